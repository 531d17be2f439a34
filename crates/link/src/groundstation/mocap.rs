//! The ground station's motion capture: poses in, measurements out.
//!
//! Simulated (seed 001 ch. 2 and §4.2): the vehicle's own pose telemetry sampled at the
//! capture rate, with the scenario's `[sensor.mocap]` noise (position per axis, a
//! body rotation vector for the attitude), latency and dropout windows; velocity from
//! the first-order filtered differentiator `s/(τs + 1)` of the captured position
//! ([`rotorlab_sim::sensor::Differentiator`]). A pose from a real system (MAVLink
//! ATT_POS_MOCAP) goes through the same latency and differentiator with no noise
//! added.
//!
//! After a gap in the captures the differentiator restarts from the mean velocity
//! across the gap.
//!
//! The safety switch (seed 001 §4.1.3) reads [`MocapTracker::bad`]: no capture for
//! longer than the timeout, or a capture that jumps more than `max_jump_m` from the last.

use std::collections::VecDeque;

use nalgebra::{UnitQuaternion, Vector3};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rotorlab_control::Measurement;
use rotorlab_sim::sensor::{Differentiator, MocapSpec};

/// A pose at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Capture time (the vehicle's clock) \[s\].
    pub t_s: f64,
    /// Position NED \[m\].
    pub p_ned: Vector3<f64>,
    /// Attitude.
    pub q_ned_from_frd: UnitQuaternion<f64>,
}

/// Noise, latency and dropouts of simulated captures, and the tracker's limits.
#[derive(Debug, Clone, PartialEq)]
pub struct MocapModel {
    /// Capture period \[s\].
    pub period_s: f64,
    /// Position noise per axis \[m\].
    pub position_noise_m: f64,
    /// Attitude noise per axis \[rad\].
    pub attitude_noise_rad: f64,
    /// Latency \[s\].
    pub latency_s: f64,
    /// Velocity differentiator τ \[s\].
    pub velocity_filter_s: f64,
    /// Windows `[start, end)` \[s\] without captures.
    pub dropouts: Vec<[f64; 2]>,
    /// Silence that makes the data bad \[s\].
    pub timeout_s: f64,
    /// A jump between captures that makes the data bad \[m\].
    pub max_jump_m: f64,
}

impl MocapModel {
    /// The model of a scenario's `[sensor.mocap]` with physics step `dt_s`; without
    /// one: 100 Hz, no noise, no latency, τ = 0.05 s (seed 001 ch. 2: a 100 Hz system).
    #[must_use]
    pub fn from_spec(spec: Option<&MocapSpec>, dt_s: f64, timeout_s: f64) -> Self {
        match spec {
            Some(s) => Self {
                period_s: s.period_steps.max(1) as f64 * dt_s,
                position_noise_m: s.position_noise_m,
                attitude_noise_rad: s.attitude_noise_rad,
                latency_s: s.latency_steps as f64 * dt_s,
                velocity_filter_s: s.velocity_filter_s,
                dropouts: s.dropouts.clone(),
                timeout_s,
                max_jump_m: 1.0,
            },
            None => Self {
                period_s: 0.01,
                position_noise_m: 0.0,
                attitude_noise_rad: 0.0,
                latency_s: 0.0,
                velocity_filter_s: 0.05,
                dropouts: Vec::new(),
                timeout_s,
                max_jump_m: 1.0,
            },
        }
    }
}

/// Captures through latency and the differentiator into measurements.
#[derive(Debug, Clone)]
pub struct MocapTracker {
    model: MocapModel,
    rng: ChaCha8Rng,
    next_capture_s: f64,
    queue: VecDeque<Pose>,
    last: Option<Pose>,
    diff: Differentiator<Vector3<f64>>,
    jumped: bool,
}

fn gauss3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        StandardNormal.sample(rng),
        StandardNormal.sample(rng),
        StandardNormal.sample(rng),
    )
}

impl MocapTracker {
    /// A tracker with `model`, noise drawn from `rng`.
    #[must_use]
    pub fn new(model: MocapModel, rng: ChaCha8Rng) -> Self {
        let diff = Differentiator::new(Vector3::zeros(), model.period_s, model.velocity_filter_s);
        Self {
            model,
            rng,
            next_capture_s: f64::NEG_INFINITY,
            queue: VecDeque::new(),
            last: None,
            diff,
            jumped: false,
        }
    }

    /// Offer the vehicle's true pose at `pose.t_s`: captured (with noise) when a
    /// capture is due and not in a dropout; `simulated` false takes it as it is (a
    /// real capture system's pose).
    pub fn offer(&mut self, pose: Pose, simulated: bool) {
        if simulated {
            if pose.t_s + 1e-9 < self.next_capture_s {
                return;
            }
            self.next_capture_s = if self.next_capture_s.is_finite() {
                (self.next_capture_s + self.model.period_s).max(pose.t_s)
            } else {
                pose.t_s + self.model.period_s
            };
            if self
                .model
                .dropouts
                .iter()
                .any(|[a, b]| pose.t_s >= *a && pose.t_s < *b)
            {
                return;
            }
        }
        let mut p = pose;
        if simulated {
            p.p_ned += gauss3(&mut self.rng) * self.model.position_noise_m;
            let rv = gauss3(&mut self.rng) * self.model.attitude_noise_rad;
            p.q_ned_from_frd = pose.q_ned_from_frd * UnitQuaternion::from_scaled_axis(rv);
        }
        self.queue.push_back(p);
    }

    /// The captures whose latency has passed by `now_s`, through the differentiator;
    /// the measurement of the newest, if any arrived.
    pub fn arrived(&mut self, now_s: f64, w_frd: Vector3<f64>) -> Option<Measurement> {
        let mut out = None;
        while let Some(front) = self.queue.front().copied() {
            if front.t_s + self.model.latency_s > now_s + 1e-9 {
                break;
            }
            self.queue.pop_front();
            if let Some(l) = self.last {
                self.jumped = (front.p_ned - l.p_ned).norm() > self.model.max_jump_m;
                // After a gap (a dropout) the differentiator restarts from the mean
                // velocity across it, not from a one-period difference of the whole gap.
                let gap = front.t_s - l.t_s;
                if gap > 1.5 * self.model.period_s {
                    self.diff
                        .restart(front.p_ned, (front.p_ned - l.p_ned) / gap);
                }
            }
            let restarted = self
                .last
                .is_some_and(|l| front.t_s - l.t_s > 1.5 * self.model.period_s);
            let v = if restarted {
                self.diff.rate()
            } else {
                self.diff.update(front.p_ned)
            };
            self.last = Some(front);
            out = Some(Measurement {
                t: now_s,
                p_ned: front.p_ned,
                v_ned: v,
                q_ned_from_frd: front.q_ned_from_frd,
                w_frd,
            });
        }
        out
    }

    /// Whether the data is bad at `now_s`: none yet, none for longer than the
    /// timeout (plus the latency), or the last capture jumped.
    #[must_use]
    pub fn bad(&self, now_s: f64) -> bool {
        match self.last {
            None => true,
            Some(l) => self.jumped || now_s - l.t_s > self.model.timeout_s + self.model.latency_s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_chacha::rand_core::SeedableRng;

    fn model() -> MocapModel {
        MocapModel {
            period_s: 0.01,
            position_noise_m: 0.0,
            attitude_noise_rad: 0.0,
            latency_s: 0.03,
            velocity_filter_s: 0.05,
            dropouts: vec![[1.0, 1.5]],
            timeout_s: 0.2,
            max_jump_m: 1.0,
        }
    }

    fn pose(t: f64, x: f64) -> Pose {
        Pose {
            t_s: t,
            p_ned: Vector3::new(x, 0.0, -1.0),
            q_ned_from_frd: UnitQuaternion::identity(),
        }
    }

    #[test]
    fn latency_differentiator_dropout_and_jump() {
        let mut m = MocapTracker::new(model(), ChaCha8Rng::seed_from_u64(1));
        // A 2 m/s ramp offered every 5 ms: captured every 10 ms, seen 30 ms later.
        let mut last = None;
        for k in 0..=180 {
            let t = k as f64 * 0.005;
            m.offer(pose(t, 2.0 * t), true);
            if let Some(meas) = m.arrived(t, Vector3::zeros()) {
                last = Some((t, meas));
            }
        }
        let (t, meas) = last.unwrap();
        assert!((t - 0.9).abs() < 1e-9);
        // The newest capture arrived is from 0.87 s (latency 30 ms).
        assert!((meas.p_ned.x - 1.74).abs() < 1e-9, "{}", meas.p_ned.x);
        // The differentiator follows the ramp's slope (τ = 50 ms, 0.87 s in).
        assert!((meas.v_ned.x - 2.0).abs() < 1e-6, "{}", meas.v_ned.x);
        assert!(!m.bad(0.9));
        // In the dropout [1.0, 1.5): nothing is captured; bad after 0.2 + 0.03 s.
        for k in 181..=300 {
            let t = k as f64 * 0.005;
            m.offer(pose(t, 2.0 * t), true);
            let _ = m.arrived(t, Vector3::zeros());
        }
        assert!(m.bad(1.3), "silent since 0.99 s");
        // After the gap the velocity restarts from the mean across it (2 m/s), not from
        // the whole gap's displacement in one period.
        let after = m.arrived(1.53, Vector3::zeros()).unwrap();
        assert!((after.v_ned.x - 2.0).abs() < 1e-9, "{}", after.v_ned.x);
        // A 5 m jump is bad at once.
        m.offer(pose(1.6, 8.0), true);
        m.arrived(1.7, Vector3::zeros());
        assert!(m.bad(1.7));
    }
}
