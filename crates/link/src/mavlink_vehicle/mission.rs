//! A mission: a short list of items flown in order in Mission mode.
//!
//! Items are kept in local NED about home (the protocol layer converts the
//! MISSION_ITEM_INT's latitude, longitude and relative altitude with
//! [`crate::frames::Home`]). PX4 behaviour: a waypoint is reached within
//! `NAV_ACC_RAD`; after the last item the vehicle holds where it is.

use nalgebra::Vector3;

/// Largest mission accepted (items).
pub const MAX_ITEMS: usize = 256;

/// One mission item.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MissionItem {
    /// Fly to a point, local NED \[m\]; face `yaw_rad` if given (MAV_CMD_NAV_WAYPOINT).
    Waypoint {
        /// Point, local NED \[m\].
        p_ned: Vector3<f64>,
        /// Heading at the point \[rad\], or keep the present one.
        yaw_rad: Option<f64>,
    },
    /// Climb to `alt_m` above home where the vehicle is (MAV_CMD_NAV_TAKEOFF).
    Takeoff {
        /// Altitude above home \[m\].
        alt_m: f64,
    },
    /// Land at a point (north, east \[m\]) or where the vehicle is (MAV_CMD_NAV_LAND).
    Land {
        /// North and east of the landing point \[m\], or here.
        ne_m: Option<[f64; 2]>,
    },
    /// Return to launch and land (MAV_CMD_NAV_RETURN_TO_LAUNCH).
    ReturnToLaunch,
}

/// A mission item number beyond the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NoSuchItem(pub u16);

/// The mission items and the one being flown.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mission {
    items: Vec<MissionItem>,
    current: usize,
    /// The vehicle is descending on a Land item.
    landing: bool,
}

impl Mission {
    /// A mission of `items`, at its first item.
    #[must_use]
    pub fn new(items: Vec<MissionItem>) -> Self {
        Self {
            items,
            current: 0,
            landing: false,
        }
    }

    /// The items.
    #[must_use]
    pub fn items(&self) -> &[MissionItem] {
        &self.items
    }

    /// Index of the item flown (equal to the number of items once finished).
    #[must_use]
    pub fn current(&self) -> usize {
        self.current
    }

    /// The item flown, `None` once finished.
    #[must_use]
    pub fn current_item(&self) -> Option<MissionItem> {
        self.items.get(self.current).copied()
    }

    /// Whether a Land item is descending.
    #[must_use]
    pub fn landing(&self) -> bool {
        self.landing
    }

    /// Back to the first item.
    pub fn restart(&mut self) {
        self.current = 0;
        self.landing = false;
    }

    /// Make item `seq` the next one.
    ///
    /// # Errors
    /// [`NoSuchItem`] when there is no such item.
    pub fn set_current(&mut self, seq: u16) -> Result<(), NoSuchItem> {
        let i = usize::from(seq);
        if i >= self.items.len() {
            return Err(NoSuchItem(seq));
        }
        self.current = i;
        self.landing = false;
        Ok(())
    }

    /// The item flown is done: go to the next one.
    pub fn advance(&mut self) {
        self.current = (self.current + 1).min(self.items.len());
        self.landing = false;
    }

    /// A Land item started descending.
    pub fn start_landing(&mut self) {
        self.landing = true;
    }
}
