//! The rings of the gimbal testbed and their inertia tensors (seed
//! `002_a62f4c029c233bfd.txt` §3.3.2 eq. 3.7–3.8).
//!
//! Ring A (outer circle, yaw) lies in the horizontal plane at rest and turns about
//! its own symmetry axis, the vertical; ring B (inner circle, pitch) with the beam
//! lies in B's x–y plane and turns about its y diameter; the beam spans B's x
//! diameter (length `2 r_B`) and carries the vehicle's roll bearing. In each
//! part's own frame (axes as the vehicle's FRD at `ψ = θ = φ = 0`), eq. 3.8:
//!
//! ```text
//! I_A = diag(½ m_A r_A²,  ½ m_A r_A²,  m_A r_A²)
//! I_B = diag(½ m_B r_B²,  ½ m_B r_B² + k m_beam (2 r_B)²,  m_B r_B² + k m_beam (2 r_B)²)
//! ```
//!
//! with `k = ½` as printed in eq. 3.8. A uniform slender beam of length `2 r_B`
//! about its centre has `k = 1/12`; the printed `k = ½` (2 m_beam r_B²) exceeds
//! the bound `m_beam r_B²` of any mass within `r_B` of the axis, so `k` is a
//! parameter of the file (`docs/testbed.md`).

use nalgebra::Matrix3;

/// Masses and radii of the testbed's rings and beam (seed 002 §3.3.2 eq. 3.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingParams {
    /// Outer ring A (yaw) mass `m_A` \[kg\].
    pub outer_mass_kg: f64,
    /// Outer ring A radius `r_A` \[m\].
    pub outer_radius_m: f64,
    /// Inner ring B (pitch) mass `m_B` \[kg\].
    pub inner_mass_kg: f64,
    /// Inner ring B radius `r_B` \[m\].
    pub inner_radius_m: f64,
    /// Beam mass `m_beam` \[kg\] (the beam spans B's x diameter, length `2 r_B`).
    pub beam_mass_kg: f64,
    /// Beam inertia coefficient `k` in `I_beam = k m_beam (2 r_B)²` \[-\]: ½ in
    /// seed 002 eq. 3.8, 1/12 for a uniform slender rod.
    pub beam_inertia_coeff: f64,
}

impl RingParams {
    /// `I_A` in ring A's frame [kg·m²], seed 002 eq. 3.8:
    /// `diag(½ m_A r_A², ½ m_A r_A², m_A r_A²)`.
    #[must_use]
    pub fn inertia_a(&self) -> Matrix3<f64> {
        let i = self.outer_mass_kg * self.outer_radius_m.powi(2);
        Matrix3::from_diagonal(&nalgebra::Vector3::new(0.5 * i, 0.5 * i, i))
    }

    /// `I_B` (inner ring and beam) in ring B's frame [kg·m²], seed 002 eq. 3.8:
    /// `diag(½ m_B r_B², ½ m_B r_B² + k m_beam (2 r_B)², m_B r_B² + k m_beam (2 r_B)²)`.
    #[must_use]
    pub fn inertia_b(&self) -> Matrix3<f64> {
        let ring = self.inner_mass_kg * self.inner_radius_m.powi(2);
        let beam =
            self.beam_inertia_coeff * self.beam_mass_kg * (2.0 * self.inner_radius_m).powi(2);
        Matrix3::from_diagonal(&nalgebra::Vector3::new(
            0.5 * ring,
            0.5 * ring + beam,
            ring + beam,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Eq. 3.8 by hand for m_A = 2, r_A = 0.5, m_B = 1, r_B = 0.4, m_beam = 0.5, k = ½:
    /// I_A = (0.25, 0.25, 0.5), I_B = (0.08, 0.08 + 0.16, 0.16 + 0.16) kg·m²
    /// (exact decimal arithmetic; tolerance 1e-15 for rounding).
    #[test]
    fn eq_3_8_by_hand() {
        let r = RingParams {
            outer_mass_kg: 2.0,
            outer_radius_m: 0.5,
            inner_mass_kg: 1.0,
            inner_radius_m: 0.4,
            beam_mass_kg: 0.5,
            beam_inertia_coeff: 0.5,
        };
        let a = r.inertia_a();
        let b = r.inertia_b();
        for (got, want) in a.diagonal().iter().zip([0.25, 0.25, 0.5]) {
            assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        }
        for (got, want) in b.diagonal().iter().zip([0.08, 0.24, 0.32]) {
            assert!((got - want).abs() < 1e-15, "{got} vs {want}");
        }
        assert_eq!(a[(0, 1)], 0.0);
        assert_eq!(b[(0, 2)], 0.0);
    }
}
