//! # rotorlab-sim — scenarios, fixed-step runs, logs and metrics
//!
//! A [`Scenario`] (TOML file, see [`scenario::file`]) names a vehicle, a
//! controller with its gains and loop rates, an initial state, setpoints (steps,
//! waypoints), disturbances (wind, gusts, Dryden turbulence, force/torque
//! impulses), rotor faults, the integrator and step, the duration, the log rate and the random
//! seed. [`run()`] flies it step by step and returns the log and a
//! [`Summary`] of step-response metrics; [`output`] writes `log.csv` and
//! `summary.json` atomically. Same scenario and seed → bit-identical log.
#![deny(missing_docs)]

pub mod batch;
pub mod bench;
pub mod campaign;
pub mod controllers;
pub mod csv_table;
pub mod disturbance;
pub mod error;
pub mod failsafe;
pub mod fault;
pub mod gust;
pub mod injection;
pub mod input;
pub mod limits;
pub mod linearize;
pub mod log;
pub mod metrics;
pub mod output;
pub mod run;
pub mod scenario;
pub mod sensor;
pub mod setpoints;
pub mod streams;
pub mod tune;
pub mod ulog_export;

pub use error::SimError;
pub use log::LogTable;
pub use metrics::{Crash, Divergence, Outcome, Summary};
pub use run::{RunFailure, RunOutput, Simulation, run};
pub use scenario::Scenario;
