//! The message loop: file header, definitions and data sections, appended data.
//! Every message is checked against its declared size before it is read; a
//! message cut off at the end of the file ends the loop with a warning.

use std::collections::HashMap;
use std::sync::Arc;

use super::bytes::{Cursor, text};
use super::format::Format;
use super::layout::{Layout, resolve};
use super::model::{DefaultParameter, Dropout, FlagBits, LogLevel, LogMessage, ParameterChange};
use super::reader::{TopicData, Ulog};
use super::value::decode;
use super::{MAGIC, SYNC_MAGIC};
use crate::DataError;

/// Most warnings kept; later ones are counted in one last warning.
const MAX_WARNINGS: usize = 50;

/// Bytes of flattened field names all layouts of one log may create.
const NAME_BUDGET: usize = 64 << 20;

/// The name of a message type, for errors: `message 'D' (data)`.
pub(crate) fn type_name(t: u8) -> String {
    let what = match t {
        b'B' => "flag bits",
        b'F' => "format",
        b'I' => "info",
        b'M' => "multi info",
        b'P' => "parameter",
        b'Q' => "default parameter",
        b'A' => "add subscription",
        b'R' => "remove subscription",
        b'D' => "data",
        b'L' => "logged string",
        b'C' => "tagged logged string",
        b'S' => "sync",
        b'O' => "dropout",
        _ => return format!("message 0x{t:02x}"),
    };
    format!("message '{}' ({what})", char::from(t))
}

struct State {
    log: Ulog,
    formats: HashMap<String, Format>,
    layouts: HashMap<String, Arc<Layout>>,
    active: HashMap<u16, usize>,
    in_data: bool,
    first: bool,
    name_budget: usize,
    extra_warnings: usize,
}

impl State {
    fn warn(&mut self, w: String) {
        if self.log.warnings.len() < MAX_WARNINGS {
            self.log.warnings.push(crate::text::one_line(&w));
        } else {
            self.extra_warnings += 1;
        }
    }

    fn message(&mut self, t: u8, body: &[u8], offset: u64) -> Result<(), String> {
        let mut c = Cursor::new(body);
        let short = || "message shorter than its fixed fields".to_string();
        let first = std::mem::replace(&mut self.first, false);
        match t {
            b'B' if first => {
                let compat = c.array().ok_or_else(short)?;
                let incompat: [u8; 8] = c.array().ok_or_else(short)?;
                let mut appended_offsets = [0u64; 3];
                for o in &mut appended_offsets {
                    *o = c.u64().ok_or_else(short)?;
                }
                if incompat[0] & !1 != 0 || incompat[1..].iter().any(|b| *b != 0) {
                    return Err(format!(
                        "unknown incompatible flags {incompat:02x?}: this log needs a newer reader"
                    ));
                }
                self.log.flags = Some(FlagBits {
                    compat,
                    incompat,
                    appended_offsets,
                });
            }
            b'B' => self.warn(format!(
                "byte {offset}: flag bits after the first message ignored"
            )),
            b'F' => {
                let f = Format::parse(&text(body))?;
                match self.formats.get(&f.name) {
                    Some(old) if *old != f => {
                        return Err(format!("format `{}` defined twice, differently", f.name));
                    }
                    Some(_) => {}
                    None => {
                        self.formats.insert(f.name.clone(), f);
                    }
                }
            }
            b'I' | b'P' | b'M' | b'Q' => self.key_value(t, &mut c, offset)?,
            b'A' => {
                self.in_data = true;
                let multi_id = c.u8().ok_or_else(short)?;
                let msg_id = c.u16().ok_or_else(short)?;
                let name = text(c.rest());
                self.subscribe(multi_id, msg_id, name)?;
            }
            b'R' => {
                let msg_id = c.u16().ok_or_else(short)?;
                if self.active.remove(&msg_id).is_none() {
                    self.warn(format!(
                        "byte {offset}: removal of message id {msg_id}, which is not subscribed"
                    ));
                }
            }
            b'D' => {
                self.in_data = true;
                let msg_id = c.u16().ok_or_else(short)?;
                let &i = self.active.get(&msg_id).ok_or_else(|| {
                    format!("data for message id {msg_id}, which no subscription added")
                })?;
                let payload = c.rest();
                let topic = &mut self.log.topics[i];
                let l = &topic.layout;
                if payload.len() < l.min_size || payload.len() > l.size {
                    return Err(format!(
                        "data of `{}` (multi_id {}) is {} bytes, expected {}..={}",
                        topic.name,
                        topic.multi_id,
                        payload.len(),
                        l.min_size,
                        l.size
                    ));
                }
                let ts = l
                    .timestamp_offset
                    .and_then(|o| Cursor::new(payload.get(o..)?).u64())
                    .unwrap_or(0);
                topic.records.extend_from_slice(&payload[..l.min_size]);
                topic.timestamps.push(ts);
                self.log.last_timestamp_us = self.log.last_timestamp_us.max(ts);
            }
            b'L' | b'C' => {
                self.in_data = true;
                let level = LogLevel::from_byte(c.u8().ok_or_else(short)?);
                let tag = if t == b'C' {
                    Some(c.u16().ok_or_else(short)?)
                } else {
                    None
                };
                let timestamp_us = c.u64().ok_or_else(short)?;
                self.log.messages.push(LogMessage {
                    timestamp_us,
                    level,
                    tag,
                    text: text(c.rest()),
                });
            }
            b'S' => {
                if c.array::<8>() != Some(SYNC_MAGIC) {
                    return Err("sync bytes are not 2F 73 13 20 25 0C BB 12".into());
                }
                self.log.sync_count += 1;
            }
            b'O' => {
                let duration_ms = c.u16().ok_or_else(short)?;
                self.log.dropouts.push(Dropout {
                    timestamp_us: self.log.last_timestamp_us,
                    duration_ms,
                });
            }
            _ => self.warn(format!(
                "byte {offset}: unknown {} of {} bytes skipped",
                type_name(t),
                body.len()
            )),
        }
        Ok(())
    }

    fn key_value(&mut self, t: u8, c: &mut Cursor<'_>, offset: u64) -> Result<(), String> {
        let short = || "message shorter than its fixed fields".to_string();
        let continued = if t == b'M' {
            c.u8().ok_or_else(short)? != 0
        } else {
            false
        };
        let default_types = if t == b'Q' {
            c.u8().ok_or_else(short)?
        } else {
            0
        };
        let key_len = c.u8().ok_or_else(short)?;
        let key = c
            .take(usize::from(key_len))
            .ok_or("key runs past the end of the message")?;
        let (name, value) = decode(&String::from_utf8_lossy(key), c.rest())?;
        let log = &mut self.log;
        match t {
            b'I' => {
                log.info.insert(name, value);
            }
            b'P' if self.in_data => log.changed_parameters.push(ParameterChange {
                timestamp_us: log.last_timestamp_us,
                name,
                value,
            }),
            b'P' => {
                log.parameters.insert(name, value);
            }
            b'Q' => log.default_parameters.push(DefaultParameter {
                name,
                value,
                system_default: default_types & 1 != 0,
                config_default: default_types & 2 != 0,
            }),
            _ => {
                let list = log.multi_info.entry(name).or_default();
                match (continued, list.last_mut(), &value) {
                    (true, Some(super::UlogValue::Text(s)), super::UlogValue::Text(more)) => {
                        s.push_str(more)
                    }
                    (true, None, _) => {
                        list.push(value);
                        self.warn(format!(
                            "byte {offset}: continued multi info with nothing before it"
                        ));
                    }
                    _ => list.push(value),
                }
            }
        }
        Ok(())
    }

    fn subscribe(&mut self, multi_id: u8, msg_id: u16, name: String) -> Result<(), String> {
        if let Some(&i) = self.active.get(&msg_id) {
            return Err(format!(
                "message id {msg_id} is already subscribed to `{}`",
                self.log.topics[i].name
            ));
        }
        let layout = match self.layouts.get(&name) {
            Some(l) => Arc::clone(l),
            None => {
                let l = Arc::new(resolve(&self.formats, &name, &mut self.name_budget)?);
                if l.timestamp_offset.is_none() {
                    return Err(format!("format `{name}` has no `uint64_t timestamp` field"));
                }
                self.layouts.insert(name.clone(), Arc::clone(&l));
                l
            }
        };
        let existing = self
            .log
            .topics
            .iter()
            .position(|t| t.name == name && t.multi_id == multi_id);
        let i = match existing {
            Some(i) if Arc::ptr_eq(&self.log.topics[i].layout, &layout) => i,
            Some(_) => {
                return Err(format!(
                    "`{name}` (multi_id {multi_id}) subscribed again with another format"
                ));
            }
            None => {
                self.log.topics.push(TopicData {
                    name,
                    multi_id,
                    layout,
                    records: Vec::new(),
                    timestamps: Vec::new(),
                });
                self.log.topics.len() - 1
            }
        };
        self.active.insert(msg_id, i);
        Ok(())
    }
}

/// The data segments of the file: from `start` to the end, split at the appended
/// data offsets of the flag bits (each segment ends where the next begins).
fn segments(
    flags: Option<FlagBits>,
    start: usize,
    len: usize,
    warn: &mut Vec<String>,
) -> Vec<(usize, usize)> {
    let mut cuts: Vec<usize> = Vec::new();
    if let Some(f) = flags.filter(|f| f.incompat[0] & 1 != 0) {
        for o in f.appended_offsets.into_iter().filter(|o| *o != 0) {
            match usize::try_from(o) {
                Ok(o) if o >= start && o <= len && cuts.last().is_none_or(|l| o > *l) => {
                    cuts.push(o)
                }
                _ => warn.push(format!(
                    "appended data offset {o} is outside the file or out of order; ignored"
                )),
            }
        }
    }
    let mut out = Vec::new();
    let mut s = start;
    for c in cuts {
        out.push((s, c));
        s = c;
    }
    out.push((s, len));
    out
}

/// Parse a whole log.
pub(crate) fn parse(file: &str, bytes: &[u8]) -> Result<Ulog, DataError> {
    let err = |offset: usize, t: String, reason: String| DataError::Ulog {
        file: crate::text::one_line(file),
        offset: offset as u64,
        message_type: t,
        reason: crate::text::one_line(&reason),
    };
    let header = bytes.get(..16).ok_or_else(|| {
        err(
            0,
            "file header".into(),
            format!(
                "file is {} bytes, shorter than the 16-byte header",
                bytes.len()
            ),
        )
    })?;
    if header[..7] != MAGIC {
        return Err(err(
            0,
            "file header".into(),
            "not a ULog file (the first 7 bytes are not `ULog` 01 12 35)".into(),
        ));
    }
    let mut st = State {
        log: Ulog::empty(header[7], Cursor::new(&header[8..]).u64().unwrap_or(0)),
        formats: HashMap::new(),
        layouts: HashMap::new(),
        active: HashMap::new(),
        in_data: false,
        first: true,
        name_budget: NAME_BUDGET,
        extra_warnings: 0,
    };
    st.log.last_timestamp_us = st.log.start_timestamp_us;
    let mut segs = vec![(16, bytes.len())];
    let mut seg = 0;
    let mut pos = 16;
    while seg < segs.len() {
        let end = segs[seg].1;
        let at_eof = end == bytes.len();
        let next = |seg: &mut usize, pos: &mut usize, segs: &[(usize, usize)]| {
            *seg += 1;
            if let Some(s) = segs.get(*seg) {
                *pos = s.0;
            }
        };
        if pos >= end {
            next(&mut seg, &mut pos, &segs);
            continue;
        }
        let Some(h) = bytes.get(pos..pos + 3).filter(|_| pos + 3 <= end) else {
            st.warn(format!("byte {pos}: the log ends inside a message header ({} bytes); the messages before it are kept", end - pos));
            next(&mut seg, &mut pos, &segs);
            continue;
        };
        if h == [0, 0, 0] && bytes[pos..end].iter().all(|b| *b == 0) {
            st.warn(format!(
                "byte {pos}: the rest of the log ({} bytes) is zeros; ignored",
                end - pos
            ));
            next(&mut seg, &mut pos, &segs);
            continue;
        }
        let size = usize::from(u16::from_le_bytes([h[0], h[1]]));
        let t = h[2];
        let body_end = pos + 3 + size;
        if body_end > end {
            let what = if at_eof {
                "the log ends inside it"
            } else {
                "it crosses the start of appended data"
            };
            st.warn(format!(
                "byte {pos}: {} cut off: {} of {size} bytes present ({what}); the messages before it are kept",
                type_name(t),
                end - pos - 3
            ));
            next(&mut seg, &mut pos, &segs);
            continue;
        }
        let was_first = st.first;
        st.message(t, &bytes[pos + 3..body_end], pos as u64)
            .map_err(|reason| err(pos, type_name(t), reason))?;
        if was_first && seg == 0 {
            let mut w = Vec::new();
            segs = segments(st.log.flags, body_end, bytes.len(), &mut w);
            w.into_iter().for_each(|m| st.warn(m));
        }
        pos = body_end;
    }
    if st.extra_warnings > 0 {
        let n = st.extra_warnings;
        st.log.warnings.push(format!("{n} more warnings not shown"));
    }
    Ok(st.log)
}
