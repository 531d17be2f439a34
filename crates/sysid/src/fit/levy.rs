//! Linear least-squares starting values for a rational fit: Levy's method (E. C. Levy,
//! "Complex-curve fitting", IRE Trans. Autom. Control 4, 1959) refined by
//! Sanathanan–Koerner iterations (IEEE Trans. Autom. Control 8, 1963).
//!
//! With the delay removed, `H'(jω) = H(jω) e^{jωτ}`, the coefficients of
//! `N(s) = Σ b_i s^{m−i}` and monic `D(s) = s^n + Σ a_i s^{n−i}` minimise
//! `Σ_k w_k |N(jω_k) − H'_k D(jω_k)|² / |D_prev(jω_k)|²`, a linear problem in `(b, a)`
//! (real and imaginary parts stacked). Frequencies are scaled by `ω_s` (the geometric
//! mean of the band) for conditioning, and the coefficients scaled back.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as Complex;

use super::FitData;

/// `(num, den)` highest power first (`den[0] = 1`) of degrees `m`, `n` fitted to `data`
/// with the delay `tau_s` removed; `None` when the least-squares problem is singular.
#[must_use]
pub fn levy_sk(
    data: &FitData,
    m: usize,
    n: usize,
    tau_s: f64,
    iterations: usize,
) -> Option<(Vec<f64>, Vec<f64>)> {
    let k = data.len();
    let ws = (data.omega_rad_s.iter().map(|w| w.ln()).sum::<f64>() / k.max(1) as f64).exp();
    let s: Vec<Complex> = data
        .omega_rad_s
        .iter()
        .map(|w| Complex::new(0.0, w / ws))
        .collect();
    let h: Vec<Complex> = data
        .omega_rad_s
        .iter()
        .zip(&data.h)
        .map(|(w, hk)| hk * Complex::from_polar(1.0, w * tau_s))
        .collect();
    let weight: Vec<f64> = data
        .coherence
        .iter()
        .map(|c| super::cost::coherence_weight(*c).sqrt())
        .collect();
    let cols = m + 1 + n;
    let mut d_prev = vec![1.0; k];
    let mut solution: Option<DVector<f64>> = None;
    for _ in 0..=iterations {
        let mut a = DMatrix::<f64>::zeros(2 * k, cols);
        let mut rhs = DVector::<f64>::zeros(2 * k);
        for i in 0..k {
            let w = weight[i] / d_prev[i] / h[i].norm().max(1e-300);
            let mut row = Vec::with_capacity(cols);
            for p in 0..=m {
                row.push(s[i].powu((m - p) as u32) * w);
            }
            for p in 1..=n {
                row.push(-h[i] * s[i].powu((n - p) as u32) * w);
            }
            let target = h[i] * s[i].powu(n as u32) * w;
            for (j, c) in row.iter().enumerate() {
                a[(2 * i, j)] = c.re;
                a[(2 * i + 1, j)] = c.im;
            }
            rhs[2 * i] = target.re;
            rhs[2 * i + 1] = target.im;
        }
        let x = a.svd(true, true).solve(&rhs, 1e-12).ok()?;
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        for i in 0..k {
            let mut d = s[i].powu(n as u32);
            for p in 1..=n {
                d += s[i].powu((n - p) as u32) * x[m + p];
            }
            d_prev[i] = d.norm().max(1e-300);
        }
        solution = Some(x);
    }
    let x = solution?;
    // Undo the scaling s̃ = s/ω_s: a coefficient of s̃^q becomes one of s^q times ω_s^{−q};
    // the monic denominator is then rescaled by ω_s^n.
    let num: Vec<f64> = (0..=m)
        .map(|p| x[p] * ws.powi(-((m - p) as i32)) * ws.powi(n as i32))
        .collect();
    let mut den = vec![1.0];
    den.extend((1..=n).map(|p| x[m + p] * ws.powi(-((n - p) as i32)) * ws.powi(n as i32)));
    Some((num, den))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_data_gives_exact_coefficients() {
        // H = (2s + 36)/(s² + 6s + 36) e^{−0.04 s} on 30 points 0.5–20 rad/s, noise-free:
        // Levy with the true delay recovers the coefficients to 1e-6 relative.
        let w: Vec<f64> = (0..30)
            .map(|k| 0.5 * 40f64.powf(f64::from(k) / 29.0))
            .collect();
        let h = w
            .iter()
            .map(|&wk| {
                let s = Complex::new(0.0, wk);
                (s * 2.0 + 36.0) / (s * s + s * 6.0 + 36.0) * Complex::from_polar(1.0, -0.04 * wk)
            })
            .collect();
        let data = FitData {
            omega_rad_s: w,
            h,
            coherence: vec![1.0; 30],
        };
        let (num, den) = levy_sk(&data, 1, 2, 0.04, 3).unwrap();
        for (a, b) in num
            .iter()
            .zip([2.0, 36.0])
            .chain(den.iter().zip([1.0, 6.0, 36.0]))
        {
            assert!((a / b - 1.0).abs() < 1e-6, "{num:?} {den:?}");
        }
    }
}
