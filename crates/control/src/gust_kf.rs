//! Horizontal wind estimation from the vehicle's tilt and measured velocity: seed
//! `001_4e85cbc9babbdfaf.txt` §5.4, where "the attitude of the IRIS+ was collected to match
//! with the identified vehicle model to estimate the wind gust" with a Kalman filter.
//!
//! Per heading-frame axis the identified translational model (seed 001 §3.1) with the
//! damping acting on the airspeed is
//!
//! `u̇ = X_u (u − u_w) − g θ`,  `v̇ = Y_v (v − v_w) + g φ`,
//!
//! and the wind is a random walk, `u̇_w = n_w`. With the velocity measured (motion
//! capture) and the tilt known, a two-state Kalman filter per axis, `x = [u, u_w]`,
//! discretised by Euler over the step, estimates the wind:
//!
//! `A = [[1 + X dt, −X dt], [0, 1]]`, `b = [−g θ dt, 0]` (`+g φ dt` laterally),
//! `Q = diag(q_v, q_w) dt`, `H = [1, 0]`, `R = r`.
//!
//! The wind is observable through the damping only (`X ≠ 0`): in a steady hover against
//! a wind the filter reads `u_w = −g θ / X_u` off the tilt.

use nalgebra::{Matrix2, Vector2, Vector3};

/// Tuning of the gust filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustKfParams {
    /// Velocity damping `X_u` \[1/s\] (negative), longitudinal.
    pub x_u_per_s: f64,
    /// Velocity damping `Y_v` \[1/s\] (negative), lateral.
    pub y_v_per_s: f64,
    /// Gravity \[m/s²\].
    pub g_m_s2: f64,
    /// Process noise density of the velocity \[(m/s)²/s\].
    pub q_velocity: f64,
    /// Process noise density of the wind (random walk) \[(m/s)²/s\].
    pub q_wind: f64,
    /// Measurement noise variance of the velocity \[(m/s)²\].
    pub r_velocity: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Axis {
    x: Vector2<f64>,
    p: Matrix2<f64>,
}

impl Axis {
    fn new() -> Self {
        Self {
            x: Vector2::zeros(),
            // A wide prior on the wind: (10 m/s)².
            p: Matrix2::new(1.0, 0.0, 0.0, 100.0),
        }
    }

    fn step(&mut self, damping: f64, accel: f64, meas: f64, k: &GustKfParams, dt: f64) {
        let a = Matrix2::new(1.0 + damping * dt, -damping * dt, 0.0, 1.0);
        self.x = a * self.x + Vector2::new(accel * dt, 0.0);
        self.p =
            a * self.p * a.transpose() + Matrix2::new(k.q_velocity * dt, 0.0, 0.0, k.q_wind * dt);
        let s = self.p[(0, 0)] + k.r_velocity;
        if s > 0.0 && s.is_finite() {
            let gain = Vector2::new(self.p[(0, 0)], self.p[(1, 0)]) / s;
            let innovation = meas - self.x[0];
            self.x += gain * innovation;
            let i_kh = Matrix2::new(1.0 - gain[0], 0.0, -gain[1], 1.0);
            self.p = i_kh * self.p;
        }
    }
}

/// The gust filter on both horizontal axes (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GustKf {
    params: GustKfParams,
    lon: Axis,
    lat: Axis,
    started: bool,
}

impl GustKf {
    /// A filter with `params`, its wind estimate starting at zero.
    #[must_use]
    pub fn new(params: GustKfParams) -> Self {
        Self {
            params,
            lon: Axis::new(),
            lat: Axis::new(),
            started: false,
        }
    }

    /// One step of `dt_s` with the measured velocity (NED, m/s), roll, pitch and heading
    /// \[rad\]; returns the wind estimate in NED \[m/s\] (vertical 0: not estimated).
    pub fn step(
        &mut self,
        v_ned: &Vector3<f64>,
        roll: f64,
        pitch: f64,
        yaw: f64,
        dt_s: f64,
    ) -> Vector3<f64> {
        let (s, c) = yaw.sin_cos();
        let u = c * v_ned.x + s * v_ned.y;
        let v = -s * v_ned.x + c * v_ned.y;
        if !self.started {
            self.lon.x[0] = u;
            self.lat.x[0] = v;
            self.started = true;
        }
        let k = self.params;
        self.lon.step(k.x_u_per_s, -k.g_m_s2 * pitch, u, &k, dt_s);
        self.lat.step(k.y_v_per_s, k.g_m_s2 * roll, v, &k, dt_s);
        let (wu, wv) = (self.lon.x[1], self.lat.x[1]);
        Vector3::new(c * wu - s * wv, s * wu + c * wv, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> GustKfParams {
        GustKfParams {
            x_u_per_s: -0.1081,
            y_v_per_s: -0.1180,
            g_m_s2: 9.81,
            q_velocity: 1e-4,
            q_wind: 0.05,
            r_velocity: 1e-4,
        }
    }

    /// A vehicle holding position (v = 0) in air moving north at 3 m/s leans against it:
    /// 0 = X_u (0 − u_w) − g θ gives θ = −X_u u_w / g = 0.1081 · 3 / 9.81 (nose up, thrust
    /// tilted south). The filter reads 3 m/s within 1 % after 60 s (the wind is seen only
    /// through the small damping).
    #[test]
    fn reads_the_wind_off_the_tilt_in_a_steady_hover() {
        let mut kf = GustKf::new(params());
        let pitch = 0.1081 * 3.0 / 9.81;
        let mut w = Vector3::zeros();
        for _ in 0..6000 {
            w = kf.step(&Vector3::zeros(), 0.0, pitch, 0.0, 0.01);
        }
        assert!((w.x - 3.0).abs() < 0.03 && w.y.abs() < 1e-9, "{w}");
        // At heading 90° (east) the same wind is v_w = −3 m/s in the heading frame, held by
        // a roll 0 = Y_v (0 − v_w) + g φ, φ = Y_v v_w / g.
        let mut kf = GustKf::new(params());
        let roll = -0.1180 * -3.0 / 9.81;
        for _ in 0..6000 {
            w = kf.step(
                &Vector3::zeros(),
                roll,
                0.0,
                std::f64::consts::FRAC_PI_2,
                0.01,
            );
        }
        assert!((w.x - 3.0).abs() < 0.03, "{w}");
    }
}
