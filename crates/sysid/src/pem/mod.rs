//! Time-domain prediction-error identification of a discrete state-space model in
//! innovation form (seed `004_d4713ef186febe84.txt` §3, eq. 8–9; Ljung, *System
//! Identification*, 2nd ed., ch. 4 and 7):
//!
//! ```text
//! x(k+1) = A x(k) + B u(k) + K e(k),   y(k) = C x(k) + D u(k) + e(k)
//! V(θ) = Σ_k ‖y(k) − ŷ(k|k−1; θ)‖²,   x̂(k+1) = A x̂ + B u + K (y − C x̂ − D u)
//! ```
//!
//! The free parameters are chosen entries of `A`, `B`, `K` and `x₀` ([`PemStructure`]);
//! output error is the case `K = 0` fixed. [`pem`] estimates a discrete structure,
//! [`pem_continuous`] a structure whose `A`, `B` are continuous and discretised by
//! zero-order hold at every evaluation.

mod estimate;
mod predictor;
mod structure;

pub use estimate::{PemOptions, PemResult, pem, pem_continuous};
pub(crate) use estimate::{jacobian, std_devs};
pub(crate) use predictor::check_data;
pub use structure::{FreeEntry, InnovationModel, Matrix, PemStructure};

#[cfg(test)]
mod tests;
