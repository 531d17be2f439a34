//! The Tischler exponential frequency sweep of seed `001_4e85cbc9babbdfaf.txt` §3.3.
//!
//! ```text
//! δ_sweep(t) = A(t) sin θ(t)
//! A(t)       = A·t/T_fade  (t < T_fade),   A  (t ≥ T_fade)          linear fade-in
//! ω(t)       = ω_min + K(t) (ω_max − ω_min),   K(t) = C₂ (e^{C₁ t/T_rec} − 1)
//! θ(t)       = ∫₀ᵗ ω(τ) dτ
//!            = ω_min t + (ω_max − ω_min) C₂ [ (T_rec/C₁)(e^{C₁ t/T_rec} − 1) − t ]
//! ```
//!
//! with `C₁ = 4.0`, `C₂ = 0.0187` (seed 001 §3.3, quoting Tischler; the seed prints
//! `C₂` as "00187" and the integral's upper limit as `T_rec` — the phase at time `t`
//! integrates to `t`). The phase is the closed form above, not a cumulative sum. With
//! these constants `K(T_rec) = 0.0187 (e⁴ − 1) = 1.0023`, so the sweep ends 0.23 % of
//! `ω_max − ω_min` above `ω_max`.

use super::Signal;
use crate::SysidError;
use crate::error::positive;

/// Parameters of a [`TischlerSweep`] (seed `001_4e85cbc9babbdfaf.txt` §3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepParams {
    /// Lowest frequency ω_min \[rad/s\] (seed 001: 0.1 rad/s for the IRIS+).
    pub omega_min_rad_s: f64,
    /// Highest frequency ω_max \[rad/s\] (seed 001: 12 rad/s for the IRIS+).
    pub omega_max_rad_s: f64,
    /// Record length T_rec \[s\] (seed 001: "close to 90 seconds").
    pub t_rec_s: f64,
    /// Length of the linear fade-in T_fade \[s\] (0: none; the seed gives no value).
    pub t_fade_s: f64,
    /// Amplitude A (unit of the channel driven).
    pub amplitude: f64,
    /// Exponent constant C₁ (seed 001: 4.0).
    pub c1: f64,
    /// Scale constant C₂ (seed 001: 0.0187).
    pub c2: f64,
}

impl Default for SweepParams {
    /// The IRIS+ sweep of seed 001 §3.3: 0.1–12 rad/s over 90 s, C₁ = 4, C₂ = 0.0187,
    /// unit amplitude, a 10 s fade-in (the seed gives none).
    fn default() -> Self {
        Self {
            omega_min_rad_s: 0.1,
            omega_max_rad_s: 12.0,
            t_rec_s: 90.0,
            t_fade_s: 10.0,
            amplitude: 1.0,
            c1: 4.0,
            c2: 0.0187,
        }
    }
}

/// A validated Tischler sweep; see the module documentation for the formulas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TischlerSweep {
    p: SweepParams,
}

impl TischlerSweep {
    /// Check the parameters: `0 ≤ ω_min < ω_max`, `T_rec > 0`, `0 ≤ T_fade ≤ T_rec`,
    /// `C₁ > 0`, `C₂ > 0`, finite amplitude.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] naming the parameter.
    pub fn new(p: SweepParams) -> Result<Self, SysidError> {
        crate::error::finite("omega_min_rad_s", p.omega_min_rad_s)?;
        if p.omega_min_rad_s < 0.0 {
            return Err(SysidError::invalid("omega_min_rad_s", "must be ≥ 0"));
        }
        if !(p.omega_max_rad_s.is_finite() && p.omega_max_rad_s > p.omega_min_rad_s) {
            return Err(SysidError::invalid(
                "omega_max_rad_s",
                format!(
                    "must be finite and above omega_min_rad_s = {}, found {}",
                    p.omega_min_rad_s, p.omega_max_rad_s
                ),
            ));
        }
        positive("t_rec_s", p.t_rec_s)?;
        if !(p.t_fade_s.is_finite() && (0.0..=p.t_rec_s).contains(&p.t_fade_s)) {
            return Err(SysidError::invalid(
                "t_fade_s",
                format!("must be within [0, t_rec_s], found {}", p.t_fade_s),
            ));
        }
        positive("c1", p.c1)?;
        positive("c2", p.c2)?;
        crate::error::finite("amplitude", p.amplitude)?;
        Ok(Self { p })
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &SweepParams {
        &self.p
    }

    /// `K(t) = C₂ (e^{C₁ t/T_rec} − 1)` (seed 001 §3.3).
    #[must_use]
    pub fn k(&self, t_s: f64) -> f64 {
        self.p.c2 * (self.p.c1 * t_s / self.p.t_rec_s).exp_m1()
    }

    /// Instantaneous frequency `ω(t) = ω_min + K(t)(ω_max − ω_min)` \[rad/s\] (seed 001 §3.3).
    #[must_use]
    pub fn omega_rad_s(&self, t_s: f64) -> f64 {
        self.p.omega_min_rad_s + self.k(t_s) * (self.p.omega_max_rad_s - self.p.omega_min_rad_s)
    }

    /// Phase `θ(t) = ∫₀ᵗ ω dτ = ω_min t + (ω_max − ω_min) C₂ [(T_rec/C₁)(e^{C₁t/T_rec} − 1) − t]`
    /// \[rad\], the exact integral of [`TischlerSweep::omega_rad_s`].
    #[must_use]
    pub fn phase_rad(&self, t_s: f64) -> f64 {
        let p = &self.p;
        let integral_k = p.c2 * (p.t_rec_s / p.c1 * (p.c1 * t_s / p.t_rec_s).exp_m1() - t_s);
        p.omega_min_rad_s * t_s + (p.omega_max_rad_s - p.omega_min_rad_s) * integral_k
    }

    /// Amplitude with the linear fade-in: `A t/T_fade` before `T_fade`, `A` after (seed 001 §3.3).
    #[must_use]
    pub fn amplitude_at(&self, t_s: f64) -> f64 {
        if t_s < self.p.t_fade_s {
            self.p.amplitude * t_s / self.p.t_fade_s
        } else {
            self.p.amplitude
        }
    }

    /// The sweep value `δ(t) = A(t) sin θ(t)`; 0 outside `[0, T_rec]`.
    #[must_use]
    pub fn value(&self, t_s: f64) -> f64 {
        if !(0.0..=self.p.t_rec_s).contains(&t_s) {
            return 0.0;
        }
        self.amplitude_at(t_s) * self.phase_rad(t_s).sin()
    }

    /// The sweep sampled every `dt_s` over `[0, T_rec]`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a `dt_s` that is not finite and > 0.
    pub fn generate(&self, dt_s: f64) -> Result<Signal, SysidError> {
        Signal::sample(self.p.t_rec_s, dt_s, |t| self.value(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep() -> TischlerSweep {
        TischlerSweep::new(SweepParams::default()).unwrap()
    }

    #[test]
    fn phase_is_the_integral_of_omega() {
        // Composite Simpson's rule on 20 000 intervals of ω(t) (seed 001 §3.3) matches the
        // closed-form θ(t); Simpson's error bound here is ≈ 1e-12 rad, tolerance 1e-8 rad.
        let s = sweep();
        for &t_end in &[1.0, 30.0, 60.0, 90.0] {
            let n = 20_000;
            let h = t_end / n as f64;
            let mut sum = s.omega_rad_s(0.0) + s.omega_rad_s(t_end);
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                sum += w * s.omega_rad_s(i as f64 * h);
            }
            let numeric = sum * h / 3.0;
            assert!(
                (numeric - s.phase_rad(t_end)).abs() < 1e-8,
                "t = {t_end}: {numeric} vs {}",
                s.phase_rad(t_end)
            );
        }
    }

    #[test]
    fn frequency_law_end_points_and_fade() {
        let s = sweep();
        // ω(0) = ω_min exactly; ω(T_rec) = ω_min + 0.0187 (e⁴ − 1)(ω_max − ω_min) (seed 001 §3.3).
        assert!((s.omega_rad_s(0.0) - 0.1).abs() < 1e-15);
        let end = 0.1 + 0.0187 * (4f64.exp() - 1.0) * 11.9;
        assert!((s.omega_rad_s(90.0) - end).abs() < 1e-12);
        assert!(
            (s.omega_rad_s(90.0) - 12.0).abs() < 0.03,
            "ends within 0.03 rad/s of ω_max"
        );
        // Linear fade-in: half amplitude at T_fade/2, full after (seed 001 §3.3).
        assert!((s.amplitude_at(5.0) - 0.5).abs() < 1e-15);
        assert!((s.amplitude_at(50.0) - 1.0).abs() < 1e-15);
        let sig = s.generate(0.01).unwrap();
        assert_eq!(sig.len(), 9001);
        assert!(sig.value.iter().all(|v| v.abs() <= 1.0));
        assert!(sig.value[0].abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_named() {
        let p = SweepParams {
            omega_max_rad_s: 0.05,
            ..SweepParams::default()
        };
        let e = TischlerSweep::new(p).unwrap_err();
        assert!(e.to_string().starts_with("omega_max_rad_s:"), "{e}");
        let p = SweepParams {
            t_fade_s: 100.0,
            ..SweepParams::default()
        };
        let e = TischlerSweep::new(p).unwrap_err();
        assert!(e.to_string().starts_with("t_fade_s:"), "{e}");
    }
}
