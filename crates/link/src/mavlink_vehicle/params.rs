//! The endpoint's parameters: its flight-mode settings under PX4's names and units,
//! and the controller's gains under `rotorlab`'s gains-file keys, read and set over
//! MAVLink's parameter protocol (PARAM_REQUEST_LIST / PARAM_REQUEST_READ / PARAM_SET).
//!
//! The defaults are PX4's (v1.14 parameter reference) except where a smaller
//! number suits a vehicle flown in a room or a test: those say so.

/// What the vehicle does when the ground station's heartbeat stops (PX4 `NAV_DLL_ACT`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinkLossAction {
    /// Nothing (PX4 0, "disabled").
    None,
    /// Hold the position (PX4 1).
    Hold,
    /// Return to launch and land (PX4 2).
    ReturnToLaunch,
    /// Land where it is (PX4 3).
    Land,
}

impl LinkLossAction {
    /// PX4's `NAV_DLL_ACT` number.
    #[must_use]
    pub fn px4(self) -> f64 {
        match self {
            Self::None => 0.0,
            Self::Hold => 1.0,
            Self::ReturnToLaunch => 2.0,
            Self::Land => 3.0,
        }
    }

    /// The action of PX4's `NAV_DLL_ACT` number, if the endpoint has it.
    #[must_use]
    pub fn from_px4(v: f64) -> Option<Self> {
        match v {
            0.0 => Some(Self::None),
            1.0 => Some(Self::Hold),
            2.0 => Some(Self::ReturnToLaunch),
            3.0 => Some(Self::Land),
            _ => None,
        }
    }

    /// The action named `hold`, `land`, `rtl` or `none` (the CLI's spelling).
    #[must_use]
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "none" => Some(Self::None),
            "hold" => Some(Self::Hold),
            "rtl" => Some(Self::ReturnToLaunch),
            "land" => Some(Self::Land),
            _ => None,
        }
    }
}

/// The flight-mode settings (PX4 names in the field docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AutopilotParams {
    /// `MIS_TAKEOFF_ALT`: take-off altitude above the take-off point \[m\]. PX4 2.5.
    pub takeoff_alt_m: f64,
    /// `RTL_RETURN_ALT`: return altitude above home \[m\] (the vehicle climbs to it
    /// if lower). PX4 60; here 10, for test areas and rooms.
    pub rtl_return_alt_m: f64,
    /// `MPC_LAND_SPEED`: descent rate of Land and the end of RTL [m/s]. PX4 0.7.
    pub land_speed_m_s: f64,
    /// `NAV_ACC_RAD`: a waypoint or the return point counts as reached within this
    /// distance \[m\]. PX4 10 (a fixed-wing number); here 0.5.
    pub acceptance_radius_m: f64,
    /// `COM_DL_LOSS_T`: ground-station heartbeat silence that is a lost link \[s\],
    /// wall-clock time. PX4 10.
    pub link_loss_timeout_s: f64,
    /// `NAV_DLL_ACT`: what a lost link does. PX4 0 (disabled); here return to launch.
    pub link_loss_action: LinkLossAction,
    /// `COM_OF_LOSS_T`: offboard setpoint silence after which the vehicle holds \[s\]
    /// (simulation time). PX4 1.
    pub offboard_loss_timeout_s: f64,
    /// `COM_DISARM_LAND`: landed this long → disarm \[s\]. PX4 2.
    pub disarm_landed_s: f64,
    /// `COM_DISARM_PRFLT`: armed on the ground without taking off this long →
    /// disarm \[s\] (≤ 0: never). PX4 10.
    pub disarm_preflight_s: f64,
    /// `MPC_MAN_TILT_MAX`: stick tilt at full deflection \[deg\]. PX4 35.
    pub manual_tilt_max_deg: f64,
    /// `MPC_MAN_Y_MAX`: stick yaw rate at full deflection [deg/s]. PX4 150.
    pub manual_yaw_rate_max_deg_s: f64,
    /// `MPC_VEL_MANUAL`: stick horizontal speed at full deflection in Position mode
    /// [m/s]. PX4 10; here 5.
    pub manual_speed_m_s: f64,
    /// `MPC_Z_VEL_MAX_UP`: stick climb rate at full throttle [m/s]. PX4 3.
    pub climb_rate_max_m_s: f64,
    /// `MPC_Z_VEL_MAX_DN`: stick descent rate at zero throttle [m/s]. PX4 1.5 (1 in
    /// older releases).
    pub descent_rate_max_m_s: f64,
    /// `RC3_TRIM`: the RC override throttle PWM read as centre stick \[µs\], in
    /// (1000, 2016). Default 1508, the middle (PX4's RC3_TRIM is 1000 for its own
    /// throttle convention; here it is the centre of the RC override map).
    pub rc_throttle_trim_us: f64,
}

impl Default for AutopilotParams {
    fn default() -> Self {
        Self {
            takeoff_alt_m: 2.5,
            rtl_return_alt_m: 10.0,
            land_speed_m_s: 0.7,
            acceptance_radius_m: 0.5,
            link_loss_timeout_s: 10.0,
            link_loss_action: LinkLossAction::ReturnToLaunch,
            offboard_loss_timeout_s: 1.0,
            disarm_landed_s: 2.0,
            disarm_preflight_s: 10.0,
            manual_tilt_max_deg: 35.0,
            manual_yaw_rate_max_deg_s: 150.0,
            manual_speed_m_s: 5.0,
            climb_rate_max_m_s: 3.0,
            descent_rate_max_m_s: 1.5,
            rc_throttle_trim_us: 1508.0,
        }
    }
}

/// The PX4 names of [`AutopilotParams`], in listing order.
pub const NAMES: [&str; 15] = [
    "MIS_TAKEOFF_ALT",
    "RTL_RETURN_ALT",
    "MPC_LAND_SPEED",
    "NAV_ACC_RAD",
    "COM_DL_LOSS_T",
    "NAV_DLL_ACT",
    "COM_OF_LOSS_T",
    "COM_DISARM_LAND",
    "COM_DISARM_PRFLT",
    "MPC_MAN_TILT_MAX",
    "MPC_MAN_Y_MAX",
    "MPC_VEL_MANUAL",
    "MPC_Z_VEL_MAX_UP",
    "MPC_Z_VEL_MAX_DN",
    "RC3_TRIM",
];

impl AutopilotParams {
    /// The value of parameter `name`, if it is one of [`NAMES`].
    #[must_use]
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "MIS_TAKEOFF_ALT" => self.takeoff_alt_m,
            "RTL_RETURN_ALT" => self.rtl_return_alt_m,
            "MPC_LAND_SPEED" => self.land_speed_m_s,
            "NAV_ACC_RAD" => self.acceptance_radius_m,
            "COM_DL_LOSS_T" => self.link_loss_timeout_s,
            "NAV_DLL_ACT" => self.link_loss_action.px4(),
            "COM_OF_LOSS_T" => self.offboard_loss_timeout_s,
            "COM_DISARM_LAND" => self.disarm_landed_s,
            "COM_DISARM_PRFLT" => self.disarm_preflight_s,
            "MPC_MAN_TILT_MAX" => self.manual_tilt_max_deg,
            "MPC_MAN_Y_MAX" => self.manual_yaw_rate_max_deg_s,
            "MPC_VEL_MANUAL" => self.manual_speed_m_s,
            "MPC_Z_VEL_MAX_UP" => self.climb_rate_max_m_s,
            "MPC_Z_VEL_MAX_DN" => self.descent_rate_max_m_s,
            "RC3_TRIM" => self.rc_throttle_trim_us,
            _ => return None,
        })
    }

    /// Set parameter `name` to `value` after checking its range.
    ///
    /// # Errors
    /// `NAME: what is wrong` for an unknown name or a value out of range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{name}: must be a finite number, got {value}"));
        }
        let positive = |lo: f64, hi: f64| {
            if value > lo && value <= hi {
                Ok(value)
            } else {
                Err(format!("{name}: must be in ({lo}, {hi}], got {value}"))
            }
        };
        match name {
            "MIS_TAKEOFF_ALT" => self.takeoff_alt_m = positive(0.0, 1000.0)?,
            "RTL_RETURN_ALT" => self.rtl_return_alt_m = positive(0.0, 1000.0)?,
            "MPC_LAND_SPEED" => self.land_speed_m_s = positive(0.0, 5.0)?,
            "NAV_ACC_RAD" => self.acceptance_radius_m = positive(0.0, 100.0)?,
            "COM_DL_LOSS_T" => self.link_loss_timeout_s = positive(0.0, 3600.0)?,
            "NAV_DLL_ACT" => {
                self.link_loss_action = LinkLossAction::from_px4(value).ok_or_else(|| {
                    format!(
                        "{name}: must be 0 (none), 1 (hold), 2 (return) or 3 (land), got {value}"
                    )
                })?;
            }
            "COM_OF_LOSS_T" => self.offboard_loss_timeout_s = positive(0.0, 60.0)?,
            "COM_DISARM_LAND" => self.disarm_landed_s = positive(0.0, 60.0)?,
            "COM_DISARM_PRFLT" => self.disarm_preflight_s = value,
            "MPC_MAN_TILT_MAX" => self.manual_tilt_max_deg = positive(0.0, 89.0)?,
            "MPC_MAN_Y_MAX" => self.manual_yaw_rate_max_deg_s = positive(0.0, 1000.0)?,
            "MPC_VEL_MANUAL" => self.manual_speed_m_s = positive(0.0, 50.0)?,
            "MPC_Z_VEL_MAX_UP" => self.climb_rate_max_m_s = positive(0.0, 20.0)?,
            "MPC_Z_VEL_MAX_DN" => self.descent_rate_max_m_s = positive(0.0, 20.0)?,
            "RC3_TRIM" => {
                if !(value > 1000.0 && value < 2016.0) {
                    return Err(format!("{name}: must be in (1000, 2016) µs, got {value}"));
                }
                self.rc_throttle_trim_us = value;
            }
            _ => return Err(format!("{name}: no such parameter")),
        }
        Ok(())
    }
}

/// MAVLink's parameter ids are at most 16 characters.
pub const PARAM_ID_LEN: usize = 16;

/// The parameter id of a controller gain: its gains-file key (`rate.kp_roll`) upper
/// case with `.` as `_` (`RATE_KP_ROLL`), or `None` when longer than 16 characters.
#[must_use]
pub fn gain_param_id(key: &str) -> Option<String> {
    let id: String = key
        .chars()
        .map(|c| {
            if c == '.' {
                '_'
            } else {
                c.to_ascii_uppercase()
            }
        })
        .collect();
    (id.len() <= PARAM_ID_LEN).then_some(id)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_and_writes_back() {
        let mut p = AutopilotParams::default();
        for name in NAMES {
            let v = p.get(name);
            assert!(v.is_some(), "{name}");
            assert!(name.len() <= PARAM_ID_LEN, "{name}");
            if let Some(v) = v {
                assert_eq!(p.set(name, v), Ok(()), "{name}");
            }
        }
        assert_eq!(p, AutopilotParams::default());
    }

    #[test]
    fn bad_values_are_refused_with_the_name() {
        let mut p = AutopilotParams::default();
        for (name, v) in [
            ("MIS_TAKEOFF_ALT", -5.0),
            ("MIS_TAKEOFF_ALT", f64::NAN),
            ("NAV_DLL_ACT", 7.0),
            ("NO_SUCH", 1.0),
        ] {
            let e = p.set(name, v);
            assert!(
                e.as_ref().is_err_and(|m| m.starts_with(name)),
                "{name}: {e:?}"
            );
        }
        assert_eq!(p, AutopilotParams::default());
    }

    #[test]
    fn gain_ids() {
        assert_eq!(
            gain_param_id("rate.kp_roll").as_deref(),
            Some("RATE_KP_ROLL")
        );
        assert_eq!(gain_param_id("trajectory.jerk_max_xy_long"), None);
    }
}
