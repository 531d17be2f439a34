//! # rotorlab-control — flight controllers for multirotors
//!
//! Controllers see measurements and setpoints only, never the plant's
//! internals; each knows the vehicle only through its own nominal
//! [`VehicleModel`] (which may be wrong on purpose) and the allocation data
//! [`MixerConfig`] computed by the vehicle crate.
//!
//! - [`Cascade`]: the default flight controller, the PX4/ArduCopter-style
//!   cascade (PX4 docs, *Controller Diagrams*, multicopter): position P →
//!   velocity PID → thrust vector with tilt and thrust limits → quaternion
//!   attitude P with reduced-attitude priority (Brescianini, Hehn & D'Andrea
//!   2013; PX4 `AttitudeControl`) → body-rate PID with filtered derivative
//!   (seed `002_a62f4c029c233bfd.txt` Table 4.1 form) → torque through the
//!   nominal inertia → [`Allocator`] with roll/pitch-before-yaw desaturation.
//!   Every loop at its own rate ([`LoopRates`]) with zero-order hold.
//! - [`OpenLoopReplay`]: replays recorded rotor speeds.
//! - [`AttitudeLqr`]: an LQR attitude law read from a gains file
//!   ([`gains_file`], written by `rotorlab design`) that replaces the cascade's
//!   attitude P and rate PID (seed `003_b9555e79c69d0d6d.txt` §2, Fig. 2b).
//!
//! Conventions: NED world, FRD body, Hamilton quaternion `q_ned_from_frd`
//! (w first), gravity +z in NED, thrust along −z body, Euler ZYX. SI units
//! unless a name says otherwise (`_deg`, `_deg_s`, `_hz`, `_frac`).
//!
//! Pure computation: no file, network or clock I/O; `update()` does not
//! allocate.
#![deny(missing_docs)]

pub mod attitude_loop;
pub mod cascade;
pub mod dyninv_hold;
pub mod error;
pub mod euler_attitude;
pub mod euler_kinematics;
pub mod filter;
pub mod gains;
pub mod gains_file;
pub mod gains_flight;
pub mod gains_meta;
pub mod gust_kf;
pub mod heading_frame;
pub mod interface;
pub mod lowpass;
pub mod lqr_attitude;
pub mod mixer;
pub mod pd_position;
pub mod rate_loop;
pub mod replay;
pub mod sampled;
pub mod schedule;
pub mod takeoff;
pub mod thrust;
pub mod trajectory;
pub mod translation;
pub mod trc;
pub mod yaw_path;

pub use cascade::Cascade;
pub use error::ControlError;
pub use gains::{
    AttitudeGains, CascadeGains, LandGains, PositionGains, RateGains, ThrustLimits,
    TrajectoryLimits, VelocityGains,
};
pub use gains_file::{GainsKind, RawGainsFile, StateFeedbackGains};
pub use interface::{
    AttitudeSetpoint, AxisLimit, Controller, LandSetpoint, Level, MAX_ROTORS, Measurement,
    RateSetpoint, Reference, RotorCommand, SaturationFlags, Setpoint, Telemetry, VehicleModel,
    VelocitySetpoint, VerticalSetpoint,
};
pub use lqr_attitude::{AttitudeLqr, LqrInput, LqrRateSetpoint};
pub use mixer::{AirMode, Allocation, Allocator, MixerConfig};
pub use replay::{Interpolation, OpenLoopReplay};
pub use schedule::LoopRates;
