//! The composite over several window lengths (CIFER's COMPOSITE, seed
//! `001_4e85cbc9babbdfaf.txt` §3.5, method of Tischler & Remple ch. 7).
//!
//! At each output frequency `ω`, every window length `i` that resolves it
//! (`ω ≥ periods · 2π/T_win,i`, `ω` below Nyquist) gives `H_i`, `γ²_i`, `ε_i`. The composite
//! minimises `Σ_i |H − H_i|²/ε_i²`, with `ε_i` computed from the coherence corrected for
//! the bias of few averages ([`debiased_coherence`]) — a long window with two or three
//! averages shows a spuriously high `γ²` and would otherwise win the weighting where
//! nothing is coherent:
//!
//! ```text
//! H_c = Σ_i w_i H_i / Σ_i w_i,   w_i = 1/ε_i²
//! ```
//!
//! and its spectra are the same weighted means of `G_xx,i`, `G_yy,i`, `G_xy,i`, giving the
//! composite coherence `γ²_c = |G_xy,c|²/(G_xx,c G_yy,c)`. The windows reuse the same data,
//! so their errors are not independent: with `n̄_d` the weighted mean of the windows'
//! `n_d`, the composite random error is `ε_r(γ²_debiased, n̄_d)`, not the smaller
//! `1/√Σw_i`, and a frequency is usable when the bias-corrected
//! `γ²_debiased = debiased_coherence(γ²_c, n̄_d) ≥ coherence_min` (0.6 by default, a
//! common CIFER guideline). The raw `γ²_c` is reported too, as CIFER reports it.

use num_complex::Complex64 as Complex;
use rotorlab_data::Table;

use super::{Segment, SpectralPoint, random_error, window_spectra};
use crate::SysidError;

/// Options of [`estimate_frf`].
#[derive(Debug, Clone, PartialEq)]
pub struct FrfOptions {
    /// Window lengths \[s\] (CIFER typically uses five).
    pub windows_s: Vec<f64>,
    /// Overlap of successive windows, in \[0, 1) (CIFER: 0.8).
    pub overlap: f64,
    /// Lowest output frequency \[rad/s\].
    pub omega_min_rad_s: f64,
    /// Highest output frequency \[rad/s\].
    pub omega_max_rad_s: f64,
    /// Number of log-spaced output frequencies.
    pub n_points: usize,
    /// Coherence at and above which a frequency is usable.
    pub coherence_min: f64,
    /// Periods of a frequency a window must hold to contribute at it.
    pub periods_per_window: f64,
}

impl Default for FrfOptions {
    /// Windows of 5, 10, 20, 30 and 45 s (a 90 s record, seed 001 §3.3), 80 % overlap,
    /// 100 points from 0.3 to 20 rad/s, usable at `γ² ≥ 0.6`, two periods per window.
    fn default() -> Self {
        Self {
            windows_s: vec![5.0, 10.0, 20.0, 30.0, 45.0],
            overlap: 0.8,
            omega_min_rad_s: 0.3,
            omega_max_rad_s: 20.0,
            n_points: 100,
            coherence_min: 0.6,
            periods_per_window: 2.0,
        }
    }
}

impl FrfOptions {
    /// The default options with five window lengths log-spaced from `T_rec/2` down to
    /// `T_rec/18` (5, 8.7, 15, 26 and 45 s for a 90 s record): the longest window at most half
    /// the record (Tischler & Remple ch. 7).
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a record length not finite and > 0.
    pub fn for_record(record_s: f64) -> Result<Self, SysidError> {
        crate::error::positive("record_s", record_s)?;
        let longest = record_s / 2.0;
        let windows_s = (0..5)
            .map(|i| longest / 9f64.powf(f64::from(4 - i) / 4.0))
            .collect();
        Ok(Self {
            windows_s,
            ..Self::default()
        })
    }
}

/// What one window length contributed.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSummary {
    /// Window length \[s\] (a whole number of samples).
    pub window_s: f64,
    /// Windows averaged.
    pub n_windows: usize,
    /// Equivalent independent averages.
    pub n_effective: f64,
    /// Lowest frequency it contributes at, `periods · 2π/T_win` \[rad/s\].
    pub omega_min_rad_s: f64,
}

/// A composite frequency-response estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfEstimate {
    /// Frequencies \[rad/s\], log-spaced.
    pub omega_rad_s: Vec<f64>,
    /// Composite `H_c` (NaN where no window resolves the frequency).
    pub h: Vec<Complex>,
    /// `20 log₁₀|H_c|` \[dB\].
    pub mag_db: Vec<f64>,
    /// Phase of `H_c`, unwrapped along frequency \[deg\].
    pub phase_deg: Vec<f64>,
    /// Composite coherence `γ²_c` (0 where no window resolves the frequency).
    pub coherence: Vec<f64>,
    /// Composite coherence corrected for the bias of few averages,
    /// [`debiased_coherence`]`(γ²_c, n̄_d)`: what `usable` and `random_error` use.
    pub coherence_debiased: Vec<f64>,
    /// Composite random error `ε_r(γ²_debiased, n̄_d)` (infinite where no window resolves
    /// the frequency or nothing is coherent).
    pub random_error: Vec<f64>,
    /// Number of window lengths used at each frequency.
    pub n_windows_used: Vec<usize>,
    /// `γ²_debiased ≥ coherence_min` at each frequency.
    pub usable: Vec<bool>,
    /// The longest run of usable frequencies, `(first, last)` \[rad/s\].
    pub usable_band_rad_s: Option<(f64, f64)>,
    /// The window lengths.
    pub windows: Vec<WindowSummary>,
}

/// `n` frequencies log-spaced from `min` to `max` inclusive.
///
/// # Errors
/// [`SysidError::Invalid`] unless `0 < min < max` and `n ≥ 2`.
pub fn log_grid(min: f64, max: f64, n: usize) -> Result<Vec<f64>, SysidError> {
    crate::error::positive("omega_min_rad_s", min)?;
    if !(max.is_finite() && max > min) || n < 2 {
        return Err(SysidError::invalid(
            "omega_max_rad_s",
            format!(
                "needs omega_max > omega_min = {min} and at least two points, found {max} and {n}"
            ),
        ));
    }
    let (a, b) = (min.ln(), max.ln());
    Ok((0..n)
        .map(|k| (a + (b - a) * k as f64 / (n - 1) as f64).exp())
        .collect())
}

/// The composite frequency response of `segments` sampled every `dt_s` (module docs).
///
/// # Errors
/// [`SysidError::Invalid`] for no window, a bad option or a window longer than every
/// record (from [`window_spectra`]).
pub fn estimate_frf(
    segments: &[Segment<'_>],
    dt_s: f64,
    opts: &FrfOptions,
) -> Result<FrfEstimate, SysidError> {
    if opts.windows_s.is_empty() {
        return Err(SysidError::invalid(
            "windows_s",
            "needs at least one window length",
        ));
    }
    crate::error::positive("periods_per_window", opts.periods_per_window)?;
    if !(0.0..=1.0).contains(&opts.coherence_min) {
        return Err(SysidError::invalid(
            "coherence_min",
            format!("must be within [0, 1], found {}", opts.coherence_min),
        ));
    }
    let grid = log_grid(opts.omega_min_rad_s, opts.omega_max_rad_s, opts.n_points)?;
    let spectra = opts
        .windows_s
        .iter()
        .map(|&w| window_spectra(segments, dt_s, w, opts.overlap))
        .collect::<Result<Vec<_>, _>>()?;
    let windows: Vec<WindowSummary> = spectra
        .iter()
        .map(|s| WindowSummary {
            window_s: s.window_s,
            n_windows: s.n_windows,
            n_effective: s.n_effective,
            omega_min_rad_s: opts.periods_per_window * std::f64::consts::TAU / s.window_s,
        })
        .collect();
    let nyquist = std::f64::consts::PI / dt_s;
    let n = grid.len();
    let mut est = FrfEstimate {
        omega_rad_s: grid.clone(),
        h: Vec::with_capacity(n),
        mag_db: Vec::with_capacity(n),
        phase_deg: Vec::with_capacity(n),
        coherence: Vec::with_capacity(n),
        coherence_debiased: Vec::with_capacity(n),
        random_error: Vec::with_capacity(n),
        n_windows_used: Vec::with_capacity(n),
        usable: Vec::with_capacity(n),
        usable_band_rad_s: None,
        windows,
    };
    let mut phase_rad = Vec::with_capacity(n);
    for &w in &grid {
        let points: Vec<(SpectralPoint, f64)> = spectra
            .iter()
            .zip(&est.windows)
            .filter(|(_, summary)| w >= summary.omega_min_rad_s && w < nyquist)
            .filter_map(|(s, _)| s.at(w).map(|p| (p, s.n_effective)))
            .filter(|(p, _)| p.coherence > 0.0 && p.h.re.is_finite() && p.h.im.is_finite())
            .collect();
        let (h, coh, nd) = combine(&points);
        let debiased = debiased_coherence(coh, nd);
        est.h.push(h);
        est.mag_db.push(20.0 * h.norm().log10());
        phase_rad.push(h.arg());
        est.coherence.push(coh);
        est.coherence_debiased.push(debiased);
        est.random_error.push(random_error(debiased, nd));
        est.n_windows_used.push(points.len());
        est.usable
            .push(!points.is_empty() && debiased >= opts.coherence_min);
    }
    rotorlab_lti::freq::unwrap_phase(&mut phase_rad);
    est.phase_deg = phase_rad.iter().map(|p| p.to_degrees()).collect();
    est.usable_band_rad_s = longest_run(&est.usable).map(|(a, b)| (grid[a], grid[b]));
    Ok(est)
}

/// `(H_c, γ²_c, n̄_d)` of the points (module docs); NaN, 0, 0 for none.
fn combine(points: &[(SpectralPoint, f64)]) -> (Complex, f64, f64) {
    if points.is_empty() {
        return (Complex::new(f64::NAN, f64::NAN), 0.0, 0.0);
    }
    // Weights from the bias-corrected coherence (module docs); ε is floored at 1e-6 so
    // noise-free data (γ² = 1) gets a finite weight.
    let weights: Vec<f64> = points
        .iter()
        .map(|(p, n)| {
            let e = random_error(debiased_coherence(p.coherence, *n), *n);
            1.0 / e.max(1e-6).powi(2)
        })
        .collect();
    let total: f64 = weights.iter().sum();
    if total.is_nan() || total <= 0.0 {
        return (Complex::new(f64::NAN, f64::NAN), 0.0, 0.0);
    }
    let mut h = Complex::new(0.0, 0.0);
    let (mut gxx, mut gyy, mut gxy, mut nd) = (0.0, 0.0, Complex::new(0.0, 0.0), 0.0);
    for ((p, n_eff), wi) in points.iter().zip(&weights) {
        let f = wi / total;
        h += p.h * f;
        gxx += p.gxx * f;
        gyy += p.gyy * f;
        gxy += p.gxy * f;
        nd += n_eff * f;
    }
    let coh = if gxx * gyy > 0.0 {
        (gxy.norm_sqr() / (gxx * gyy)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (h, coh, nd)
}

/// Coherence with the bias of few averages removed, `max(0, (n_d γ² − 1)/(n_d − 1))`, which
/// inverts `E[γ̂²] ≈ γ² + (1 − γ²)²/n_d` to first order (Carter, Knapp & Nuttall, IEEE Trans.
/// Audio Electroacoust. 21, 1973): 0 for the `1/n_d` an unrelated output shows, 1 for 1;
/// 0 for `n_d ≤ 1`, where one window always shows `γ̂² = 1`.
#[must_use]
pub fn debiased_coherence(coherence: f64, n_effective: f64) -> f64 {
    if n_effective <= 1.0 {
        return 0.0;
    }
    ((n_effective * coherence - 1.0) / (n_effective - 1.0)).clamp(0.0, 1.0)
}

/// Index range `(first, last)` of the longest run of `true`.
fn longest_run(flags: &[bool]) -> Option<(usize, usize)> {
    let mut best: Option<(usize, usize)> = None;
    let mut start = None;
    for (i, &f) in flags.iter().chain(std::iter::once(&false)).enumerate() {
        match (f, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                if best.is_none_or(|(a, b)| i - s > b - a + 1) {
                    best = Some((s, i - 1));
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

impl FrfEstimate {
    /// The estimate as a table: `omega_rad_s, mag_db, phase_deg, coherence,
    /// coherence_debiased, random_error, usable` (1 or 0), one row per frequency.
    ///
    /// # Errors
    /// None in practice (fixed, distinct column names); [`SysidError::Data`] otherwise.
    pub fn to_table(&self) -> Result<Table, SysidError> {
        let names = [
            "omega_rad_s",
            "mag_db",
            "phase_deg",
            "coherence",
            "coherence_debiased",
            "random_error",
            "usable",
        ];
        let units = ["rad/s", "dB", "deg", "", "", "", ""];
        let mut t = Table::with_units(
            names.iter().map(|s| (*s).to_string()).collect(),
            units.iter().map(|s| (*s).to_string()).collect(),
        )?;
        t.reserve_rows(self.omega_rad_s.len());
        for i in 0..self.omega_rad_s.len() {
            t.push_row(&[
                self.omega_rad_s[i],
                self.mag_db[i],
                self.phase_deg[i],
                self.coherence[i],
                self.coherence_debiased[i],
                self.random_error[i],
                f64::from(u8::from(self.usable[i])),
            ]);
        }
        Ok(t)
    }
}
