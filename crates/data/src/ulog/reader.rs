//! The reader's API: a parsed log, its topics as [`Table`]s, its info, parameters,
//! logged strings and dropouts.

use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

use super::layout::Layout;
use super::model::{
    DefaultParameter, Dropout, FlagBits, LogMessage, ParameterChange, Topic, TopicField,
};
use super::value::UlogValue;
use crate::{DataError, Table};

/// Largest ULog file [`Ulog::read`] reads: 1 GiB (a long PX4 flight at the
/// default logging profile is tens of MiB).
pub const MAX_ULOG_BYTES: u64 = 1 << 30;

/// Name of the time column of a topic table \[s\].
pub const TIME_COLUMN: &str = "t_s";

/// The stored data of one topic: the records as logged (without trailing padding).
#[derive(Debug, Clone)]
pub(crate) struct TopicData {
    pub name: String,
    pub multi_id: u8,
    pub layout: Arc<Layout>,
    /// `layout.min_size` bytes per message, back to back.
    pub records: Vec<u8>,
    pub timestamps: Vec<u64>,
}

impl TopicData {
    fn record(&self, i: usize) -> &[u8] {
        let w = self.layout.min_size;
        self.records.get(i * w..(i + 1) * w).unwrap_or(&[])
    }
}

/// A parsed ULog file.
///
/// ```
/// # fn main() -> Result<(), rotorlab_data::DataError> {
/// use rotorlab_data::ulog::{TopicDef, Ulog, UlogWriter};
/// let mut w = UlogWriter::new(1_000_000);
/// let gyro = w.add_topic(TopicDef::parse("gyro:uint64_t timestamp;float[3] xyz;")?, 0)?;
/// w.push(gyro, 1_000_000, &[0.5, 0.0, -0.25])?;
/// let log = Ulog::from_bytes(&w.to_bytes()?)?;
/// let t = log.table("gyro", 0)?;
/// assert_eq!(t.columns(), ["t_s", "xyz[0]", "xyz[1]", "xyz[2]"]);
/// assert_eq!(t.row(0), Some(&[1.0, 0.5, 0.0, -0.25][..]));
/// # Ok(()) }
/// ```
#[derive(Debug, Clone)]
pub struct Ulog {
    pub(crate) version: u8,
    pub(crate) start_timestamp_us: u64,
    pub(crate) last_timestamp_us: u64,
    pub(crate) flags: Option<FlagBits>,
    pub(crate) info: BTreeMap<String, UlogValue>,
    pub(crate) multi_info: BTreeMap<String, Vec<UlogValue>>,
    pub(crate) parameters: BTreeMap<String, UlogValue>,
    pub(crate) changed_parameters: Vec<ParameterChange>,
    pub(crate) default_parameters: Vec<DefaultParameter>,
    pub(crate) topics: Vec<TopicData>,
    pub(crate) messages: Vec<LogMessage>,
    pub(crate) dropouts: Vec<Dropout>,
    pub(crate) sync_count: usize,
    pub(crate) warnings: Vec<String>,
}

impl Ulog {
    pub(crate) fn empty(version: u8, start_timestamp_us: u64) -> Self {
        Self {
            version,
            start_timestamp_us,
            last_timestamp_us: start_timestamp_us,
            flags: None,
            info: BTreeMap::new(),
            multi_info: BTreeMap::new(),
            parameters: BTreeMap::new(),
            changed_parameters: Vec::new(),
            default_parameters: Vec::new(),
            topics: Vec::new(),
            messages: Vec::new(),
            dropouts: Vec::new(),
            sync_count: 0,
            warnings: Vec::new(),
        }
    }

    /// Parse a log held in memory; errors name it `ulog`.
    ///
    /// # Errors
    /// [`DataError::Ulog`] with the byte offset and type of the first malformed
    /// message. A message cut off at the end is not an error: the messages before
    /// it are kept and [`Ulog::warnings`] says where the log ends.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, DataError> {
        Self::from_bytes_named("ulog", bytes)
    }

    /// [`Ulog::from_bytes`] with the name errors give (a file name).
    ///
    /// # Errors
    /// As [`Ulog::from_bytes`].
    pub fn from_bytes_named(name: &str, bytes: &[u8]) -> Result<Self, DataError> {
        super::parse::parse(name, bytes)
    }

    /// Read and parse a `.ulg` file of at most [`MAX_ULOG_BYTES`] (through
    /// [`crate::input::read_bytes_limited`]: regular files only).
    ///
    /// # Errors
    /// [`DataError::Io`] (missing, not a regular file, too large), or as
    /// [`Ulog::from_bytes`] with the path named.
    pub fn read(path: &Path) -> Result<Self, DataError> {
        let bytes = crate::input::read_bytes_limited(path, MAX_ULOG_BYTES)?;
        Self::from_bytes_named(&path.display().to_string(), &bytes)
    }

    /// File format version of the header (1 for every PX4 log so far).
    #[must_use]
    pub fn version(&self) -> u8 {
        self.version
    }

    /// Time the logging started, from the file header \[µs\] (autopilot clock).
    #[must_use]
    pub fn start_timestamp_us(&self) -> u64 {
        self.start_timestamp_us
    }

    /// Largest `timestamp` of any data message, or the start if there is none \[µs\].
    #[must_use]
    pub fn last_timestamp_us(&self) -> u64 {
        self.last_timestamp_us
    }

    /// `(last − start) / 10⁶` \[s\], as `pyulog`'s `ulog_info` reports it. A topic
    /// logged once with a stale timestamp can make it longer than the flight; the
    /// span of a periodic topic ([`Ulog::timestamps_us`]) is then the better measure.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.last_timestamp_us
            .saturating_sub(self.start_timestamp_us) as f64
            * 1e-6
    }

    /// The flag bits message, if the log has one.
    #[must_use]
    pub fn flag_bits(&self) -> Option<FlagBits> {
        self.flags
    }

    /// Info messages 'I' by key (`sys_name`, `ver_hw`, ...).
    #[must_use]
    pub fn info(&self) -> &BTreeMap<String, UlogValue> {
        &self.info
    }

    /// The text of info message `key` (`ver_hw` → `"PX4_SITL"`).
    #[must_use]
    pub fn info_text(&self, key: &str) -> Option<&str> {
        self.info.get(key).and_then(UlogValue::as_str)
    }

    /// Multi-info messages 'M' by key, continued parts joined.
    #[must_use]
    pub fn multi_info(&self) -> &BTreeMap<String, Vec<UlogValue>> {
        &self.multi_info
    }

    /// Parameters at the start of the log (the definitions section), by name.
    #[must_use]
    pub fn parameters(&self) -> &BTreeMap<String, UlogValue> {
        &self.parameters
    }

    /// The value of parameter `name` at the start of the log, as a number.
    #[must_use]
    pub fn parameter(&self, name: &str) -> Option<f64> {
        self.parameters.get(name).and_then(UlogValue::as_f64)
    }

    /// Parameters changed during the log, in file order.
    #[must_use]
    pub fn changed_parameters(&self) -> &[ParameterChange] {
        &self.changed_parameters
    }

    /// Default parameters ('Q'), in file order.
    #[must_use]
    pub fn default_parameters(&self) -> &[DefaultParameter] {
        &self.default_parameters
    }

    /// The topics in the order they were subscribed.
    #[must_use]
    pub fn topics(&self) -> Vec<Topic> {
        self.topics.iter().map(describe).collect()
    }

    /// Topic `name` with multi-instance id `multi_id`.
    #[must_use]
    pub fn topic(&self, name: &str, multi_id: u8) -> Option<Topic> {
        self.find(name, multi_id).map(describe)
    }

    fn find(&self, name: &str, multi_id: u8) -> Option<&TopicData> {
        self.topics
            .iter()
            .find(|t| t.name == name && t.multi_id == multi_id)
    }

    fn get(&self, name: &str, multi_id: u8) -> Result<&TopicData, DataError> {
        self.find(name, multi_id).ok_or_else(|| {
            DataError::UlogUsage(format!(
                "the log has no topic `{}` with multi_id {multi_id}",
                crate::text::one_line(name)
            ))
        })
    }

    /// The `timestamp` of each message of a topic \[µs\], in file order.
    #[must_use]
    pub fn timestamps_us(&self, name: &str, multi_id: u8) -> Option<&[u64]> {
        self.find(name, multi_id).map(|t| t.timestamps.as_slice())
    }

    /// Logged strings ('L' and 'C') in file order.
    #[must_use]
    pub fn messages(&self) -> &[LogMessage] {
        &self.messages
    }

    /// Dropouts in file order.
    #[must_use]
    pub fn dropouts(&self) -> &[Dropout] {
        &self.dropouts
    }

    /// Number of sync messages.
    #[must_use]
    pub fn sync_count(&self) -> usize {
        self.sync_count
    }

    /// What was skipped or cut off, one line each, with its byte offset (empty for a
    /// complete, well-formed log).
    #[must_use]
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// A topic as a table: `t_s` = `timestamp` / 10⁶ \[s\] (the autopilot clock, not
    /// shifted), then every numeric field but `timestamp` as `f64`, arrays
    /// flattened (`xyz[0]`, `xyz[1]`, ...), nested fields `esc[0].esc_rpm`.
    /// Text (`char[n]`) and padding fields are left out; `bool` is 0 or 1.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`] when the topic is not in the log;
    /// [`DataError::DuplicateColumn`] when its format repeats a field name.
    pub fn table(&self, name: &str, multi_id: u8) -> Result<Table, DataError> {
        let t = self.get(name, multi_id)?;
        let leaves: Vec<_> = t
            .layout
            .leaves
            .iter()
            .filter(|l| l.text_len.is_none() && l.name != "timestamp")
            .collect();
        let mut columns = vec![TIME_COLUMN.to_string()];
        columns.extend(leaves.iter().map(|l| l.name.clone()));
        let mut units = vec![String::new(); columns.len()];
        units[0] = "s".into();
        let mut table = Table::with_units(columns, units)?;
        table.reserve_rows(t.timestamps.len());
        let mut row = Vec::with_capacity(leaves.len() + 1);
        for (i, ts) in t.timestamps.iter().enumerate() {
            let rec = t.record(i);
            row.clear();
            row.push(*ts as f64 / 1e6);
            row.extend(
                leaves
                    .iter()
                    .map(|l| l.ty.decode(rec.get(l.offset..).unwrap_or(&[]))),
            );
            table.push_row(&row);
        }
        Ok(table)
    }

    /// The values of text field `field` (a `char[n]`) of a topic, one per message.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`] when the topic or its text field does not exist.
    pub fn text_field(
        &self,
        name: &str,
        multi_id: u8,
        field: &str,
    ) -> Result<Vec<String>, DataError> {
        let t = self.get(name, multi_id)?;
        let leaf = t
            .layout
            .leaves
            .iter()
            .find(|l| l.name == field && l.text_len.is_some())
            .ok_or_else(|| {
                DataError::UlogUsage(format!(
                    "topic `{name}` has no text field `{}`",
                    crate::text::one_line(field)
                ))
            })?;
        Ok((0..t.timestamps.len())
            .map(|i| {
                super::bytes::text(
                    t.record(i)
                        .get(leaf.offset..leaf.offset + leaf.len())
                        .unwrap_or(&[]),
                )
            })
            .collect())
    }
}

fn describe(t: &TopicData) -> Topic {
    Topic {
        name: t.name.clone(),
        multi_id: t.multi_id,
        fields: t
            .layout
            .leaves
            .iter()
            .map(|l| TopicField {
                name: l.name.clone(),
                type_name: match l.text_len {
                    Some(n) => format!("char[{n}]"),
                    None => l.ty.name().to_string(),
                },
            })
            .collect(),
        n_messages: t.timestamps.len(),
        message_size: t.layout.size,
    }
}
