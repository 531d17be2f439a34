//! The binary layout of a subscribed message: its format with nested formats
//! resolved, arrays flattened (`xyz[0]`, `esc[1].rpm`), padding skipped.

use std::collections::HashMap;

use super::format::{BaseType, FieldType, Format};

/// Largest message a ULog data message can carry \[bytes\] (its size field is a
/// `u16`); formats larger than this are refused.
pub const MAX_MESSAGE_BYTES: usize = u16::MAX as usize;

/// Deepest nesting of formats accepted (PX4 nests at most two levels).
const MAX_DEPTH: usize = 16;

/// One flattened field: a number, or a `char[n]` text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Leaf {
    /// Flattened name (`xyz[2]`, `esc[0].esc_rpm`).
    pub name: String,
    /// Base type.
    pub ty: BaseType,
    /// Byte offset in the message.
    pub offset: usize,
    /// `Some(n)` for a `char[n]` text field.
    pub text_len: Option<usize>,
}

impl Leaf {
    /// Bytes the leaf takes.
    pub fn len(&self) -> usize {
        self.text_len.unwrap_or(self.ty.size())
    }
}

/// A resolved message layout.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Layout {
    /// Flattened fields in byte order (padding left out).
    pub leaves: Vec<Leaf>,
    /// Full size of the message \[bytes\].
    pub size: usize,
    /// Size without trailing padding, which PX4 does not log \[bytes\].
    pub min_size: usize,
    /// Offset of the top-level `uint64_t timestamp`.
    pub timestamp_offset: Option<usize>,
}

struct Resolver<'a> {
    formats: &'a HashMap<String, Format>,
    sizes: HashMap<String, usize>,
    name_budget: &'a mut usize,
    leaves: Vec<Leaf>,
}

impl Resolver<'_> {
    fn format(&self, name: &str) -> Result<&Format, String> {
        self.formats
            .get(name)
            .ok_or_else(|| format!("type `{}` has no format", crate::text::one_line(name)))
    }

    fn size_of(&mut self, name: &str, depth: usize) -> Result<usize, String> {
        if let Some(s) = self.sizes.get(name) {
            return Ok(*s);
        }
        if depth > MAX_DEPTH {
            return Err(format!(
                "formats nest deeper than {MAX_DEPTH} levels at `{name}` (a cycle?)"
            ));
        }
        let fields = self.format(name)?.fields.clone();
        let mut total = 0usize;
        for f in &fields {
            let one = match &f.ty {
                FieldType::Base(b) => b.size(),
                FieldType::Nested(n) => self.size_of(n, depth + 1)?,
            };
            total = one
                .checked_mul(f.array_len.unwrap_or(1))
                .and_then(|s| s.checked_add(total))
                .filter(|s| *s <= MAX_MESSAGE_BYTES)
                .ok_or_else(|| {
                    format!("format `{name}` is larger than {MAX_MESSAGE_BYTES} bytes")
                })?;
        }
        self.sizes.insert(name.to_string(), total);
        Ok(total)
    }

    fn push(
        &mut self,
        name: String,
        ty: BaseType,
        offset: usize,
        text_len: Option<usize>,
    ) -> Result<(), String> {
        *self.name_budget = self
            .name_budget
            .checked_sub(name.len() + 32)
            .ok_or("the formats expand to too many fields")?;
        self.leaves.push(Leaf {
            name,
            ty,
            offset,
            text_len,
        });
        Ok(())
    }

    fn expand(&mut self, prefix: &str, name: &str, mut offset: usize) -> Result<(), String> {
        let fields = self.format(name)?.fields.clone();
        for f in &fields {
            let full = format!("{prefix}{}", f.name);
            match &f.ty {
                FieldType::Base(b) => {
                    let n = f.array_len.unwrap_or(1);
                    if f.is_padding() {
                    } else if *b == BaseType::Char && f.array_len.is_some() {
                        self.push(full, *b, offset, Some(n))?;
                    } else if f.array_len.is_none() {
                        self.push(full, *b, offset, None)?;
                    } else {
                        for i in 0..n {
                            self.push(format!("{full}[{i}]"), *b, offset + i * b.size(), None)?;
                        }
                    }
                    offset += n * b.size();
                }
                FieldType::Nested(inner) => {
                    let s = self.size_of(inner, 0)?;
                    let n = f.array_len.unwrap_or(1);
                    if s > 0 && !f.is_padding() {
                        for i in 0..n {
                            let p = match f.array_len {
                                Some(_) => format!("{full}[{i}]."),
                                None => format!("{full}."),
                            };
                            self.expand(&p, inner, offset + i * s)?;
                        }
                    }
                    offset += n * s;
                }
            }
        }
        Ok(())
    }
}

/// Resolve format `name` against `formats`. `name_budget` \[bytes\] bounds the
/// names all layouts of one log may create, so a hostile file cannot exhaust memory.
///
/// # Errors
/// A one-line reason: an undefined type, a cycle, a message over
/// [`MAX_MESSAGE_BYTES`], or too many fields.
pub(crate) fn resolve(
    formats: &HashMap<String, Format>,
    name: &str,
    name_budget: &mut usize,
) -> Result<Layout, String> {
    let mut r = Resolver {
        formats,
        sizes: HashMap::new(),
        name_budget,
        leaves: Vec::new(),
    };
    let size = r.size_of(name, 0)?;
    r.expand("", name, 0)?;
    let leaves = r.leaves;
    let min_size = leaves.iter().map(|l| l.offset + l.len()).max().unwrap_or(0);
    let timestamp_offset = leaves
        .iter()
        .find(|l| l.name == "timestamp" && l.ty == BaseType::UInt64)
        .map(|l| l.offset);
    Ok(Layout {
        leaves,
        size,
        min_size,
        timestamp_offset,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn formats(list: &[&str]) -> HashMap<String, Format> {
        list.iter()
            .map(|t| {
                let f = Format::parse(t).unwrap();
                (f.name.clone(), f)
            })
            .collect()
    }

    #[test]
    fn flattens_nested_arrays_and_skips_padding() {
        let f = formats(&[
            "esc_status:uint64_t timestamp;uint8_t count;uint8_t[3] _padding0;esc_report[2] esc;char[4] name;uint8_t[4] _padding1;",
            "esc_report:int32_t rpm;float[2] v;",
        ]);
        let mut budget = 1 << 20;
        let l = resolve(&f, "esc_status", &mut budget).unwrap();
        let names: Vec<_> = l.leaves.iter().map(|l| l.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "timestamp",
                "count",
                "esc[0].rpm",
                "esc[0].v[0]",
                "esc[0].v[1]",
                "esc[1].rpm",
                "esc[1].v[0]",
                "esc[1].v[1]",
                "name"
            ]
        );
        // 8 + 1 + 3 + 2 * 12 + 4 + 4 bytes; the trailing padding is not logged.
        assert_eq!((l.size, l.min_size), (44, 40));
        assert_eq!(l.leaves[2].offset, 12);
        assert_eq!(l.leaves[5].offset, 24);
        assert_eq!(l.leaves[8].text_len, Some(4));
        assert_eq!(l.timestamp_offset, Some(0));
    }

    #[test]
    fn refuses_cycles_unknown_types_and_huge_formats() {
        let mut budget = 1 << 20;
        let f = formats(&["a:uint64_t timestamp;b x;", "b:a y;"]);
        assert!(
            resolve(&f, "a", &mut budget)
                .unwrap_err()
                .contains("nest deeper")
        );
        let f = formats(&["a:uint64_t timestamp;c x;"]);
        assert_eq!(
            resolve(&f, "a", &mut budget).unwrap_err(),
            "type `c` has no format"
        );
        let f = formats(&["a:b[60000] x;", "b:uint8_t[60000] y;"]);
        assert!(
            resolve(&f, "a", &mut budget)
                .unwrap_err()
                .contains("larger than 65535")
        );
        let f = formats(&["a:uint8_t[60000] y;"]);
        let mut small = 1000;
        assert_eq!(
            resolve(&f, "a", &mut small).unwrap_err(),
            "the formats expand to too many fields"
        );
    }
}
