//! Links between rotorlab's physics and real flight code.
//!
//! - [`frames`]: the one module of frame conversions every protocol uses: rotorlab's
//!   NED/FRD state ↔ ArduPilot's JSON backend (NED/FRD, quaternion `w, x, y, z`),
//!   PX4's HIL messages (body specific force, body rates, magnetic field in gauss,
//!   geodetic position from a home) and ENU/FLU peers (ROS, Gazebo).
//! - [`ardupilot_json`]: the ArduPilot SITL JSON physics backend (ArduPilot's
//!   `libraries/SITL/SIM_JSON.cpp`): servo packets in, one lockstep physics frame per
//!   packet, the vehicle state out as one JSON line.
//! - [`px4_hil`]: the PX4 simulator MAVLink API (what jMAVSim and Gazebo speak to
//!   PX4 SITL): a TCP server on port 4560, `HIL_SENSOR`/`HIL_GPS`/`HIL_STATE_QUATERNION`
//!   out, `HIL_ACTUATOR_CONTROLS` in, one lockstep physics frame per actuator message.
//!
//! - [`mavlink_vehicle`]: the vehicle as a MAVLink 2 endpoint for ground stations
//!   (flight modes, offboard setpoints, sticks, parameters, missions, telemetry).
//!
//! - [`groundstation`]: seed 001's ground station: an outer loop on motion capture
//!   flying a vehicle through MAVLink RC overrides.
//!
//! Only this crate may depend on the `mavlink` crate (ARCHITECTURE.md); the JSON
//! backend needs none, the PX4 link uses its common dialect.
#![deny(missing_docs)]

pub mod ardupilot_json;
pub mod error;
pub mod frames;
pub mod groundstation;
pub mod mavlink_vehicle;
pub mod px4_hil;

pub use error::LinkError;
