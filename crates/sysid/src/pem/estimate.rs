//! Prediction-error estimation (Ljung, *System Identification*, 2nd ed., ch. 7;
//! seed `004_d4713ef186febe84.txt` §3, eq. 8–9):
//!
//! ```text
//! θ̂ = arg min V(θ),   V(θ) = Σ_k ‖y(k) − ŷ(k|k−1; θ)‖²
//! ```
//!
//! minimised by Levenberg–Marquardt ([`crate::fit::lm`], central-difference Jacobian). The
//! covariance is the Gauss–Newton one (Ljung ch. 9, the asymptotic covariance in its Gauss–Newton form):
//! `Cov θ̂ = σ̂² (JᵀJ)⁻¹`, `σ̂² = V(θ̂)/(N p − d)` with `J = ∂ε/∂θ` at `θ̂`, `N` samples, `p`
//! outputs and `d` free parameters.

use nalgebra::DMatrix;
use rotorlab_lti::{Discretization, Domain, StateSpace, c2d};

use crate::SysidError;
use crate::fit::{LmOptions, levenberg_marquardt};
use crate::validate::nrmse_fit_percent;

use super::predictor::{check_data, prediction_errors};
use super::structure::{InnovationModel, PemStructure};

/// Options of [`pem`] and [`pem_continuous`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PemOptions {
    /// Levenberg–Marquardt settings (default: 200 iterations, `tol = 1e-10`).
    pub lm: LmOptions,
}

/// What [`pem`] and [`pem_continuous`] return.
#[derive(Debug, Clone, PartialEq)]
pub struct PemResult {
    /// The identified discrete innovation-form model.
    pub model: InnovationModel,
    /// For [`pem_continuous`], the identified continuous `(A, B)` (its ZOH discretisation
    /// is `model.a`, `model.b`); `None` for [`pem`].
    pub continuous_ab: Option<(DMatrix<f64>, DMatrix<f64>)>,
    /// Sample time \[s\].
    pub dt_s: f64,
    /// Names of the free entries (`A[1,0]`, …), in the order of `params`.
    pub names: Vec<String>,
    /// Estimated parameters `θ̂`.
    pub params: Vec<f64>,
    /// Standard deviations `√diag(σ̂² (JᵀJ)⁻¹)`, same order.
    pub std_dev: Vec<f64>,
    /// `V(θ̂) = Σ‖ε‖²`.
    pub cost: f64,
    /// `σ̂² = V(θ̂)/(N p − d)`.
    pub noise_variance: f64,
    /// NRMSE fit \[%\] of the one-step prediction per output,
    /// `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)`; with `K = 0` the simulation fit.
    pub fit_percent: Vec<f64>,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
    /// Whether a tolerance (not the iteration limit) stopped the minimisation.
    pub converged: bool,
}

impl PemResult {
    /// The identified `(A, B, C, D)` as a discrete [`StateSpace`] with sample time `dt_s`.
    ///
    /// # Errors
    /// [`SysidError::Lti`] if the model is not finite.
    pub fn state_space(&self) -> Result<StateSpace, SysidError> {
        Ok(StateSpace::new(
            self.model.a.clone(),
            self.model.b.clone(),
            self.model.c.clone(),
            self.model.d.clone(),
            Domain::discrete(self.dt_s)?,
        )?)
    }
}

/// Prediction-error estimate of the free entries of a discrete innovation-form structure
/// from inputs `u[j][k]` and outputs `y[i][k]` sampled every `dt_s` (output error when
/// `K` is fixed at zero).
///
/// # Errors
/// [`SysidError::Invalid`] for a bad structure or data (naming the entry or channel);
/// [`SysidError::Fit`] when no finite minimum is found or a free entry does not affect the
/// prediction errors (singular `JᵀJ`, naming it).
pub fn pem(
    structure: &PemStructure,
    dt_s: f64,
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    opts: &PemOptions,
) -> Result<PemResult, SysidError> {
    estimate(structure, dt_s, u, y, opts, false)
}

/// As [`pem`], for a structure whose `A` and `B` are continuous (`ẋ = A x + B u`): each
/// evaluation discretises them by zero-order hold at `dt_s` ([`rotorlab_lti::c2d`]), so
/// continuous entries (seed 004 eq. 10) are estimated directly. `K` and `x₀` are discrete.
///
/// # Errors
/// As [`pem`].
pub fn pem_continuous(
    structure: &PemStructure,
    dt_s: f64,
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    opts: &PemOptions,
) -> Result<PemResult, SysidError> {
    estimate(structure, dt_s, u, y, opts, true)
}

/// The discrete model of `θ`: the structure's model, discretised when `continuous`.
fn discrete_model(
    structure: &PemStructure,
    theta: &[f64],
    dt_s: f64,
    continuous: bool,
) -> Result<InnovationModel, SysidError> {
    let mut model = structure.model(theta);
    if continuous {
        let sys = StateSpace::new(
            model.a.clone(),
            model.b.clone(),
            model.c.clone(),
            model.d.clone(),
            Domain::Continuous,
        )?;
        let (ad, bd, _, _) = c2d(&sys, dt_s, Discretization::Zoh)?.into_matrices();
        model.a = ad;
        model.b = bd;
    }
    Ok(model)
}

fn estimate(
    structure: &PemStructure,
    dt_s: f64,
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    opts: &PemOptions,
    continuous: bool,
) -> Result<PemResult, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    structure.check()?;
    let (_, m, p) = structure.nominal.dims();
    let len = check_data(u, y, m, p)?;
    let d = structure.free.len();
    if len * p <= d {
        return Err(SysidError::invalid(
            "y",
            format!("{len} samples of {p} outputs cannot fix {d} parameters"),
        ));
    }
    let residuals = |theta: &[f64], out: &mut Vec<f64>| match discrete_model(
        structure, theta, dt_s, continuous,
    ) {
        Ok(model) => prediction_errors(&model, u, y, out),
        Err(_) => {
            out.clear();
            out.resize(len * p, f64::NAN);
        }
    };
    let theta0 = structure.initial();
    let inf = vec![f64::INFINITY; d];
    let ninf = vec![f64::NEG_INFINITY; d];
    let res = levenberg_marquardt(residuals, &theta0, &ninf, &inf, opts.lm);
    if !res.cost.is_finite() {
        return Err(SysidError::Fit {
            message: "prediction errors are not finite at the start (unstable predictor A − KC?)"
                .into(),
        });
    }
    let names: Vec<String> = structure.free.iter().map(|e| e.name()).collect();
    let jac = jacobian(residuals, &res.params, len * p);
    let noise_variance = res.cost / (len * p - d) as f64;
    let std_dev = std_devs(&jac, noise_variance, &names)?;
    let model = discrete_model(structure, &res.params, dt_s, continuous)?;
    let mut eps = Vec::new();
    prediction_errors(&model, u, y, &mut eps);
    let fit_percent = (0..p)
        .map(|i| {
            let yhat: Vec<f64> = (0..len).map(|k| y[i][k] - eps[k * p + i]).collect();
            nrmse_fit_percent(&y[i], &yhat)
        })
        .collect();
    let continuous_ab = continuous.then(|| {
        let c = structure.model(&res.params);
        (c.a, c.b)
    });
    Ok(PemResult {
        model,
        continuous_ab,
        dt_s,
        names,
        params: res.params,
        std_dev,
        cost: res.cost,
        noise_variance,
        fit_percent,
        iterations: res.iterations,
        converged: res.converged,
    })
}

/// Central-difference Jacobian `∂r/∂θ` (rows: residuals), step `1e-6·max(|θ_j|, 1e-3)` as
/// in [`crate::fit::lm`].
pub(crate) fn jacobian(
    mut residuals: impl FnMut(&[f64], &mut Vec<f64>),
    theta: &[f64],
    rows: usize,
) -> DMatrix<f64> {
    let d = theta.len();
    let mut jac = DMatrix::<f64>::zeros(rows, d);
    let (mut rp, mut rm) = (Vec::new(), Vec::new());
    for j in 0..d {
        let h = 1e-6 * theta[j].abs().max(1e-3);
        let mut q = theta.to_vec();
        q[j] = theta[j] + h;
        residuals(&q, &mut rp);
        q[j] = theta[j] - h;
        residuals(&q, &mut rm);
        for i in 0..rows.min(rp.len()).min(rm.len()) {
            jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
        }
    }
    jac
}

/// `√diag(σ² (JᵀJ)⁻¹)`; an error naming the first parameter whose column of `J` is zero
/// when `JᵀJ` is singular.
pub(crate) fn std_devs(
    jac: &DMatrix<f64>,
    sigma2: f64,
    names: &[String],
) -> Result<Vec<f64>, SysidError> {
    let jtj = jac.transpose() * jac;
    let singular = || {
        let j = (0..jac.ncols())
            .find(|&j| jac.column(j).iter().all(|v| *v == 0.0))
            .unwrap_or(0);
        SysidError::Fit {
            message: format!(
                "JᵀJ is singular: {} (or a combination with it) does not affect the residuals",
                names.get(j).map_or("a parameter", String::as_str)
            ),
        }
    };
    let inv = jtj.try_inverse().ok_or_else(singular)?;
    let sd: Vec<f64> = (0..inv.nrows())
        .map(|j| (sigma2 * inv[(j, j)]).sqrt())
        .collect();
    if sd.iter().any(|v| !v.is_finite()) {
        return Err(singular());
    }
    Ok(sd)
}
