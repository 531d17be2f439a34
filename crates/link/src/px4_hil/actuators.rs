//! `HIL_ACTUATOR_CONTROLS` → rotor speed commands.
//!
//! PX4 sends its actuator outputs as `controls[i]` in 0..1 for motors (PX4's
//! `simulator_mavlink` copies `actuator_outputs_sim`, and zeros while disarmed). As
//! the Gazebo Classic motor model does (rotor speed proportional to the input), the
//! link maps a control `u` linearly onto the rotor's speed range from the vehicle file:
//!
//! ```text
//! armed:     ω = ω_min + clamp(u, 0, 1) · (ω_max − ω_min)     (NaN reads as 0)
//! disarmed:  ω = 0   (the stop command; the plant treats an exact 0 as stopped)
//! ```
//!
//! PX4's quad-X order (`ROMFS/px4fmu_common/init.d-posix/airframes/10015_gazebo-classic_iris`
//! and `10016_none_iris`: `CA_ROTOR0..3` at (+0.1515, +0.245), (−0.1515, −0.1875),
//! (+0.1515, −0.245), (−0.1515, +0.1875) m with `CA_ROTORn_KM` +0.05, +0.05, −0.05,
//! −0.05, i.e. CCW, CCW, CW, CW; `PWM_MAIN_FUNC1..4 = 101..104`, Motor 1..4 on outputs
//! 1..4):
//!
//! | control | PX4 motor | position | spin (from above) |
//! |---|---|---|---|
//! | 0 | 1 | front right | CCW |
//! | 1 | 2 | back left | CCW |
//! | 2 | 3 | front left | CW |
//! | 3 | 4 | back right | CW |
//!
//! `vehicles/iris-plus.toml` lists its rotors in this order (front right CCW, back
//! left CCW, front left CW, back right CW — ArduCopter's quad-X order is the same), so
//! rotor *i* takes control *i* by default. Another order is given as the control
//! channel (1-based) of each rotor in the vehicle file's order (`--motor-map`).

use rotorlab_control::RotorCommand;
use rotorlab_vehicle::{MAX_ROTORS, VehicleParams};

use crate::LinkError;

/// Number of control channels of `HIL_ACTUATOR_CONTROLS`.
pub const CHANNELS: usize = 16;

/// Which control channel drives each rotor, with the rotors' speed ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorMap {
    channel_of_rotor: Vec<usize>,
    omega_min_rad_s: Vec<f64>,
    omega_max_rad_s: Vec<f64>,
}

impl ActuatorMap {
    /// The control channels (0-based) of each rotor from `"c1,c2,..."` (1-based
    /// channel numbers, one per rotor in the vehicle file's order).
    ///
    /// # Errors
    /// [`LinkError::MotorMap`] for a number outside 1..=16 or a repeated one.
    pub fn parse(text: &str) -> Result<Vec<usize>, LinkError> {
        let mut out = Vec::new();
        for part in text.split(',') {
            let t = part.trim();
            let n: usize = t.parse().map_err(|_| {
                LinkError::MotorMap(format!(
                    "`{t}` is not a control channel (1..16) in `{text}`"
                ))
            })?;
            if !(1..=CHANNELS).contains(&n) {
                return Err(LinkError::MotorMap(format!(
                    "control channel {n} is outside 1..16 in `{text}`"
                )));
            }
            if out.contains(&(n - 1)) {
                return Err(LinkError::MotorMap(format!(
                    "control channel {n} is given twice in `{text}`"
                )));
            }
            out.push(n - 1);
        }
        Ok(out)
    }

    /// The map for `vehicle`: `channels` (0-based, one per rotor; `None`: rotor *i* on
    /// control *i*, PX4's order, module docs).
    ///
    /// # Errors
    /// [`LinkError::MotorMap`] when the count differs from the vehicle's rotors, a
    /// channel is beyond 15, or there are more rotors than channels.
    pub fn for_vehicle(
        vehicle: &VehicleParams,
        channels: Option<&[usize]>,
    ) -> Result<Self, LinkError> {
        let rotors = vehicle.rotors();
        let n = rotors.len();
        if n > CHANNELS.min(MAX_ROTORS) {
            return Err(LinkError::MotorMap(format!(
                "{n} rotors, at most {}",
                CHANNELS.min(MAX_ROTORS)
            )));
        }
        let channel_of_rotor = channels.map_or_else(|| (0..n).collect(), <[usize]>::to_vec);
        if channel_of_rotor.len() != n {
            return Err(LinkError::MotorMap(format!(
                "{} control channels given for the {n} rotors of `{}`",
                channel_of_rotor.len(),
                vehicle.name()
            )));
        }
        if let Some(c) = channel_of_rotor.iter().find(|c| **c >= CHANNELS) {
            return Err(LinkError::MotorMap(format!(
                "control channel {} is outside 1..16",
                c + 1
            )));
        }
        Ok(Self {
            channel_of_rotor,
            omega_min_rad_s: rotors.iter().map(|r| r.omega_min_rad_s).collect(),
            omega_max_rad_s: rotors.iter().map(|r| r.omega_max_rad_s).collect(),
        })
    }

    /// 0-based control channel of each rotor.
    #[must_use]
    pub fn channels(&self) -> &[usize] {
        &self.channel_of_rotor
    }

    /// Rotor speed commands \[rad/s\] for `controls` (module docs' map).
    #[must_use]
    pub fn command(&self, controls: &[f32; CHANNELS], armed: bool) -> RotorCommand {
        let n = self.channel_of_rotor.len();
        let mut cmd = RotorCommand::zeros(n);
        if !armed {
            return cmd;
        }
        for (i, c) in self.channel_of_rotor.iter().enumerate() {
            let u = f64::from(controls.get(*c).copied().unwrap_or(0.0));
            let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
            let (lo, hi) = (self.omega_min_rad_s[i], self.omega_max_rad_s[i]);
            cmd.omega_rad_s[i] = lo + u * (hi - lo);
        }
        cmd
    }

    /// The control of rotor `i` that commands `omega_rad_s` (the inverse of
    /// [`ActuatorMap::command`] while armed; `None` outside the rotor's range).
    #[must_use]
    pub fn control_for_omega(&self, i: usize, omega_rad_s: f64) -> Option<f64> {
        let lo = *self.omega_min_rad_s.get(i)?;
        let hi = *self.omega_max_rad_s.get(i)?;
        let u = (omega_rad_s - lo) / (hi - lo);
        (0.0..=1.0).contains(&u).then_some(u)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn iris() -> VehicleParams {
        rotorlab_vehicle::builtin::load("iris-plus").unwrap()
    }

    /// Armed: u = 0 → ω_min = 141.79 rad/s, u = 1 → ω_max = 690.73 rad/s, u = 0.5 →
    /// the middle, out-of-range and NaN inputs clamped (vehicles/iris-plus.toml);
    /// disarmed: all 0 whatever the controls.
    #[test]
    fn controls_map_linearly_onto_the_speed_range() {
        let m = ActuatorMap::for_vehicle(&iris(), None).unwrap();
        let mut u = [0.0_f32; CHANNELS];
        u[1] = 1.0;
        u[2] = 0.5;
        u[3] = f32::NAN;
        u[4] = 0.9;
        let c = m.command(&u, true);
        assert_eq!(c.n, 4);
        let want = [141.79, 690.73, 0.5 * (141.79 + 690.73), 141.79];
        for (got, w) in c.omega_rad_s.iter().zip(want) {
            assert!((got - w).abs() < 1e-9, "{got} vs {w}");
        }
        u[0] = 7.0;
        assert!((m.command(&u, true).omega_rad_s[0] - 690.73).abs() < 1e-9);
        assert!(m.command(&u, false).omega_rad_s.iter().all(|w| *w == 0.0));
        let back = m.control_for_omega(2, want[2]).unwrap();
        assert!((back - 0.5).abs() < 1e-12);
    }

    /// A permuted map takes rotor 1 from control 3; bad texts are refused.
    #[test]
    fn permuted_map_and_errors() {
        let ch = ActuatorMap::parse("3, 1,4,2").unwrap();
        assert_eq!(ch, vec![2, 0, 3, 1]);
        let m = ActuatorMap::for_vehicle(&iris(), Some(&ch)).unwrap();
        let mut u = [0.0_f32; CHANNELS];
        u[2] = 1.0;
        assert!((m.command(&u, true).omega_rad_s[0] - 690.73).abs() < 1e-9);
        for bad in ["1,2,x,4", "1,1,2,3", "0,1,2,3", "1,2,3,17"] {
            let e = ActuatorMap::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("motor map: "), "{e}");
        }
        let e = ActuatorMap::for_vehicle(&iris(), Some(&[0, 1, 2])).unwrap_err();
        assert!(e.to_string().contains("3 control channels"), "{e}");
    }
}
