//! The PX4 simulator MAVLink API: PX4's flight code, rotorlab's physics and sensors.
//!
//! PX4 SITL (its `simulator_mavlink` module, `src/modules/simulation/simulator_mavlink/`)
//! connects as a TCP client to the simulator on port `4560 + instance`
//! (`ROMFS/px4fmu_common/init.d-posix/px4-rc.simulator`) and exchanges MAVLink 2 with
//! it, as jMAVSim and Gazebo Classic do:
//!
//! ```text
//! rotorlab (TCP server :4560)                         PX4 SITL (client)
//!   HIL_SENSOR (107) for time t, every frame ───────►  sets its clock to time_usec, runs
//!   HIL_GPS (113) at 10 Hz, HIL_STATE_QUATERNION (115) estimators and controllers
//!   ◄──────── HIL_ACTUATOR_CONTROLS (93): controls[0..16] in 0..1, mode, flags
//!   one frame of physics (lockstep), then HIL_SENSOR for t + frame ...
//! ```
//!
//! - [`sensors`]: the sensor models (IMU through `rotorlab_sim::sensor::Imu`, the ISA
//!   barometer, the magnetometer from a world field, the GPS with noise and latency)
//!   and their defaults with sources.
//! - [`actuators`]: controls → rotor speed, linear between the rotor's speed limits,
//!   through a map from rotor to control channel (PX4's quad-X order by default).
//! - [`messages`]: the MAVLink messages built from SI values and the actuator message
//!   decoded, with the `HIL_SENSOR_UPDATED_FLAGS` bits.
//! - [`lockstep`]: the lockstep state machine, independent of the socket.
//! - [`server`]: the TCP server: one connection per PX4 run, pacing, restarts.
//!
//! `docs/sitl-px4.md` is the user's guide.

pub mod actuators;
pub mod lockstep;
pub mod messages;
pub mod sensors;
pub mod server;

pub use actuators::ActuatorMap;
pub use lockstep::{Counters, Handled, LockstepOptions, Px4Lockstep};
pub use messages::{ActuatorControls, decode_actuator_controls};
pub use sensors::{GpsSpec, SensorSpec};
pub use server::{Ended, Event, Px4Server, ServerOptions};
