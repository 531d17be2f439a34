//! Message formats: the text of a ULog format message 'F'
//! (`name:type field;type[n] field;...`), its field types and their binary sizes.

/// A ULog base type (little endian, as in C).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `int8_t`.
    Int8,
    /// `uint8_t`.
    UInt8,
    /// `int16_t`.
    Int16,
    /// `uint16_t`.
    UInt16,
    /// `int32_t`.
    Int32,
    /// `uint32_t`.
    UInt32,
    /// `int64_t`.
    Int64,
    /// `uint64_t`.
    UInt64,
    /// `float` (IEEE 754 single).
    Float,
    /// `double` (IEEE 754 double).
    Double,
    /// `bool` (one byte, non-zero is true).
    Bool,
    /// `char` (one byte; arrays of it are text).
    Char,
}

const NAMES: [(&str, BaseType); 12] = [
    ("int8_t", BaseType::Int8),
    ("uint8_t", BaseType::UInt8),
    ("int16_t", BaseType::Int16),
    ("uint16_t", BaseType::UInt16),
    ("int32_t", BaseType::Int32),
    ("uint32_t", BaseType::UInt32),
    ("int64_t", BaseType::Int64),
    ("uint64_t", BaseType::UInt64),
    ("float", BaseType::Float),
    ("double", BaseType::Double),
    ("bool", BaseType::Bool),
    ("char", BaseType::Char),
];

impl BaseType {
    /// The type for its C name (`float`, `uint64_t`, ...), else `None`.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        NAMES.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// The C name of the type.
    #[must_use]
    pub fn name(self) -> &'static str {
        NAMES
            .iter()
            .find(|(_, t)| *t == self)
            .map_or("?", |(n, _)| n)
    }

    /// Size \[bytes\].
    #[must_use]
    pub fn size(self) -> usize {
        match self {
            Self::Int8 | Self::UInt8 | Self::Bool | Self::Char => 1,
            Self::Int16 | Self::UInt16 => 2,
            Self::Int32 | Self::UInt32 | Self::Float => 4,
            Self::Int64 | Self::UInt64 | Self::Double => 8,
        }
    }

    /// The value at the start of `b` as `f64` (`u64`/`i64` beyond 2⁵³ are rounded);
    /// `NaN` if `b` is shorter than the type.
    #[must_use]
    pub fn decode(self, b: &[u8]) -> f64 {
        fn get<const N: usize>(b: &[u8]) -> Option<[u8; N]> {
            b.get(..N)?.try_into().ok()
        }
        let v = match self {
            Self::Int8 => get::<1>(b).map(|a| f64::from(i8::from_le_bytes(a))),
            Self::UInt8 | Self::Char => get::<1>(b).map(|a| f64::from(a[0])),
            Self::Bool => get::<1>(b).map(|a| if a[0] == 0 { 0.0 } else { 1.0 }),
            Self::Int16 => get(b).map(|a| f64::from(i16::from_le_bytes(a))),
            Self::UInt16 => get(b).map(|a| f64::from(u16::from_le_bytes(a))),
            Self::Int32 => get(b).map(|a| f64::from(i32::from_le_bytes(a))),
            Self::UInt32 => get(b).map(|a| f64::from(u32::from_le_bytes(a))),
            Self::Float => get(b).map(|a| f64::from(f32::from_le_bytes(a))),
            Self::Int64 => get(b).map(|a| i64::from_le_bytes(a) as f64),
            Self::UInt64 => get(b).map(|a| u64::from_le_bytes(a) as f64),
            Self::Double => get(b).map(f64::from_le_bytes),
        };
        v.unwrap_or(f64::NAN)
    }

    /// Append `v` in this type: integers rounded to nearest and saturated at the
    /// type's range (`NaN` → 0), `bool` true for any non-zero value.
    pub fn encode(self, v: f64, out: &mut Vec<u8>) {
        let r = v.round();
        match self {
            Self::Int8 => out.extend((r as i8).to_le_bytes()),
            Self::UInt8 | Self::Char => out.extend((r as u8).to_le_bytes()),
            Self::Bool => out.push(u8::from(v != 0.0 && !v.is_nan())),
            Self::Int16 => out.extend((r as i16).to_le_bytes()),
            Self::UInt16 => out.extend((r as u16).to_le_bytes()),
            Self::Int32 => out.extend((r as i32).to_le_bytes()),
            Self::UInt32 => out.extend((r as u32).to_le_bytes()),
            Self::Int64 => out.extend((r as i64).to_le_bytes()),
            Self::UInt64 => out.extend((r as u64).to_le_bytes()),
            Self::Float => out.extend((v as f32).to_le_bytes()),
            Self::Double => out.extend(v.to_le_bytes()),
        }
    }
}

/// The type of one field: a base type or another format (a nested message).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum FieldType {
    /// A base type.
    Base(BaseType),
    /// A nested message, by its format name.
    Nested(String),
}

/// One field of a format: `type name` or `type[n] name`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldDef {
    /// The field's name (`_padding0` for padding).
    pub name: String,
    /// Its type.
    pub ty: FieldType,
    /// The array length for `type[n]`, `None` for a scalar.
    pub array_len: Option<usize>,
}

/// Longest field or format name accepted \[bytes\] (PX4's are under 64).
pub const MAX_NAME_LEN: usize = 255;

impl FieldDef {
    /// The field's type as written in a format (`float[3]`, `uint64_t`, `my_type`).
    #[must_use]
    pub fn type_text(&self) -> String {
        let base = match &self.ty {
            FieldType::Base(b) => b.name().to_string(),
            FieldType::Nested(n) => n.clone(),
        };
        match self.array_len {
            Some(n) => format!("{base}[{n}]"),
            None => base,
        }
    }

    /// Whether this is a padding field (its name starts with `_padding`), which
    /// takes space but holds no value.
    #[must_use]
    pub fn is_padding(&self) -> bool {
        self.name.starts_with("_padding")
    }

    /// Parse `type name` or `type[n] name`.
    ///
    /// # Errors
    /// A one-line reason.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (ty, name) = text
            .trim()
            .split_once(' ')
            .ok_or_else(|| format!("field `{text}` is not `type name`"))?;
        let name = name.trim();
        check_name(name, "field")?;
        let (base, array_len) = match ty.split_once('[') {
            None => (ty, None),
            Some((base, rest)) => {
                let n = rest
                    .strip_suffix(']')
                    .and_then(|n| n.parse::<usize>().ok())
                    .ok_or_else(|| format!("field `{name}`: bad array length in `{ty}`"))?;
                (base, Some(n))
            }
        };
        check_name(base, "type")?;
        let ty = BaseType::from_name(base)
            .map_or_else(|| FieldType::Nested(base.into()), FieldType::Base);
        Ok(Self {
            name: name.to_string(),
            ty,
            array_len,
        })
    }
}

fn check_name(name: &str, what: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err(format!("empty {what} name"));
    }
    if name.len() > MAX_NAME_LEN {
        return Err(format!("{what} name longer than {MAX_NAME_LEN} bytes"));
    }
    if let Some(c) = name
        .chars()
        .find(|c| c.is_control() || c.is_whitespace() || ":;[]".contains(*c))
    {
        return Err(format!(
            "{what} name `{}` contains `{}`",
            crate::text::one_line(name),
            c.escape_default()
        ));
    }
    Ok(())
}

/// A message format: a name and its fields in order.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Format {
    /// The format (message) name, `vehicle_status`.
    pub name: String,
    /// The fields in order.
    pub fields: Vec<FieldDef>,
}

impl Format {
    /// Parse the text of a format message: `name:type field;type[n] field;`
    /// (the last `;` optional).
    ///
    /// # Errors
    /// A one-line reason.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (name, fields) = text
            .split_once(':')
            .ok_or_else(|| "format has no `:` after its name".to_string())?;
        check_name(name, "format")?;
        let fields = fields
            .split(';')
            .filter(|f| !f.trim().is_empty())
            .map(FieldDef::parse)
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("format `{name}`: {e}"))?;
        Ok(Self {
            name: name.to_string(),
            fields,
        })
    }

    /// The format as ULog text, `name:type field;...;`.
    #[must_use]
    pub fn to_text(&self) -> String {
        let mut s = format!("{}:", self.name);
        for f in &self.fields {
            s.push_str(&format!("{} {};", f.type_text(), f.name));
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_writes_formats() {
        let f = Format::parse(
            "esc_report:uint64_t timestamp;float[3] xyz;uint8_t[2] _padding0;my_t[4] m;",
        )
        .unwrap();
        assert_eq!(f.name, "esc_report");
        assert_eq!(f.fields.len(), 4);
        assert_eq!(f.fields[1].ty, FieldType::Base(BaseType::Float));
        assert_eq!(f.fields[1].array_len, Some(3));
        assert!(f.fields[2].is_padding());
        assert_eq!(f.fields[3].ty, FieldType::Nested("my_t".into()));
        assert_eq!(Format::parse(&f.to_text()).unwrap(), f);
        assert_eq!(f.fields[3].type_text(), "my_t[4]");
    }

    #[test]
    fn refuses_malformed_formats() {
        assert_eq!(
            Format::parse("abc").unwrap_err(),
            "format has no `:` after its name"
        );
        let e = Format::parse("a:float[x] y;").unwrap_err();
        assert_eq!(e, "format `a`: field `y`: bad array length in `float[x]`");
        let e = Format::parse("a:floaty;").unwrap_err();
        assert_eq!(e, "format `a`: field `floaty` is not `type name`");
        let e = Format::parse("a\n:float y;").unwrap_err();
        assert_eq!(e, "format name `a\\n` contains `\\n`");
    }

    #[test]
    fn base_types_round_trip_through_bytes() {
        // Each value is exactly representable in its type, so it must come back bit-equal.
        let cases = [
            (BaseType::Int8, -5.0),
            (BaseType::UInt8, 200.0),
            (BaseType::Int16, -30000.0),
            (BaseType::UInt16, 65535.0),
            (BaseType::Int32, -2e9),
            (BaseType::UInt32, 4e9),
            (BaseType::Int64, -9.0e15),
            (BaseType::UInt64, 1.710_773_350_346e15),
            (BaseType::Float, 0.15f32 as f64),
            (BaseType::Double, 0.1),
            (BaseType::Bool, 1.0),
            (BaseType::Char, 65.0),
        ];
        for (t, v) in cases {
            let mut b = Vec::new();
            t.encode(v, &mut b);
            assert_eq!(b.len(), t.size(), "{t:?}");
            assert_eq!(t.decode(&b), v, "{t:?}");
            assert_eq!(BaseType::from_name(t.name()), Some(t));
        }
        let mut b = Vec::new();
        BaseType::UInt8.encode(300.0, &mut b);
        assert_eq!(b, [255], "saturates");
        assert!(BaseType::Double.decode(&[0; 4]).is_nan(), "short input");
    }
}
