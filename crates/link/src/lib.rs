//! Links between rotorlab's physics and real flight code.
//!
//! - [`frames`]: the one module of frame conversions every protocol uses: rotorlab's
//!   NED/FRD state ↔ ArduPilot's JSON backend (NED/FRD, quaternion `w, x, y, z`),
//!   PX4's HIL messages (body specific force, body rates, magnetic field in gauss,
//!   geodetic position from a home) and ENU/FLU peers (ROS, Gazebo).
//! - [`ardupilot_json`]: the ArduPilot SITL JSON physics backend (ArduPilot's
//!   `libraries/SITL/SIM_JSON.cpp`): servo packets in, one lockstep physics frame per
//!   packet, the vehicle state out as one JSON line.
//!
//! - [`mavlink_vehicle`]: the vehicle as a MAVLink 2 endpoint for ground stations
//!   (flight modes, offboard setpoints, sticks, parameters, missions, telemetry).
//!
//! Only this crate may depend on the `mavlink` crate (ARCHITECTURE.md); the JSON
//! backend needs none.
#![deny(missing_docs)]

pub mod ardupilot_json;
pub mod error;
pub mod frames;
pub mod mavlink_vehicle;

pub use error::LinkError;
