//! The MAVLink vehicle endpoint: the scenario's vehicle, flown by its own controller
//! under an onboard flight-mode machine, speaking MAVLink 2 (common dialect) to a
//! ground station (QGroundControl, MAVSDK, pymavlink, MAVProxy).
//!
//! - [`modes`]: the flight modes and PX4's numbers for them (the endpoint is a PX4
//!   autopilot to its clients).
//! - [`autopilot`]: the flight-mode machine (arming, take-off, hold, offboard, sticks,
//!   mission, return, land, land detector, lost-link failsafe) — no MAVLink in it.
//! - [`guidance`]: the reference each mode flies.
//! - [`protocol`], [`param_proto`], [`mission_proto`]: messages in, requests and
//!   replies out; [`telemetry`]: the streamed messages; [`sticks`]: RC and manual
//!   control to sticks; [`params`]: the parameter table.
//! - [`server`]: the connection, real-time pacing and the run loop.
//!
//! `docs/mavlink-endpoint.md` is the user's guide.

pub mod autopilot;
pub mod guidance;
pub mod mission;
pub mod mission_proto;
pub mod modes;
pub mod param_proto;
pub mod params;
pub mod protocol;
pub mod server;
pub mod sticks;
pub mod telemetry;

pub use autopilot::{Autopilot, Request, VehicleView};
pub use modes::FlightMode;
pub use params::{AutopilotParams, LinkLossAction};
pub use protocol::Endpoint;
pub use server::{Ended, MavlinkOptions, MavlinkVehicle, Report};

#[cfg(test)]
mod autopilot_tests;

#[cfg(test)]
mod protocol_tests;

#[cfg(test)]
mod protocol_props;
