//! Tischler's frequency-response cost function (Tischler & Remple, *Aircraft and
//! Rotorcraft System Identification*, 2nd ed., ch. 11, transfer-function modelling; the
//! book is seed `001_4e85cbc9babbdfaf.txt`'s reference \[30\], which the seed follows for
//! its CIFER fits in §3.5 without printing the cost):
//!
//! ```text
//! J = (20/n_ω) Σ_{k=1}^{n_ω} W_γ,k [ W_g (|T_c| − |T|)² + W_p (∠T_c − ∠T)² ]
//! W_g = 1.0,  W_p = 0.01745,  W_γ,k = [1.58 (1 − e^{−γ_k²})]²
//! ```
//!
//! magnitudes in dB, phases in degrees; `T` is the measured frequency response, `T_c` the
//! model's. `W_p = 0.01745` (= π/180) makes 1 dB of magnitude error cost as much as 7.57°
//! of phase error; `W_γ` is 0.9975 at `γ² = 1`, 0.757 at `γ² = 0.8` and 0 at `γ² = 0`. `J ≤ 100` is generally an acceptable fit for flight-dynamics modelling
//! (same source). The phase difference is wrapped into (−180°, 180°], so the cost does not
//! depend on how the measured phase was unwrapped.

use num_complex::Complex64 as Complex;

/// Magnitude weight `W_g` (Tischler & Remple ch. 11).
pub const W_G: f64 = 1.0;
/// Phase weight `W_p` \[1/deg² relative to dB²\] (Tischler & Remple ch. 11).
pub const W_P: f64 = 0.01745;
/// `J` at or below which a fit is acceptable (Tischler & Remple ch. 11).
pub const J_GOOD: f64 = 100.0;

/// Coherence weight `W_γ = [1.58 (1 − e^{−γ²})]²`.
#[must_use]
pub fn coherence_weight(coherence: f64) -> f64 {
    (1.58 * (1.0 - (-coherence).exp())).powi(2)
}

/// `∠a − ∠b` wrapped into (−180°, 180°] \[deg\].
#[must_use]
pub fn phase_error_deg(model: Complex, measured: Complex) -> f64 {
    (model / measured).arg().to_degrees()
}

/// The measured data a cost is computed on: frequencies, responses and coherences.
#[derive(Debug, Clone, PartialEq)]
pub struct FitData {
    /// Frequencies \[rad/s\].
    pub omega_rad_s: Vec<f64>,
    /// Measured `T(jω)`.
    pub h: Vec<Complex>,
    /// Coherence `γ²` at each frequency.
    pub coherence: Vec<f64>,
}

impl FitData {
    /// Number of frequencies `n_ω`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.omega_rad_s.len()
    }

    /// Whether there is no frequency.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.omega_rad_s.is_empty()
    }

    /// Write the `2 n_ω` weighted residuals whose sum of squares is `J`:
    /// `√(20 W_γ W_g/n_ω)·ΔdB` and `√(20 W_γ W_p/n_ω)·Δ°`, for the model values `model`.
    pub fn residuals_into(&self, model: &[Complex], out: &mut Vec<f64>) {
        out.clear();
        let n = self.len().max(1) as f64;
        for k in 0..self.len() {
            let wg = coherence_weight(self.coherence[k]) * 20.0 / n;
            let db = 20.0 * (model[k].norm() / self.h[k].norm()).log10();
            let deg = phase_error_deg(model[k], self.h[k]);
            out.push((wg * W_G).sqrt() * db);
            out.push((wg * W_P).sqrt() * deg);
        }
    }

    /// Tischler's `J` of the model values `model` (one per frequency).
    #[must_use]
    pub fn cost(&self, model: &[Complex]) -> f64 {
        let mut r = Vec::with_capacity(2 * self.len());
        self.residuals_into(model, &mut r);
        r.iter().map(|v| v * v).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_and_a_known_cost() {
        // W_γ(1) = (1.58 (1 − 1/e))² = 0.99750 and W_γ(0.8) = 0.75700 (to 1e-5); W_γ(0) = 0.
        assert!((coherence_weight(1.0) - 0.99750).abs() < 1e-5);
        assert!((coherence_weight(0.8) - 0.75700).abs() < 1e-5);
        assert_eq!(coherence_weight(0.0), 0.0);
        // 20 points, γ² = 1, every model 1 dB high and 10° late:
        // J = 20/20 · 20 · W_γ(1) · (1 + 0.01745 · 100) = 20 · 0.99750 · 2.745 = 54.76 (to 0.01).
        let data = FitData {
            omega_rad_s: (1..=20).map(f64::from).collect(),
            h: vec![Complex::new(1.0, 0.0); 20],
            coherence: vec![1.0; 20],
        };
        let model = vec![Complex::from_polar(10f64.powf(0.05), (-10f64).to_radians()); 20];
        assert!(
            (data.cost(&model) - 54.76).abs() < 0.01,
            "{}",
            data.cost(&model)
        );
        // Phase differences wrap: 350° late is 10° early.
        let e = phase_error_deg(
            Complex::from_polar(1.0, 10f64.to_radians()),
            Complex::from_polar(1.0, 360f64.to_radians()),
        );
        assert!((e - 10.0).abs() < 1e-9);
    }
}
