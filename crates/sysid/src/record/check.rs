//! Checks of a record before it is used: time stamps strictly increasing, no gap larger
//! than a bound, no NaN or infinite value; and whether a record is long enough for the
//! lowest frequency asked for.

use rotorlab_data::Table;

use super::column;
use crate::SysidError;

/// What [`check_record`] checks beyond finite values and increasing time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RecordCheck {
    /// Largest allowed step between successive time stamps \[s\] (`None`: no bound).
    pub max_gap_s: Option<f64>,
}

/// Check `table`'s time column `time_column` and every other column.
///
/// In order: every time is finite; times strictly increase (a repeated stamp is
/// [`SysidError::DuplicateTime`], a decrease [`SysidError::NonMonotonicTime`]); no step
/// exceeds `max_gap_s` ([`SysidError::Gap`]); every value of every column is finite
/// ([`SysidError::NonFinite`] naming the column, row and time). Fewer than two rows is an
/// error.
///
/// # Errors
/// As listed, or [`SysidError::MissingColumn`].
pub fn check_record(table: &Table, time_column: &str, opts: RecordCheck) -> Result<(), SysidError> {
    let t = column(table, time_column)?;
    if t.len() < 2 {
        return Err(SysidError::invalid(
            time_column,
            format!("a record needs at least two rows, found {}", t.len()),
        ));
    }
    if let Some(max) = opts.max_gap_s {
        crate::error::positive("max_gap_s", max)?;
    }
    for (i, &ti) in t.iter().enumerate() {
        if !ti.is_finite() {
            return Err(SysidError::NonFinite {
                column: time_column.to_string(),
                row: i,
                t_s: ti,
            });
        }
        if i == 0 {
            continue;
        }
        let prev = t[i - 1];
        if ti == prev {
            return Err(SysidError::DuplicateTime {
                column: time_column.to_string(),
                row: i,
                t_s: ti,
            });
        }
        if ti < prev {
            return Err(SysidError::NonMonotonicTime {
                column: time_column.to_string(),
                row: i,
                t_s: ti,
                previous_s: prev,
            });
        }
        if let Some(max) = opts.max_gap_s
            && ti - prev > max
        {
            return Err(SysidError::Gap {
                column: time_column.to_string(),
                t_s: prev,
                gap_s: ti - prev,
                max_gap_s: max,
            });
        }
    }
    for i in 0..table.n_rows() {
        let Some(row) = table.row(i) else { continue };
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(SysidError::NonFinite {
                column: table.columns()[j].clone(),
                row: i,
                t_s: t[i],
            });
        }
    }
    Ok(())
}

/// Check that a record of `duration_s` holds `periods` periods of the lowest frequency
/// asked for: `duration_s ≥ periods · 2π / ω_min`.
///
/// For frequency responses the longest window should hold about two periods of the
/// lowest frequency and be at most half the record (Tischler & Remple, *Aircraft and
/// Rotorcraft System Identification*, 2nd ed., ch. 7; seed `001_4e85cbc9babbdfaf.txt`
/// §3.3 cites the book as \[30\] for the 90 s records it flies): `periods = 4` for a whole
/// record.
///
/// # Errors
/// [`SysidError::TooShort`], or [`SysidError::Invalid`] for a non-positive argument.
pub fn check_duration(
    duration_s: f64,
    omega_min_rad_s: f64,
    periods: f64,
) -> Result<(), SysidError> {
    crate::error::positive("omega_min_rad_s", omega_min_rad_s)?;
    crate::error::positive("periods", periods)?;
    crate::error::finite("duration_s", duration_s)?;
    let needed_s = periods * std::f64::consts::TAU / omega_min_rad_s;
    if duration_s < needed_s {
        return Err(SysidError::TooShort {
            duration_s,
            omega_min_rad_s,
            needed_s,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::table;

    #[test]
    fn bad_time_stamps_are_located() {
        let ok = table(
            &["t_s", "u"],
            vec![vec![0.0, 0.1, 0.2], vec![1.0, 2.0, 3.0]],
        );
        assert_eq!(check_record(&ok, "t_s", RecordCheck::default()), Ok(()));
        let dup = table(
            &["t_s", "u"],
            vec![vec![0.0, 0.1, 0.1], vec![1.0, 2.0, 3.0]],
        );
        let e = check_record(&dup, "t_s", RecordCheck::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `t_s`: duplicated time stamp t = 0.1 s at row 2"
        );
        let back = table(
            &["t_s", "u"],
            vec![vec![0.0, 0.2, 0.1], vec![1.0, 2.0, 3.0]],
        );
        let e = check_record(&back, "t_s", RecordCheck::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `t_s`: time decreases at row 2 (t = 0.1 s after 0.2 s)"
        );
        let gap = table(
            &["t_s", "u"],
            vec![vec![0.0, 0.1, 0.5], vec![1.0, 2.0, 3.0]],
        );
        let opts = RecordCheck {
            max_gap_s: Some(0.15),
        };
        let e = check_record(&gap, "t_s", opts).unwrap_err();
        assert!(
            matches!(e, SysidError::Gap { t_s, .. } if t_s == 0.1),
            "{e}"
        );
        let nan = table(
            &["t_s", "u"],
            vec![vec![0.0, 0.1, 0.2], vec![1.0, f64::NAN, 3.0]],
        );
        let e = check_record(&nan, "t_s", RecordCheck::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `u`: non-finite value at t = 0.1 s (row 1)"
        );
        let e = check_record(&ok, "time", RecordCheck::default()).unwrap_err();
        assert_eq!(e.to_string(), "table has no column `time`");
    }

    #[test]
    fn duration_for_the_lowest_frequency() {
        // 0.1 rad/s, 4 periods: 4·2π/0.1 = 251.3 s; 90 s is too short, 260 s is enough.
        let e = check_duration(90.0, 0.1, 4.0).unwrap_err();
        assert!(
            matches!(e, SysidError::TooShort { needed_s, .. } if (needed_s - 251.327).abs() < 1e-3)
        );
        assert!(check_duration(260.0, 0.1, 4.0).is_ok());
    }
}
