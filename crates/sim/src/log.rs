//! The simulation log: the schema of [`rotorlab_data::log`] (columns, units, order —
//! the one definition shared with the report that reads `log.csv`), kept in a
//! [`LogTable`] or streamed row by row to any [`LogSink`] (a CSV file on disk, so
//! memory does not grow with model time).

use std::io::Write;

pub use rotorlab_data::Table as LogTable;
pub use rotorlab_data::log::{LogLayout, LogSample};

use crate::error::SimError;

/// Where a run's log rows go, in order, each with one value per column.
pub trait LogSink {
    /// Append one row.
    ///
    /// # Errors
    /// The sink's failure (a full disk, a row of the wrong length).
    fn push(&mut self, row: &[f64]) -> Result<(), SimError>;
}

/// A sink that keeps nothing: a run for its summary (or a campaign's row) only.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullSink;

impl LogSink for NullSink {
    #[inline]
    fn push(&mut self, _row: &[f64]) -> Result<(), SimError> {
        Ok(())
    }
}

impl LogSink for LogTable {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        if self.push_row(row) {
            Ok(())
        } else {
            Err(SimError::Io {
                path: "log".into(),
                message: format!(
                    "row has {} values, the log has {} columns",
                    row.len(),
                    self.columns().len()
                ),
            })
        }
    }
}

/// Two sinks fed the same rows, the first before the second (a CSV file and a
/// [`crate::ulog_export::UlogExport`]); the first error stops the row.
#[derive(Debug, Clone, Default)]
pub struct Tee<A, B>(pub A, pub B);

impl<A: LogSink, B: LogSink> LogSink for Tee<A, B> {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        self.0.push(row)?;
        self.1.push(row)
    }
}

/// An optional sink: `None` keeps nothing.
impl<S: LogSink> LogSink for Option<S> {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        match self {
            Some(s) => s.push(row),
            None => Ok(()),
        }
    }
}

/// A log streamed as CSV ([`rotorlab_data::csv::CsvWriter`]); `path` names the file
/// in errors.
#[derive(Debug)]
pub struct CsvSink<W: Write> {
    writer: rotorlab_data::csv::CsvWriter<W>,
    path: String,
}

impl<W: Write> CsvSink<W> {
    /// Write the header of `columns` to `out` (named `path` in errors).
    ///
    /// # Errors
    /// [`SimError::Io`].
    pub fn new(out: W, columns: &[String], path: &str) -> Result<Self, SimError> {
        let mut writer = rotorlab_data::csv::CsvWriter::new(out, columns);
        let path = path.to_string();
        writer.header().map_err(|e| io_err(&path, &e))?;
        Ok(Self { writer, path })
    }

    /// Rows written so far.
    #[must_use]
    pub fn rows(&self) -> u64 {
        self.writer.rows()
    }

    /// Flush and return the writer.
    ///
    /// # Errors
    /// [`SimError::Io`].
    pub fn finish(self) -> Result<W, SimError> {
        let path = self.path;
        self.writer.finish().map_err(|e| io_err(&path, &e))
    }
}

fn io_err(path: &str, e: &std::io::Error) -> SimError {
    SimError::Io {
        path: path.to_string(),
        message: e.to_string(),
    }
}

impl<W: Write> LogSink for CsvSink<W> {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        self.writer.row(row).map_err(|e| io_err(&self.path, &e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_sink_writes_what_the_table_would() {
        let cols = vec!["t".to_string(), "x".to_string()];
        let mut table = LogTable::new(cols.clone()).unwrap();
        let mut sink = CsvSink::new(Vec::new(), &cols, "log.csv").unwrap();
        for row in [[0.0, 1.5], [0.1, -2.0]] {
            table.push(&row).unwrap();
            sink.push(&row).unwrap();
        }
        assert!(sink.push(&[1.0]).is_err());
        assert!(table.push(&[1.0]).is_err());
        assert_eq!(sink.rows(), 2);
        let bytes = sink.finish().unwrap();
        assert_eq!(String::from_utf8(bytes).unwrap(), table.to_csv_string());
        assert_eq!(table.to_csv_string(), "t,x\n0,1.5\n0.1,-2\n");
    }

    /// A tee feeds both sinks the same rows; a row the first refuses never reaches the
    /// second; an absent optional sink keeps nothing and accepts everything.
    #[test]
    fn tee_feeds_both_and_stops_at_the_first_error() {
        let cols = vec!["t".to_string(), "x".to_string()];
        let mut tee = Tee(
            LogTable::new(cols.clone()).unwrap(),
            Some(LogTable::new(vec!["t".into(), "x".into(), "y".into()]).unwrap()),
        );
        assert!(
            tee.push(&[0.0, 1.0]).is_err(),
            "the second refuses two values"
        );
        assert!(
            tee.push(&[0.0, 1.0, 2.0]).is_err(),
            "the first refuses three"
        );
        assert_eq!(tee.0.n_rows(), 1);
        assert_eq!(tee.1.as_ref().map(LogTable::n_rows), Some(0));
        let mut none: Option<LogTable> = None;
        assert!(none.push(&[1.0; 7]).is_ok());
    }
}
