//! One channel of an identified vehicle: a single-input state-space model with
//! the outputs the kinematics read.

use rotorlab_lti::StateSpace;

use super::stick::StickMap;

/// Largest number of states of one channel model.
pub const MAX_CHANNEL_STATES: usize = 8;

/// A channel: `ẋ = A x + B δ` (continuous, single input δ, the model input of
/// the channel's [`StickMap`]), with
/// * `attitude_state`: the state that is the tilt angle (roll φ or pitch θ) \[rad\];
/// * `velocity`: the output read as a velocity \[m/s\] — state j times scale `c_j`;
/// * `rate`: the output read as a body rate \[rad/s\] (yaw channel), a row of C.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    model_name: String,
    n: usize,
    a: [[f64; MAX_CHANNEL_STATES]; MAX_CHANNEL_STATES],
    b: [f64; MAX_CHANNEL_STATES],
    attitude_state: Option<usize>,
    velocity: Option<(usize, f64)>,
    rate_row: Option<[f64; MAX_CHANNEL_STATES]>,
    delay_s: f64,
    stick: StickMap,
    max_angle_rad: Option<f64>,
}

/// What a channel reads from its model (checked when a channel is built).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelRoles {
    /// Index of the attitude state, if the channel has one.
    pub attitude_state: Option<usize>,
    /// Index of the velocity output, if any.
    pub velocity_output: Option<usize>,
    /// Index of the rate output, if any.
    pub rate_output: Option<usize>,
}

impl Channel {
    /// Build a channel from a continuous single-input model without output delays.
    ///
    /// # Errors
    /// A one-line reason: the model is discrete, has more than one input or more than
    /// [`MAX_CHANNEL_STATES`] states, has output delays or a feed-through, a role
    /// index is out of range, or the velocity output reads more than one state.
    pub fn new(
        model_name: &str,
        ss: &StateSpace,
        roles: ChannelRoles,
        stick: StickMap,
    ) -> Result<Self, String> {
        let n = ss.nstates();
        if ss.domain().is_discrete() {
            return Err(format!("model `{model_name}` must be continuous"));
        }
        if ss.ninputs() != 1 {
            return Err(format!(
                "model `{model_name}` has {} inputs; a channel takes one",
                ss.ninputs()
            ));
        }
        if n == 0 || n > MAX_CHANNEL_STATES {
            return Err(format!(
                "model `{model_name}` has {n} states; a channel takes 1..{MAX_CHANNEL_STATES}"
            ));
        }
        if ss.output_delays_s().iter().any(|d| *d != 0.0) {
            return Err(format!(
                "model `{model_name}` has output delays; give the channel's delay as an input delay"
            ));
        }
        if ss.d().iter().any(|d| *d != 0.0) {
            return Err(format!(
                "model `{model_name}` has a direct feed-through (D ≠ 0), which the kinematics cannot integrate"
            ));
        }
        let mut a = [[0.0; MAX_CHANNEL_STATES]; MAX_CHANNEL_STATES];
        let mut b = [0.0; MAX_CHANNEL_STATES];
        for i in 0..n {
            b[i] = ss.b()[(i, 0)];
            for j in 0..n {
                a[i][j] = ss.a()[(i, j)];
            }
        }
        let check_out = |k: usize, what: &str| -> Result<(), String> {
            if k >= ss.noutputs() {
                Err(format!(
                    "{what} output {k} is out of range: model `{model_name}` has {} outputs",
                    ss.noutputs()
                ))
            } else {
                Ok(())
            }
        };
        if let Some(k) = roles.attitude_state
            && k >= n
        {
            return Err(format!(
                "attitude state {k} is out of range: model `{model_name}` has {n} states"
            ));
        }
        let velocity = match roles.velocity_output {
            None => None,
            Some(k) => {
                check_out(k, "velocity")?;
                let nz: Vec<usize> = (0..n).filter(|&j| ss.c()[(k, j)] != 0.0).collect();
                let [j] = nz.as_slice() else {
                    return Err(format!(
                        "the velocity output of model `{model_name}` must read exactly one state (found {})",
                        nz.len()
                    ));
                };
                Some((*j, ss.c()[(k, *j)]))
            }
        };
        let rate_row = match roles.rate_output {
            None => None,
            Some(k) => {
                check_out(k, "rate")?;
                Some(std::array::from_fn(|j| {
                    if j < n { ss.c()[(k, j)] } else { 0.0 }
                }))
            }
        };
        let delay_s = ss.input_delays_s().first().copied().unwrap_or(0.0);
        Ok(Self {
            model_name: model_name.to_string(),
            n,
            a,
            b,
            attitude_state: roles.attitude_state,
            velocity,
            rate_row,
            delay_s,
            stick,
            max_angle_rad: None,
        })
    }

    /// The attitude the autopilot commands at full stick \[rad\] (its angle limit,
    /// ArduCopter's `ANGLE_MAX`; seed 001 Table 4.2 θ_max, φ_max), if given.
    #[must_use]
    pub fn max_angle_rad(&self) -> Option<f64> {
        self.max_angle_rad
    }

    /// Set the angle at full stick \[rad\].
    pub fn set_max_angle_rad(&mut self, a: f64) {
        self.max_angle_rad = Some(a);
    }

    /// Name of the channel's model.
    #[must_use]
    pub fn model_name(&self) -> &str {
        &self.model_name
    }

    /// Number of model states.
    #[must_use]
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// Input (transport) delay of the channel \[s\].
    #[must_use]
    pub fn delay_s(&self) -> f64 {
        self.delay_s
    }

    /// The stick mapping of the channel's RC input.
    #[must_use]
    pub fn stick(&self) -> &StickMap {
        &self.stick
    }

    /// `ẋ = A (x − e_j V_air/c_j) + B δ`: the channel derivative with the wind
    /// component `wind_axis_m_s` along the channel's velocity axis entering the
    /// damping as air-relative velocity (module documentation).
    #[must_use]
    pub fn derivative(
        &self,
        x: &[f64; MAX_CHANNEL_STATES],
        delta: f64,
        wind_axis_m_s: f64,
    ) -> [f64; MAX_CHANNEL_STATES] {
        let mut xa = *x;
        if let Some((j, c)) = self.velocity {
            xa[j] -= wind_axis_m_s / c;
        }
        let mut dx = [0.0; MAX_CHANNEL_STATES];
        for i in 0..self.n {
            let mut s = self.b[i] * delta;
            for j in 0..self.n {
                s += self.a[i][j] * xa[j];
            }
            dx[i] = s;
        }
        dx
    }

    /// The damping of the velocity state, `A[j][j]` \[1/s\] (`X_u`, `Y_v`, `Z_w` of seed 001
    /// Table 3.1), for a channel with a velocity output.
    #[must_use]
    pub fn velocity_damping_per_s(&self) -> Option<f64> {
        self.velocity.map(|(j, _)| self.a[j][j])
    }

    /// The attitude angle \[rad\] (0 for a channel without one).
    #[must_use]
    pub fn attitude(&self, x: &[f64; MAX_CHANNEL_STATES]) -> f64 {
        self.attitude_state.map_or(0.0, |k| x[k])
    }

    /// The attitude rate from a derivative \[rad/s\] (0 without an attitude state).
    #[must_use]
    pub fn attitude_rate(&self, dx: &[f64; MAX_CHANNEL_STATES]) -> f64 {
        self.attitude_state.map_or(0.0, |k| dx[k])
    }

    /// The velocity output \[m/s\] (0 for a channel without one).
    #[must_use]
    pub fn velocity(&self, x: &[f64; MAX_CHANNEL_STATES]) -> f64 {
        self.velocity.map_or(0.0, |(j, c)| c * x[j])
    }

    /// The rate output \[rad/s\] (0 for a channel without one).
    #[must_use]
    pub fn rate(&self, x: &[f64; MAX_CHANNEL_STATES]) -> f64 {
        self.rate_row
            .map_or(0.0, |row| (0..self.n).map(|j| row[j] * x[j]).sum())
    }

    /// The steady state for a constant model input `delta` (`A x = −B δ`), zero when
    /// `delta` is 0 or A is singular.
    #[must_use]
    pub fn steady_state(&self, delta: f64) -> [f64; MAX_CHANNEL_STATES] {
        let mut out = [0.0; MAX_CHANNEL_STATES];
        if delta == 0.0 {
            return out;
        }
        let a = nalgebra::DMatrix::from_fn(self.n, self.n, |i, j| self.a[i][j]);
        let rhs = nalgebra::DVector::from_fn(self.n, |i, _| -self.b[i] * delta);
        if let Some(x) = a.lu().solve(&rhs) {
            for i in 0..self.n {
                out[i] = x[i];
            }
        }
        out
    }
}
