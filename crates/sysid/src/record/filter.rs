//! Zero-phase low-pass filtering: a second-order Butterworth section run forward and
//! backward (as MATLAB/scipy `filtfilt`).
//!
//! The section is the bilinear transform of `ω_c²/(s² + √2 ω_c s + ω_c²)` prewarped at the
//! cut-off: with `K = tan(π f_c/f_s)` and `n = 1/(1 + √2 K + K²)`,
//! `b = [K², 2K², K²] n`, `a = [1, 2(K² − 1) n, (1 − √2 K + K²) n]`
//! (Oppenheim & Schafer, *Discrete-Time Signal Processing*, 3rd ed., ch. 7, bilinear transformation). Forward and
//! backward passes square the magnitude and cancel the phase: the gain at `f_c` is
//! exactly 1/2 (−6.02 dB). Each end is padded by odd reflection over `3 f_s/f_c` samples
//! and the state starts at the steady state of the first padded sample, so a constant
//! passes unchanged.

use rotorlab_data::Table;

use super::{column, rebuild, selected};
use crate::SysidError;

/// Coefficients `(b, a)` of the prewarped second-order Butterworth low-pass section for
/// cut-off `cutoff_hz` at sample step `dt_s` (`a[0] = 1`).
///
/// # Errors
/// [`SysidError::Invalid`] unless `0 < f_c < f_s/2`.
pub fn butterworth2_lowpass(dt_s: f64, cutoff_hz: f64) -> Result<([f64; 3], [f64; 3]), SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    crate::error::positive("cutoff_hz", cutoff_hz)?;
    let nyquist_hz = 0.5 / dt_s;
    if cutoff_hz >= nyquist_hz {
        return Err(SysidError::invalid(
            "cutoff_hz",
            format!("{cutoff_hz} Hz must be below the Nyquist frequency {nyquist_hz} Hz"),
        ));
    }
    let k = (std::f64::consts::PI * cutoff_hz * dt_s).tan();
    let r2 = std::f64::consts::SQRT_2;
    let n = 1.0 / (1.0 + r2 * k + k * k);
    let b0 = k * k * n;
    Ok((
        [b0, 2.0 * b0, b0],
        [1.0, 2.0 * (k * k - 1.0) * n, (1.0 - r2 * k + k * k) * n],
    ))
}

/// One pass of the biquad (transposed direct form II) starting at the steady state of `x[0]`.
fn pass(b: &[f64; 3], a: &[f64; 3], x: &mut [f64]) {
    let Some(&x0) = x.first() else { return };
    let (mut z1, mut z2) = ((1.0 - b[0]) * x0, (b[2] - a[2]) * x0);
    for v in x.iter_mut() {
        let xi = *v;
        let y = b[0] * xi + z1;
        z1 = b[1] * xi - a[1] * y + z2;
        z2 = b[2] * xi - a[2] * y;
        *v = y;
    }
}

/// `x` sampled every `dt_s`, low-pass filtered forward and backward at `cutoff_hz`.
///
/// # Errors
/// As [`butterworth2_lowpass`]; [`SysidError::Invalid`] for fewer than two samples.
pub fn lowpass_zero_phase_slice(
    x: &[f64],
    dt_s: f64,
    cutoff_hz: f64,
) -> Result<Vec<f64>, SysidError> {
    let (b, a) = butterworth2_lowpass(dt_s, cutoff_hz)?;
    let n = x.len();
    if n < 2 {
        return Err(SysidError::invalid(
            "x",
            "filtering needs at least two samples",
        ));
    }
    let pad = ((3.0 / (cutoff_hz * dt_s)).ceil() as usize).clamp(1, n - 1);
    let mut y = Vec::with_capacity(n + 2 * pad);
    y.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
    y.extend_from_slice(x);
    y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    pass(&b, &a, &mut y);
    y.reverse();
    pass(&b, &a, &mut y);
    y.reverse();
    Ok(y[pad..pad + n].to_vec())
}

/// `table` with the named columns (every column but time when empty) filtered by
/// [`lowpass_zero_phase_slice`]; the time column must be uniform to 1e-6 of its step.
///
/// # Errors
/// [`SysidError::MissingColumn`]; [`SysidError::Invalid`] for a non-uniform time column
/// (naming the time) or a bad cut-off.
pub fn lowpass_zero_phase(
    table: &Table,
    time_column: &str,
    columns: &[&str],
    cutoff_hz: f64,
) -> Result<Table, SysidError> {
    let t = column(table, time_column)?;
    let idx = selected(table, time_column, columns)?;
    if t.len() < 2 {
        return Err(SysidError::invalid(
            time_column,
            "filtering needs at least two rows",
        ));
    }
    let dt = t[1] - t[0];
    if let Some(k) = (1..t.len()).find(|&k| ((t[k] - t[k - 1]) - dt).abs() > 1e-6 * dt.abs()) {
        return Err(SysidError::invalid(
            time_column,
            format!(
                "filtering needs a uniform grid; the step changes at t = {} s (resample first)",
                t[k - 1]
            ),
        ));
    }
    let mut cols = table.to_columns();
    for j in idx {
        cols[j] = lowpass_zero_phase_slice(&cols[j], dt, cutoff_hz)?;
    }
    rebuild(table, cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::table;

    #[test]
    fn gain_at_cutoff_is_one_half_with_no_phase() {
        // Sine at f_c = 2 Hz, 200 Hz sampling: forward–backward Butterworth gain |H(f_c)|² =
        // 1/2 exactly (prewarped bilinear design, Oppenheim & Schafer ch. 7) and zero phase, so
        // away from the ends y = x/2 pointwise (tolerance 0.01 of the amplitude).
        let dt = 0.005;
        let x: Vec<f64> = (0..2000)
            .map(|k| (std::f64::consts::TAU * 2.0 * k as f64 * dt).sin())
            .collect();
        let y = lowpass_zero_phase_slice(&x, dt, 2.0).unwrap();
        for k in 400..1600 {
            assert!(
                (y[k] - 0.5 * x[k]).abs() < 0.01,
                "k = {k}: {} vs {}",
                y[k],
                0.5 * x[k]
            );
        }
        // A sine a decade above the cut-off is attenuated by about 40 dB each pass: < 0.001.
        let hi: Vec<f64> = (0..2000)
            .map(|k| (std::f64::consts::TAU * 20.0 * k as f64 * dt).sin())
            .collect();
        let yh = lowpass_zero_phase_slice(&hi, dt, 2.0).unwrap();
        assert!(yh[400..1600].iter().all(|v| v.abs() < 1e-3));
        // A constant passes unchanged (steady-state start, DC gain 1), to 1e-12.
        let c = lowpass_zero_phase_slice(&[3.0; 50], dt, 2.0).unwrap();
        assert!(c.iter().all(|v| (v - 3.0).abs() < 1e-12));
    }

    #[test]
    fn table_needs_a_uniform_grid() {
        let tab = table(
            &["t_s", "x"],
            vec![vec![0.0, 0.01, 0.03], vec![1.0, 1.0, 1.0]],
        );
        let e = lowpass_zero_phase(&tab, "t_s", &[], 5.0).unwrap_err();
        assert!(e.to_string().contains("t = 0.01 s"), "{e}");
        assert!(butterworth2_lowpass(0.01, 50.0).is_err());
    }
}
