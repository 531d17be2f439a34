//! Servo PWM → rotor speed command, per rotor, through the vehicle file's
//! `command_map` (`crates/vehicle/src/rotor.rs`, `CommandMap`).
//!
//! ArduCopter drives its motors on the servo outputs SERVO*n* whose function is
//! Motor*n* (`SERVOn_FUNCTION = 33..36` for motors 1..4, ArduCopter's usual setting of
//! SERVO1..4).
//! For the quad X frame (`FRAME_CLASS = 1`, `FRAME_TYPE = 1`; ArduPilot's
//! `libraries/AP_Motors/AP_MotorsMatrix.cpp`, `setup_quad_matrix`) the motors are:
//!
//! | SERVO | ArduCopter motor | position | spin (from above) |
//! |---|---|---|---|
//! | 1 | 1 | front right | CCW |
//! | 2 | 2 | back left | CCW |
//! | 3 | 3 | front left | CW |
//! | 4 | 4 | back right | CW |
//!
//! A vehicle file whose rotors are listed in that order (as `vehicles/iris-plus.toml`'s
//! are) takes rotor *i* from SERVO*i* ([`MotorMap::identity`]). Another order is given
//! as the servo number of each rotor, in the vehicle file's rotor order
//! ([`MotorMap::parse`], `--motor-map 3,1,4,2` on the command line);
//! [`MotorMap::for_vehicle`] checks that every rotor has a `command_map` in `pwm_us`.

use rotorlab_control::RotorCommand;
use rotorlab_vehicle::{CommandMap, MAX_ROTORS, VehicleParams};

use super::packet::ServoPacket;
use crate::LinkError;

/// Which servo output drives each rotor, with the rotors' PWM maps.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorMap {
    /// 0-based servo index of each rotor, in the vehicle file's rotor order.
    servo_of_rotor: Vec<usize>,
    /// The PWM → ω map of each rotor.
    maps: Vec<CommandMap>,
}

/// Servo numbers (1-based) of each rotor: `"1,2,3,4"`.
///
/// # Errors
/// [`LinkError::MotorMap`] for a number that is not 1..=32 or a repeated one.
fn parse_servos(text: &str) -> Result<Vec<usize>, LinkError> {
    let mut out = Vec::new();
    for part in text.split(',') {
        let t = part.trim();
        let n: usize = t.parse().map_err(|_| {
            LinkError::MotorMap(format!("`{t}` is not a servo number (1..32) in `{text}`"))
        })?;
        if !(1..=32).contains(&n) {
            return Err(LinkError::MotorMap(format!(
                "servo {n} is outside 1..32 in `{text}`"
            )));
        }
        if out.contains(&(n - 1)) {
            return Err(LinkError::MotorMap(format!(
                "servo {n} is given twice in `{text}`"
            )));
        }
        out.push(n - 1);
    }
    Ok(out)
}

impl MotorMap {
    /// Rotor *i* on SERVO*i* for `n` rotors (ArduCopter's motor order, module docs).
    #[must_use]
    pub fn identity(n: usize) -> Vec<usize> {
        (0..n).collect()
    }

    /// The servo index of each rotor from `"s1,s2,..."` (1-based servo numbers, one per
    /// rotor in the vehicle file's order).
    ///
    /// # Errors
    /// As [`parse_servos`].
    pub fn parse(text: &str) -> Result<Vec<usize>, LinkError> {
        parse_servos(text)
    }

    /// The map for `vehicle`: `servos` (0-based, one per rotor; `None`: identity).
    ///
    /// # Errors
    /// [`LinkError::MotorMap`] when the count differs from the vehicle's rotors, a
    /// servo index is beyond 31, or a rotor has no `command_map` in `pwm_us`.
    pub fn for_vehicle(
        vehicle: &VehicleParams,
        servos: Option<&[usize]>,
    ) -> Result<Self, LinkError> {
        let rotors = vehicle.rotors();
        let n = rotors.len();
        let servo_of_rotor = servos.map_or_else(|| Self::identity(n), <[usize]>::to_vec);
        if servo_of_rotor.len() != n {
            return Err(LinkError::MotorMap(format!(
                "{} servo numbers given for the {n} rotors of `{}`",
                servo_of_rotor.len(),
                vehicle.name()
            )));
        }
        if n > MAX_ROTORS {
            return Err(LinkError::MotorMap(format!(
                "{n} rotors, at most {MAX_ROTORS}"
            )));
        }
        if let Some(s) = servo_of_rotor.iter().find(|s| **s >= 32) {
            return Err(LinkError::MotorMap(format!(
                "servo {} is outside 1..32",
                s + 1
            )));
        }
        let mut maps = Vec::with_capacity(n);
        for (i, r) in rotors.iter().enumerate() {
            match &r.command_map {
                Some(m) if m.input_unit() == "pwm_us" => maps.push(m.clone()),
                Some(m) => {
                    return Err(LinkError::MotorMap(format!(
                        "rotor {} of `{}` maps `{}`, not `pwm_us`",
                        i + 1,
                        vehicle.name(),
                        m.input_unit()
                    )));
                }
                None => {
                    return Err(LinkError::MotorMap(format!(
                        "rotor {} of `{}` has no command_map (PWM → rotor speed); add [rotor_defaults.command_map] to the vehicle file",
                        i + 1,
                        vehicle.name()
                    )));
                }
            }
        }
        Ok(Self {
            servo_of_rotor,
            maps,
        })
    }

    /// 0-based servo index of each rotor.
    #[must_use]
    pub fn servos(&self) -> &[usize] {
        &self.servo_of_rotor
    }

    /// Rotor speed commands \[rad/s\] of one packet: rotor *i* gets
    /// `command_map_i(pwm[servo_i])` (the plant clamps to its speed range). A servo
    /// beyond the packet's channels reads as 0 µs.
    #[must_use]
    pub fn command(&self, pkt: &ServoPacket) -> RotorCommand {
        let n = self.maps.len();
        let mut cmd = RotorCommand::zeros(n);
        for (i, (s, m)) in self.servo_of_rotor.iter().zip(&self.maps).enumerate() {
            let pwm = if *s < pkt.channels {
                pkt.pwm_us.get(*s).copied().unwrap_or(0)
            } else {
                0
            };
            cmd.omega_rad_s[i] = m.omega_rad_s(f64::from(pwm));
        }
        cmd
    }

    /// The PWM \[µs\] at which rotor `i`'s map gives `omega_rad_s` (bisection on the
    /// monotone map over 800..2200 µs, to 1e-6 µs; for peers and tests that need the
    /// hover PWM).
    #[must_use]
    pub fn pwm_for_omega(&self, i: usize, omega_rad_s: f64) -> Option<f64> {
        let m = self.maps.get(i)?;
        let (mut lo, mut hi) = (800.0_f64, 2200.0_f64);
        if m.omega_rad_s(lo) > omega_rad_s || m.omega_rad_s(hi) < omega_rad_s {
            return None;
        }
        while hi - lo > 1e-6 {
            let mid = 0.5 * (lo + hi);
            if m.omega_rad_s(mid) < omega_rad_s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn iris() -> VehicleParams {
        rotorlab_vehicle::builtin::load("iris-plus").unwrap()
    }

    /// Identity order: rotor i reads SERVO i; seed 002 Table 3.1's PWM 1500 µs gives
    /// 4631 rpm (within 1e-9 rad/s).
    #[test]
    fn identity_map_reads_each_rotor_from_its_servo() {
        let m = MotorMap::for_vehicle(&iris(), None).unwrap();
        let pkt = ServoPacket::new16(1200, 1, &[1500, 1000, 2000, 1100]);
        let c = m.command(&pkt);
        let rpm = std::f64::consts::TAU / 60.0;
        assert_eq!(c.n, 4);
        for (got, want) in c.omega_rad_s.iter().zip([4631.0, 1354.0, 7907.0, 2009.0]) {
            assert!((got - want * rpm).abs() < 1e-9, "{got}");
        }
    }

    /// A permuted map takes rotor 1 from SERVO3 etc.; bad texts are refused.
    #[test]
    fn permuted_map_and_errors() {
        let servos = MotorMap::parse("3, 1,4,2").unwrap();
        assert_eq!(servos, vec![2, 0, 3, 1]);
        let m = MotorMap::for_vehicle(&iris(), Some(&servos)).unwrap();
        let pkt = ServoPacket::new16(1200, 1, &[1000, 1100, 1500, 1200]);
        let c = m.command(&pkt);
        let base = MotorMap::for_vehicle(&iris(), None).unwrap();
        let id = base.command(&pkt);
        assert_eq!(c.omega_rad_s[0], id.omega_rad_s[2]);
        assert_eq!(c.omega_rad_s[1], id.omega_rad_s[0]);
        for bad in ["1,2,x,4", "1,1,2,3", "0,1,2,3", "1,2,3,33"] {
            let e = MotorMap::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with("motor map: "), "{e}");
        }
        let e = MotorMap::for_vehicle(&iris(), Some(&[0, 1, 2])).unwrap_err();
        assert!(e.to_string().contains("3 servo numbers"), "{e}");
    }

    /// The inverse map gives back the PWM of a speed within 1e-4 µs.
    #[test]
    fn pwm_for_omega_inverts_the_map() {
        let m = MotorMap::for_vehicle(&iris(), None).unwrap();
        let w = m
            .command(&ServoPacket::new16(1200, 1, &[1437; 4]))
            .omega_rad_s[0];
        assert!((m.pwm_for_omega(0, w).unwrap() - 1437.0).abs() < 1e-4);
        assert!(m.pwm_for_omega(0, 1e6).is_none());
    }
}
