//! The ground station of seed 001 (§3.4 Fig. 3.9, ch. 4–5): an outer loop on motion
//! capture that flies a vehicle through MAVLink RC overrides.
//!
//! - [`mocap`]: simulated motion capture from the vehicle's pose telemetry (noise,
//!   latency, dropouts, the filtered differentiator for velocity) and the data checks
//!   of the safety switch.
//! - [`station`]: the flight — configure the vehicle's stick scaling, arm, take off,
//!   run the scenario's `trc` or `dynamic_inversion` law at its rate with the
//!   scenario's setpoints and injected sweeps, send RC_CHANNELS_OVERRIDE, release it on
//!   bad capture data, return; one log row per capture.
//!
//! `rotorlab groundstation` (`docs/groundstation.md`) drives it.

pub mod mocap;
pub mod station;

pub use mocap::{MocapModel, MocapTracker, Pose};
pub use station::{COLUMNS, GroundStation, StationOptions};
