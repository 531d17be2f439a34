//! Resampling onto a uniform grid by linear interpolation, refusing to extrapolate.
//!
//! `x(t) = x_i + (t − t_i)(x_{i+1} − x_i)/(t_{i+1} − t_i)` for `t_i ≤ t ≤ t_{i+1}`.

use rotorlab_data::Table;

use super::{RecordCheck, check_record, column, rebuild};
use crate::SysidError;

/// `table` resampled every `dt_s` from its first time to its last (the last grid point
/// is the last whole step inside the record), every column linearly interpolated.
///
/// The record is first checked by [`check_record`] with `opts`.
///
/// # Errors
/// Those of [`check_record`]; [`SysidError::Invalid`] for a `dt_s` not > 0 or above the
/// record's length, or more than 10⁸ samples.
pub fn resample(
    table: &Table,
    time_column: &str,
    dt_s: f64,
    opts: RecordCheck,
) -> Result<Table, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    check_record(table, time_column, opts)?;
    let t = column(table, time_column)?;
    let (t0, t1) = (t[0], t[t.len() - 1]);
    if dt_s > t1 - t0 {
        return Err(SysidError::invalid(
            "dt_s",
            format!("{dt_s} s is longer than the record ({} s)", t1 - t0),
        ));
    }
    let grid = crate::signal::time_grid(t1 - t0, dt_s)?;
    // Grid points past the end by rounding (1e-9 of a step) are clamped onto it.
    let times: Vec<f64> = grid.iter().map(|g| (t0 + g).min(t1)).collect();
    interpolate(table, time_column, &t, &times)
}

/// `table` linearly interpolated at `times_s` (increasing), which must lie within the
/// record: a time outside `[t_first, t_last]` is [`SysidError::Extrapolation`].
///
/// # Errors
/// Those of [`check_record`] (no gap bound); [`SysidError::Extrapolation`];
/// [`SysidError::Invalid`] when `times_s` does not increase.
pub fn resample_at(table: &Table, time_column: &str, times_s: &[f64]) -> Result<Table, SysidError> {
    check_record(table, time_column, RecordCheck::default())?;
    let t = column(table, time_column)?;
    if let Some(k) = (1..times_s.len())
        .find(|&k| times_s[k].partial_cmp(&times_s[k - 1]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(SysidError::invalid(
            "times_s",
            format!(
                "must increase, found {} after {}",
                times_s[k],
                times_s[k - 1]
            ),
        ));
    }
    interpolate(table, time_column, &t, times_s)
}

fn interpolate(
    table: &Table,
    time_column: &str,
    t: &[f64],
    times: &[f64],
) -> Result<Table, SysidError> {
    let (start_s, end_s) = (t[0], t[t.len() - 1]);
    if let Some(&bad) = times.iter().find(|&&q| !(start_s..=end_s).contains(&q)) {
        return Err(SysidError::Extrapolation {
            column: time_column.to_string(),
            t_s: bad,
            start_s,
            end_s,
        });
    }
    let src = table.to_columns();
    let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(times.len()); src.len()];
    let mut i = 0;
    for &q in times {
        while i + 2 < t.len() && t[i + 1] < q {
            i += 1;
        }
        let f = ((q - t[i]) / (t[i + 1] - t[i])).clamp(0.0, 1.0);
        for (o, c) in out.iter_mut().zip(&src) {
            o.push(c[i] + f * (c[i + 1] - c[i]));
        }
    }
    if let Some(j) = table.index_of(time_column) {
        out[j] = times.to_vec();
    }
    rebuild(table, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::table;

    #[test]
    fn linear_data_is_reproduced_on_the_grid() {
        // x = 2t + 1 sampled unevenly; linear interpolation is exact for a line (to 1e-12).
        let t = vec![0.0, 0.013, 0.021, 0.05, 0.071, 0.1];
        let x: Vec<f64> = t.iter().map(|v| 2.0 * v + 1.0).collect();
        let r = resample(
            &table(&["t_s", "x"], vec![t, x]),
            "t_s",
            0.01,
            RecordCheck::default(),
        )
        .unwrap();
        let (rt, rx) = (r.column("t_s").unwrap(), r.column("x").unwrap());
        assert_eq!(rt.len(), 11);
        for (tk, xk) in rt.iter().zip(&rx) {
            assert!((xk - (2.0 * tk + 1.0)).abs() < 1e-12, "{tk} {xk}");
        }
        assert!((rt[10] - 0.1).abs() < 1e-12);
    }

    #[test]
    fn extrapolation_and_gaps_are_refused() {
        let tab = table(
            &["t_s", "x"],
            vec![vec![0.0, 0.1, 0.2], vec![0.0, 1.0, 2.0]],
        );
        let e = resample_at(&tab, "t_s", &[0.05, 0.25]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `t_s`: t = 0.25 s is outside the record [0, 0.2] s"
        );
        let v = resample_at(&tab, "t_s", &[0.05, 0.15]).unwrap();
        assert_eq!(v.column("x").unwrap(), vec![0.5, 1.5]);
        let gap = RecordCheck {
            max_gap_s: Some(0.05),
        };
        assert!(matches!(
            resample(&tab, "t_s", 0.01, gap),
            Err(SysidError::Gap { .. })
        ));
    }
}
