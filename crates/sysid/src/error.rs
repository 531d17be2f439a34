//! The one error type of this crate. Every message is one line and names the
//! column, time, row or field it is about.

use thiserror::Error;

/// Every way an identification step can fail.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SysidError {
    /// An argument is out of its range or inconsistent with another.
    #[error("{field}: {message}")]
    Invalid {
        /// The argument or option (e.g. `omega_max_rad_s`).
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// A column the step needs is not in the table.
    #[error("table has no column `{column}`")]
    MissingColumn {
        /// The column asked for.
        column: String,
    },
    /// A NaN or infinite value in a record.
    #[error("column `{column}`: non-finite value at t = {t_s} s (row {row})")]
    NonFinite {
        /// The column holding it.
        column: String,
        /// Row index, from 0.
        row: usize,
        /// Time of the row \[s\] (NaN when the time itself is not finite).
        t_s: f64,
    },
    /// Time goes backwards.
    #[error("column `{column}`: time decreases at row {row} (t = {t_s} s after {previous_s} s)")]
    NonMonotonicTime {
        /// The time column.
        column: String,
        /// Row index, from 0.
        row: usize,
        /// Time of that row \[s\].
        t_s: f64,
        /// Time of the row before \[s\].
        previous_s: f64,
    },
    /// Two rows with the same time stamp.
    #[error("column `{column}`: duplicated time stamp t = {t_s} s at row {row}")]
    DuplicateTime {
        /// The time column.
        column: String,
        /// Row index of the second occurrence, from 0.
        row: usize,
        /// The repeated time \[s\].
        t_s: f64,
    },
    /// Two successive samples further apart than allowed.
    #[error("column `{column}`: gap of {gap_s} s after t = {t_s} s exceeds {max_gap_s} s")]
    Gap {
        /// The time column.
        column: String,
        /// Time of the sample before the gap \[s\].
        t_s: f64,
        /// Length of the gap \[s\].
        gap_s: f64,
        /// The largest gap allowed \[s\].
        max_gap_s: f64,
    },
    /// A resampling time outside the record (no extrapolation).
    #[error("column `{column}`: t = {t_s} s is outside the record [{start_s}, {end_s}] s")]
    Extrapolation {
        /// The time column.
        column: String,
        /// The time asked for \[s\].
        t_s: f64,
        /// First time of the record \[s\].
        start_s: f64,
        /// Last time of the record \[s\].
        end_s: f64,
    },
    /// A record too short for the lowest frequency asked for.
    #[error(
        "record of {duration_s} s is too short for {omega_min_rad_s} rad/s: needs at least {needed_s} s"
    )]
    TooShort {
        /// Length of the record \[s\].
        duration_s: f64,
        /// The lowest frequency asked for \[rad/s\].
        omega_min_rad_s: f64,
        /// The length it needs \[s\].
        needed_s: f64,
    },
    /// Records that must have the same columns do not.
    #[error("record {index}: columns {found:?} differ from the first record's {expected:?}")]
    ColumnsDiffer {
        /// Index of the record, from 0.
        index: usize,
        /// The first record's columns.
        expected: Vec<String>,
        /// This record's columns.
        found: Vec<String>,
    },
    /// A fit found no usable data or did not produce a finite model.
    #[error("fit: {message}")]
    Fit {
        /// What went wrong.
        message: String,
    },
    /// An error of the linear-systems crate (model construction, simulation).
    #[error(transparent)]
    Lti(#[from] rotorlab_lti::LtiError),
    /// An error of the data crate (table construction).
    #[error(transparent)]
    Data(#[from] rotorlab_data::DataError),
}

impl SysidError {
    /// A [`SysidError::Invalid`] for `field`.
    #[must_use]
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// `Ok(())` if `value` is finite and > 0, else an error naming `field`.
///
/// # Errors
/// [`SysidError::Invalid`].
pub(crate) fn positive(field: &str, value: f64) -> Result<(), SysidError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SysidError::invalid(
            field,
            format!("must be finite and > 0, found {value}"),
        ))
    }
}

/// `Ok(())` if `value` is finite, else an error naming `field`.
///
/// # Errors
/// [`SysidError::Invalid`].
pub(crate) fn finite(field: &str, value: f64) -> Result<(), SysidError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SysidError::invalid(
            field,
            format!("must be finite, found {value}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_column_and_time() {
        let e = SysidError::Gap {
            column: "t_s".into(),
            t_s: 1.5,
            gap_s: 0.2,
            max_gap_s: 0.05,
        };
        assert_eq!(
            e.to_string(),
            "column `t_s`: gap of 0.2 s after t = 1.5 s exceeds 0.05 s"
        );
        assert!(positive("dt_s", 0.0).is_err());
        assert!(positive("dt_s", 0.01).is_ok());
        assert!(finite("x", f64::NAN).is_err());
    }
}
