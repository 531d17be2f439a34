//! `kind = "state_feedback"`: full-state feedback with reference scaling on a linear
//! attitude plant, `u = N̄ r − K x` (seed `004_d4713ef186febe84.txt` §4, eq. 12 and
//! Fig. 9), at the attitude setpoint level.
//!
//! K is the LQR gain of the plant's own model for diagonal weights (eq. 13,
//! `J = ∫ xᵀQx + uᵀRu dt`), or given; N̄ makes the closed-loop DC gain from the
//! angle references r = (φ, θ, ψ) to the angles the identity ([`rotorlab_lti::reference_gain`]).
//! The state is measured: the angles are the ZYX Euler angles of the measured attitude,
//! the rates the measured body rates; a model with further states is refused.
//!
//! ```toml
//! [controller]
//! kind = "state_feedback"
//! q_diag = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]   # LQR weights on the model's states (default: ones)
//! r_diag = [1.0, 1.0, 1.0]                  # and inputs (default: ones)
//! # k = [[...], [...], [...]]               # or the gain itself (m × n), e.g. from `rotorlab design lqr`
//! reference_scaling = true                  # N̄ (default); false: u = r − K x as eq. 12 writes it
//! ```

use std::sync::Arc;

use nalgebra::DMatrix;
use rotorlab_control::{
    ControlError, Controller, Level, MAX_ROTORS, Measurement, Reference, RotorCommand, Telemetry,
};
use rotorlab_lti::{Domain, StateSpace, lqr, reference_gain};
use serde::Deserialize;

use super::{Commands, ControllerConfig, ControllerContext, ControllerKind, deserialize_table};

/// The registry entry.
#[derive(Debug, Clone, Copy)]
pub struct StateFeedbackKind;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFeedbackFile {
    q_diag: Option<Vec<f64>>,
    r_diag: Option<Vec<f64>>,
    k: Option<Vec<Vec<f64>>>,
    #[serde(default = "yes")]
    reference_scaling: bool,
}

fn yes() -> bool {
    true
}

/// A validated configuration: gains and the state layout.
#[derive(Debug, Clone)]
pub struct StateFeedbackConfig {
    k: DMatrix<f64>,
    n_bar: DMatrix<f64>,
    roles: [usize; 6],
}

/// The controller (module documentation).
#[derive(Debug, Clone)]
pub struct StateFeedback {
    c: StateFeedbackConfig,
    last: Telemetry,
}

impl ControllerConfig for StateFeedbackConfig {
    fn kind(&self) -> &'static str {
        "state_feedback"
    }

    fn build(&self, _dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        Ok(Box::new(StateFeedback {
            c: self.clone(),
            last: Telemetry::unavailable(0.0),
        }))
    }

    fn levels(&self) -> &'static [Level] {
        &[Level::Attitude]
    }

    fn commands(&self) -> Commands {
        Commands::ModelInputs
    }
}

impl Controller for StateFeedback {
    fn update(
        &mut self,
        meas: &Measurement,
        reference: &Reference,
    ) -> Result<RotorCommand, ControlError> {
        let Reference::Attitude(sp) = reference else {
            return Err(ControlError::UnsupportedLevel {
                controller: "state_feedback",
                level: reference.level().as_str(),
            });
        };
        let (roll, pitch, yaw) =
            rotorlab_vehicle::frames::euler_zyx_from_quat(&meas.q_ned_from_frd);
        let n = self.c.k.ncols();
        let mut x = nalgebra::DVector::<f64>::zeros(n);
        let r = self.c.roles;
        let w = meas.w_frd;
        for (k, v) in [roll, pitch, yaw, w.x, w.y, w.z].into_iter().enumerate() {
            x[r[k]] = v;
        }
        // The heading reference nearest the measured heading (the model's yaw is not wrapped).
        let yaw_ref = yaw + rotorlab_vehicle::frames::wrap_pi(sp.yaw - yaw);
        let refs = nalgebra::DVector::from_vec(vec![sp.roll, sp.pitch, yaw_ref]);
        let u = &self.c.n_bar * refs - &self.c.k * x;
        let mut out = [0.0; MAX_ROTORS];
        for (o, v) in out.iter_mut().zip(u.iter()) {
            *o = *v;
        }
        self.last = Telemetry::unavailable(meas.t);
        self.last.roll_sp = sp.roll;
        self.last.pitch_sp = sp.pitch;
        self.last.yaw_sp = sp.yaw;
        Ok(RotorCommand {
            omega_rad_s: out,
            n: u.len(),
        })
    }

    fn accepts(&self, level: Level) -> bool {
        level == Level::Attitude
    }

    fn telemetry(&self) -> Telemetry {
        self.last
    }

    fn reset(&mut self) {
        self.last = Telemetry::unavailable(0.0);
    }
}

fn diag(key: &str, v: Option<Vec<f64>>, n: usize) -> Result<DMatrix<f64>, String> {
    let v = v.unwrap_or_else(|| vec![1.0; n]);
    if v.len() != n {
        return Err(format!("controller.{key}: {} entries for {n}", v.len()));
    }
    if let Some(x) = v.iter().find(|x| !(x.is_finite() && **x >= 0.0)) {
        return Err(format!(
            "controller.{key}: entries must be finite and ≥ 0, got {x}"
        ));
    }
    Ok(DMatrix::from_diagonal(&nalgebra::DVector::from_vec(v)))
}

impl ControllerKind for StateFeedbackKind {
    fn name(&self) -> &'static str {
        "state_feedback"
    }

    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let f: StateFeedbackFile =
            deserialize_table("controller", table.clone()).map_err(|e| vec![e])?;
        let Some(plant) = ctx.linear else {
            return Err(vec![
                "controller.kind: `state_feedback` needs a linear attitude plant (e.g. seed004-attitude); on a rotor vehicle use `cascade` with LQR gains".into(),
            ]);
        };
        let (a, b) = (plant.a().clone(), plant.b().clone());
        let (n, m) = (a.nrows(), b.ncols());
        if n != 6 {
            return Err(vec![format!(
                "controller.kind: `state_feedback` measures the three angles and three rates; the model has {n} states"
            )]);
        }
        let k = match f.k {
            Some(rows) => {
                if rows.len() != m || rows.iter().any(|r| r.len() != n) {
                    return Err(vec![format!("controller.k: must be {m} rows of {n} gains")]);
                }
                if rows.iter().flatten().any(|v| !v.is_finite()) {
                    return Err(vec!["controller.k: gains must be finite".into()]);
                }
                if f.q_diag.is_some() || f.r_diag.is_some() {
                    return Err(vec![
                        "controller: give `k` or the LQR weights, not both".into(),
                    ]);
                }
                DMatrix::from_fn(m, n, |i, j| rows[i][j])
            }
            None => {
                let q = diag("q_diag", f.q_diag, n).map_err(|e| vec![e])?;
                let r = diag("r_diag", f.r_diag, m).map_err(|e| vec![e])?;
                lqr(&a, &b, &q, &r, None)
                    .map_err(|e| vec![format!("controller: LQR of the plant's model: {e}")])?
                    .k
            }
        };
        let roles = plant.roles();
        let n_bar = if f.reference_scaling {
            let c = DMatrix::from_fn(3, n, |i, j| if j == roles[i] { 1.0 } else { 0.0 });
            let sys = StateSpace::new(a, b, c, DMatrix::zeros(3, m), Domain::Continuous)
                .map_err(|e| vec![format!("controller: {e}")])?;
            reference_gain(&sys, &k)
                .map_err(|e| vec![format!("controller.reference_scaling: {e}")])?
        } else {
            if m != 3 {
                return Err(vec![format!(
                    "controller.reference_scaling: without N̄ the three references go straight to the inputs, but the model has {m}"
                )]);
            }
            DMatrix::identity(3, 3)
        };
        Ok(Arc::new(StateFeedbackConfig { k, n_bar, roles }))
    }
}
