//! Averaged auto- and cross-spectra of one window length (CIFER's FRESPID step, seed
//! `001_4e85cbc9babbdfaf.txt` §3.5).
//!
//! Each record is cut into windows of `N = T_win/Δt` samples spaced `hop = N(1 − overlap)`
//! apart; each window has its mean removed, is tapered by the Hann window `w` and
//! transformed (`X_k = Σ_i w_i x_i e^{−2πjik/N}`). With `U = Δt/Σw²` the one-sided spectra
//! at `ω_k = 2πk/(NΔt)` are (Bendat & Piersol, *Random Data*, 4th ed., ch. 11)
//!
//! ```text
//! G_xx = 2U/n_d Σ |X_k|²,  G_yy = 2U/n_d Σ |Y_k|²,  G_xy = 2U/n_d Σ X_k* Y_k
//! ```
//!
//! summed over the `n_d` windows of every record; a window never spans two records.

use num_complex::Complex64 as Complex;
use realfft::RealFftPlanner;

use super::window::{effective_averages, hann};
use super::{Segment, SpectralPoint};
use crate::SysidError;

/// The averaged spectra of one window length.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSpectra {
    /// Window length \[s\].
    pub window_s: f64,
    /// Samples per window `N`.
    pub n_samples: usize,
    /// Number of windows averaged `n_d`, over all records.
    pub n_windows: usize,
    /// Welch's equivalent number of independent averages (see `window`).
    pub n_effective: f64,
    /// Bin frequencies `ω_k = 2πk/(NΔt)`, `k = 0 … N/2` \[rad/s\].
    pub omega_rad_s: Vec<f64>,
    /// Input auto-spectrum `G_xx` \[unit_x²·s\].
    pub gxx: Vec<f64>,
    /// Output auto-spectrum `G_yy` \[unit_y²·s\].
    pub gyy: Vec<f64>,
    /// Cross-spectrum `G_xy` \[unit_x·unit_y·s\].
    pub gxy: Vec<Complex>,
}

/// Spectra of `segments` (each an input/output pair sampled every `dt_s`) for windows of
/// `window_s` seconds overlapping by `overlap` (0 ≤ overlap < 1).
///
/// # Errors
/// [`SysidError::Invalid`] for a bad step, window or overlap, for input and output of
/// different lengths, or when no record holds one window.
pub fn window_spectra(
    segments: &[Segment<'_>],
    dt_s: f64,
    window_s: f64,
    overlap: f64,
) -> Result<WindowSpectra, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    crate::error::positive("window_s", window_s)?;
    if !(0.0..1.0).contains(&overlap) {
        return Err(SysidError::invalid(
            "overlap",
            format!("must be within [0, 1), found {overlap}"),
        ));
    }
    let n = (window_s / dt_s).round() as usize;
    if n < 8 {
        return Err(SysidError::invalid(
            "window_s",
            format!("{window_s} s is fewer than 8 samples at {dt_s} s"),
        ));
    }
    let hop = ((n as f64 * (1.0 - overlap)).round() as usize).max(1);
    for (i, s) in segments.iter().enumerate() {
        if s.input.len() != s.output.len() {
            return Err(SysidError::invalid(
                format!("segment {i}"),
                format!(
                    "input has {} samples, output {}",
                    s.input.len(),
                    s.output.len()
                ),
            ));
        }
    }
    let w = hann(n);
    let u_scale = dt_s / w.iter().map(|v| v * v).sum::<f64>();
    let bins = n / 2 + 1;
    let mut gxx = vec![0.0; bins];
    let mut gyy = vec![0.0; bins];
    let mut gxy = vec![Complex::new(0.0, 0.0); bins];
    let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let (mut xin, mut yin) = (fft.make_input_vec(), fft.make_input_vec());
    let (mut xf, mut yf) = (fft.make_output_vec(), fft.make_output_vec());
    let mut scratch = fft.make_scratch_vec();
    let mut n_windows = 0usize;
    let mut n_effective = 0.0;
    for s in segments {
        let mut count = 0usize;
        let mut start = 0usize;
        while start + n <= s.input.len() {
            taper(&s.input[start..start + n], &w, &mut xin);
            taper(&s.output[start..start + n], &w, &mut yin);
            fft.process_with_scratch(&mut xin, &mut xf, &mut scratch)
                .map_err(|e| SysidError::invalid("fft", e.to_string()))?;
            fft.process_with_scratch(&mut yin, &mut yf, &mut scratch)
                .map_err(|e| SysidError::invalid("fft", e.to_string()))?;
            for k in 0..bins {
                gxx[k] += xf[k].norm_sqr();
                gyy[k] += yf[k].norm_sqr();
                gxy[k] += xf[k].conj() * yf[k];
            }
            count += 1;
            start += hop;
        }
        n_windows += count;
        n_effective += effective_averages(&w, hop, count);
    }
    if n_windows == 0 {
        return Err(SysidError::invalid(
            "window_s",
            format!("{window_s} s is longer than every record"),
        ));
    }
    let scale = 2.0 * u_scale / n_windows as f64;
    gxx.iter_mut().for_each(|v| *v *= scale);
    gyy.iter_mut().for_each(|v| *v *= scale);
    gxy.iter_mut().for_each(|v| *v *= scale);
    let dw = std::f64::consts::TAU / (n as f64 * dt_s);
    Ok(WindowSpectra {
        window_s: n as f64 * dt_s,
        n_samples: n,
        n_windows,
        n_effective,
        omega_rad_s: (0..bins).map(|k| k as f64 * dw).collect(),
        gxx,
        gyy,
        gxy,
    })
}

/// `out = w · (x − mean x)`.
fn taper(x: &[f64], w: &[f64], out: &mut [f64]) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    for ((o, v), wi) in out.iter_mut().zip(x).zip(w) {
        *o = (v - mean) * wi;
    }
}

impl WindowSpectra {
    /// The spectra linearly interpolated between the two bins around `omega_rad_s`, with
    /// `H₁`, coherence and random error (see [`SpectralPoint`]); `None` outside the bins.
    #[must_use]
    pub fn at(&self, omega_rad_s: f64) -> Option<SpectralPoint> {
        let dw = self.omega_rad_s.get(1)?;
        let pos = omega_rad_s / dw;
        let last = self.omega_rad_s.len() - 1;
        if !(pos >= 0.0 && pos <= last as f64) {
            return None;
        }
        let k = (pos.floor() as usize).min(last.saturating_sub(1));
        let f = pos - k as f64;
        let gxx = self.gxx[k] + f * (self.gxx[k + 1] - self.gxx[k]);
        let gyy = self.gyy[k] + f * (self.gyy[k + 1] - self.gyy[k]);
        let gxy = self.gxy[k] + (self.gxy[k + 1] - self.gxy[k]) * f;
        Some(SpectralPoint::new(
            omega_rad_s,
            gxx,
            gyy,
            gxy,
            self.n_effective,
        ))
    }
}
