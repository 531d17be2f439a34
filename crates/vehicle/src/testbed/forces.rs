//! What drives the gimbal: the vehicle's rotor torques, reused from the rotor
//! vehicle's own dynamics, and the bearings' viscous friction.
//!
//! The torque on C is the rigid-body vehicle's ([`crate::dynamics`]): rotor
//! thrust moments and reaction torques `Σ (p_i × k_T ω_i² a_i − s_i k_Q ω_i² a_i)`
//! (seed `002_a62f4c029c233bfd.txt` eq. 2.12–2.16), the rotors' gyroscopic terms
//! `−ω_C × h − ḣ` (eq. 2.19), any `[aero]` moments and the environment's external
//! torque, with the motor lag `ω̇_i = (ω_cmd,i − ω_i)/τ_i` of the same vehicle. It
//! is read back from the vehicle's derivative as `τ = J ω̇ + ω × J ω` (Euler's
//! equation solved for the torque), so no rotor formula is repeated here. Thrust
//! and every force go into the pivot, which is fixed; gravity does no work because
//! every pivot is at its part's centre of mass (seed 002 §3.3.1.3; eq. 3.20 has no
//! potential energy).
//!
//! Generalised forces (virtual work, [`super::dynamics`]):
//! `Q = W_Cᵀ τ_frd − diag(b_φ, b_θ, b_ψ) q̇`, the second term viscous friction of
//! the roll, pitch and yaw bearings (an addition to seed 002 eq. 3.21, zero by default).

use nalgebra::Vector3;

use super::GimbalTestbed;
use super::dynamics::{Jacobians, jacobians};
use super::state::TestbedState;
use crate::dynamics::{Environment, derivative};
use crate::frames::quat_from_euler_zyx;
use crate::{MAX_ROTORS, State};

/// Time derivative of a [`TestbedState`]: `q̈` from seed 002 eq. 3.21 (re-derived,
/// [`super::dynamics`]), `ω̇` the motor lag `(ω_cmd − ω)/τ` (seed
/// `000_0c5d9b5842edcee3.txt` Equation 5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestbedDerivative {
    /// `q̇ = (φ̇, θ̇, ψ̇)` \[rad/s\].
    pub dq: Vector3<f64>,
    /// `q̈ = (φ̈, θ̈, ψ̈)` \[rad/s²\].
    pub ddq: Vector3<f64>,
    /// Rotor accelerations \[rad/s²\].
    pub domega: [f64; MAX_ROTORS],
}

/// The rigid-body vehicle state that C is at: centre at rest at the origin,
/// attitude `Rz(ψ)Ry(θ)Rx(φ)` (ZYX Euler = the gimbal angles), body rates `W_C q̇`.
fn vehicle_state(x: &TestbedState, j: &Jacobians) -> State {
    State {
        p_ned: Vector3::zeros(),
        v_ned: Vector3::zeros(),
        q_ned_from_frd: quat_from_euler_zyx(x.phi_c, x.theta_b, x.psi_a),
        w_frd: j.w[2] * x.q_dot(),
        omega_rad_s: x.omega_rad_s,
    }
}

impl GimbalTestbed {
    /// Torque on the vehicle C in FRD \[N·m\] and the rotor accelerations
    /// \[rad/s²\] at `x` under clamped rotor commands `omega_cmd` \[rad/s\]: the
    /// rotor vehicle's torque (seed 002 eq. 2.12–2.16) with its gyroscopic terms
    /// (eq. 2.19) and `env.m_ext_frd`, as `τ = J ω̇ + ω × J ω` of the vehicle's own
    /// derivative (module docs); no ground plane.
    #[must_use]
    pub fn body_torque_frd(
        &self,
        x: &TestbedState,
        omega_cmd: &[f64; MAX_ROTORS],
        env: &Environment,
    ) -> (Vector3<f64>, [f64; MAX_ROTORS]) {
        self.body_torque_at(x, &jacobians(x.phi_c, x.theta_b), omega_cmd, env)
    }

    fn body_torque_at(
        &self,
        x: &TestbedState,
        j: &Jacobians,
        omega_cmd: &[f64; MAX_ROTORS],
        env: &Environment,
    ) -> (Vector3<f64>, [f64; MAX_ROTORS]) {
        let s = vehicle_state(x, j);
        let env = Environment {
            ground_z_ned: None,
            f_ext_ned: Vector3::zeros(),
            ..*env
        };
        let d = derivative(&self.vehicle, &s, omega_cmd, &env);
        let inertia = self.vehicle.inertia_kg_m2();
        let tau = inertia * d.dw_frd + s.w_frd.cross(&(inertia * s.w_frd));
        (tau, d.domega)
    }

    /// Generalised forces `Q = W_Cᵀ τ_frd − b ⊙ q̇` \[N·m\] at `x`: the right-hand
    /// side of seed 002 eq. 3.21 by virtual work (the thesis puts `τ` itself there)
    /// plus viscous bearing friction (module docs).
    #[must_use]
    pub fn generalised_forces(
        &self,
        x: &TestbedState,
        omega_cmd: &[f64; MAX_ROTORS],
        env: &Environment,
    ) -> (Vector3<f64>, [f64; MAX_ROTORS]) {
        self.generalised_forces_at(x, &jacobians(x.phi_c, x.theta_b), omega_cmd, env)
    }

    fn generalised_forces_at(
        &self,
        x: &TestbedState,
        j: &Jacobians,
        omega_cmd: &[f64; MAX_ROTORS],
        env: &Environment,
    ) -> (Vector3<f64>, [f64; MAX_ROTORS]) {
        let (tau, domega) = self.body_torque_at(x, j, omega_cmd, env);
        let q_force =
            j.w[2].transpose() * tau - self.friction_nm_s_per_rad.component_mul(&x.q_dot());
        (q_force, domega)
    }

    /// The state derivative at `x` under clamped rotor commands `omega_cmd`
    /// \[rad/s\]: `q̈ = M⁻¹(Q − c)` (seed 002 eq. 3.21, re-derived) and the motor lag.
    #[must_use]
    pub fn derivative(
        &self,
        x: &TestbedState,
        omega_cmd: &[f64; MAX_ROTORS],
        env: &Environment,
    ) -> TestbedDerivative {
        let j = jacobians(x.phi_c, x.theta_b);
        let (q_force, domega) = self.generalised_forces_at(x, &j, omega_cmd, env);
        let dq = x.q_dot();
        TestbedDerivative {
            dq,
            ddq: self.inertias.accelerations_at(&j, &dq, &q_force),
            domega,
        }
    }
}
