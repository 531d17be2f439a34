//! PX4 ULog flight logs (`.ulg`): reading and writing.
//!
//! The format is PX4's "ULog File Format" specification: a 16-byte header (magic
//! `ULog` 01 12 35, version 1, start time in µs), a definitions section (flag bits
//! 'B', formats 'F', info 'I', multi-info 'M', parameters 'P', default parameters
//! 'Q') and a data section (subscriptions 'A' and 'R', data 'D', logged strings 'L'
//! and 'C', sync 'S', dropouts 'O', and info and parameters again), all little endian.
//!
//! * [`Ulog`] parses a log from bytes or a file and gives its topics as
//!   [`crate::Table`]s (`t_s` from `timestamp`, arrays flattened), its info,
//!   parameters, logged strings and dropouts. A malformed message is an error naming
//!   its byte offset and type; a message cut off at the end of the file (a log whose
//!   recording stopped abruptly) is a warning and the rest is kept.
//! * [`UlogWriter`] writes a log from topic definitions and rows.
//!
//! What maps to what is described in `docs/ulog.md`.

mod bytes;
mod format;
mod layout;
mod model;
mod parse;
mod reader;
mod value;
mod writer;

#[cfg(test)]
mod tests_corrupt;
#[cfg(test)]
mod tests_real;
#[cfg(test)]
mod tests_round_trip;

pub use format::BaseType;
pub use layout::MAX_MESSAGE_BYTES;
pub use model::{
    DefaultParameter, Dropout, FlagBits, LogLevel, LogMessage, ParameterChange, Topic, TopicField,
};
pub use reader::{MAX_ULOG_BYTES, TIME_COLUMN, Ulog};
pub use value::UlogValue;
pub use writer::{TopicDef, TopicId, UlogWriter};

/// The first 7 bytes of every ULog file: `ULog` then 01 12 35.
pub const MAGIC: [u8; 7] = [0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35];

/// The file format version the writer puts in the header.
pub const VERSION: u8 = 1;

/// The 8 bytes of a sync message 'S'.
pub const SYNC_MAGIC: [u8; 8] = [0x2f, 0x73, 0x13, 0x20, 0x25, 0x0c, 0xbb, 0x12];
