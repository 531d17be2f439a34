//! Test-signal injection: a recorded signal added to the plant's command after the
//! feedback controller, for system identification in closed loop.
//!
//! Seed `001_4e85cbc9babbdfaf.txt` §3.3 injects its sweeps "after the feedback
//! controller" with an authority K, `δ_total = K δ_injected + δ_controller`. A scenario's
//! `[[injection]]` does that with a signal read from CSV (as `rotorlab signal` writes it):
//!
//! ```toml
//! [[injection]]
//! signal_csv = "sweep.csv"   # relative to the scenario file
//! column = "sweep"           # default: the second column; time is the first (seconds)
//! at = "rc_pitch_us"         # a plant input (rc_*_us, omega_cmd_i), or on a rotor
//!                            # vehicle thrust_n / torque_x_nm / torque_y_nm / torque_z_nm
//! gain = 1.0                 # authority K
//! start_s = 5.0              # when the signal's t = 0 is played
//! ```
//!
//! The signal is interpolated linearly in time and is zero before its first and after its
//! last sample (nothing is extrapolated). On a rotor vehicle a thrust or torque injection
//! enters through the allocation's pseudo-inverse on the squared rotor speeds,
//! `ω_i² ← ω_i² + Σ_j E⁺_ij δw_j` (the mixer input, after the controller), so the injected
//! wrench is exact while no rotor reaches a limit.

use serde::Deserialize;

/// One `[[injection]]` table as written.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InjectionFile {
    /// CSV file of the signal (time in the first column, seconds).
    pub signal_csv: String,
    /// Column of the signal (default: the second).
    pub column: Option<String>,
    /// Where it is added (module documentation).
    pub at: String,
    /// Authority K.
    #[serde(default = "one")]
    pub gain: f64,
    /// Model time at which the signal's t = 0 is played \[s\].
    #[serde(default)]
    pub start_s: f64,
}

fn one() -> f64 {
    1.0
}

/// Where an injection is added.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InjectionPoint {
    /// Plant input `i` (its own unit).
    Input(usize),
    /// Wrench component `j` of a rotor vehicle's allocation: 0 thrust \[N\], 1..3
    /// torque x, y, z \[N·m\].
    Wrench(usize),
}

/// A validated injection.
#[derive(Debug, Clone, PartialEq)]
pub struct Injection {
    /// Where it is added.
    pub point: InjectionPoint,
    /// Authority K.
    pub gain: f64,
    /// When the signal starts \[s\].
    pub start_s: f64,
    /// Sample times of the signal, increasing \[s\].
    pub t_s: Vec<f64>,
    /// Signal values.
    pub value: Vec<f64>,
}

impl Injection {
    /// `K δ(t − start)`, linear between samples, 0 outside the record.
    #[must_use]
    pub fn at(&self, t: f64) -> f64 {
        let tau = t - self.start_s;
        let (Some(&t0), Some(&t1)) = (self.t_s.first(), self.t_s.last()) else {
            return 0.0;
        };
        if !(tau >= t0 && tau <= t1) {
            return 0.0;
        }
        let k = self.t_s.partition_point(|x| *x <= tau).max(1) - 1;
        let v = if k + 1 < self.t_s.len() {
            let (ta, tb) = (self.t_s[k], self.t_s[k + 1]);
            let w = (tau - ta) / (tb - ta);
            self.value[k] + w * (self.value[k + 1] - self.value[k])
        } else {
            self.value[k]
        };
        self.gain * v
    }
}

/// The wrench names a rotor-vehicle injection may use, in allocation order.
pub const WRENCH: [&str; 4] = ["thrust_n", "torque_x_nm", "torque_y_nm", "torque_z_nm"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_inside_and_is_zero_outside() {
        let inj = Injection {
            point: InjectionPoint::Input(0),
            gain: 2.0,
            start_s: 1.0,
            t_s: vec![0.0, 1.0, 2.0],
            value: vec![0.0, 10.0, -10.0],
        };
        assert_eq!(inj.at(0.5), 0.0);
        assert_eq!(inj.at(1.5), 10.0);
        assert_eq!(inj.at(2.0), 20.0);
        assert_eq!(inj.at(2.75), -10.0);
        assert_eq!(inj.at(3.0), -20.0);
        assert_eq!(inj.at(3.5), 0.0);
        assert_eq!(inj.at(f64::NAN), 0.0);
    }
}
