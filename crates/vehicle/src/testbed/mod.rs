//! The 3-DOF gimbal testbed of seed `002_a62f4c029c233bfd.txt` §3.3 as a plant.
//!
//! A rotor vehicle C (the IRIS+ of the thesis) sits on a beam inside an inner ring
//! B, which turns inside an outer ring A (Figure 3.17): A yaws about the vertical
//! (ψ), B pitches relative to A about A's y axis (θ), C rolls relative to B about
//! B's x axis (φ); the centre is fixed. So `R_ned_from_frd = Rz(ψ) Ry(θ) Rx(φ)`:
//! the gimbal angles are exactly C's ZYX Euler angles (eq. 3.10–3.11).
//!
//! - [`rings`]: `I_A`, `I_B` from the ring masses and radii (eq. 3.8);
//! - [`dynamics`]: the re-derived Euler–Lagrange equations `M(q) q̈ + c(q, q̇) = Q`
//!   (eq. 3.17–3.27; differences from the printed ones in `docs/testbed.md`);
//! - [`forces`]: `Q` from the vehicle's rotor torques (its own rotor, allocation and
//!   motor-lag model) and viscous bearing friction;
//! - [`plant`]: the [`crate::Plant`] implementation (RK4 / semi-implicit Euler);
//! - [`file`](mod@file): the testbed file (`kind = "gimbal_testbed"`).
//!
//! The built-in testbed files are [`BUILTIN_TESTBEDS`] ([`GimbalTestbed::builtin`]);
//! they are not in [`crate::builtin::BUILTIN`], which lists rotor vehicles only.

pub mod dynamics;
pub mod file;
pub mod forces;
pub mod plant;
pub mod rings;
pub mod state;

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::error::{Problem, VehicleError};
use crate::params::VehicleParams;
pub use dynamics::PartInertias;
pub use forces::TestbedDerivative;
pub use rings::RingParams;
pub use state::TestbedState;

/// `(name, file text)` of every built-in testbed (the repository's `vehicles/` folder).
pub const BUILTIN_TESTBEDS: &[(&str, &str)] = &[(
    "iris-plus-testbed",
    include_str!("../../../../vehicles/iris-plus-testbed.toml"),
)];

/// A rotor vehicle on the 3-DOF gimbal testbed (seed 002 §3.3).
#[derive(Debug, Clone, PartialEq)]
pub struct GimbalTestbed {
    name: String,
    description: String,
    sources: Vec<String>,
    vehicle: VehicleParams,
    inertias: PartInertias,
    friction_nm_s_per_rad: Vector3<f64>,
    pivot_ned_m: Vector3<f64>,
}

impl GimbalTestbed {
    /// A testbed flying `vehicle` (its inertia is `I_C`) with ring inertias
    /// `inertia_a`, `inertia_b` [kg·m²] (each in its ring's frame, about the pivot;
    /// [`RingParams`] gives them by seed 002 eq. 3.8) and viscous bearing friction
    /// `friction_nm_s_per_rad = (b_φ, b_θ, b_ψ)` [N·m·s/rad]; pivot at the NED origin.
    ///
    /// # Errors
    /// [`VehicleError::Invalid`] if an inertia is not finite, symmetric and positive
    /// semi-definite, or a friction coefficient is negative or not finite.
    pub fn new(
        name: &str,
        vehicle: VehicleParams,
        inertia_a: Matrix3<f64>,
        inertia_b: Matrix3<f64>,
        friction_nm_s_per_rad: Vector3<f64>,
    ) -> Result<Self, VehicleError> {
        let mut problems = Vec::new();
        for (key, i) in [("inertia_a", &inertia_a), ("inertia_b", &inertia_b)] {
            if let Some(why) = inertia_problem(i) {
                problems.push(Problem {
                    key: key.into(),
                    message: why,
                });
            }
        }
        for (k, axis) in ["roll", "pitch", "yaw"].iter().enumerate() {
            let b = friction_nm_s_per_rad[k];
            if !(b.is_finite() && b >= 0.0) {
                problems.push(Problem {
                    key: format!("friction.{axis}_nm_s_per_rad"),
                    message: format!("must be a finite number ≥ 0 (N·m·s/rad), found {b}"),
                });
            }
        }
        if !problems.is_empty() {
            return Err(VehicleError::Invalid {
                source_name: name.to_string(),
                problems,
            });
        }
        let inertias = PartInertias {
            a: inertia_a,
            b: inertia_b,
            c: *vehicle.inertia_kg_m2(),
        };
        Ok(Self {
            name: name.to_string(),
            description: String::new(),
            sources: Vec::new(),
            vehicle,
            inertias,
            friction_nm_s_per_rad,
            pivot_ned_m: Vector3::zeros(),
        })
    }

    /// The same testbed with its pivot (the fixed centre) at `pivot_ned_m` \[m\].
    #[must_use]
    pub fn with_pivot_ned(mut self, pivot_ned_m: Vector3<f64>) -> Self {
        self.pivot_ned_m = pivot_ned_m;
        self
    }

    /// Load a built-in testbed ([`BUILTIN_TESTBEDS`]).
    ///
    /// # Errors
    /// [`VehicleError::UnknownBuiltin`] for an unknown name, or the loader's errors.
    pub fn builtin(name: &str) -> Result<Self, VehicleError> {
        let Some((_, text)) = BUILTIN_TESTBEDS.iter().find(|(n, _)| *n == name) else {
            return Err(VehicleError::UnknownBuiltin {
                name: name.to_string(),
                available: BUILTIN_TESTBEDS
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        };
        Self::from_toml_str(&format!("vehicles/{name}.toml"), text)
    }

    /// Testbed name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }
    /// One-line description.
    #[must_use]
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Sources of the numbers (the file's `sources`).
    #[must_use]
    pub fn sources(&self) -> &[String] {
        &self.sources
    }
    /// The flown rotor vehicle C.
    #[must_use]
    pub fn vehicle(&self) -> &VehicleParams {
        &self.vehicle
    }
    /// `I_A`, `I_B`, `I_C` (seed 002 eq. 3.7).
    #[must_use]
    pub fn inertias(&self) -> &PartInertias {
        &self.inertias
    }
    /// Viscous friction of the roll, pitch and yaw bearings `(b_φ, b_θ, b_ψ)` [N·m·s/rad].
    #[must_use]
    pub fn friction_nm_s_per_rad(&self) -> &Vector3<f64> {
        &self.friction_nm_s_per_rad
    }
    /// The fixed centre (common pivot) in NED \[m\].
    #[must_use]
    pub fn pivot_ned_m(&self) -> &Vector3<f64> {
        &self.pivot_ned_m
    }
}

/// Why `i` is not a finite, symmetric, positive semi-definite inertia, if it is not.
fn inertia_problem(i: &Matrix3<f64>) -> Option<String> {
    if i.iter().any(|v| !v.is_finite()) {
        return Some("all entries must be finite numbers (kg·m²)".into());
    }
    let scale = i.amax();
    if (i - i.transpose()).amax() > 1e-9 * scale {
        return Some("must be symmetric (kg·m²)".into());
    }
    let eig = SymmetricEigen::new(*i).eigenvalues;
    if eig.iter().any(|l| *l < -1e-12 * scale) {
        return Some(format!(
            "must be positive semi-definite (principal moments {:?} kg·m²)",
            eig.as_slice()
        ));
    }
    None
}
