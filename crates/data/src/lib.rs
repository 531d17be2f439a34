//! # rotorlab-data — tables, the log schema, CSV, safe input and atomic outputs
//!
//! The foundation every other rotorlab crate reads and writes through:
//!
//! * [`Table`]: a time-series table of named `f64` columns with units;
//! * [`log`]: the one schema of the simulation log (`log.csv`), used by the
//!   simulator that writes it and the report that reads it;
//! * [`csv`]: CSV reading with errors naming the 1-based file line and the
//!   column, and a streaming writer whose bytes equal Rust's shortest
//!   round-trip formatting of each number;
//! * [`input`]: reading input files safely (regular files only, size cap);
//! * [`ulog`]: PX4 ULog flight logs, read into tables and written from rows;
//! * [`shape`]: serde arrays of an exact declared shape (longer arrays are errors);
//! * [`params`]: parameter metadata tables (key, unit, range, default, source, PX4
//!   parameter) and the docs generated from them;
//! * [`output`]: atomic outputs that never replace or follow anything but a
//!   regular file or a directory, and output sets (a run's log, summary and
//!   figures) committed together under a lock.
//!
//! This crate depends on no other rotorlab crate.
#![deny(missing_docs)]

pub mod csv;
pub mod error;
pub mod input;
pub mod log;
pub mod output;
pub mod params;
pub mod shape;
pub mod table;
pub mod text;
pub mod ulog;

pub use error::DataError;
pub use table::Table;
