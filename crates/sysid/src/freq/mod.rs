//! Frequency-response estimation in the manner of CIFER's FRESPID and COMPOSITE
//! (seed `001_4e85cbc9babbdfaf.txt` §3.5: the sweep records "converted into frequency
//! domain" by CIFER; the method is Tischler & Remple, *Aircraft and Rotorcraft System
//! Identification*, 2nd ed., ch. 7, the seed's reference \[30\]).
//!
//! For each window length ([`window_spectra`]): overlapped Hann-tapered windows, averaged
//! spectra `G_xx`, `G_yy`, `G_xy`. At each frequency ([`SpectralPoint`], Bendat & Piersol,
//! *Random Data*, 4th ed., §9.2–9.3):
//!
//! ```text
//! H₁  = G_xy / G_xx
//! γ²  = |G_xy|² / (G_xx G_yy)
//! ε_r = √(1 − γ²) / (|γ| √(2 n_d))      normalised random error of |H|
//! ```
//!
//! with `n_d` the equivalent number of independent averages (`window`). The composite
//! ([`estimate_frf`]) combines the window lengths at each frequency by least squares,
//! each weighted by `1/ε_r²`; a window contributes only above `periods · 2π / T_win` (two
//! periods per window by default, Tischler & Remple ch. 7), so the low end of the band is
//! set by the longest window and is reported rather than extrapolated.

mod composite;
mod spectra;
mod window;

pub use composite::{
    FrfEstimate, FrfOptions, WindowSummary, debiased_coherence, estimate_frf, log_grid,
};
pub use spectra::{WindowSpectra, window_spectra};
pub use window::{effective_averages, hann};

use num_complex::Complex64 as Complex;

/// One record's input and output, sampled on the same uniform grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<'a> {
    /// Input samples (e.g. the injected sweep δ).
    pub input: &'a [f64],
    /// Output samples (e.g. the pitch attitude θ).
    pub output: &'a [f64],
}

/// Spectra and the quantities derived from them at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralPoint {
    /// Frequency \[rad/s\].
    pub omega_rad_s: f64,
    /// Input auto-spectrum `G_xx`.
    pub gxx: f64,
    /// Output auto-spectrum `G_yy`.
    pub gyy: f64,
    /// Cross-spectrum `G_xy`.
    pub gxy: Complex,
    /// `H₁ = G_xy/G_xx` (NaN when `G_xx = 0`).
    pub h: Complex,
    /// Coherence `γ² = |G_xy|²/(G_xx G_yy)` in \[0, 1\] (0 when a spectrum is 0).
    pub coherence: f64,
    /// Random error `ε_r = √(1 − γ²)/(|γ| √(2 n_d))` (infinite at `γ² = 0`).
    pub random_error: f64,
}

impl SpectralPoint {
    /// The derived quantities of spectra averaged over `n_effective` independent windows.
    #[must_use]
    pub fn new(omega_rad_s: f64, gxx: f64, gyy: f64, gxy: Complex, n_effective: f64) -> Self {
        let h = gxy / gxx;
        let denom = gxx * gyy;
        let coherence = if denom > 0.0 {
            (gxy.norm_sqr() / denom).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Self {
            omega_rad_s,
            gxx,
            gyy,
            gxy,
            h,
            coherence,
            random_error: random_error(coherence, n_effective),
        }
    }
}

/// `ε_r = √(1 − γ²)/(|γ| √(2 n_d))` (Bendat & Piersol, *Random Data*, 4th ed., ch. 9, random error of the gain factor;
/// CIFER uses the same expression);
/// infinite for `γ² = 0` or `n_d ≤ 0`.
#[must_use]
pub fn random_error(coherence: f64, n_effective: f64) -> f64 {
    if coherence <= 0.0 || n_effective <= 0.0 {
        return f64::INFINITY;
    }
    (1.0 - coherence).max(0.0).sqrt() / (coherence.sqrt() * (2.0 * n_effective).sqrt())
}

#[cfg(test)]
mod tests;
