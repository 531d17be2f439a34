//! Tapering windows and the number of statistically independent averages of overlapped
//! windows.
//!
//! Hann window `w_i = sin²(π i / N)`, `i = 0 … N − 1` (periodic form, Harris, "On the use
//! of windows for harmonic analysis with the DFT", Proc. IEEE 66, 1978). Overlapped
//! windows are correlated, so `n_d` windows give fewer than `n_d` independent averages;
//! Welch (IEEE Trans. Audio Electroacoust. 15, 1967) gives the equivalent number
//!
//! ```text
//! n_eff = n_d / (1 + 2 Σ_{j=1}^{n_d−1} (1 − j/n_d) ρ(j·hop)²),
//! ρ(s)  = Σ_i w_i w_{i+s} / Σ_i w_i²
//! ```
//!
//! which is what the random error of the frequency-response estimate uses.

/// The periodic Hann window of `n` samples, `sin²(π i/n)`.
#[must_use]
pub fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (std::f64::consts::PI * i as f64 / n as f64).sin().powi(2))
        .collect()
}

/// Welch's equivalent number of independent averages of `n_windows` windows `w` spaced
/// `hop` samples apart (module documentation).
#[must_use]
pub fn effective_averages(w: &[f64], hop: usize, n_windows: usize) -> f64 {
    if n_windows == 0 || hop == 0 {
        return n_windows as f64;
    }
    let energy: f64 = w.iter().map(|v| v * v).sum();
    if energy <= 0.0 {
        return n_windows as f64;
    }
    let nd = n_windows as f64;
    let mut denom = 1.0;
    for j in 1..n_windows {
        let shift = j * hop;
        if shift >= w.len() {
            break;
        }
        let rho: f64 = w[..w.len() - shift]
            .iter()
            .zip(&w[shift..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / energy;
        denom += 2.0 * (1.0 - j as f64 / nd) * rho * rho;
    }
    nd / denom
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hann_overlap_correlation_matches_harris() {
        // Harris (1978) table I: the Hann window's overlap correlation is 16.7 % at 50 %
        // overlap and 65.9 % at 75 % overlap (to 0.1 %-points for N = 1000).
        let w = hann(1000);
        let energy: f64 = w.iter().map(|v| v * v).sum();
        let rho = |s: usize| -> f64 {
            w[..1000 - s]
                .iter()
                .zip(&w[s..])
                .map(|(a, b)| a * b)
                .sum::<f64>()
                / energy
        };
        assert!((rho(500) - 0.167).abs() < 1e-3, "{}", rho(500));
        assert!((rho(250) - 0.659).abs() < 1e-3, "{}", rho(250));
        // Disjoint windows are independent: n_eff = n_d exactly.
        assert_eq!(effective_averages(&w, 1000, 7), 7.0);
        // 50 % overlap, many windows: n_eff → n_d/(1 + 2·0.167²) = 0.947 n_d (to 1 %).
        let n = effective_averages(&w, 500, 200);
        assert!(
            (n / 200.0 - 1.0 / (1.0 + 2.0 * 0.167f64.powi(2))).abs() < 0.01,
            "{n}"
        );
    }
}
