//! # rotorlab-sysid — system identification
//!
//! From test inputs to identified models and physical parameters:
//!
//! * [`signal`]: test inputs — the Tischler frequency sweep (seed
//!   `001_4e85cbc9babbdfaf.txt` §3.3), doublet, 3-2-1-1, step (seed
//!   `000_0c5d9b5842edcee3.txt` §VI), PRBS, Schroeder multisine, and the injection
//!   `δ_total = K δ_injected + δ_piloted` (seed 001 §3.3);
//! * [`record`]: conditioning of recorded data held in a [`rotorlab_data::Table`] —
//!   checks of the time column, uniform resampling, trim removal, detrending, zero-phase
//!   low-pass filtering, estimation/validation split, concatenation of repeated records
//!   (seed 000 §VI);
//! * [`freq`]: frequency-response estimation in the manner of CIFER's FRESPID and
//!   COMPOSITE (seed 001 §3.5): overlapped tapered windows, averaged spectra, `H₁`,
//!   coherence, random error, and a composite over several window lengths;
//! * [`fit`]: transfer function with delay fitted to a frequency response by Tischler's
//!   cost `J` and Levenberg–Marquardt, giving a [`rotorlab_lti::TransferFunction`] (and a
//!   model file); the same form fitted to a step response (seed 000 §VI);
//! * [`log_check`]: whether a flight log can be identified — armed and airborne segments,
//!   their length against the lowest frequency, input excitation, a coherent octave;
//! * [`pem`]: prediction-error identification of a state-space model in innovation form
//!   (seed `004_d4713ef186febe84.txt` §3, eq. 8–9);
//! * [`n4sid`]: subspace identification of a discrete MIMO state-space model (N4SID);
//! * [`simulate`]: the response of a fitted model to a recorded input, for validation;
//! * [`validate`]: NRMSE fit, Theil's inequality coefficient, discrete simulation;
//! * [`physical`]: thrust and torque coefficients from a stand table (seed
//!   `002_a62f4c029c233bfd.txt` §3.2.2.1, Table 3.1), lift and drag factors (seed
//!   `003_b9555e79c69d0d6d.txt` §3.1, §4.1), moments of inertia from pendulum periods
//!   (seed 002 §3.2.2.2, eqs. 3.3–3.6).
//!
//! Pure computation: no file, network or clock I/O (callers read and write tables
//! through `rotorlab-data`); no random generator inside. See `docs/sysid.md`.
#![deny(missing_docs)]

pub mod error;
pub mod fit;
pub mod freq;
pub mod log_check;
pub mod n4sid;
pub mod pem;
pub mod physical;
pub mod record;
pub mod signal;
pub mod simulate;
pub mod validate;

#[cfg(test)]
mod testutil;

pub use error::SysidError;
pub use simulate::{simulate_tf, variance_accounted_for};
pub use validate::{nrmse_fit_percent, simulate_ss, theil_inequality};
