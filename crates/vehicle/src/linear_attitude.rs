//! A linear attitude plant read from a model file: seed `004_d4713ef186febe84.txt`
//! eq. (10), or any continuous state-space model whose states include the three Euler
//! angles and the three body rates.
//!
//! `ẋ = A x + B u`; the attitude is `q_ned_from_frd` = ZYX Euler of the roll, pitch and yaw
//! states, the body rates are the p, q, r states (the linear model's small-angle reading),
//! and the position stays where it started (translation is not modelled). Inputs are the
//! model's own (for seed 004 the normalised moment commands u₂..u₄ of its eq. 2–4),
//! clamped to the file's `input_limits` if given.
//!
//! ```toml
//! kind = "linear_attitude"
//! name = "seed004-attitude"
//! model = "seed004-attitude"   # a built-in model, or a path relative to this file
//! airframe = "f450"            # the rotor vehicle a scenario checks the start against
//! roll_state = "roll"          # state labels of the angles [rad] and rates [rad/s]
//! pitch_state = "pitch"
//! yaw_state = "yaw"
//! p_state = "p"
//! q_state = "q"
//! r_state = "r"
//! # input_limits = [[-1.0, 1.0], [-1.0, 1.0], [-1.0, 1.0]]
//! ```

use nalgebra::{DMatrix, Vector3};
use serde::Deserialize;

use crate::MAX_ROTORS;
use crate::dynamics::Environment;
use crate::error::{Problem, VehicleError};
use crate::frames::quat_from_euler_zyx;
use crate::integrate::Integrator;
use crate::plant::{Input, MAX_INPUTS, Plant, Truth};

/// `(name, file text)` of the built-in linear attitude plants.
pub const BUILTIN_LINEAR: &[(&str, &str)] = &[(
    "seed004-attitude",
    include_str!("../../../vehicles/seed004-attitude.toml"),
)];

/// Largest state dimension of a linear attitude plant.
pub const MAX_LINEAR_STATES: usize = 16;

/// State: the model state and the (fixed) position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearAttitudeState {
    /// Model state, first `n` entries used.
    pub x: [f64; MAX_LINEAR_STATES],
    /// Position, NED \[m\] (constant).
    pub p_ned: Vector3<f64>,
}

/// The plant (module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearAttitude {
    name: String,
    airframe: String,
    model_name: String,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    labels: Vec<String>,
    input_labels: Vec<String>,
    /// Indices of roll, pitch, yaw, p, q, r.
    roles: [usize; 6],
    limits: Vec<(f64, f64)>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    kind: String,
    name: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    sources: Vec<String>,
    model: String,
    airframe: String,
    roll_state: String,
    pitch_state: String,
    yaw_state: String,
    p_state: String,
    q_state: String,
    r_state: String,
    input_limits: Option<Vec<[f64; 2]>>,
}

impl LinearAttitude {
    /// Parse a `kind = "linear_attitude"` file; `model_text` resolves a model reference
    /// that is not a built-in model (the caller reads files).
    ///
    /// # Errors
    /// [`VehicleError::Parse`] for bad TOML; [`VehicleError::Invalid`] naming the key.
    pub fn from_toml_str(
        source_name: &str,
        text: &str,
        model_text: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<Self, VehicleError> {
        let raw: RawFile = crate::toml_de::from_str(source_name, text)?;
        let _ = (&raw.description, &raw.sources);
        let invalid = |key: &str, message: String| VehicleError::Invalid {
            source_name: source_name.to_string(),
            problems: vec![Problem {
                key: key.to_string(),
                message: crate::toml_de::one_line(&message),
            }],
        };
        if raw.kind != "linear_attitude" {
            return Err(invalid(
                "kind",
                format!("expected \"linear_attitude\", found \"{}\"", raw.kind),
            ));
        }
        let text = match crate::identified::builtin_model_text(&raw.model) {
            Some(t) => t.to_string(),
            None => model_text(&raw.model).map_err(|e| invalid("model", e))?,
        };
        let ss = rotorlab_lti::parse_model_file(&text)
            .and_then(|f| {
                use rotorlab_lti::Lti;
                f.model.to_ss()
            })
            .map_err(|e| invalid("model", e.to_string()))?;
        if ss.domain().is_discrete() || ss.has_delays() {
            return Err(invalid(
                "model",
                "must be continuous and without delays".into(),
            ));
        }
        let n = ss.nstates();
        if n > MAX_LINEAR_STATES || ss.ninputs() > MAX_INPUTS {
            return Err(invalid(
                "model",
                format!(
                    "{n} states and {} inputs: at most {MAX_LINEAR_STATES} and {MAX_INPUTS}",
                    ss.ninputs()
                ),
            ));
        }
        let labels = ss.state_labels().to_vec();
        let mut roles = [0; 6];
        let wanted = [
            ("roll_state", &raw.roll_state),
            ("pitch_state", &raw.pitch_state),
            ("yaw_state", &raw.yaw_state),
            ("p_state", &raw.p_state),
            ("q_state", &raw.q_state),
            ("r_state", &raw.r_state),
        ];
        for (k, (key, label)) in wanted.iter().enumerate() {
            roles[k] = labels.iter().position(|l| l == *label).ok_or_else(|| {
                invalid(
                    key,
                    format!("`{label}` is not one of the model's states {labels:?}"),
                )
            })?;
        }
        let m = ss.ninputs();
        let limits = match raw.input_limits {
            None => vec![(f64::NEG_INFINITY, f64::INFINITY); m],
            Some(l) if l.len() != m => {
                return Err(invalid(
                    "input_limits",
                    format!("{} pairs for {m} inputs", l.len()),
                ));
            }
            Some(l) => {
                for (i, [lo, hi]) in l.iter().enumerate() {
                    if lo.is_nan() || hi.is_nan() || lo >= hi {
                        return Err(invalid(
                            &format!("input_limits[{i}]"),
                            format!("needs min < max, got [{lo}, {hi}]"),
                        ));
                    }
                }
                l.iter().map(|[lo, hi]| (*lo, *hi)).collect()
            }
        };
        Ok(Self {
            name: raw.name,
            airframe: raw.airframe,
            model_name: raw.model,
            a: ss.a().clone(),
            b: ss.b().clone(),
            labels,
            input_labels: ss.input_labels().to_vec(),
            roles,
            limits,
        })
    }

    /// The rotor vehicle a scenario checks its start against (contact points, step size);
    /// nothing of it is flown.
    #[must_use]
    pub fn airframe(&self) -> &str {
        &self.airframe
    }

    /// The model's state matrix.
    #[must_use]
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// The model's input matrix.
    #[must_use]
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// State indices of roll, pitch, yaw, p, q, r.
    #[must_use]
    pub fn roles(&self) -> [usize; 6] {
        self.roles
    }

    /// Name of the model the plant was read from.
    #[must_use]
    pub fn model_name(&self) -> &str {
        &self.model_name
    }

    /// A state with the angles and rates given (others zero) at `p_ned`.
    #[must_use]
    pub fn state_at(
        &self,
        euler_rpy: [f64; 3],
        w_frd: [f64; 3],
        p_ned: Vector3<f64>,
    ) -> LinearAttitudeState {
        let mut x = [0.0; MAX_LINEAR_STATES];
        for k in 0..3 {
            x[self.roles[k]] = euler_rpy[k];
            x[self.roles[3 + k]] = w_frd[k];
        }
        LinearAttitudeState { x, p_ned }
    }

    fn rates(&self, x: &[f64; MAX_LINEAR_STATES], u: &Input) -> [f64; MAX_LINEAR_STATES] {
        let n = self.a.nrows();
        let mut dx = [0.0; MAX_LINEAR_STATES];
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += self.a[(i, j)] * x[j];
            }
            for j in 0..self.b.ncols() {
                s += self.b[(i, j)] * u[j];
            }
            dx[i] = s;
        }
        dx
    }
}

fn axpy(
    x: &[f64; MAX_LINEAR_STATES],
    k: &[f64; MAX_LINEAR_STATES],
    h: f64,
) -> [f64; MAX_LINEAR_STATES] {
    std::array::from_fn(|i| x[i] + h * k[i])
}

impl Plant for LinearAttitude {
    type State = LinearAttitudeState;

    fn name(&self) -> &str {
        &self.name
    }

    fn n_inputs(&self) -> usize {
        self.b.ncols()
    }

    fn input_labels(&self) -> Vec<String> {
        self.input_labels.clone()
    }

    fn clamp_input(&self, u: &Input) -> Input {
        let mut out: Input = [0.0; MAX_INPUTS];
        for (i, (lo, hi)) in self.limits.iter().enumerate() {
            out[i] = if u[i].is_nan() {
                0.0
            } else {
                u[i].clamp(*lo, *hi)
            };
        }
        out
    }

    fn step(
        &self,
        s: &LinearAttitudeState,
        u: &Input,
        _env: &Environment,
        dt: f64,
        _integrator: Integrator,
    ) -> LinearAttitudeState {
        // RK4 on the linear model (exact to O(dt⁵) per step).
        let x = &s.x;
        let k1 = self.rates(x, u);
        let k2 = self.rates(&axpy(x, &k1, dt / 2.0), u);
        let k3 = self.rates(&axpy(x, &k2, dt / 2.0), u);
        let k4 = self.rates(&axpy(x, &k3, dt), u);
        let x =
            std::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        LinearAttitudeState { x, p_ned: s.p_ned }
    }

    fn truth(&self, s: &LinearAttitudeState) -> Truth {
        let r = self.roles;
        Truth {
            p_ned: s.p_ned,
            v_ned: Vector3::zeros(),
            q_ned_from_frd: quat_from_euler_zyx(s.x[r[0]], s.x[r[1]], s.x[r[2]]),
            w_frd: Vector3::new(s.x[r[3]], s.x[r[4]], s.x[r[5]]),
            omega_rad_s: [0.0; MAX_ROTORS],
            n_rotors: 0,
        }
    }

    fn specific_force_frd(
        &self,
        s: &LinearAttitudeState,
        _u: &Input,
        env: &Environment,
    ) -> Vector3<f64> {
        self.truth(s).q_ned_from_frd.inverse() * Vector3::new(0.0, 0.0, -env.g_m_s2)
    }

    fn first_non_finite(&self, s: &LinearAttitudeState) -> Option<String> {
        (0..self.a.nrows())
            .find(|&i| !s.x[i].is_finite())
            .map(|i| self.labels[i].clone())
    }

    fn describe(&self, s: &LinearAttitudeState) -> String {
        (0..self.a.nrows())
            .map(|i| format!("{}={}", self.labels[i], s.x[i]))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn tangent_labels(&self) -> Vec<String> {
        self.labels.clone()
    }

    fn rest_state(&self, p_ned: Vector3<f64>, yaw: f64, _u: &[f64]) -> LinearAttitudeState {
        self.state_at([0.0, 0.0, yaw], [0.0; 3], p_ned)
    }

    fn tangent_rates(
        &self,
        base: &LinearAttitudeState,
        dx: &[f64],
        u: &[f64],
        _env: &Environment,
    ) -> Vec<f64> {
        let mut x = base.x;
        for (i, d) in dx.iter().enumerate().take(MAX_LINEAR_STATES) {
            x[i] += d;
        }
        let mut uu: Input = [0.0; MAX_INPUTS];
        for (i, v) in u.iter().enumerate().take(MAX_INPUTS) {
            uu[i] = *v;
        }
        self.rates(&x, &uu)[..self.a.nrows()].to_vec()
    }

    fn trim_guess(&self, _g_m_s2: f64) -> Vec<f64> {
        vec![0.0; self.b.ncols()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed004() -> LinearAttitude {
        LinearAttitude::from_toml_str(
            "seed004-attitude.toml",
            include_str!("../../../vehicles/seed004-attitude.toml"),
            &|r| Err(format!("no model {r}")),
        )
        .unwrap()
    }

    /// A constant roll input u settles the roll at B₁₀ u / 0.048: the DC gain of
    /// 3.3047 / (s² + 4.92 s + 0.048) (seed 004 eq. 10).
    #[test]
    fn roll_dc_gain_matches_the_model() {
        let v = seed004();
        let mut s = v.state_at([0.0; 3], [0.0; 3], Vector3::zeros());
        let mut u: Input = [0.0; MAX_INPUTS];
        u[0] = 0.001;
        // Slow pole at −0.00976 1/s: 2000 s leaves e^{−19.5}.
        for _ in 0..200_000 {
            s = v.step(&s, &u, &Environment::default(), 0.01, Integrator::Rk4);
        }
        let (roll, _, _) = crate::frames::euler_zyx_from_quat(&v.truth(&s).q_ned_from_frd);
        let expect = 3.3047 * 0.001 / 0.048;
        assert!(
            (roll - expect).abs() < 1e-6 * expect.max(1.0),
            "{roll} vs {expect}"
        );
    }

    #[test]
    fn bad_state_label_names_the_key() {
        let text = include_str!("../../../vehicles/seed004-attitude.toml")
            .replace("p_state = \"p\"", "p_state = \"roll_rate\"");
        let e = LinearAttitude::from_toml_str("v.toml", &text, &|_| Err(String::new()))
            .unwrap_err()
            .to_string();
        assert!(e.contains("p_state") && e.contains("roll_rate"), "{e}");
    }
}
