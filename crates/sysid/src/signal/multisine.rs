//! Multisine inputs with Schroeder phases (M. R. Schroeder, "Synthesis of low-peak-factor
//! signals and binary sequences with low autocorrelation", IEEE Trans. Inf. Theory 16,
//! 1970).
//!
//! ```text
//! u(t) = Σ_{j=1}^{N} a cos(2π k_j t / T + φ_j),   k_j = k_min + j − 1,
//! φ_j  = −π j (j − 1) / N                      (Schroeder, flat power spectrum)
//! ```
//!
//! Every harmonic of the period `T` from `k_min` to `k_max` gets the same amplitude `a`;
//! Schroeder's phases keep the crest factor near 1.7 (1.72 for 30 harmonics) where
//! random phases give 2.3–3.4 (mean 2.8 over the 20 draws of the test) and zero phases
//! `√(2N)`.

use super::Signal;
use crate::SysidError;
use crate::error::{finite, positive};

/// Schroeder's phases `φ_j = −π j (j − 1)/N`, `j = 1 … N` \[rad\] (Schroeder 1970).
#[must_use]
pub fn schroeder_phases(n: usize) -> Vec<f64> {
    (1..=n)
        .map(|j| -std::f64::consts::PI * (j * (j - 1)) as f64 / n as f64)
        .collect()
}

/// A sum of equal-amplitude cosines at harmonics `k_min … k_max` of `1/T`.
#[derive(Debug, Clone, PartialEq)]
pub struct Multisine {
    period_s: f64,
    k_min: usize,
    amplitude: f64,
    phases_rad: Vec<f64>,
}

impl Multisine {
    /// Harmonics `k_min … k_max` of the period `period_s` \[s\], each of amplitude
    /// `amplitude`, with the given phases (one per harmonic) \[rad\].
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for `k_min = 0` or `k_min > k_max`, a period not > 0, a
    /// non-finite amplitude or phase, or a phase count other than `k_max − k_min + 1`.
    pub fn new(
        period_s: f64,
        k_min: usize,
        k_max: usize,
        amplitude: f64,
        phases_rad: Vec<f64>,
    ) -> Result<Self, SysidError> {
        positive("period_s", period_s)?;
        finite("amplitude", amplitude)?;
        if k_min == 0 || k_min > k_max {
            return Err(SysidError::invalid(
                "k_min",
                format!("needs 1 ≤ k_min ≤ k_max, found {k_min} and {k_max}"),
            ));
        }
        if phases_rad.len() != k_max - k_min + 1 {
            return Err(SysidError::invalid(
                "phases_rad",
                format!(
                    "has {} phases for {} harmonics",
                    phases_rad.len(),
                    k_max - k_min + 1
                ),
            ));
        }
        if let Some(p) = phases_rad.iter().find(|p| !p.is_finite()) {
            return Err(SysidError::invalid(
                "phases_rad",
                format!("must be finite, found {p}"),
            ));
        }
        Ok(Self {
            period_s,
            k_min,
            amplitude,
            phases_rad,
        })
    }

    /// Harmonics `k_min … k_max` of `1/period_s` with Schroeder's phases ([`schroeder_phases`]).
    ///
    /// # Errors
    /// As [`Multisine::new`].
    pub fn schroeder(
        period_s: f64,
        k_min: usize,
        k_max: usize,
        amplitude: f64,
    ) -> Result<Self, SysidError> {
        let n = k_max.saturating_sub(k_min) + 1;
        Self::new(period_s, k_min, k_max, amplitude, schroeder_phases(n))
    }

    /// The frequencies of the components `2π k_j / T` \[rad/s\].
    #[must_use]
    pub fn omegas_rad_s(&self) -> Vec<f64> {
        (0..self.phases_rad.len())
            .map(|j| 2.0 * std::f64::consts::PI * (self.k_min + j) as f64 / self.period_s)
            .collect()
    }

    /// `u(t) = Σ a cos(2π k_j t/T + φ_j)`.
    #[must_use]
    pub fn value(&self, t_s: f64) -> f64 {
        let w0 = 2.0 * std::f64::consts::PI / self.period_s;
        self.phases_rad
            .iter()
            .enumerate()
            .map(|(j, phi)| (w0 * (self.k_min + j) as f64 * t_s + phi).cos())
            .sum::<f64>()
            * self.amplitude
    }

    /// The multisine sampled every `dt_s` over `[0, duration_s]`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a duration or step that is not finite and > 0.
    pub fn generate(&self, duration_s: f64, dt_s: f64) -> Result<Signal, SysidError> {
        Signal::sample(duration_s, dt_s, |t| self.value(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::SplitMix;

    /// Crest factor over one period (the last grid point, equal to the first, left out).
    fn crest(m: &Multisine) -> f64 {
        let mut s = m.generate(20.0, 0.002).unwrap();
        s.value.pop();
        s.crest_factor()
    }

    #[test]
    fn schroeder_phases_lower_the_crest_factor() {
        // 30 harmonics of 1/20 s. Schroeder (1970): crest ≈ 1.7 for a flat spectrum (1.72
        // here, bound < 1.8); zero phases peak at N a with rms a√(N/2): crest √(2N) = √60 (to 1 %);
        // random phases (20 draws; 2.32–3.39 here) average > 2.5 and every draw is above
        // Schroeder's.
        let sch = crest(&Multisine::schroeder(20.0, 1, 30, 1.0).unwrap());
        assert!(sch < 1.8, "Schroeder crest {sch}");
        let zero = crest(&Multisine::new(20.0, 1, 30, 1.0, vec![0.0; 30]).unwrap());
        assert!(
            (zero / 60f64.sqrt() - 1.0).abs() < 0.01,
            "zero-phase crest {zero}"
        );
        let mut rng = SplitMix(7);
        let random: Vec<f64> = (0..20)
            .map(|_| {
                let ph = (0..30)
                    .map(|_| rng.uniform() * std::f64::consts::TAU)
                    .collect();
                crest(&Multisine::new(20.0, 1, 30, 1.0, ph).unwrap())
            })
            .collect();
        let mean = random.iter().sum::<f64>() / 20.0;
        assert!(mean > 2.5, "mean random-phase crest {mean}");
        assert!(random.iter().all(|c| *c > sch), "{random:?} vs {sch}");
    }

    #[test]
    fn components_and_validation() {
        // Harmonics 2 … 4 of 1/10 s: 2π·0.2, 2π·0.3, 2π·0.4 rad/s (exact to 1e-12);
        // value at t = 0 with zero phases is N a = 3.
        let m = Multisine::new(10.0, 2, 4, 1.0, vec![0.0; 3]).unwrap();
        let w = m.omegas_rad_s();
        assert!((w[0] - 0.4 * std::f64::consts::PI).abs() < 1e-12);
        assert!((w[2] - 0.8 * std::f64::consts::PI).abs() < 1e-12);
        assert!((m.value(0.0) - 3.0).abs() < 1e-12);
        assert!(Multisine::new(10.0, 0, 4, 1.0, vec![0.0; 5]).is_err());
        let e = Multisine::new(10.0, 1, 4, 1.0, vec![0.0; 3]).unwrap_err();
        assert!(e.to_string().contains("3 phases for 4 harmonics"), "{e}");
    }
}
