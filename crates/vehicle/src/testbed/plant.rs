//! The gimbal testbed as a [`Plant`] (seed `002_a62f4c029c233bfd.txt` §3.3).
//!
//! - State: [`TestbedState`] (`[phi, theta, psi, phi_dot, theta_dot, psi_dot,
//!   omega_1..N]`); inputs: the vehicle's rotor-speed commands `omega_cmd_1..N`
//!   \[rad/s\], clamped by the vehicle's own [`clamp_command`] (limits, idle, stop).
//! - Step: RK4 or semi-implicit Euler (rates first, then angles with the new
//!   rates) on `(q, q̇, ω)` with the command held over the step; no ground contact.
//! - Truth: `q_ned_from_frd = Rz(ψ) Ry(θ) Rx(φ)` (the gimbal angles are C's ZYX
//!   Euler angles), `w_frd = W_C q̇` (C's body rates), position the fixed pivot,
//!   velocity zero, the rotor speeds.
//! - Accelerometer: the centre is fixed (`a = 0`), so `f_frd = Rᵀ(0 − g_ned)`,
//!   `−g` along gravity rotated into FRD (`(0, 0, −g)` level).
//! - Tangent coordinates: the flat layout itself (the angles are a chart, no
//!   quaternion), `dx` added to the state; trim guess the vehicle's hover command
//!   (zero torque).

use nalgebra::Vector3;

use super::GimbalTestbed;
use super::forces::TestbedDerivative;
use super::state::TestbedState;
use crate::MAX_ROTORS;
use crate::dynamics::Environment;
use crate::fault::RotorHealth;
use crate::frames::quat_from_euler_zyx;
use crate::integrate::{Integrator, clamp_command};
use crate::plant::{Input, Plant, Truth};

/// `x + h·d` over the first `n` rotors.
fn advance(x: &TestbedState, d: &TestbedDerivative, h: f64, n: usize) -> TestbedState {
    let mut y = *x;
    y.phi_c += h * d.dq.x;
    y.theta_b += h * d.dq.y;
    y.psi_a += h * d.dq.z;
    y.phi_c_dot += h * d.ddq.x;
    y.theta_b_dot += h * d.ddq.y;
    y.psi_a_dot += h * d.ddq.z;
    for i in 0..n {
        y.omega_rad_s[i] += h * d.domega[i];
    }
    y
}

/// `x ⊞ dx` in the flat layout (missing entries of `dx` are 0).
fn plus_tangent(x: &TestbedState, dx: &[f64], n: usize) -> TestbedState {
    let at = |i: usize| dx.get(i).copied().unwrap_or(0.0);
    let mut y = *x;
    y.phi_c += at(0);
    y.theta_b += at(1);
    y.psi_a += at(2);
    y.phi_c_dot += at(3);
    y.theta_b_dot += at(4);
    y.psi_a_dot += at(5);
    for i in 0..n {
        y.omega_rad_s[i] += at(6 + i);
    }
    y
}

impl GimbalTestbed {
    /// The gimbal state at which the vehicle C has attitude `q_ned_from_frd` and FRD
    /// body rates `w_frd` \[rad/s\], rotors at `omega_rad_s` \[rad/s\]: the angles are
    /// its ZYX Euler angles (`frames::euler_zyx_from_quat`, seed 002 eq. 3.11), the
    /// rates `q̇ = W_C⁻¹ w_frd` (eq. 3.16). `None` at gimbal lock (|cos θ| < 1e-9),
    /// where `W_C` is singular. The inverse of [`Plant::truth`] for the attitude.
    #[must_use]
    pub fn state_from_attitude(
        &self,
        q_ned_from_frd: &nalgebra::UnitQuaternion<f64>,
        w_frd: &Vector3<f64>,
        omega_rad_s: &[f64],
    ) -> Option<TestbedState> {
        let (phi, theta, psi) = crate::frames::euler_zyx_from_quat(q_ned_from_frd);
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        if ct.abs() < 1e-9 {
            return None;
        }
        // W_C⁻¹ = [1, sφ tθ, cφ tθ; 0, cφ, −sφ; 0, sφ/cθ, cφ/cθ] (ZYX Euler rates).
        let psi_dot = (sf * w_frd.y + cf * w_frd.z) / ct;
        let mut x = TestbedState {
            phi_c: phi,
            theta_b: theta,
            psi_a: psi,
            phi_c_dot: w_frd.x + st * psi_dot,
            theta_b_dot: cf * w_frd.y - sf * w_frd.z,
            psi_a_dot: psi_dot,
            ..TestbedState::default()
        };
        for (o, v) in x
            .omega_rad_s
            .iter_mut()
            .zip(omega_rad_s.iter().take(self.vehicle.n_rotors()))
        {
            *o = *v;
        }
        Some(x)
    }

    /// Advance `x` by `dt` \[s\] under rotor-speed commands `u` \[rad/s\] (held,
    /// clamped to the rotor limits) in `env`: seed 002 eq. 3.21 (re-derived) and the
    /// motor lag integrated by `integrator` (module docs).
    #[must_use]
    pub fn step_state(
        &self,
        x: &TestbedState,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> TestbedState {
        let cmd = clamp_command(&self.vehicle, u);
        let n = self.vehicle.n_rotors();
        match integrator {
            Integrator::Rk4 => {
                let k1 = self.derivative(x, &cmd, env);
                let k2 = self.derivative(&advance(x, &k1, 0.5 * dt, n), &cmd, env);
                let k3 = self.derivative(&advance(x, &k2, 0.5 * dt, n), &cmd, env);
                let k4 = self.derivative(&advance(x, &k3, dt, n), &cmd, env);
                let mut domega = [0.0; MAX_ROTORS];
                for i in 0..n {
                    domega[i] =
                        (k1.domega[i] + 2.0 * (k2.domega[i] + k3.domega[i]) + k4.domega[i]) / 6.0;
                }
                let mean = TestbedDerivative {
                    dq: (k1.dq + (k2.dq + k3.dq) * 2.0 + k4.dq) / 6.0,
                    ddq: (k1.ddq + (k2.ddq + k3.ddq) * 2.0 + k4.ddq) / 6.0,
                    domega,
                };
                advance(x, &mean, dt, n)
            }
            Integrator::SemiImplicitEuler => {
                let d = self.derivative(x, &cmd, env);
                let rates = x.q_dot() + d.ddq * dt;
                let semi = TestbedDerivative {
                    dq: rates,
                    ddq: d.ddq,
                    domega: d.domega,
                };
                advance(x, &semi, dt, n)
            }
        }
    }
}

/// The gimbal testbed (module docs): inputs are the vehicle's rotor-speed
/// commands `omega_cmd_1..N` \[rad/s\].
impl Plant for GimbalTestbed {
    type State = TestbedState;

    fn name(&self) -> &str {
        GimbalTestbed::name(self)
    }

    fn n_inputs(&self) -> usize {
        self.vehicle.n_rotors()
    }

    fn input_labels(&self) -> Vec<String> {
        self.vehicle.input_labels()
    }

    fn clamp_input(&self, u: &Input) -> Input {
        clamp_command(&self.vehicle, u)
    }

    fn step(
        &self,
        x: &TestbedState,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> TestbedState {
        self.step_state(x, u, env, dt, integrator)
    }

    fn truth(&self, x: &TestbedState) -> Truth {
        let q = x.q();
        Truth {
            p_ned: self.pivot_ned_m,
            v_ned: Vector3::zeros(),
            q_ned_from_frd: quat_from_euler_zyx(q.x, q.y, q.z),
            w_frd: super::dynamics::w_frd(&q, &x.q_dot()),
            omega_rad_s: x.omega_rad_s,
            n_rotors: self.vehicle.n_rotors(),
        }
    }

    fn specific_force_frd(&self, x: &TestbedState, _u: &Input, env: &Environment) -> Vector3<f64> {
        let q = x.q();
        let q_ned_from_frd = quat_from_euler_zyx(q.x, q.y, q.z);
        q_ned_from_frd.inverse_transform_vector(&Vector3::new(0.0, 0.0, -env.g_m_s2))
    }

    fn first_non_finite(&self, x: &TestbedState) -> Option<String> {
        x.first_non_finite(self.vehicle.n_rotors())
    }

    fn describe(&self, x: &TestbedState) -> String {
        let n = self.vehicle.n_rotors();
        TestbedState::labels(n)
            .iter()
            .zip(x.to_vec(n))
            .map(|(l, v)| format!("{l}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn tangent_labels(&self) -> Vec<String> {
        TestbedState::labels(self.vehicle.n_rotors())
    }

    /// Level and at rest with ring A at yaw `yaw` \[rad\], rotors at `u`; `p_ned`
    /// is ignored (the pivot is the testbed's, [`GimbalTestbed::pivot_ned_m`]).
    fn rest_state(&self, p_ned: Vector3<f64>, yaw: f64, u: &[f64]) -> TestbedState {
        let _ = p_ned;
        let mut x = TestbedState {
            psi_a: yaw,
            ..TestbedState::default()
        };
        for (o, v) in x
            .omega_rad_s
            .iter_mut()
            .zip(u.iter().take(self.vehicle.n_rotors()))
        {
            *o = *v;
        }
        x
    }

    fn tangent_rates(
        &self,
        base: &TestbedState,
        dx: &[f64],
        u: &[f64],
        env: &Environment,
    ) -> Vec<f64> {
        let n = self.vehicle.n_rotors();
        let x = plus_tangent(base, dx, n);
        let mut cmd = [0.0; MAX_ROTORS];
        for i in 0..n {
            cmd[i] = u.get(i).copied().unwrap_or(0.0);
        }
        let d = self.derivative(&x, &cmd, env);
        let mut out = Vec::with_capacity(6 + n);
        out.extend_from_slice(d.dq.as_slice());
        out.extend_from_slice(d.ddq.as_slice());
        out.extend_from_slice(&d.domega[..n]);
        out
    }

    fn trim_guess(&self, g_m_s2: f64) -> Vec<f64> {
        self.vehicle.trim_guess(g_m_s2)
    }

    fn with_rotor_health(&self, health: &RotorHealth) -> Option<Self> {
        let mut t = self.clone();
        t.vehicle = self.vehicle.with_rotor_health(health);
        Some(t)
    }
}
