//! Structured fit of the longitudinal attitude-command/attitude-hold (ACAH) model of seed
//! `001_4e85cbc9babbdfaf.txt` §3.2.1 (numbers in `models/iris-plus-long.toml`, §4.2.2,
//! Table 3.1) to frequency responses, with Cramér–Rao bounds and insensitivities
//! (Tischler & Remple, *Aircraft and Rotorcraft System Identification*, 2nd ed., ch. 11–12).
//!
//! States `[u, θ, x₂, x₃]`, input `θ_cmd` delayed by `τ`:
//!
//! ```text
//! u̇  = X_u u − g θ
//! θ̇  = −K_D θ + x₂ + K_D,in θ_cmd
//! ẋ₂ = −K_P θ + x₃ + K_P,in θ_cmd
//! ẋ₃ = −K_I θ      + K_I,in θ_cmd
//! ```
//!
//! (the state `K_D` holds `K_D − M_q`; the state and input gains are separate parameters,
//! as in the identified numbers). The cost is Tischler's `J` ([`super::cost`]) summed over
//! the `θ/θ_cmd` and `u/θ_cmd` responses, minimised by [`super::lm`].
//!
//! Bounds: with `r` the `N_r` weighted residuals of `J` and `S = ∂r/∂θ` at the minimum, the
//! Fisher information is approximated by Gauss–Newton, `F = SᵀS/σ̂²`, `σ̂² = J/(N_r − d)`;
//! the Cramér–Rao bound `CR_i = √(F⁻¹)_ii`, the insensitivity (the bound with only
//! parameter `i` free) `I_i = 1/√F_ii`, reported as `CR% = 100 CR_i/|θ_i|`,
//! `I% = 100 I_i/|θ_i|`; CIFER's guidelines flag `CR% > 20` or `I% > 10` (ch. 12).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as Complex;

use super::cost::FitData;
use super::lm::{LmOptions, levenberg_marquardt};
use crate::SysidError;
use crate::pem::{jacobian, std_devs};

/// Names of the eight parameters, in the order of [`AcahLongitudinal::to_vec`].
pub const ACAH_NAMES: [&str; 8] = [
    "X_u", "K_D", "K_P", "K_I", "K_D_in", "K_P_in", "K_I_in", "tau_s",
];

/// CR% above which a parameter is suspect (Tischler & Remple ch. 12).
pub const CR_PERCENT_LIMIT: f64 = 20.0;
/// I% above which a parameter is suspect (Tischler & Remple ch. 12).
pub const I_PERCENT_LIMIT: f64 = 10.0;

/// The longitudinal ACAH model's parameters (seed 001 §3.2.1); `g` is fixed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcahLongitudinal {
    /// Speed damping `X_u` \[1/s\].
    pub x_u: f64,
    /// Gravity `g` in the unit of `u` per second (32.513 ft/s² in seed 001), fixed.
    pub g: f64,
    /// State-matrix `K_D` (with `M_q`).
    pub kd: f64,
    /// State-matrix `K_P`.
    pub kp: f64,
    /// State-matrix `K_I`.
    pub ki: f64,
    /// Input-matrix `K_D`.
    pub kd_in: f64,
    /// Input-matrix `K_P`.
    pub kp_in: f64,
    /// Input-matrix `K_I`.
    pub ki_in: f64,
    /// Input delay `τ` \[s\].
    pub tau_s: f64,
}

impl AcahLongitudinal {
    /// `[X_u, K_D, K_P, K_I, K_D,in, K_P,in, K_I,in, τ]`.
    #[must_use]
    pub fn to_vec(&self) -> Vec<f64> {
        vec![
            self.x_u, self.kd, self.kp, self.ki, self.kd_in, self.kp_in, self.ki_in, self.tau_s,
        ]
    }

    /// The model with `g` and the parameters `v` in the order of [`ACAH_NAMES`].
    #[must_use]
    pub fn from_vec(g: f64, v: &[f64]) -> Self {
        let at = |i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        Self {
            x_u: at(0),
            g,
            kd: at(1),
            kp: at(2),
            ki: at(3),
            kd_in: at(4),
            kp_in: at(5),
            ki_in: at(6),
            tau_s: at(7),
        }
    }

    /// `(A, B)` of the states `[u, θ, x₂, x₃]`.
    #[must_use]
    pub fn matrices(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(4, 4, &[
            self.x_u, -self.g, 0.0, 0.0,
            0.0, -self.kd, 1.0, 0.0,
            0.0, -self.kp, 0.0, 1.0,
            0.0, -self.ki, 0.0, 0.0,
        ]);
        let b = DMatrix::from_column_slice(4, 1, &[0.0, self.kd_in, self.kp_in, self.ki_in]);
        (a, b)
    }

    /// `(θ/θ_cmd, u/θ_cmd)` at `ω` \[rad/s\]: `(jωI − A)⁻¹ B e^{−jωτ}`; `None` at a pole.
    #[must_use]
    pub fn response(&self, omega_rad_s: f64) -> Option<(Complex, Complex)> {
        let (a, b) = self.matrices();
        let jw = Complex::new(0.0, omega_rad_s);
        let m = DMatrix::from_fn(4, 4, |r, c| {
            let d = if r == c { jw } else { Complex::new(0.0, 0.0) };
            d - Complex::new(a[(r, c)], 0.0)
        });
        let rhs = DVector::from_fn(4, |r, _| Complex::new(b[(r, 0)], 0.0));
        let x = m.lu().solve(&rhs)?;
        let delay = Complex::from_polar(1.0, -omega_rad_s * self.tau_s);
        Some((x[1] * delay, x[0] * delay))
    }
}

/// What [`fit_acah`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct AcahFit {
    /// The fitted model.
    pub model: AcahLongitudinal,
    /// `J_θ + J_u`.
    pub cost: f64,
    /// Tischler's `J` of the `θ/θ_cmd` response.
    pub cost_theta: f64,
    /// Tischler's `J` of the `u/θ_cmd` response.
    pub cost_u: f64,
    /// Cramér–Rao bounds `CR_i`, order of [`ACAH_NAMES`].
    pub cramer_rao: Vec<f64>,
    /// `CR% = 100 CR_i/|θ_i|`.
    pub cr_percent: Vec<f64>,
    /// Insensitivities `I% = 100 I_i/|θ_i|`.
    pub insensitivity_percent: Vec<f64>,
    /// Whether `CR% > 20` or `I% > 10` (CIFER's guidelines).
    pub suspect: Vec<bool>,
    /// Levenberg–Marquardt iterations.
    pub iterations: usize,
}

/// Fit the ACAH structure to the measured `θ/θ_cmd` and `u/θ_cmd` responses from `start`
/// (its `g` is kept), with `0 ≤ τ ≤ tau_max_s`.
///
/// # Errors
/// [`SysidError::Invalid`] for an empty response or a bad `tau_max_s`; [`SysidError::Fit`]
/// when no finite minimum is found or the information matrix is singular.
pub fn fit_acah(
    theta: &FitData,
    u: &FitData,
    start: &AcahLongitudinal,
    tau_max_s: f64,
    opts: LmOptions,
) -> Result<AcahFit, SysidError> {
    crate::error::positive("tau_max_s", tau_max_s)?;
    for (name, d) in [("theta", theta), ("u", u)] {
        if d.len() < 2 {
            return Err(SysidError::invalid(name, "needs at least two frequencies"));
        }
    }
    let g = start.g;
    let residuals = |v: &[f64], out: &mut Vec<f64>| {
        let (rt, ru) = costs_residuals(&AcahLongitudinal::from_vec(g, v), theta, u);
        out.clear();
        out.extend(rt);
        out.extend(ru);
    };
    let mut lower = vec![f64::NEG_INFINITY; 8];
    let mut upper = vec![f64::INFINITY; 8];
    lower[7] = 0.0;
    upper[7] = tau_max_s;
    let res = levenberg_marquardt(residuals, &start.to_vec(), &lower, &upper, opts);
    if !res.cost.is_finite() {
        return Err(SysidError::Fit {
            message: "ACAH: the cost is not finite at the start".into(),
        });
    }
    let model = AcahLongitudinal::from_vec(g, &res.params);
    let (rt, ru) = costs_residuals(&model, theta, u);
    let rows = rt.len() + ru.len();
    let sens = jacobian(residuals, &res.params, rows);
    let sigma2 = res.cost / (rows - 8) as f64;
    let names: Vec<String> = ACAH_NAMES.iter().map(|s| (*s).to_string()).collect();
    let cramer_rao = std_devs(&sens, sigma2, &names)?;
    let pct = |s: f64, v: f64| 100.0 * s / v.abs();
    let cr_percent: Vec<f64> = cramer_rao
        .iter()
        .zip(&res.params)
        .map(|(s, v)| pct(*s, *v))
        .collect();
    let insensitivity_percent: Vec<f64> = (0..8)
        .map(|j| {
            let fjj = sens.column(j).norm_squared();
            pct((sigma2 / fjj).sqrt(), res.params[j])
        })
        .collect();
    let suspect = cr_percent
        .iter()
        .zip(&insensitivity_percent)
        .map(|(c, i)| !(*c <= CR_PERCENT_LIMIT && *i <= I_PERCENT_LIMIT))
        .collect();
    Ok(AcahFit {
        model,
        cost: res.cost,
        cost_theta: rt.iter().map(|v| v * v).sum(),
        cost_u: ru.iter().map(|v| v * v).sum(),
        cramer_rao,
        cr_percent,
        insensitivity_percent,
        suspect,
        iterations: res.iterations,
    })
}

/// The weighted residuals of `J_θ` and `J_u` (NaN where the model has a pole on the axis).
fn costs_residuals(model: &AcahLongitudinal, theta: &FitData, u: &FitData) -> (Vec<f64>, Vec<f64>) {
    let nan = Complex::new(f64::NAN, f64::NAN);
    let one = |data: &FitData, pick: fn((Complex, Complex)) -> Complex| {
        let h: Vec<Complex> = data
            .omega_rad_s
            .iter()
            .map(|&w| model.response(w).map_or(nan, pick))
            .collect();
        let mut r = Vec::new();
        data.residuals_into(&h, &mut r);
        r
    };
    (one(theta, |p| p.0), one(u, |p| p.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn response_matches_the_transfer_functions() {
        // θ/θ_cmd = (K_D,in s² + K_P,in s + K_I,in)/(s³ + K_D s² + K_P s + K_I) e^{−τs} and
        // u/θ = −g/(s − X_u), evaluated directly at 2 rad/s (to 1e-12 relative).
        let m = AcahLongitudinal {
            x_u: -0.1081,
            g: 32.513,
            kd: 6.88,
            kp: 10.931,
            ki: 1.235,
            kd_in: 0.0053854,
            kp_in: 0.0069518,
            ki_in: 0.001443,
            tau_s: 0.175,
        };
        let s = Complex::new(0.0, 2.0);
        let att = (m.kd_in * s * s + m.kp_in * s + m.ki_in)
            / (s * s * s + m.kd * s * s + m.kp * s + m.ki)
            * (-s * m.tau_s).exp();
        let vel = att * (-m.g) / (s - m.x_u);
        let (t, u) = m.response(2.0).unwrap();
        assert!((t - att).norm() < 1e-12 * att.norm());
        assert!((u - vel).norm() < 1e-12 * vel.norm());
        assert_eq!(AcahLongitudinal::from_vec(m.g, &m.to_vec()), m);
    }
}
