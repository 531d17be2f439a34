//! The vehicle's flight modes and how they are named on the wire.
//!
//! The endpoint presents itself as a PX4 autopilot (HEARTBEAT `autopilot =
//! MAV_AUTOPILOT_PX4`), because the clients users reach for (QGroundControl,
//! MAVSDK, pymavlink's `set_mode`) then know its modes. PX4 packs a mode into the
//! HEARTBEAT's 32-bit `custom_mode` as `main_mode << 16 | sub_mode << 24`
//! (PX4 `src/modules/commander/px4_custom_mode.h`); the numbers below are PX4's.

/// A flight mode of the vehicle endpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FlightMode {
    /// Sticks command attitude and collective thrust (PX4 STABILIZED; MANUAL is
    /// flown the same way by a multirotor).
    Stabilized,
    /// Sticks command attitude and climb rate; the altitude is held when the
    /// throttle is centred (PX4 ALTCTL).
    Altitude,
    /// Sticks command horizontal and vertical velocity; released sticks hold the
    /// position (PX4 POSCTL).
    Position,
    /// Climb to the take-off altitude above the take-off point, then hold (PX4
    /// AUTO_TAKEOFF).
    Takeoff,
    /// Hold the position where the mode was entered (PX4 AUTO_LOITER, "Hold").
    Hold,
    /// Fly the uploaded mission (PX4 AUTO_MISSION).
    Mission,
    /// Return to the home position at the return altitude and land (PX4 AUTO_RTL;
    /// seed 001's "Go Home").
    ReturnToLaunch,
    /// Descend where the vehicle is and disarm on touchdown (PX4 AUTO_LAND).
    Land,
    /// Fly the setpoints streamed by SET_POSITION_TARGET_LOCAL_NED (PX4 OFFBOARD).
    Offboard,
}

/// PX4 main modes (`PX4_CUSTOM_MAIN_MODE_*`).
mod main {
    pub const MANUAL: u8 = 1;
    pub const ALTCTL: u8 = 2;
    pub const POSCTL: u8 = 3;
    pub const AUTO: u8 = 4;
    pub const OFFBOARD: u8 = 6;
    pub const STABILIZED: u8 = 7;
}

/// PX4 AUTO sub-modes (`PX4_CUSTOM_SUB_MODE_AUTO_*`).
mod auto {
    pub const TAKEOFF: u8 = 2;
    pub const LOITER: u8 = 3;
    pub const MISSION: u8 = 4;
    pub const RTL: u8 = 5;
    pub const LAND: u8 = 6;
}

impl FlightMode {
    /// Every mode, for listings and tests.
    pub const ALL: [Self; 9] = [
        Self::Stabilized,
        Self::Altitude,
        Self::Position,
        Self::Takeoff,
        Self::Hold,
        Self::Mission,
        Self::ReturnToLaunch,
        Self::Land,
        Self::Offboard,
    ];

    /// PX4's `(main_mode, sub_mode)` of the mode.
    #[must_use]
    pub fn px4(self) -> (u8, u8) {
        match self {
            Self::Stabilized => (main::STABILIZED, 0),
            Self::Altitude => (main::ALTCTL, 0),
            Self::Position => (main::POSCTL, 0),
            Self::Takeoff => (main::AUTO, auto::TAKEOFF),
            Self::Hold => (main::AUTO, auto::LOITER),
            Self::Mission => (main::AUTO, auto::MISSION),
            Self::ReturnToLaunch => (main::AUTO, auto::RTL),
            Self::Land => (main::AUTO, auto::LAND),
            Self::Offboard => (main::OFFBOARD, 0),
        }
    }

    /// The HEARTBEAT `custom_mode` of the mode: `main << 16 | sub << 24`.
    #[must_use]
    pub fn custom_mode(self) -> u32 {
        let (m, s) = self.px4();
        (u32::from(m) << 16) | (u32::from(s) << 24)
    }

    /// The mode of PX4's `(main_mode, sub_mode)`, if the endpoint has it. MANUAL is
    /// flown as STABILIZED; an AUTO sub-mode of 0 (none given) is Hold.
    #[must_use]
    pub fn from_px4(main_mode: u8, sub_mode: u8) -> Option<Self> {
        Some(match (main_mode, sub_mode) {
            (main::MANUAL | main::STABILIZED, _) => Self::Stabilized,
            (main::ALTCTL, _) => Self::Altitude,
            (main::POSCTL, _) => Self::Position,
            (main::OFFBOARD, _) => Self::Offboard,
            (main::AUTO, 0 | auto::LOITER) => Self::Hold,
            (main::AUTO, auto::TAKEOFF) => Self::Takeoff,
            (main::AUTO, auto::MISSION) => Self::Mission,
            (main::AUTO, auto::RTL) => Self::ReturnToLaunch,
            (main::AUTO, auto::LAND) => Self::Land,
            _ => return None,
        })
    }

    /// The mode of a HEARTBEAT-style `custom_mode` word.
    #[must_use]
    pub fn from_custom_mode(custom_mode: u32) -> Option<Self> {
        let main_mode = ((custom_mode >> 16) & 0xff) as u8;
        let sub_mode = ((custom_mode >> 24) & 0xff) as u8;
        Self::from_px4(main_mode, sub_mode)
    }

    /// A short upper-case name (PX4's, for STATUSTEXT and the CLI).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Stabilized => "STABILIZED",
            Self::Altitude => "ALTCTL",
            Self::Position => "POSCTL",
            Self::Takeoff => "TAKEOFF",
            Self::Hold => "HOLD",
            Self::Mission => "MISSION",
            Self::ReturnToLaunch => "RTL",
            Self::Land => "LAND",
            Self::Offboard => "OFFBOARD",
        }
    }

    /// Whether the pilot's sticks fly the mode.
    #[must_use]
    pub fn is_manual(self) -> bool {
        matches!(self, Self::Stabilized | Self::Altitude | Self::Position)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn custom_mode_round_trips_every_mode() {
        for m in FlightMode::ALL {
            assert_eq!(FlightMode::from_custom_mode(m.custom_mode()), Some(m));
        }
    }

    #[test]
    fn px4_numbers() {
        // px4_custom_mode.h: AUTO = 4, RTL sub-mode = 5; OFFBOARD = 6.
        assert_eq!(
            FlightMode::ReturnToLaunch.custom_mode(),
            (4 << 16) | (5 << 24)
        );
        assert_eq!(FlightMode::Offboard.custom_mode(), 6 << 16);
        assert_eq!(FlightMode::from_px4(1, 0), Some(FlightMode::Stabilized));
        assert_eq!(FlightMode::from_px4(9, 0), None);
        assert_eq!(FlightMode::from_px4(4, 42), None);
    }
}
