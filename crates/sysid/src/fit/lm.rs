//! A small Levenberg–Marquardt least-squares solver (Marquardt, "An algorithm for
//! least-squares estimation of nonlinear parameters", SIAM J. Appl. Math. 11, 1963;
//! Nocedal & Wright, *Numerical Optimization*, 2nd ed., §10.3).
//!
//! Minimises `S(p) = Σ r_i(p)²`. Each iteration solves
//! `(JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr` with the Jacobian `J` by central differences
//! (step `h_j = 1e-6·max(|p_j|, 1e-3)`), projects `p + δ` onto the bounds, and accepts the
//! step if `S` falls (then `λ ← λ/3`), else `λ ← 2λ` and retries. It stops when the relative
//! fall of `S` is below `tol` three times in a row, or the step is below `tol` relative to
//! `p`, or after `max_iter` iterations.

use nalgebra::{DMatrix, DVector};

/// Options of [`levenberg_marquardt`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmOptions {
    /// Iteration limit.
    pub max_iter: usize,
    /// Relative tolerance on the fall of `S` and on the step.
    pub tol: f64,
    /// Initial damping λ.
    pub lambda0: f64,
}

impl Default for LmOptions {
    /// 200 iterations, `tol = 1e-10`, `λ₀ = 1e-3`.
    fn default() -> Self {
        Self {
            max_iter: 200,
            tol: 1e-10,
            lambda0: 1e-3,
        }
    }
}

/// What [`levenberg_marquardt`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct LmResult {
    /// The parameters at the minimum found.
    pub params: Vec<f64>,
    /// `S = Σ r²` there.
    pub cost: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Whether a tolerance (not the iteration limit) stopped it.
    pub converged: bool,
}

/// Minimise `Σ r(p)²` from `p0`, with `residuals(p, out)` writing `r(p)` into `out` and
/// `lower`/`upper` bounds per parameter (use ±∞ for none). Non-finite residuals count as
/// an infinite cost, so a step into them is rejected.
#[must_use]
pub fn levenberg_marquardt(
    mut residuals: impl FnMut(&[f64], &mut Vec<f64>),
    p0: &[f64],
    lower: &[f64],
    upper: &[f64],
    opts: LmOptions,
) -> LmResult {
    let n = p0.len();
    let clamp = |p: &mut [f64]| {
        for j in 0..n {
            p[j] = p[j].clamp(lower[j], upper[j]);
        }
    };
    let mut p = p0.to_vec();
    clamp(&mut p);
    let mut r = Vec::new();
    let mut cost_of = |p: &[f64], r: &mut Vec<f64>| -> f64 {
        residuals(p, r);
        let s: f64 = r.iter().map(|v| v * v).sum();
        if s.is_finite() { s } else { f64::INFINITY }
    };
    let mut cost = cost_of(&p, &mut r);
    let mut lambda = opts.lambda0;
    let (mut rp, mut rm) = (Vec::new(), Vec::new());
    let mut small = 0;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < opts.max_iter && cost.is_finite() {
        iterations += 1;
        let m = r.len();
        let mut jac = DMatrix::<f64>::zeros(m, n);
        for j in 0..n {
            let h = 1e-6 * p[j].abs().max(1e-3);
            let mut q = p.clone();
            q[j] = p[j] + h;
            cost_of(&q, &mut rp);
            q[j] = p[j] - h;
            cost_of(&q, &mut rm);
            if rp.len() != m || rm.len() != m {
                return LmResult {
                    params: p,
                    cost,
                    iterations,
                    converged,
                };
            }
            for i in 0..m {
                jac[(i, j)] = (rp[i] - rm[i]) / (2.0 * h);
            }
        }
        let rv = DVector::from_column_slice(&r);
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * rv;
        let mut accepted = false;
        for _ in 0..30 {
            let mut a = jtj.clone();
            // Marquardt's scaling by diag(JᵀJ), floored so a parameter the residuals do not
            // see still gets a damped (zero) step instead of a singular system.
            let floor = 1e-9 * (0..n).map(|j| jtj[(j, j)]).fold(0.0, f64::max) + 1e-300;
            for j in 0..n {
                a[(j, j)] += lambda * jtj[(j, j)].max(floor);
            }
            let Some(delta) = a.lu().solve(&(-&g)) else {
                lambda *= 2.0;
                continue;
            };
            let mut q: Vec<f64> = p.iter().zip(delta.iter()).map(|(a, b)| a + b).collect();
            clamp(&mut q);
            let c = cost_of(&q, &mut rp);
            if c < cost {
                let step: f64 = q
                    .iter()
                    .zip(&p)
                    .map(|(a, b)| (a - b).abs() / b.abs().max(1e-3))
                    .fold(0.0, f64::max);
                let fall = (cost - c) / cost.max(f64::MIN_POSITIVE);
                p = q;
                std::mem::swap(&mut r, &mut rp);
                cost = c;
                lambda = (lambda / 3.0).max(1e-12);
                accepted = true;
                small = if fall < opts.tol { small + 1 } else { 0 };
                if small >= 3 || step < opts.tol {
                    converged = true;
                }
                break;
            }
            lambda *= 2.0;
        }
        if !accepted {
            // No descent at any damping: a (local) minimum to working precision.
            converged = true;
        }
        if converged {
            break;
        }
    }
    LmResult {
        params: p,
        cost,
        iterations,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rosenbrock_minimum() {
        // Rosenbrock as least squares r = (10(y − x²), 1 − x): minimum (1, 1), S = 0
        // (the Rosenbrock function); from (−1.2, 1) to 1e-6.
        let res = levenberg_marquardt(
            |p, r| {
                r.clear();
                r.push(10.0 * (p[1] - p[0] * p[0]));
                r.push(1.0 - p[0]);
            },
            &[-1.2, 1.0],
            &[f64::NEG_INFINITY; 2],
            &[f64::INFINITY; 2],
            LmOptions::default(),
        );
        assert!(
            (res.params[0] - 1.0).abs() < 1e-6 && (res.params[1] - 1.0).abs() < 1e-6,
            "{res:?}"
        );
        assert!(res.cost < 1e-12 && res.converged);
    }

    #[test]
    fn exponential_fit_and_bounds() {
        // y = 2 e^{−0.5 t} sampled exactly: recovers (2, 0.5) to 1e-6. With the rate bounded
        // to ≤ 0.3 the solution sits on the bound (exactly 0.3).
        let t: Vec<f64> = (0..20).map(|k| 0.25 * f64::from(k)).collect();
        let y: Vec<f64> = t.iter().map(|v| 2.0 * (-0.5 * v).exp()).collect();
        let model = |p: &[f64], r: &mut Vec<f64>| {
            r.clear();
            r.extend(
                t.iter()
                    .zip(&y)
                    .map(|(ti, yi)| p[0] * (-p[1] * ti).exp() - yi),
            );
        };
        let inf = [f64::INFINITY; 2];
        let free = levenberg_marquardt(model, &[1.0, 1.0], &[0.0; 2], &inf, LmOptions::default());
        assert!((free.params[0] - 2.0).abs() < 1e-6 && (free.params[1] - 0.5).abs() < 1e-6);
        let bounded = levenberg_marquardt(
            model,
            &[1.0, 0.1],
            &[0.0; 2],
            &[10.0, 0.3],
            LmOptions::default(),
        );
        assert_eq!(bounded.params[1], 0.3);
    }

    #[test]
    fn a_parameter_the_residuals_ignore_stays_put() {
        // r = p₀ − 3 ignores p₁: p₀ → 3 (to 1e-9), p₁ stays at its start 5 (exactly).
        let res = levenberg_marquardt(
            |p, r| {
                r.clear();
                r.push(p[0] - 3.0);
            },
            &[0.0, 5.0],
            &[f64::NEG_INFINITY; 2],
            &[f64::INFINITY; 2],
            LmOptions::default(),
        );
        assert!((res.params[0] - 3.0).abs() < 1e-9, "{res:?}");
        assert_eq!(res.params[1], 5.0);
    }
}
