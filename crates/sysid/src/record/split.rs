//! Estimation/validation split and the concatenation of repeated records.
//!
//! Seed `000_0c5d9b5842edcee3.txt` §VI: identical manoeuvres were flown several times
//! and combined, because a single record is not always representative. [`concatenate`]
//! joins such records end to end on one time axis and reports where each starts, so a
//! frequency-response estimate can keep its windows inside one record
//! (`freq::Segment`).

use rotorlab_data::Table;

use super::{RecordCheck, check_record, column, rebuild};
use crate::SysidError;

/// The first `fraction` of the rows (estimation) and the rest (validation).
///
/// # Errors
/// [`SysidError::Invalid`] unless `0 < fraction < 1` and each part has at least two rows.
pub fn split(table: &Table, fraction: f64) -> Result<(Table, Table), SysidError> {
    if !(fraction.is_finite() && fraction > 0.0 && fraction < 1.0) {
        return Err(SysidError::invalid(
            "fraction",
            format!("must be within (0, 1), found {fraction}"),
        ));
    }
    let n = table.n_rows();
    let k = (fraction * n as f64).round() as usize;
    if k < 2 || n - k.min(n) < 2 {
        return Err(SysidError::invalid(
            "fraction",
            format!("{fraction} of {n} rows leaves a part with fewer than two rows"),
        ));
    }
    let cols = table.to_columns();
    let first = cols.iter().map(|c| c[..k].to_vec()).collect();
    let second = cols.iter().map(|c| c[k..].to_vec()).collect();
    Ok((rebuild(table, first)?, rebuild(table, second)?))
}

/// Records joined end to end ([`concatenate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Concatenated {
    /// The joined table; its time runs on, each record starting one step after the last.
    pub table: Table,
    /// First row of each record in `table`.
    pub starts: Vec<usize>,
}

impl Concatenated {
    /// Row ranges `[start, end)` of the records.
    #[must_use]
    pub fn ranges(&self) -> Vec<std::ops::Range<usize>> {
        let n = self.table.n_rows();
        self.starts
            .iter()
            .enumerate()
            .map(|(i, &s)| s..self.starts.get(i + 1).copied().unwrap_or(n))
            .collect()
    }
}

/// Join repeated records with the same columns. Each is checked ([`check_record`]); record
/// `i + 1` is shifted in time to start one step (its own first step) after record `i` ends.
///
/// # Errors
/// [`SysidError::Invalid`] for no record; [`SysidError::ColumnsDiffer`]; those of
/// [`check_record`].
pub fn concatenate(records: &[Table], time_column: &str) -> Result<Concatenated, SysidError> {
    let Some(first) = records.first() else {
        return Err(SysidError::invalid("records", "needs at least one record"));
    };
    let tj = first
        .index_of(time_column)
        .ok_or_else(|| SysidError::MissingColumn {
            column: time_column.to_string(),
        })?;
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); first.columns().len()];
    let mut starts = Vec::with_capacity(records.len());
    let mut end: Option<f64> = None;
    for (i, r) in records.iter().enumerate() {
        if r.columns() != first.columns() {
            return Err(SysidError::ColumnsDiffer {
                index: i,
                expected: first.columns().to_vec(),
                found: r.columns().to_vec(),
            });
        }
        check_record(r, time_column, RecordCheck::default())?;
        let t = column(r, time_column)?;
        let offset = end.map_or(0.0, |e| e + (t[1] - t[0]) - t[0]);
        starts.push(cols[tj].len());
        for (j, c) in r.to_columns().into_iter().enumerate() {
            if j == tj {
                cols[j].extend(c.iter().map(|v| v + offset));
            } else {
                cols[j].extend(c);
            }
        }
        end = cols[tj].last().copied();
    }
    Ok(Concatenated {
        table: rebuild(first, cols)?,
        starts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::table;

    #[test]
    fn split_keeps_order_and_counts() {
        let t: Vec<f64> = (0..10).map(f64::from).collect();
        let tab = table(&["t_s", "x"], vec![t.clone(), t]);
        let (a, b) = split(&tab, 0.7).unwrap();
        assert_eq!((a.n_rows(), b.n_rows()), (7, 3));
        assert_eq!(b.column("x").unwrap()[0], 7.0);
        assert!(split(&tab, 0.95).is_err());
        assert!(split(&tab, 1.0).is_err());
    }

    #[test]
    fn records_join_on_one_time_axis() {
        // Two 3-row records at 0.1 s: the second starts at 0.2 + 0.1 = 0.3 s (to 1e-12).
        let a = table(
            &["t_s", "x"],
            vec![vec![0.0, 0.1, 0.2], vec![1.0, 2.0, 3.0]],
        );
        let b = table(
            &["t_s", "x"],
            vec![vec![5.0, 5.1, 5.2], vec![4.0, 5.0, 6.0]],
        );
        let c = concatenate(&[a.clone(), b], "t_s").unwrap();
        let t = c.table.column("t_s").unwrap();
        assert!((t[3] - 0.3).abs() < 1e-12 && (t[5] - 0.5).abs() < 1e-12);
        assert_eq!(c.starts, vec![0, 3]);
        assert_eq!(c.ranges(), vec![0..3, 3..6]);
        assert_eq!(c.table.column("x").unwrap()[3], 4.0);
        let other = table(&["t_s", "y"], vec![vec![0.0, 0.1], vec![1.0, 2.0]]);
        let e = concatenate(&[a, other], "t_s").unwrap_err();
        assert!(e.to_string().starts_with("record 1: columns"), "{e}");
    }
}
