//! Euler–Lagrange equations of the three-body gimbal (seed
//! `002_a62f4c029c233bfd.txt` §3.3.2 eq. 3.9–3.27, re-derived; the differences
//! from the printed equations are listed in `docs/testbed.md`).
//!
//! With `q = (φ, θ, ψ)` and each part's angular velocity in its own frame
//! (eq. 3.12–3.16, 3.18),
//!
//! ```text
//! ω_A = ψ̇ e_z                      = W_A q̇,   W_A = [0 0 0; 0 0 0; 0 0 1]
//! ω_B = Ry(θ)ᵀ ω_A + θ̇ e_y         = W_B q̇,   W_B = [0 0 −sθ; 0 1 0; 0 0 cθ]
//! ω_C = Rx(φ)ᵀ ω_B + φ̇ e_x         = W_C q̇,   W_C = [1 0 −sθ; 0 cφ sφcθ; 0 −sφ cφcθ]
//! ```
//!
//! the kinetic energy (eq. 3.17, 3.20; no potential energy: every pivot is at its
//! part's centre of mass, §3.3.1.3) is `T = ½ Σ ω_iᵀ I_i ω_i = ½ q̇ᵀ M(q) q̇` with
//! the mass matrix `M(q) = Σ W_iᵀ I_i W_i` (symmetric, any symmetric `I_i`).
//! Lagrange's equation (eq. 3.21) `d/dt ∂T/∂q̇ − ∂T/∂q = Q` becomes
//!
//! ```text
//! M(q) q̈ + c(q, q̇) = Q,
//! c = Σ_i [ Ẇ_iᵀ I_i ω_i + W_iᵀ I_i Ẇ_i q̇ ] − Σ_k e_k Σ_i (∂W_i/∂q_k q̇)ᵀ I_i ω_i,
//! Ẇ_i = φ̇ ∂W_i/∂φ + θ̇ ∂W_i/∂θ          (W_i does not depend on ψ),
//! ```
//!
//! and the generalised force of a torque `τ_frd` acting on C (virtual work
//! `δW = τ_frdᵀ δϑ_C`, `δϑ_C = W_C δq`) is `Q = W_Cᵀ τ_frd`:
//! `Q_φ = τ_x`, `Q_θ = cφ τ_y − sφ τ_z` (the component along B's y axis),
//! `Q_ψ = −sθ τ_x + sφcθ τ_y + cφcθ τ_z` (the vertical component).

use nalgebra::{Matrix3, Vector3};

/// The angular-velocity Jacobians `W_A, W_B, W_C` (`ω_i = W_i q̇`, each part's own
/// frame) and their partial derivatives by φ and θ (seed 002 eq. 3.16, 3.18).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobians {
    /// `[W_A, W_B, W_C]`.
    pub w: [Matrix3<f64>; 3],
    /// `[∂W_A/∂φ, ∂W_B/∂φ, ∂W_C/∂φ]`.
    pub d_phi: [Matrix3<f64>; 3],
    /// `[∂W_A/∂θ, ∂W_B/∂θ, ∂W_C/∂θ]`.
    pub d_theta: [Matrix3<f64>; 3],
}

/// The Jacobians at roll `phi`, pitch `theta` \[rad\]: `W_C` is the matrix of seed 002
/// eq. 3.16, `W_B` the columns of `ω_BN` in B (eq. 3.13), `W_A` eq. 3.12.
#[must_use]
pub fn jacobians(phi: f64, theta: f64) -> Jacobians {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let z = Matrix3::zeros();
    #[rustfmt::skip]
    let w_a = Matrix3::new(
        0.0, 0.0, 0.0,
        0.0, 0.0, 0.0,
        0.0, 0.0, 1.0,
    );
    #[rustfmt::skip]
    let w_b = Matrix3::new(
        0.0, 0.0, -st,
        0.0, 1.0, 0.0,
        0.0, 0.0, ct,
    );
    #[rustfmt::skip]
    let w_c = Matrix3::new(
        1.0, 0.0, -st,
        0.0, cf, sf * ct,
        0.0, -sf, cf * ct,
    );
    #[rustfmt::skip]
    let w_c_phi = Matrix3::new(
        0.0, 0.0, 0.0,
        0.0, -sf, cf * ct,
        0.0, -cf, -sf * ct,
    );
    #[rustfmt::skip]
    let w_b_theta = Matrix3::new(
        0.0, 0.0, -ct,
        0.0, 0.0, 0.0,
        0.0, 0.0, -st,
    );
    #[rustfmt::skip]
    let w_c_theta = Matrix3::new(
        0.0, 0.0, -ct,
        0.0, 0.0, -sf * st,
        0.0, 0.0, -cf * st,
    );
    Jacobians {
        w: [w_a, w_b, w_c],
        d_phi: [z, z, w_c_phi],
        d_theta: [z, w_b_theta, w_c_theta],
    }
}

/// Body rates of the vehicle C in FRD, `ω_C = W_C(φ, θ) q̇` \[rad/s\] (seed 002
/// eq. 3.16: the ZYX Euler-rate kinematics).
#[must_use]
pub fn w_frd(q: &Vector3<f64>, q_dot: &Vector3<f64>) -> Vector3<f64> {
    jacobians(q.x, q.y).w[2] * q_dot
}

/// Generalised force `Q = W_Cᵀ τ_frd` of a torque `tau_frd` \[N·m\] on C (FRD) at
/// `q` (virtual work; module docs). Seed 002 eq. 3.21 equates `T_i` to the body
/// torques directly, which holds only at `φ = θ = 0`.
#[must_use]
pub fn generalised_force(q: &Vector3<f64>, tau_frd: &Vector3<f64>) -> Vector3<f64> {
    jacobians(q.x, q.y).w[2].transpose() * tau_frd
}

/// Inertia tensors of the three parts, each about its pivot (= its centre of mass)
/// in its own frame [kg·m²] (seed 002 eq. 3.7: `I_A`, `I_B` from eq. 3.8, `I_C` the
/// vehicle's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartInertias {
    /// Ring A.
    pub a: Matrix3<f64>,
    /// Ring B with the beam.
    pub b: Matrix3<f64>,
    /// The vehicle C (FRD).
    pub c: Matrix3<f64>,
}

impl PartInertias {
    fn parts(&self) -> [&Matrix3<f64>; 3] {
        [&self.a, &self.b, &self.c]
    }

    /// Kinetic energy `T = ½ Σ ω_iᵀ I_i ω_i` \[J\] (seed 002 eq. 3.17).
    #[must_use]
    pub fn kinetic_energy(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>) -> f64 {
        let j = jacobians(q.x, q.y);
        self.parts()
            .iter()
            .zip(j.w.iter())
            .map(|(i, w)| {
                let om = w * q_dot;
                0.5 * om.dot(&(*i * om))
            })
            .sum()
    }

    /// Mass matrix `M(q) = Σ W_iᵀ I_i W_i` [kg·m²] (the quadratic form of seed 002
    /// eq. 3.20).
    #[must_use]
    pub fn mass_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        self.mass_matrix_at(&jacobians(q.x, q.y))
    }

    fn mass_matrix_at(&self, j: &Jacobians) -> Matrix3<f64> {
        self.parts()
            .iter()
            .zip(j.w.iter())
            .map(|(i, w)| w.transpose() * *i * w)
            .sum()
    }

    /// Velocity terms `c(q, q̇) = d/dt(∂T/∂q̇) − M q̈ − ∂T/∂q` \[N·m\] (module docs;
    /// the non-`q̈` terms of seed 002 eq. 3.23, 3.25, 3.27, corrected).
    #[must_use]
    pub fn coriolis(&self, q: &Vector3<f64>, q_dot: &Vector3<f64>) -> Vector3<f64> {
        self.coriolis_at(&jacobians(q.x, q.y), q_dot)
    }

    fn coriolis_at(&self, j: &Jacobians, q_dot: &Vector3<f64>) -> Vector3<f64> {
        let mut c = Vector3::zeros();
        for (k, i) in self.parts().iter().enumerate() {
            let om = j.w[k] * q_dot;
            let h = *i * om;
            let w_dot = j.d_phi[k] * q_dot.x + j.d_theta[k] * q_dot.y;
            let dom_phi = j.d_phi[k] * q_dot;
            let dom_theta = j.d_theta[k] * q_dot;
            c += w_dot.transpose() * h + j.w[k].transpose() * (*i * (w_dot * q_dot));
            c.x -= dom_phi.dot(&h);
            c.y -= dom_theta.dot(&h);
        }
        c
    }

    /// Generalised accelerations `q̈ = M(q)⁻¹ (Q − c(q, q̇))` \[rad/s²\] for the
    /// generalised forces `gen_force` \[N·m\] (seed 002 eq. 3.21 solved for q̈).
    ///
    /// `M` is positive definite whenever `I_C` is and either `cos θ ≠ 0` or ring A
    /// has `I_Azz > 0`; at a singular `M` (gimbal lock of C without rings) the
    /// result is NaN, which the simulator reports as a divergence.
    #[must_use]
    pub fn accelerations(
        &self,
        q: &Vector3<f64>,
        q_dot: &Vector3<f64>,
        gen_force: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.accelerations_at(&jacobians(q.x, q.y), q_dot, gen_force)
    }

    /// [`PartInertias::accelerations`] with the Jacobians at `q` already evaluated.
    #[must_use]
    pub fn accelerations_at(
        &self,
        j: &Jacobians,
        q_dot: &Vector3<f64>,
        gen_force: &Vector3<f64>,
    ) -> Vector3<f64> {
        let m = self.mass_matrix_at(j);
        let rhs = gen_force - self.coriolis_at(j, q_dot);
        match m.cholesky() {
            Some(ch) => ch.solve(&rhs),
            None => Vector3::repeat(f64::NAN),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `∂W/∂φ`, `∂W/∂θ` against central differences (step 1e-6; the O(h²) error and
    /// rounding stay below 1e-9).
    #[test]
    fn jacobian_partials_match_differences() {
        let (phi, theta, h) = (0.4, -0.7, 1e-6);
        let j = jacobians(phi, theta);
        for k in 0..3 {
            let dp = (jacobians(phi + h, theta).w[k] - jacobians(phi - h, theta).w[k]) / (2.0 * h);
            let dt = (jacobians(phi, theta + h).w[k] - jacobians(phi, theta - h).w[k]) / (2.0 * h);
            assert!((dp - j.d_phi[k]).amax() < 1e-9, "part {k} phi");
            assert!((dt - j.d_theta[k]).amax() < 1e-9, "part {k} theta");
        }
    }

    /// `ω_C = W_C q̇` is the ZYX Euler-rate kinematics: the body rate read off the
    /// rotation `Rz(ψ)Ry(θ)Rx(φ)` differentiated numerically, `ω = vee(Rᵀ Ṙ)`
    /// (central difference, step 1e-6 s; tolerance 1e-8 rad/s).
    #[test]
    fn w_c_is_zyx_kinematics() {
        let q = Vector3::new(0.3, -0.5, 1.2);
        let qd = Vector3::new(0.7, -0.4, 0.9);
        let rot = |q: &Vector3<f64>| {
            crate::frames::quat_from_euler_zyx(q.x, q.y, q.z).to_rotation_matrix()
        };
        let h = 1e-6;
        let r_dot = (rot(&(q + qd * h)).matrix() - rot(&(q - qd * h)).matrix()) / (2.0 * h);
        let s = rot(&q).matrix().transpose() * r_dot;
        let w_num = Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)]);
        assert!((w_frd(&q, &qd) - w_num).norm() < 1e-8, "{w_num}");
    }
}
