//! # rotorlab-vehicle — the multirotor as a physical object
//!
//! Vehicle files (TOML, one per airframe, every number with its source), their
//! two-step loading (raw serde structs with `deny_unknown_fields`, then
//! validated [`VehicleParams`]), the allocation (mixer) matrix computed from the
//! rotor list, and the nonlinear 6-DOF dynamics: rigid body with unit-quaternion
//! attitude (NED world, FRD body), Euler's equations with the full inertia
//! tensor, rotor thrust and reaction torque ∝ ω² (seed `002_a62f4c029c233bfd.txt`
//! eq. 2.12–2.16), first-order motor lag (seed `000_0c5d9b5842edcee3.txt`
//! Equation 5), rotor gyroscopic torque (seed 002 eq. 2.19), body drag on the
//! air-relative velocity, optional rotor aerodynamics ([`aero`]: rotor drag, blade
//! flapping, translational lift, a thrust cap, ground effect), gravity, a ground plane, wind (constant, steps/ramps,
//! gusts, Dryden turbulence) and fixed-step integrators (RK4, semi-implicit Euler).
//! The same vehicle also flies on the 3-DOF gimbal testbed of seed 002 §3.3
//! ([`testbed`], another [`Plant`]).
//!
//! Pure computation: no file, network or clock I/O; random generators are
//! passed in by the caller.
#![deny(missing_docs)]

pub mod aero;
pub mod aero_params;
pub mod allocation;
pub mod builtin;
mod checker;
pub mod dynamics;
pub mod error;
pub mod fault;
pub mod file;
pub mod frames;
pub mod ground;
pub mod ground_params;
pub mod hover;
pub mod identified;
pub mod integrate;
pub mod linear_attitude;
pub mod param_meta;
pub mod params;
mod params_rotor;
pub mod plant;
pub mod rotor;
pub mod state;
pub mod testbed;
pub mod toml_de;
pub mod units;
pub mod wind;

pub use allocation::Allocation;
pub use dynamics::{Derivative, Environment};
pub use error::{Problem, VehicleError};
pub use fault::RotorHealth;
pub use ground::{Contact, CrashCause};
pub use integrate::{Integrator, step, step_contact};
pub use params::VehicleParams;
pub use plant::{Plant, Truth};
pub use rotor::{CommandMap, Rotor, Spin};
pub use state::State;
pub use testbed::{GimbalTestbed, TestbedState};

/// Largest number of rotors a vehicle may have (octocopter). Fixed-size arrays
/// of this length keep the dynamics step free of heap allocation.
pub const MAX_ROTORS: usize = 8;

/// Standard gravity [m/s²] (ISO 80000-3; CGPM 1901), the default `g`.
pub const G_STANDARD: f64 = 9.80665;
