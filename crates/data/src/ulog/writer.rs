//! Writing a ULog: header, flag bits, formats, info, parameters, subscriptions,
//! then data and logged strings in timestamp order.

use std::collections::HashMap;
use std::path::Path;

use super::format::{BaseType, FieldDef, FieldType, Format};
use super::layout::{Layout, resolve};
use super::model::LogLevel;
use super::value::{UlogValue, encode};
use super::{MAGIC, VERSION};
use crate::DataError;

fn usage(m: String) -> DataError {
    DataError::UlogUsage(crate::text::one_line(&m))
}

/// A topic the writer can log: a format of base types and arrays of them, whose
/// first field is `uint64_t timestamp` (no nested types, no `char` text).
#[derive(Debug, Clone, PartialEq)]
pub struct TopicDef {
    format: Format,
    layout: Layout,
}

impl TopicDef {
    /// From ULog format text: `vehicle_angular_velocity:uint64_t timestamp;float[3] xyz;`.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`]: malformed text, a nested or text field, no leading
    /// `uint64_t timestamp`, or a message over 65533 bytes.
    pub fn parse(text: &str) -> Result<Self, DataError> {
        Self::from_format(Format::parse(text).map_err(usage)?)
    }

    /// From a name and `(field, type)` pairs: `[("timestamp", "uint64_t"), ("xyz", "float[3]")]`.
    ///
    /// # Errors
    /// As [`TopicDef::parse`].
    pub fn new(name: &str, fields: &[(&str, &str)]) -> Result<Self, DataError> {
        let text: String = fields.iter().map(|(n, t)| format!("{t} {n};")).collect();
        Self::parse(&format!("{name}:{text}"))
    }

    fn from_format(format: Format) -> Result<Self, DataError> {
        let first_is_timestamp = format.fields.first().is_some_and(|f| {
            f.name == "timestamp"
                && f.ty == FieldType::Base(BaseType::UInt64)
                && f.array_len.is_none()
        });
        if !first_is_timestamp {
            return Err(usage(format!(
                "topic `{}`: the first field must be `uint64_t timestamp`",
                format.name
            )));
        }
        for f in &format.fields {
            match f.ty {
                FieldType::Nested(_) => {
                    return Err(usage(format!(
                        "topic `{}`: nested field `{}` cannot be written",
                        format.name, f.name
                    )));
                }
                FieldType::Base(BaseType::Char) if !f.is_padding() => {
                    return Err(usage(format!(
                        "topic `{}`: text field `{}` cannot be written",
                        format.name, f.name
                    )));
                }
                FieldType::Base(_) => {}
            }
        }
        let formats = HashMap::from([(format.name.clone(), format.clone())]);
        let mut budget = usize::MAX;
        let layout = resolve(&formats, &format.name, &mut budget).map_err(usage)?;
        if layout.size + 2 > usize::from(u16::MAX) {
            return Err(usage(format!(
                "topic `{}` is {} bytes, more than a message holds",
                format.name, layout.size
            )));
        }
        Ok(Self { format, layout })
    }

    /// The topic name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.format.name
    }

    /// The value columns [`UlogWriter::push`] takes, in order: every field but
    /// `timestamp` and padding, arrays flattened (`xyz[0]`, `xyz[1]`, ...).
    #[must_use]
    pub fn columns(&self) -> Vec<String> {
        self.layout
            .leaves
            .iter()
            .skip(1)
            .map(|l| l.name.clone())
            .collect()
    }
}

/// A topic added to a [`UlogWriter`], for [`UlogWriter::push`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TopicId(usize);

#[derive(Debug, Clone)]
enum Item {
    Data {
        topic: usize,
        bytes: Vec<u8>,
    },
    Log {
        level: LogLevel,
        tag: Option<u16>,
        text: String,
    },
}

/// Builds a ULog file in memory.
///
/// The file has: the header (version 1, `start_timestamp_us`); a flag bits message
/// with no flag set; one format per topic name; the info messages; the parameters;
/// one subscription per topic (message ids 0, 1, ... in the order added); then all
/// data messages (without trailing padding fields, as PX4 logs them) and logged
/// strings sorted by timestamp (stable: equal timestamps keep the order they were
/// given in).
#[derive(Debug, Clone)]
pub struct UlogWriter {
    start_timestamp_us: u64,
    info: Vec<(String, UlogValue)>,
    parameters: Vec<(String, UlogValue)>,
    topics: Vec<(TopicDef, u8)>,
    items: Vec<(u64, Item)>,
}

fn check_key(key: &str) -> Result<(), DataError> {
    FieldDef::parse(&format!("int32_t {key}"))
        .map(|_| ())
        .map_err(|e| usage(format!("key: {e}")))
}

impl UlogWriter {
    /// An empty log whose header says logging started at `start_timestamp_us` \[µs\].
    #[must_use]
    pub fn new(start_timestamp_us: u64) -> Self {
        Self {
            start_timestamp_us,
            info: Vec::new(),
            parameters: Vec::new(),
            topics: Vec::new(),
            items: Vec::new(),
        }
    }

    /// Add an info message ('I'): `sys_name`, `ver_hw`, `ver_sw`, ... Text is written
    /// as `char[n]`, integers as `int32_t`/`uint32_t` (64-bit beyond their range),
    /// floats as `double`.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`]: a key that is not a field name, an empty array.
    pub fn info(&mut self, key: &str, value: UlogValue) -> Result<(), DataError> {
        check_key(key)?;
        value.type_text().map_err(usage)?;
        self.info.push((key.to_string(), value));
        Ok(())
    }

    /// Add a parameter ('P'), as PX4 stores them: `Int` as `int32_t`, `Float` as
    /// `float` (rounded to single precision).
    ///
    /// # Errors
    /// [`DataError::UlogUsage`]: a bad name, an integer outside `i32`, another kind of value.
    pub fn parameter(&mut self, name: &str, value: UlogValue) -> Result<(), DataError> {
        check_key(name)?;
        match value {
            UlogValue::Int(v) if i32::try_from(v).is_ok() => {}
            UlogValue::Float(_) => {}
            _ => {
                return Err(usage(format!(
                    "parameter `{name}` must be an int32 or a float"
                )));
            }
        }
        self.parameters.push((name.to_string(), value));
        Ok(())
    }

    /// Add a topic instance.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`]: the same name and `multi_id` twice, or the same
    /// name with another format.
    pub fn add_topic(&mut self, def: TopicDef, multi_id: u8) -> Result<TopicId, DataError> {
        for (d, m) in &self.topics {
            if d.name() == def.name() && (*m == multi_id || d.format != def.format) {
                return Err(usage(format!(
                    "topic `{}` (multi_id {multi_id}) added twice or with two formats",
                    def.name()
                )));
            }
        }
        if self.topics.len() > usize::from(u16::MAX) {
            return Err(usage("more than 65536 topics".into()));
        }
        self.topics.push((def, multi_id));
        Ok(TopicId(self.topics.len() - 1))
    }

    /// Add one message of a topic: `values` in the order of [`TopicDef::columns`],
    /// each converted to its field's type ([`BaseType::encode`]).
    ///
    /// # Errors
    /// [`DataError::UlogUsage`]: an unknown id or the wrong number of values.
    pub fn push(
        &mut self,
        topic: TopicId,
        timestamp_us: u64,
        values: &[f64],
    ) -> Result<(), DataError> {
        let (def, _) = self
            .topics
            .get(topic.0)
            .ok_or_else(|| usage("unknown topic id".into()))?;
        let leaves = &def.layout.leaves[1..];
        if values.len() != leaves.len() {
            return Err(usage(format!(
                "topic `{}` takes {} values, got {}",
                def.name(),
                leaves.len(),
                values.len()
            )));
        }
        // Trailing padding is not written, as PX4 does (and pyulog expects).
        let mut bytes = vec![0u8; def.layout.min_size];
        bytes[..8].copy_from_slice(&timestamp_us.to_le_bytes());
        let mut one = Vec::with_capacity(8);
        for (l, v) in leaves.iter().zip(values) {
            one.clear();
            l.ty.encode(*v, &mut one);
            bytes[l.offset..l.offset + one.len()].copy_from_slice(&one);
        }
        self.items.push((
            timestamp_us,
            Item::Data {
                topic: topic.0,
                bytes,
            },
        ));
        Ok(())
    }

    /// Add a logged string ('L'; with `tag`, a tagged string 'C').
    ///
    /// # Errors
    /// [`DataError::UlogUsage`] for a text over 65000 bytes.
    pub fn log_message(
        &mut self,
        level: LogLevel,
        tag: Option<u16>,
        timestamp_us: u64,
        text: &str,
    ) -> Result<(), DataError> {
        if text.len() > 65_000 {
            return Err(usage("logged string longer than 65000 bytes".into()));
        }
        let text = text.to_string();
        self.items
            .push((timestamp_us, Item::Log { level, tag, text }));
        Ok(())
    }

    /// The file's bytes.
    ///
    /// # Errors
    /// [`DataError::UlogUsage`] when an info value does not fit in one message.
    pub fn to_bytes(&self) -> Result<Vec<u8>, DataError> {
        let mut out = Vec::new();
        out.extend(MAGIC);
        out.push(VERSION);
        out.extend(self.start_timestamp_us.to_le_bytes());
        message(&mut out, b'B', &[0u8; 40])?;
        let mut written: Vec<&str> = Vec::new();
        for (d, _) in &self.topics {
            if !written.contains(&d.name()) {
                written.push(d.name());
                message(&mut out, b'F', d.format.to_text().as_bytes())?;
            }
        }
        for (k, v) in &self.info {
            let mut value = Vec::new();
            encode(v, &mut value);
            key_value(
                &mut out,
                b'I',
                &format!("{} {k}", v.type_text().map_err(usage)?),
                &value,
            )?;
        }
        for (k, v) in &self.parameters {
            match v {
                UlogValue::Float(x) => key_value(
                    &mut out,
                    b'P',
                    &format!("float {k}"),
                    &(*x as f32).to_le_bytes(),
                )?,
                UlogValue::Int(x) => key_value(
                    &mut out,
                    b'P',
                    &format!("int32_t {k}"),
                    &(*x as i32).to_le_bytes(),
                )?,
                _ => {
                    return Err(usage(format!(
                        "parameter `{k}` must be an int32 or a float"
                    )));
                }
            }
        }
        for (i, (d, multi_id)) in self.topics.iter().enumerate() {
            let mut body = vec![*multi_id];
            body.extend((i as u16).to_le_bytes());
            body.extend(d.name().as_bytes());
            message(&mut out, b'A', &body)?;
        }
        let mut order: Vec<usize> = (0..self.items.len()).collect();
        order.sort_by_key(|&i| self.items[i].0);
        for i in order {
            let (ts, item) = &self.items[i];
            match item {
                Item::Data { topic, bytes } => {
                    let mut body = (*topic as u16).to_le_bytes().to_vec();
                    body.extend(bytes);
                    message(&mut out, b'D', &body)?;
                }
                Item::Log { level, tag, text } => {
                    let mut body = vec![level.to_byte()];
                    if let Some(tag) = tag {
                        body.extend(tag.to_le_bytes());
                    }
                    body.extend(ts.to_le_bytes());
                    body.extend(text.as_bytes());
                    message(&mut out, if tag.is_some() { b'C' } else { b'L' }, &body)?;
                }
            }
        }
        Ok(out)
    }

    /// Write the file atomically ([`crate::output::write_atomic`]).
    ///
    /// # Errors
    /// As [`UlogWriter::to_bytes`]; [`DataError::Io`] when writing fails.
    pub fn write(&self, path: &Path) -> Result<(), DataError> {
        crate::output::write_atomic(path, &self.to_bytes()?)
    }
}

fn key_value(out: &mut Vec<u8>, t: u8, key: &str, value: &[u8]) -> Result<(), DataError> {
    let len =
        u8::try_from(key.len()).map_err(|_| usage(format!("key `{key}` longer than 255 bytes")))?;
    let mut body = vec![len];
    body.extend(key.as_bytes());
    body.extend(value);
    message(out, t, &body)
}

fn message(out: &mut Vec<u8>, t: u8, body: &[u8]) -> Result<(), DataError> {
    let size = u16::try_from(body.len()).map_err(|_| {
        usage(format!(
            "{} of {} bytes does not fit in one message",
            super::parse::type_name(t),
            body.len()
        ))
    })?;
    out.extend(size.to_le_bytes());
    out.push(t);
    out.extend(body);
    Ok(())
}
