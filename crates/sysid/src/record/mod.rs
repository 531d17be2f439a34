//! Conditioning of recorded input/output data held in a [`rotorlab_data::Table`] with a
//! time column: checks of the time stamps ([`check_record`]), uniform resampling by
//! linear interpolation without extrapolation ([`resample`]), trim removal
//! ([`remove_trim`]), linear detrending ([`detrend_linear`]), zero-phase low-pass
//! filtering ([`lowpass_zero_phase`]), an estimation/validation split ([`split`]) and
//! the concatenation of repeated records ([`concatenate`], seed
//! `000_0c5d9b5842edcee3.txt` §VI: identical manoeuvres flown several times and
//! combined). Seed `001_4e85cbc9babbdfaf.txt` §3.4 notes that CIFER requires evenly
//! spaced samples, which [`resample`] provides.
//!
//! Errors name the column and the time (or row) at fault.

mod check;
mod condition;
mod filter;
mod resample;
mod split;

pub use check::{RecordCheck, check_duration, check_record};
pub use condition::{detrend_linear, remove_trim};
pub use filter::{butterworth2_lowpass, lowpass_zero_phase, lowpass_zero_phase_slice};
pub use resample::{resample, resample_at};
pub use split::{Concatenated, concatenate, split};

use rotorlab_data::Table;

use crate::SysidError;

/// The values of column `name` (copied), or [`SysidError::MissingColumn`].
///
/// # Errors
/// [`SysidError::MissingColumn`].
pub fn column(table: &Table, name: &str) -> Result<Vec<f64>, SysidError> {
    table.column(name).ok_or_else(|| SysidError::MissingColumn {
        column: name.to_string(),
    })
}

/// Indices of the columns to process: the named ones, or every column but `time_column`
/// when `names` is empty.
fn selected(table: &Table, time_column: &str, names: &[&str]) -> Result<Vec<usize>, SysidError> {
    if names.is_empty() {
        return Ok((0..table.columns().len())
            .filter(|&j| table.columns()[j] != time_column)
            .collect());
    }
    names
        .iter()
        .map(|n| {
            table.index_of(n).ok_or_else(|| SysidError::MissingColumn {
                column: (*n).to_string(),
            })
        })
        .collect()
}

/// A table with the same names and units as `like` and these columns.
fn rebuild(like: &Table, columns: Vec<Vec<f64>>) -> Result<Table, SysidError> {
    let mut out = Table::with_units(like.columns().to_vec(), like.units().to_vec())?;
    let rows = columns.first().map_or(0, Vec::len);
    out.reserve_rows(rows);
    let mut row = vec![0.0; columns.len()];
    for i in 0..rows {
        for (r, c) in row.iter_mut().zip(&columns) {
            *r = c[i];
        }
        out.push_row(&row);
    }
    Ok(out)
}

#[cfg(test)]
pub(crate) fn table(names: &[&str], columns: Vec<Vec<f64>>) -> Table {
    Table::from_columns(names.iter().map(|s| (*s).to_string()).collect(), columns)
        .expect("test table")
}
