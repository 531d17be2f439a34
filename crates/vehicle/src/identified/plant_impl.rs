//! [`Plant`] for the identified vehicle: channel models plus heading kinematics.
//!
//! Body rates are `p = φ̇`, `q = θ̇` (the small-angle attitude kinematics of seed
//! `001_4e85cbc9babbdfaf.txt` §3.2.1, "θ̇ = cos φ q − sin φ r = q when φ ≈ 0") and
//! `r` from the yaw channel; the heading follows the exact Euler kinematics
//! `ψ̇ = (q sin φ + r cos φ) / cos θ`. The state also holds the model inputs of the
//! step being flown, so the truth (whose body rates contain `B δ`) needs no input.
//! The integrator is RK4 whichever is asked (the channels are linear and smooth;
//! there is nothing for a symplectic method to preserve). The identified vehicle
//! has no contact model: it flies through the ground plane.

use nalgebra::{UnitQuaternion, Vector3};

use super::channel::MAX_CHANNEL_STATES;
use super::{CHANNELS, IdentifiedState, IdentifiedVehicle, PITCH, ROLL, THROTTLE, YAW};
use crate::MAX_ROTORS;
use crate::dynamics::Environment;
use crate::frames::quat_from_euler_zyx;
use crate::integrate::Integrator;
use crate::plant::{Input, MAX_INPUTS, Plant, Truth};

/// Time derivative of an identified vehicle's state.
#[derive(Debug, Clone, Copy)]
struct Rates {
    p_ned: Vector3<f64>,
    yaw: f64,
    x: [[f64; MAX_CHANNEL_STATES]; 4],
}

impl IdentifiedVehicle {
    /// Heading-frame velocity `[u, v, w]` \[m/s\] (w NED down) of `s`.
    fn velocity_hf(&self, s: &IdentifiedState) -> Vector3<f64> {
        Vector3::new(
            self.channel(PITCH).velocity(&s.x[PITCH]),
            self.channel(ROLL).velocity(&s.x[ROLL]),
            self.channel(THROTTLE).velocity(&s.x[THROTTLE]),
        )
    }

    fn rates(&self, s: &IdentifiedState, delta: &[f64; 4], env: &Environment) -> Rates {
        let (sy, cy) = s.yaw_rad.sin_cos();
        let w = env.wind_ned;
        let wind_hf = [-sy * w.x + cy * w.y, cy * w.x + sy * w.y, w.z, 0.0];
        let x = std::array::from_fn(|i| self.channel(i).derivative(&s.x[i], delta[i], wind_hf[i]));
        let v = self.velocity_hf(s);
        let p_ned = Vector3::new(cy * v.x - sy * v.y, sy * v.x + cy * v.y, v.z);
        let phi = self.channel(ROLL).attitude(&s.x[ROLL]);
        let theta = self.channel(PITCH).attitude(&s.x[PITCH]);
        let q = self.channel(PITCH).attitude_rate(&x[PITCH]);
        let r = self.channel(YAW).rate(&s.x[YAW]);
        let yaw = (q * phi.sin() + r * phi.cos()) / theta.cos();
        Rates { p_ned, yaw, x }
    }

    fn add(s: &IdentifiedState, k: &Rates, h: f64) -> IdentifiedState {
        let mut out = *s;
        out.p_ned += k.p_ned * h;
        out.yaw_rad += k.yaw * h;
        for c in 0..4 {
            for i in 0..MAX_CHANNEL_STATES {
                out.x[c][i] += k.x[c][i] * h;
            }
        }
        out
    }
}

impl Plant for IdentifiedVehicle {
    type State = IdentifiedState;

    fn name(&self) -> &str {
        self.vehicle_name()
    }

    fn n_inputs(&self) -> usize {
        4
    }

    fn input_labels(&self) -> Vec<String> {
        CHANNELS.iter().map(|c| format!("rc_{c}_us")).collect()
    }

    fn clamp_input(&self, u: &Input) -> Input {
        let mut out: Input = [0.0; MAX_INPUTS];
        for i in 0..4 {
            let m = self.channel(i).stick();
            out[i] = if u[i].is_nan() {
                m.bias_us
            } else {
                u[i].clamp(m.min_us, m.max_us)
            };
        }
        out
    }

    fn input_delays_s(&self) -> [f64; MAX_INPUTS] {
        let mut d = [0.0; MAX_INPUTS];
        for (i, v) in d.iter_mut().enumerate().take(4) {
            *v = self.channel(i).delay_s();
        }
        d
    }

    fn step(
        &self,
        x: &IdentifiedState,
        u: &Input,
        env: &Environment,
        dt: f64,
        _integrator: Integrator,
    ) -> IdentifiedState {
        let delta = self.model_inputs(u);
        let k1 = self.rates(x, &delta, env);
        let k2 = self.rates(&Self::add(x, &k1, dt / 2.0), &delta, env);
        let k3 = self.rates(&Self::add(x, &k2, dt / 2.0), &delta, env);
        let k4 = self.rates(&Self::add(x, &k3, dt), &delta, env);
        let mut out = *x;
        out.p_ned += (k1.p_ned + 2.0 * k2.p_ned + 2.0 * k3.p_ned + k4.p_ned) * (dt / 6.0);
        out.yaw_rad += (k1.yaw + 2.0 * k2.yaw + 2.0 * k3.yaw + k4.yaw) * (dt / 6.0);
        for c in 0..4 {
            for i in 0..MAX_CHANNEL_STATES {
                out.x[c][i] +=
                    (k1.x[c][i] + 2.0 * k2.x[c][i] + 2.0 * k3.x[c][i] + k4.x[c][i]) * (dt / 6.0);
            }
        }
        out.delta = delta;
        out
    }

    fn truth(&self, s: &IdentifiedState) -> Truth {
        let phi = self.channel(ROLL).attitude(&s.x[ROLL]);
        let theta = self.channel(PITCH).attitude(&s.x[PITCH]);
        let k = self.rates(s, &s.delta, &Environment::default());
        let v = k.p_ned;
        Truth {
            p_ned: s.p_ned,
            v_ned: v,
            q_ned_from_frd: quat_from_euler_zyx(phi, theta, s.yaw_rad),
            w_frd: Vector3::new(
                self.channel(ROLL).attitude_rate(&k.x[ROLL]),
                self.channel(PITCH).attitude_rate(&k.x[PITCH]),
                self.channel(YAW).rate(&s.x[YAW]),
            ),
            omega_rad_s: [0.0; MAX_ROTORS],
            n_rotors: 0,
        }
    }

    fn specific_force_frd(
        &self,
        x: &IdentifiedState,
        u: &Input,
        env: &Environment,
    ) -> Vector3<f64> {
        let delta = self.model_inputs(u);
        let k = self.rates(x, &delta, env);
        let (sy, cy) = x.yaw_rad.sin_cos();
        let v = self.velocity_hf(x);
        let dv = Vector3::new(
            self.channel(PITCH).velocity(&k.x[PITCH]),
            self.channel(ROLL).velocity(&k.x[ROLL]),
            self.channel(THROTTLE).velocity(&k.x[THROTTLE]),
        );
        // d/dt (R_z(ψ) v_hf) = R_z(ψ) v̇_hf + ψ̇ R_z'(ψ) v_hf.
        let a_ned = Vector3::new(
            cy * dv.x - sy * dv.y + k.yaw * (-sy * v.x - cy * v.y),
            sy * dv.x + cy * dv.y + k.yaw * (cy * v.x - sy * v.y),
            dv.z,
        );
        let q: UnitQuaternion<f64> = self.truth(x).q_ned_from_frd;
        q.inverse() * (a_ned - Vector3::new(0.0, 0.0, env.g_m_s2))
    }

    fn first_non_finite(&self, s: &IdentifiedState) -> Option<String> {
        for (i, l) in ["x", "y", "z"].iter().enumerate() {
            if !s.p_ned[i].is_finite() {
                return Some((*l).to_string());
            }
        }
        if !s.yaw_rad.is_finite() {
            return Some("yaw".into());
        }
        for c in 0..4 {
            for i in 0..self.channel(c).n_states() {
                if !s.x[c][i].is_finite() {
                    return Some(format!("{}_x{}", CHANNELS[c], i + 1));
                }
            }
        }
        None
    }

    fn describe(&self, s: &IdentifiedState) -> String {
        let mut parts = vec![
            format!("x={}", s.p_ned.x),
            format!("y={}", s.p_ned.y),
            format!("z={}", s.p_ned.z),
            format!("yaw={}", s.yaw_rad),
        ];
        for c in 0..4 {
            for i in 0..self.channel(c).n_states() {
                parts.push(format!("{}_x{}={}", CHANNELS[c], i + 1, s.x[c][i]));
            }
        }
        parts.join(" ")
    }

    fn tangent_labels(&self) -> Vec<String> {
        let mut out: Vec<String> = ["x", "y", "z", "yaw"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for c in 0..4 {
            for i in 0..self.channel(c).n_states() {
                out.push(format!("{}_x{}", CHANNELS[c], i + 1));
            }
        }
        out
    }

    fn rest_state(&self, p_ned: Vector3<f64>, yaw: f64, u: &[f64]) -> IdentifiedState {
        let delta = self.model_inputs(u);
        IdentifiedState {
            p_ned,
            yaw_rad: yaw,
            x: std::array::from_fn(|c| self.channel(c).steady_state(delta[c])),
            delta,
        }
    }

    fn tangent_rates(
        &self,
        base: &IdentifiedState,
        dx: &[f64],
        u: &[f64],
        env: &Environment,
    ) -> Vec<f64> {
        let mut s = *base;
        let at = |k: usize| dx.get(k).copied().unwrap_or(0.0);
        for i in 0..3 {
            s.p_ned[i] += at(i);
        }
        s.yaw_rad += at(3);
        let mut k = 4;
        for c in 0..4 {
            for i in 0..self.channel(c).n_states() {
                s.x[c][i] += at(k);
                k += 1;
            }
        }
        let r = self.rates(&s, &self.model_inputs(u), env);
        let mut out = vec![r.p_ned.x, r.p_ned.y, r.p_ned.z, r.yaw];
        for c in 0..4 {
            out.extend_from_slice(&r.x[c][..self.channel(c).n_states()]);
        }
        out
    }

    fn trim_guess(&self, _g_m_s2: f64) -> Vec<f64> {
        self.trim_command_us().to_vec()
    }
}
