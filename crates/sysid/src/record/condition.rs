//! Trim removal and linear detrending of record columns.
//!
//! Trim removal: `x ← x − mean{x(t) : t < t₀ + T_trim}`, the mean over a leading window
//! in which the vehicle sits at its trim point (seed `001_4e85cbc9babbdfaf.txt` §3.3: the
//! response is centred on the trim point; the sweep starts from trim). Linear detrend:
//! `x ← x − (a + b t)` with `a, b` the least-squares line through the whole column.

use rotorlab_data::Table;

use super::{column, rebuild, selected};
use crate::SysidError;

/// `table` with the mean of the leading `trim_window_s` seconds subtracted from the named
/// columns (every column but time when `columns` is empty).
///
/// # Errors
/// [`SysidError::MissingColumn`]; [`SysidError::Invalid`] for a window not > 0 or holding
/// no row.
pub fn remove_trim(
    table: &Table,
    time_column: &str,
    columns: &[&str],
    trim_window_s: f64,
) -> Result<Table, SysidError> {
    crate::error::positive("trim_window_s", trim_window_s)?;
    let t = column(table, time_column)?;
    let idx = selected(table, time_column, columns)?;
    let t0 = t.first().copied().unwrap_or(0.0);
    let n = t.iter().take_while(|&&v| v < t0 + trim_window_s).count();
    if n == 0 {
        return Err(SysidError::invalid(
            "trim_window_s",
            format!("{trim_window_s} s holds no row of the record"),
        ));
    }
    let mut cols = table.to_columns();
    for j in idx {
        let mean = cols[j][..n].iter().sum::<f64>() / n as f64;
        cols[j].iter_mut().for_each(|v| *v -= mean);
    }
    rebuild(table, cols)
}

/// `table` with the least-squares line `a + b t` removed from the named columns (every
/// column but time when `columns` is empty).
///
/// # Errors
/// [`SysidError::MissingColumn`]; [`SysidError::Invalid`] for fewer than two rows or a
/// constant time column.
pub fn detrend_linear(
    table: &Table,
    time_column: &str,
    columns: &[&str],
) -> Result<Table, SysidError> {
    let t = column(table, time_column)?;
    let idx = selected(table, time_column, columns)?;
    let n = t.len() as f64;
    let tm = t.iter().sum::<f64>() / n;
    let stt: f64 = t.iter().map(|v| (v - tm).powi(2)).sum();
    if t.len() < 2 || stt.is_nan() || stt <= 0.0 {
        return Err(SysidError::invalid(
            time_column,
            "detrending needs at least two distinct times",
        ));
    }
    let mut cols = table.to_columns();
    for j in idx {
        let xm = cols[j].iter().sum::<f64>() / n;
        let stx: f64 = t
            .iter()
            .zip(&cols[j])
            .map(|(a, b)| (a - tm) * (b - xm))
            .sum();
        let slope = stx / stt;
        for (v, tk) in cols[j].iter_mut().zip(&t) {
            *v -= xm + slope * (tk - tm);
        }
    }
    rebuild(table, cols)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::table;

    #[test]
    fn trim_mean_of_the_leading_window_is_removed() {
        // Trim 3.0 for t < 0.2 s (rows 0, 1), then a step: result 0, 0, 1, 1 (exact).
        let tab = table(
            &["t_s", "theta_rad"],
            vec![vec![0.0, 0.1, 0.2, 0.3], vec![3.0, 3.0, 4.0, 4.0]],
        );
        let r = remove_trim(&tab, "t_s", &[], 0.2).unwrap();
        assert_eq!(r.column("theta_rad").unwrap(), vec![0.0, 0.0, 1.0, 1.0]);
        assert_eq!(r.column("t_s").unwrap(), vec![0.0, 0.1, 0.2, 0.3]);
        assert!(remove_trim(&tab, "t_s", &["nope"], 0.2).is_err());
    }

    #[test]
    fn a_line_is_removed() {
        // Detrending the line x = 0.5 + 2t leaves zero (least squares is exact on a line,
        // to 1e-12 in floating point).
        let t: Vec<f64> = (0..101).map(|k| k as f64 * 0.01).collect();
        let line: Vec<f64> = t.iter().map(|v| 0.5 + 2.0 * v).collect();
        let r = detrend_linear(&table(&["t_s", "x"], vec![t, line]), "t_s", &["x"]).unwrap();
        assert!(r.column("x").unwrap().iter().all(|v| v.abs() < 1e-12));
    }
}
