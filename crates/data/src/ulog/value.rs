//! Values of info, multi-info and parameter messages: a key `type name` and the
//! value's bytes.

use super::format::{BaseType, FieldDef, FieldType};

/// The value of an info message or a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum UlogValue {
    /// A signed integer (`int8_t` .. `int64_t`).
    Int(i64),
    /// An unsigned integer (`uint8_t` .. `uint64_t`).
    UInt(u64),
    /// A `float` or `double`.
    Float(f64),
    /// A `bool`.
    Bool(bool),
    /// A `char[n]` (trailing NUL bytes dropped).
    Text(String),
    /// An array of a non-`char` base type.
    Array(Vec<UlogValue>),
}

impl UlogValue {
    /// The value as a number (integers, floats, bools); `None` for text and arrays.
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Int(v) => Some(*v as f64),
            Self::UInt(v) => Some(*v as f64),
            Self::Float(v) => Some(*v),
            Self::Bool(v) => Some(f64::from(u8::from(*v))),
            Self::Text(_) | Self::Array(_) => None,
        }
    }

    /// The value as text, for `char[n]` values.
    #[must_use]
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Self::Text(s) => Some(s),
            _ => None,
        }
    }

    /// The ULog type this value is written as: `char[len]`, `int32_t` (or `int64_t`
    /// beyond its range), `uint32_t`/`uint64_t`, `double`, `bool`; arrays as the
    /// type of their first element.
    pub(crate) fn type_text(&self) -> Result<String, String> {
        Ok(match self {
            Self::Int(v) if i32::try_from(*v).is_ok() => "int32_t".into(),
            Self::Int(_) => "int64_t".into(),
            Self::UInt(v) if u32::try_from(*v).is_ok() => "uint32_t".into(),
            Self::UInt(_) => "uint64_t".into(),
            Self::Float(_) => "double".into(),
            Self::Bool(_) => "bool".into(),
            Self::Text(s) => format!("char[{}]", s.len()),
            Self::Array(items) => {
                let first = items.first().ok_or("an empty array has no type")?;
                if matches!(first, Self::Array(_) | Self::Text(_)) {
                    return Err("arrays of arrays or text cannot be written".into());
                }
                format!("{}[{}]", first.type_text()?, items.len())
            }
        })
    }
}

fn decode_one(ty: BaseType, b: &[u8]) -> UlogValue {
    let v = ty.decode(b);
    match ty {
        BaseType::Int8 | BaseType::Int16 | BaseType::Int32 => UlogValue::Int(v as i64),
        BaseType::Int64 => UlogValue::Int(
            b.get(..8)
                .and_then(|s| s.try_into().ok())
                .map_or(0, i64::from_le_bytes),
        ),
        BaseType::UInt8 | BaseType::UInt16 | BaseType::UInt32 | BaseType::Char => {
            UlogValue::UInt(v as u64)
        }
        BaseType::UInt64 => UlogValue::UInt(
            b.get(..8)
                .and_then(|s| s.try_into().ok())
                .map_or(0, u64::from_le_bytes),
        ),
        BaseType::Float | BaseType::Double => UlogValue::Float(v),
        BaseType::Bool => UlogValue::Bool(v != 0.0),
    }
}

/// Split a key `type name` and decode `bytes` as that type.
///
/// # Errors
/// A one-line reason: the key is not `type name` of a base type, or the value has
/// the wrong length.
pub(crate) fn decode(key: &str, bytes: &[u8]) -> Result<(String, UlogValue), String> {
    let def =
        FieldDef::parse(key).map_err(|e| format!("key `{}`: {e}", crate::text::one_line(key)))?;
    let FieldType::Base(ty) = def.ty else {
        return Err(format!("key `{}` has no base type", def.name));
    };
    let n = def.array_len.unwrap_or(1);
    let want = n.saturating_mul(ty.size());
    // Text values may be shorter than declared by some writers; numbers may not.
    let ok = if ty == BaseType::Char {
        bytes.len() <= want
    } else {
        bytes.len() == want
    };
    if !ok {
        return Err(format!(
            "`{}` is {} with {} value bytes, expected {want}",
            def.name,
            def.type_text(),
            bytes.len()
        ));
    }
    let value = match (ty, def.array_len) {
        (BaseType::Char, Some(_)) => UlogValue::Text(super::bytes::text(bytes)),
        (_, None) => decode_one(ty, bytes),
        (_, Some(_)) => {
            UlogValue::Array(bytes.chunks(ty.size()).map(|c| decode_one(ty, c)).collect())
        }
    };
    Ok((def.name, value))
}

/// Append the value's bytes in the type [`UlogValue::type_text`] names.
pub(crate) fn encode(v: &UlogValue, out: &mut Vec<u8>) {
    match v {
        UlogValue::Int(x) if i32::try_from(*x).is_ok() => out.extend((*x as i32).to_le_bytes()),
        UlogValue::Int(x) => out.extend(x.to_le_bytes()),
        UlogValue::UInt(x) if u32::try_from(*x).is_ok() => out.extend((*x as u32).to_le_bytes()),
        UlogValue::UInt(x) => out.extend(x.to_le_bytes()),
        UlogValue::Float(x) => out.extend(x.to_le_bytes()),
        UlogValue::Bool(x) => out.push(u8::from(*x)),
        UlogValue::Text(s) => out.extend(s.as_bytes()),
        UlogValue::Array(items) => items.iter().for_each(|i| encode(i, out)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_keys_and_values() {
        let (k, v) = decode("char[3] sys_name", b"PX4").unwrap();
        assert_eq!((k.as_str(), v.as_str()), ("sys_name", Some("PX4")));
        let (k, v) = decode("int32_t SYS_AUTOSTART", &10020i32.to_le_bytes()).unwrap();
        assert_eq!((k.as_str(), v), ("SYS_AUTOSTART", UlogValue::Int(10020)));
        let (_, v) = decode("float MC_ROLLRATE_P", &0.14f32.to_le_bytes()).unwrap();
        assert_eq!(v.as_f64(), Some(f64::from(0.14f32)));
        let (_, v) = decode("uint8_t[2] a", &[1, 2]).unwrap();
        assert_eq!(
            v,
            UlogValue::Array(vec![UlogValue::UInt(1), UlogValue::UInt(2)])
        );
        let e = decode("int32_t x", &[1, 2]).unwrap_err();
        assert_eq!(e, "`x` is int32_t with 2 value bytes, expected 4");
        assert!(decode("int32_t", &[]).is_err());
        assert!(decode("my_t x", &[]).unwrap_err().contains("no base type"));
    }

    #[test]
    fn encoded_values_decode_back() {
        let values = [
            UlogValue::Int(-3),
            UlogValue::Int(1 << 40),
            UlogValue::UInt(7),
            UlogValue::UInt(1 << 40),
            UlogValue::Float(0.25),
            UlogValue::Bool(true),
            UlogValue::Text("CUBEPILOT".into()),
            UlogValue::Array(vec![UlogValue::Float(1.0), UlogValue::Float(-2.0)]),
        ];
        for v in values {
            let key = format!("{} k", v.type_text().unwrap());
            let mut b = Vec::new();
            encode(&v, &mut b);
            assert_eq!(decode(&key, &b).unwrap().1, v, "{key}");
        }
        assert!(UlogValue::Array(vec![]).type_text().is_err());
    }
}
