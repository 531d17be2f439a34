//! The plant seam: anything the simulator can fly.
//!
//! A [`Plant`] owns its state type, advances it one fixed step under an
//! actuator command and an [`Environment`], and reports the *truth* a sensor
//! model measures ([`Truth`], [`Plant::specific_force_frd`]). The simulator's
//! run loop is generic over it (static dispatch in the hot loop), so the
//! rigid-body rotor vehicle of this crate ([`VehicleParams`]), an identified
//! closed-loop model or a gimbal testbed plug into the same loop, logs and
//! metrics.
//!
//! Trim and linearisation are generic too: a plant describes small deviations
//! about a rest state in *tangent coordinates* ([`Plant::tangent_labels`],
//! [`Plant::tangent_rates`]) — a flat vector in which attitude errors are
//! rotation vectors rather than quaternion components — so `rotorlab-sim`'s
//! trim search and central-difference Jacobians work on any plant.
//!
//! Actuator commands are a fixed array of [`MAX_INPUTS`] numbers of which the
//! first [`Plant::n_inputs`] are used; [`Plant::input_labels`] names them and
//! their units (rotor speeds in rad/s for the rotor vehicle).

use nalgebra::{UnitQuaternion, Vector3};

use crate::dynamics::{Environment, derivative};
use crate::fault::RotorHealth;
use crate::frames::so3_right_jacobian_inv;
use crate::ground::Contact;
use crate::integrate::{Integrator, clamp_command, step, step_contact};
use crate::params::VehicleParams;
use crate::{MAX_ROTORS, State};

/// Largest number of actuator inputs of any plant (the rotor count limit).
pub const MAX_INPUTS: usize = MAX_ROTORS;

/// Actuator command: entries `0..n_inputs` are used, the rest are zero.
pub type Input = [f64; MAX_INPUTS];

/// What a plant is doing, as a perfect sensor would report it.
///
/// NED world, FRD body (`../shared/DESIGN.md`); a plant without rotors leaves
/// `omega_rad_s` zero and `n_rotors` 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Position of the centre of mass (or the reference point) in NED \[m\].
    pub p_ned: Vector3<f64>,
    /// Velocity in NED \[m/s\].
    pub v_ned: Vector3<f64>,
    /// Attitude, rotation FRD → NED (Hamilton, `v_ned = q * v_frd`).
    pub q_ned_from_frd: UnitQuaternion<f64>,
    /// Body angular velocity relative to NED, in FRD \[rad/s\].
    pub w_frd: Vector3<f64>,
    /// Rotor speeds \[rad/s\] (first `n_rotors` entries).
    pub omega_rad_s: [f64; MAX_ROTORS],
    /// Number of rotors whose speeds are reported.
    pub n_rotors: usize,
}

/// A dynamic system the simulator can step: state, actuators, truth outputs.
///
/// Implementations must be pure: `step` is a function of its arguments only
/// (no interior state, no I/O, no clock), so runs are reproducible and a
/// lockstep driver can replay them.
pub trait Plant {
    /// The plant's state (named fields; its flat layout is the implementor's to document).
    type State: Copy + core::fmt::Debug;

    /// Name for logs and errors (the vehicle name).
    fn name(&self) -> &str;

    /// Number of actuator inputs in use (≤ [`MAX_INPUTS`]).
    fn n_inputs(&self) -> usize;

    /// Labels of the actuator inputs, with their unit in the name or doc
    /// (`omega_cmd_1..N` in rad/s for the rotor vehicle).
    fn input_labels(&self) -> Vec<String>;

    /// The command as the actuators will apply it (clamped to their limits;
    /// NaN entries replaced by a safe idle value; entries beyond `n_inputs` zero).
    fn clamp_input(&self, u: &Input) -> Input;

    /// Transport delay of each actuator input \[s\] (entries `0..n_inputs`): the
    /// simulator applies input i to the plant `input_delays_s()[i]` after it was
    /// commanded (an identified model's input delay). None by default.
    fn input_delays_s(&self) -> [f64; MAX_INPUTS] {
        [0.0; MAX_INPUTS]
    }

    /// Advance `x` by `dt` \[s\] with `u` held over the step (zero-order hold) in `env`.
    fn step(
        &self,
        x: &Self::State,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> Self::State;

    /// [`Plant::step`], also returning the ground contact made at the end of the
    /// step, if any (for crash detection). The default reports no contact (a plant
    /// without contact points).
    fn step_contact(
        &self,
        x: &Self::State,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> (Self::State, Option<Contact>) {
        (self.step(x, u, env, dt, integrator), None)
    }

    /// Kinematic truth of `x` (what a perfect state sensor reports).
    fn truth(&self, x: &Self::State) -> Truth;

    /// Specific force `f = Rᵀ (a − g_ned)` in FRD \[m/s²\] at `x` under `u` and
    /// `env` — what an ideal accelerometer at the centre of mass reads (≈ −g
    /// along +z FRD in level hover). Costs one derivative evaluation, so the
    /// simulator asks only when a sensor needs it.
    fn specific_force_frd(&self, x: &Self::State, u: &Input, env: &Environment) -> Vector3<f64>;

    /// Name of the first non-finite field of `x`, if any (allocation-free when all are finite).
    fn first_non_finite(&self, x: &Self::State) -> Option<String>;

    /// `label=value` pairs of the whole state, for divergence reports.
    fn describe(&self, x: &Self::State) -> String;

    /// Labels of the tangent (error-state) coordinates used by trim and
    /// linearisation; their number is the linear model's state dimension.
    fn tangent_labels(&self) -> Vec<String>;

    /// A state at rest at `p_ned` \[m\] with heading `yaw` \[rad\] (level), any
    /// internal actuator states at their steady value for the command `u`.
    fn rest_state(&self, p_ned: Vector3<f64>, yaw: f64, u: &[f64]) -> Self::State;

    /// Time derivative of the tangent coordinates at `base ⊞ dx` under command
    /// `u` (length `n_inputs`) in `env`. `dx` has the length of
    /// [`Plant::tangent_labels`]; `dx = 0` is `base` itself.
    fn tangent_rates(
        &self,
        base: &Self::State,
        dx: &[f64],
        u: &[f64],
        env: &Environment,
    ) -> Vec<f64>;

    /// A starting command for the trim search (e.g. the analytic hover command).
    fn trim_guess(&self, g_m_s2: f64) -> Vec<f64>;

    /// The plant with degraded rotors ([`crate::fault`]: thrust and torque of rotor i
    /// scaled by its efficiency, its speed capped), same state type; `None` for a
    /// plant without rotors (the default).
    fn with_rotor_health(&self, health: &RotorHealth) -> Option<Self>
    where
        Self: Sized,
    {
        let _ = health;
        None
    }
}

/// Tangent layout of the rotor vehicle:
/// `[x, y, z, vx, vy, vz, roll_err, pitch_err, yaw_err, p, q, r, omega_1..omega_N]`,
/// attitude error a body-frame rotation vector, `q = q̄ ⊗ Exp(δθ)`.
pub const BODY_TANGENT: [&str; 12] = [
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "roll_err",
    "pitch_err",
    "yaw_err",
    "p",
    "q",
    "r",
];

/// The rigid-body rotor vehicle (module docs of [`crate::dynamics`]): inputs are
/// the rotor speed commands `omega_cmd_1..N` \[rad/s\].
impl Plant for VehicleParams {
    type State = State;

    fn name(&self) -> &str {
        VehicleParams::name(self)
    }

    fn n_inputs(&self) -> usize {
        self.n_rotors()
    }

    fn input_labels(&self) -> Vec<String> {
        (1..=self.n_rotors())
            .map(|i| format!("omega_cmd_{i}"))
            .collect()
    }

    #[inline]
    fn clamp_input(&self, u: &Input) -> Input {
        clamp_command(self, u)
    }

    #[inline]
    fn step(
        &self,
        x: &State,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> State {
        step(self, x, u, env, dt, integrator)
    }

    #[inline]
    fn step_contact(
        &self,
        x: &State,
        u: &Input,
        env: &Environment,
        dt: f64,
        integrator: Integrator,
    ) -> (State, Option<Contact>) {
        step_contact(self, x, u, env, dt, integrator)
    }

    #[inline]
    fn truth(&self, x: &State) -> Truth {
        Truth {
            p_ned: x.p_ned,
            v_ned: x.v_ned,
            q_ned_from_frd: x.q_ned_from_frd,
            w_frd: x.w_frd,
            omega_rad_s: x.omega_rad_s,
            n_rotors: self.n_rotors(),
        }
    }

    fn specific_force_frd(&self, x: &State, u: &Input, env: &Environment) -> Vector3<f64> {
        let cmd = clamp_command(self, u);
        let d = derivative(self, x, &cmd, env);
        let g_ned = Vector3::new(0.0, 0.0, env.g_m_s2);
        x.q_ned_from_frd.inverse() * (d.dv_ned - g_ned)
    }

    #[inline]
    fn first_non_finite(&self, x: &State) -> Option<String> {
        x.first_non_finite(self.n_rotors())
    }

    fn describe(&self, x: &State) -> String {
        let n = self.n_rotors();
        State::labels(n)
            .iter()
            .zip(x.to_vec(n))
            .map(|(l, v)| format!("{l}={v}"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn tangent_labels(&self) -> Vec<String> {
        let mut l: Vec<String> = BODY_TANGENT.iter().map(|s| (*s).to_string()).collect();
        l.extend((1..=self.n_rotors()).map(|i| format!("omega_{i}")));
        l
    }

    fn rest_state(&self, p_ned: Vector3<f64>, yaw: f64, u: &[f64]) -> State {
        let mut omega = [0.0; MAX_ROTORS];
        for (o, v) in omega.iter_mut().zip(u.iter().take(self.n_rotors())) {
            *o = *v;
        }
        State {
            p_ned,
            v_ned: Vector3::zeros(),
            q_ned_from_frd: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
            w_frd: Vector3::zeros(),
            omega_rad_s: omega,
        }
    }

    /// `q = q̄ ⊗ Exp(δθ)`; the body rate implied by the quaternion derivative,
    /// `w = 2 vec(q* ⊗ q̇)`, maps to `δθ̇ = J_r⁻¹(δθ) w` (SO(3) right Jacobian).
    fn tangent_rates(&self, base: &State, dx: &[f64], u: &[f64], env: &Environment) -> Vec<f64> {
        let n = self.n_rotors();
        let at = |i: usize| dx.get(i).copied().unwrap_or(0.0);
        let dtheta = Vector3::new(at(6), at(7), at(8));
        let q = base.q_ned_from_frd * UnitQuaternion::from_scaled_axis(dtheta);
        let mut omega = base.omega_rad_s;
        let mut cmd = [0.0; MAX_ROTORS];
        for i in 0..n {
            omega[i] += at(12 + i);
            cmd[i] = u.get(i).copied().unwrap_or(0.0);
        }
        let state = State {
            p_ned: base.p_ned + Vector3::new(at(0), at(1), at(2)),
            v_ned: base.v_ned + Vector3::new(at(3), at(4), at(5)),
            q_ned_from_frd: q,
            w_frd: base.w_frd + Vector3::new(at(9), at(10), at(11)),
            omega_rad_s: omega,
        };
        let d = derivative(self, &state, &cmd, env);
        let w_kin = (q.quaternion().conjugate() * d.dq).imag() * 2.0;
        let dtheta_dot = so3_right_jacobian_inv(&dtheta) * w_kin;
        let mut out = Vec::with_capacity(12 + n);
        out.extend_from_slice(d.dp_ned.as_slice());
        out.extend_from_slice(d.dv_ned.as_slice());
        out.extend_from_slice(dtheta_dot.as_slice());
        out.extend_from_slice(d.dw_frd.as_slice());
        out.extend_from_slice(&d.domega[..n]);
        out
    }

    fn with_rotor_health(&self, health: &RotorHealth) -> Option<Self> {
        Some(VehicleParams::with_rotor_health(self, health))
    }

    fn trim_guess(&self, g_m_s2: f64) -> Vec<f64> {
        let n = self.n_rotors();
        crate::hover::hover_omega_rad_s(self, g_m_s2)
            .map(|w| w[..n].to_vec())
            .unwrap_or_else(|_| {
                let (lo, hi) = self.omega_limits_rad_s();
                (0..n).map(|i| 0.5 * (lo[i] + hi[i])).collect()
            })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;
    use crate::builtin;

    fn iris() -> VehicleParams {
        builtin::load("iris-plus").unwrap()
    }

    /// In level hover the accelerometer reads −g along +z FRD (specific force
    /// points up): `f = Rᵀ(a − g) = −g e_z` with a = 0; tolerance from the
    /// hover solve's residual (the hover command zeroes the thrust to ~1e-12).
    #[test]
    fn hover_specific_force_is_minus_g() {
        let v = iris();
        let u0 = v.trim_guess(9.80665);
        let x = v.rest_state(Vector3::new(0.0, 0.0, -2.0), 0.3, &u0);
        let mut u = [0.0; MAX_INPUTS];
        u[..u0.len()].copy_from_slice(&u0);
        let env = Environment {
            ground_z_ned: None,
            ..Environment::default()
        };
        let f = v.specific_force_frd(&x, &u, &env);
        assert!((f - Vector3::new(0.0, 0.0, -9.80665)).norm() < 1e-9, "{f}");
    }

    /// The tangent rates at `dx = 0` equal the plain derivative (velocity and
    /// body-rate rows), and the attitude rows are the body rates to first order.
    #[test]
    fn tangent_rates_at_base_match_derivative() {
        let v = iris();
        let u0 = v.trim_guess(9.80665);
        let mut x = v.rest_state(Vector3::zeros(), 0.0, &u0);
        x.w_frd = Vector3::new(0.1, -0.2, 0.05);
        let env = Environment {
            ground_z_ned: None,
            ..Environment::default()
        };
        let dx = vec![0.0; v.tangent_labels().len()];
        let r = v.tangent_rates(&x, &dx, &u0, &env);
        let mut cmd = [0.0; MAX_ROTORS];
        cmd[..u0.len()].copy_from_slice(&u0);
        let d = derivative(&v, &x, &cmd, &env);
        for i in 0..3 {
            assert!((r[3 + i] - d.dv_ned[i]).abs() < 1e-12);
            assert!((r[9 + i] - d.dw_frd[i]).abs() < 1e-12);
            assert!((r[6 + i] - x.w_frd[i]).abs() < 1e-12);
        }
    }
}
