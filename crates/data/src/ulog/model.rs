//! The plain data a ULog holds besides its topics: flag bits, logged strings,
//! dropouts, parameter changes and defaults, and the description of a topic.

use super::value::UlogValue;

/// The flag bits message 'B'.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FlagBits {
    /// Compatible flags (readers may ignore them). Byte 0 bit 0: `DEFAULT_PARAMETERS`.
    pub compat: [u8; 8],
    /// Incompatible flags. Byte 0 bit 0: data appended at `appended_offsets`; any
    /// other bit makes the log unreadable by this reader.
    pub incompat: [u8; 8],
    /// File offsets where appended data starts (0 = unused).
    pub appended_offsets: [u64; 3],
}

/// Severity of a logged string, as the ASCII digits `'0'..'7'` PX4 writes
/// (syslog levels).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LogLevel {
    /// `'0'`: system is unusable.
    Emergency,
    /// `'1'`: action must be taken immediately.
    Alert,
    /// `'2'`: critical condition.
    Critical,
    /// `'3'`: error.
    Error,
    /// `'4'`: warning.
    Warning,
    /// `'5'`: normal but significant.
    Notice,
    /// `'6'`: information.
    Info,
    /// `'7'`: debug.
    Debug,
    /// Any other byte.
    Other(u8),
}

const LEVELS: [LogLevel; 8] = [
    LogLevel::Emergency,
    LogLevel::Alert,
    LogLevel::Critical,
    LogLevel::Error,
    LogLevel::Warning,
    LogLevel::Notice,
    LogLevel::Info,
    LogLevel::Debug,
];

impl LogLevel {
    /// The level of the byte in a message.
    #[must_use]
    pub fn from_byte(b: u8) -> Self {
        b.checked_sub(b'0')
            .and_then(|i| LEVELS.get(usize::from(i)).copied())
            .unwrap_or(Self::Other(b))
    }

    /// The byte written for this level.
    #[must_use]
    pub fn to_byte(self) -> u8 {
        match self {
            Self::Other(b) => b,
            level => b'0' + LEVELS.iter().position(|l| *l == level).unwrap_or(0) as u8,
        }
    }
}

/// A logged string: message 'L', or 'C' with a tag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogMessage {
    /// Time \[µs\], the autopilot's clock (the same as the topics' `timestamp`).
    pub timestamp_us: u64,
    /// Severity.
    pub level: LogLevel,
    /// The tag of a tagged string ('C'), `None` for 'L'.
    pub tag: Option<u16>,
    /// The text (invalid UTF-8 replaced).
    pub text: String,
}

/// A dropout message 'O': the logger lost data for `duration_ms`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dropout {
    /// The latest data timestamp before the dropout \[µs\].
    pub timestamp_us: u64,
    /// How long data was lost \[ms\].
    pub duration_ms: u16,
}

/// A parameter message 'P' in the data section: a parameter changed in flight.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterChange {
    /// The latest data timestamp before the change \[µs\].
    pub timestamp_us: u64,
    /// Parameter name.
    pub name: String,
    /// New value.
    pub value: UlogValue,
}

/// A default parameter message 'Q'.
#[derive(Debug, Clone, PartialEq)]
pub struct DefaultParameter {
    /// Parameter name.
    pub name: String,
    /// Default value.
    pub value: UlogValue,
    /// Bit 0 of `default_types`: the system-wide default.
    pub system_default: bool,
    /// Bit 1 of `default_types`: the default of the current configuration (airframe).
    pub config_default: bool,
}

/// One flattened field of a topic, as it becomes a table column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicField {
    /// Flattened name: `xyz[0]`, `esc[1].esc_rpm`, `timestamp`.
    pub name: String,
    /// ULog type: `float`, `uint64_t`, or `char[n]` for a text field.
    pub type_name: String,
}

/// A subscribed topic of a log (one per name and multi-instance id).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Topic {
    /// Topic (format) name, `vehicle_angular_velocity`.
    pub name: String,
    /// Multi-instance id (0 for the first instance).
    pub multi_id: u8,
    /// Flattened fields, padding left out, in byte order.
    pub fields: Vec<TopicField>,
    /// Number of data messages.
    pub n_messages: usize,
    /// Size of one message as its format defines it \[bytes\].
    pub message_size: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_ascii_digits() {
        assert_eq!(LogLevel::from_byte(b'6'), LogLevel::Info);
        assert_eq!(LogLevel::from_byte(b'3'), LogLevel::Error);
        assert_eq!(LogLevel::from_byte(7), LogLevel::Other(7));
        for b in 0..=255u8 {
            assert_eq!(LogLevel::from_byte(b).to_byte(), b);
        }
    }
}
