//! The one error type of this crate.

use thiserror::Error;

/// Errors of tables, CSV files, ULog flight logs, input files and outputs.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum DataError {
    /// A file or directory could not be read, written or renamed.
    #[error("{path}: {message}")]
    Io {
        /// The path (one line).
        path: String,
        /// What happened (one line).
        message: String,
    },
    /// A CSV file is malformed; `line` is 1-based, `column` the header name when known.
    #[error("{path}:{line}: {}{message}", column.as_ref().map(|c| format!("column `{c}`: ")).unwrap_or_default())]
    Csv {
        /// The file.
        path: String,
        /// 1-based line in the file.
        line: u64,
        /// The column's name, when the problem is in one field.
        column: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// A ULog flight log is malformed: the byte offset of the message (from the start
    /// of the file) and its type name the place.
    #[error("{file}: byte {offset}: {message_type}: {reason}")]
    Ulog {
        /// The file, or `ulog` for bytes that came from elsewhere (one line).
        file: String,
        /// Byte offset of the message's header in the file.
        offset: u64,
        /// What was being read: `file header` or `message 'D' (data)`, ...
        message_type: String,
        /// What is wrong (one line).
        reason: String,
    },
    /// A ULog topic, field or value asked of a log or given to the writer does not
    /// exist or does not fit.
    #[error("ulog: {0}")]
    UlogUsage(String),
    /// The same column name appears twice in a table.
    #[error("table has column `{column}` twice")]
    DuplicateColumn {
        /// The repeated name.
        column: String,
    },
    /// A table was given a different number of names and data columns.
    #[error("table has {names} column names but {columns} data columns")]
    ColumnCount {
        /// Number of names.
        names: usize,
        /// Number of data vectors.
        columns: usize,
    },
    /// A column or row has the wrong length.
    #[error("table: `{name}` has {len} values, expected {expected}")]
    LengthMismatch {
        /// Column name or `row N`.
        name: String,
        /// Its length.
        len: usize,
        /// The length it must have.
        expected: usize,
    },
}

impl DataError {
    /// An [`DataError::Io`] naming `path`, both kept on one line.
    #[must_use]
    pub fn io(path: &std::path::Path, message: impl std::fmt::Display) -> Self {
        Self::Io {
            path: crate::text::one_line(&path.display().to_string()),
            message: crate::text::one_line(&message.to_string()),
        }
    }
}
