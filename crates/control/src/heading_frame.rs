//! The heading frame and the first-order command filter of the seed 001 ground-station
//! controllers (`001_4e85cbc9babbdfaf.txt` §4.1.3 and Figure 4.4).
//!
//! The heading frame turns NED about down by the heading ψ: `T_hf/I = [cos ψ, sin ψ;
//! −sin ψ, cos ψ]` on the horizontal components, the vertical (down) component
//! unchanged. The command filter is `x_cmd = x_input/(τ s + 1)` with
//! `ẋ_cmd = s x_input/(τ s + 1)`, discretised exactly over a held step.

use nalgebra::{UnitQuaternion, Vector3};

/// `v` (NED) in the heading frame of heading `yaw` \[rad\].
#[must_use]
pub fn hf_from_ned(v: &Vector3<f64>, yaw: f64) -> Vector3<f64> {
    let (s, c) = yaw.sin_cos();
    Vector3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z)
}

/// `v` (heading frame of heading `yaw`) in NED.
#[must_use]
pub fn ned_from_hf(v: &Vector3<f64>, yaw: f64) -> Vector3<f64> {
    let (s, c) = yaw.sin_cos();
    Vector3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z)
}

/// ZYX heading of an attitude \[rad\]: the direction of the FRD x axis in NED.
#[must_use]
pub fn yaw_of(q: &UnitQuaternion<f64>) -> f64 {
    (2.0 * (q.w * q.k + q.i * q.j)).atan2(1.0 - 2.0 * (q.j * q.j + q.k * q.k))
}

/// The first-order command filter on three axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter {
    tau_s: f64,
    value: Option<Vector3<f64>>,
}

impl CommandFilter {
    /// A filter with time constant `tau_s` \[s\], started at the first input's
    /// measured value ([`CommandFilter::step`]).
    #[must_use]
    pub fn new(tau_s: f64) -> Self {
        Self { tau_s, value: None }
    }

    /// One held step of `dt_s`: returns `(x_cmd, ẋ_cmd)` after it, where `ẋ_cmd` is the
    /// rate at the start of the step. The first call starts the filter at `start`
    /// (so a command from rest gives no kick).
    pub fn step(
        &mut self,
        input: Vector3<f64>,
        start: Vector3<f64>,
        dt_s: f64,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let x = self.value.unwrap_or(start);
        let rate = (input - x) / self.tau_s;
        let next = input + (x - input) * (-dt_s / self.tau_s).exp();
        self.value = Some(next);
        (next, rate)
    }

    /// Back to unstarted.
    pub fn reset(&mut self) {
        self.value = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_frame_round_trip_and_quarter_turn() {
        let v = Vector3::new(1.0, 2.0, 3.0);
        let back = ned_from_hf(&hf_from_ned(&v, 0.7), 0.7);
        assert!((back - v).norm() < 1e-15);
        // Heading east: north is to the left (−y in the heading frame).
        let hf = hf_from_ned(&Vector3::new(1.0, 0.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert!((hf - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
        let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.7);
        assert!((yaw_of(&q) - 0.7).abs() < 1e-12);
    }

    /// A unit step through 1/(τs + 1): after one time constant 1 − e^{−1}.
    #[test]
    fn filter_follows_the_first_order_response() {
        let mut f = CommandFilter::new(0.7);
        let mut x = Vector3::zeros();
        for _ in 0..700 {
            x = f
                .step(Vector3::new(1.0, 0.0, 0.0), Vector3::zeros(), 1e-3)
                .0;
        }
        assert!((x.x - (1.0 - (-1.0_f64).exp())).abs() < 1e-12);
    }
}
