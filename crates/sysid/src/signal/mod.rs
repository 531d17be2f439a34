//! Test inputs for identification: the Tischler frequency sweep (seed
//! `001_4e85cbc9babbdfaf.txt` §3.3), doublet, 3-2-1-1 and step pulses, a maximal-length
//! PRBS, a Schroeder-phased multisine, and the injection of a computer-generated
//! input into the piloted command (seed 001 §3.3, `δ_total = K δ_injected + δ_piloted`).
//!
//! Every generator samples on the grid `t_k = k·dt`, `k = 0 … ⌊T/dt⌋`, and returns a
//! [`Signal`]; [`Signal::to_table`] turns it into a [`rotorlab_data::Table`] with a `t_s`
//! column for writing as CSV.

mod multisine;
mod prbs;
mod pulses;
mod sweep;

pub use multisine::{Multisine, schroeder_phases};
pub use prbs::{Prbs, lfsr_taps, prbs_period_bits};
pub use pulses::{Pulse, PulseShape};
pub use sweep::{SweepParams, TischlerSweep};

use rotorlab_data::Table;

use crate::SysidError;
use crate::error::positive;

/// A sampled input: times `t_s` \[s\] and values (in the unit of the channel it drives).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Signal {
    /// Sample times \[s\], uniformly spaced from 0.
    pub t_s: Vec<f64>,
    /// One value per time.
    pub value: Vec<f64>,
}

impl Signal {
    /// Sample `f(t)` on `t_k = k·dt_s`, `k = 0 … ⌊duration_s/dt_s⌋`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] unless `duration_s` and `dt_s` are finite and > 0.
    pub fn sample(duration_s: f64, dt_s: f64, f: impl Fn(f64) -> f64) -> Result<Self, SysidError> {
        let t_s = time_grid(duration_s, dt_s)?;
        let value = t_s.iter().map(|&t| f(t)).collect();
        Ok(Self { t_s, value })
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.value.len()
    }

    /// Whether the signal has no samples.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.value.is_empty()
    }

    /// Root mean square `sqrt(Σ u_k² / N)` (0 for an empty signal).
    #[must_use]
    pub fn rms(&self) -> f64 {
        if self.value.is_empty() {
            return 0.0;
        }
        (self.value.iter().map(|v| v * v).sum::<f64>() / self.value.len() as f64).sqrt()
    }

    /// Crest factor `max |u_k| / rms(u)` (Schroeder 1970; √2 for a sine); NaN for a zero signal.
    #[must_use]
    pub fn crest_factor(&self) -> f64 {
        let peak = self.value.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        peak / self.rms()
    }

    /// The signal as a two-column table `t_s, <name>` with units `s` and `unit`.
    ///
    /// # Errors
    /// [`SysidError::Data`] when `name` is `t_s`.
    pub fn to_table(&self, name: &str, unit: &str) -> Result<Table, SysidError> {
        let mut table = Table::with_units(
            vec!["t_s".to_string(), name.to_string()],
            vec!["s".to_string(), unit.to_string()],
        )?;
        table.reserve_rows(self.len());
        for (t, v) in self.t_s.iter().zip(&self.value) {
            table.push_row(&[*t, *v]);
        }
        Ok(table)
    }
}

/// The sample grid `t_k = k·dt_s`, `k = 0 … ⌊duration_s/dt_s⌋` (a duration that is a
/// whole number of steps, up to 1e-9 of a step, includes its end).
///
/// # Errors
/// [`SysidError::Invalid`] unless both are finite and > 0, or past 10⁸ samples.
pub fn time_grid(duration_s: f64, dt_s: f64) -> Result<Vec<f64>, SysidError> {
    positive("duration_s", duration_s)?;
    positive("dt_s", dt_s)?;
    let steps = (duration_s / dt_s + 1e-9).floor();
    if steps > 1e8 {
        return Err(SysidError::invalid(
            "dt_s",
            format!("{duration_s} s at {dt_s} s is more than 1e8 samples"),
        ));
    }
    Ok((0..=steps as usize).map(|k| k as f64 * dt_s).collect())
}

/// The total input `δ_total = K δ_injected + δ_piloted` (seed `001_4e85cbc9babbdfaf.txt`
/// §3.3): the computer-generated input scaled by the authority `K` added to the pilot's.
///
/// # Errors
/// [`SysidError::Invalid`] when the two have different lengths or `gain_k` is not finite.
pub fn inject(gain_k: f64, injected: &[f64], piloted: &[f64]) -> Result<Vec<f64>, SysidError> {
    crate::error::finite("gain_k", gain_k)?;
    if injected.len() != piloted.len() {
        return Err(SysidError::invalid(
            "injected",
            format!(
                "has {} samples but the piloted input has {}",
                injected.len(),
                piloted.len()
            ),
        ));
    }
    Ok(injected
        .iter()
        .zip(piloted)
        .map(|(i, p)| gain_k * i + p)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_includes_the_end_and_injection_adds() {
        // 1 s at 0.1 s: 11 samples, the last at 1.0 s (to 1e-12, float steps).
        let t = time_grid(1.0, 0.1).unwrap();
        assert_eq!(t.len(), 11);
        assert!((t[10] - 1.0).abs() < 1e-12);
        assert!(time_grid(1.0, 0.0).is_err());
        // δ_total = K δ_inj + δ_pil with K = 0.2 (seed 001 §3.3), exact in binary to 1e-15.
        let total = inject(0.2, &[1.0, -1.0], &[0.5, 0.5]).unwrap();
        assert!((total[0] - 0.7).abs() < 1e-15 && (total[1] - 0.3).abs() < 1e-15);
        let e = inject(0.2, &[1.0], &[0.5, 0.5]).unwrap_err();
        assert!(e.to_string().starts_with("injected: has 1 samples"), "{e}");
    }

    #[test]
    fn crest_factor_of_a_sine_is_root_two() {
        // A whole number of periods of a sine: crest √2 (definition), to 1e-4 at 1000 samples/period.
        let s = Signal::sample(1.0, 0.001, |t| (2.0 * std::f64::consts::PI * t).sin()).unwrap();
        assert!((s.crest_factor() - 2f64.sqrt()).abs() < 1e-3);
        let table = s.to_table("u", "rad").unwrap();
        assert_eq!(table.columns(), ["t_s", "u"]);
        assert_eq!(table.n_rows(), 1001);
        assert!(s.to_table("t_s", "s").is_err());
    }

    #[test]
    fn a_generated_signal_survives_csv() {
        // Table → CSV text → table keeps every bit (the writer prints shortest round-trip
        // numbers, `rotorlab_data::csv`).
        let sweep = TischlerSweep::new(SweepParams::default()).unwrap();
        let s = sweep.generate(0.01).unwrap();
        let text = s.to_table("delta", "").unwrap().to_csv_string();
        let back = rotorlab_data::csv::parse("sweep.csv", &text).unwrap();
        assert_eq!(back.column("delta").unwrap(), s.value);
        assert_eq!(back.column("t_s").unwrap(), s.t_s);
    }
}
