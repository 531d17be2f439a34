//! A little-endian byte cursor over one message's payload: every read checks the
//! length and returns `None` past the end, so no input can index out of bounds.

/// Reads little-endian integers and byte runs from a slice.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cursor<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    /// A cursor at the start of `buf`.
    pub(crate) fn new(buf: &'a [u8]) -> Self {
        Self { buf, pos: 0 }
    }

    /// The next `n` bytes, or `None` if fewer are left.
    pub(crate) fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.pos.checked_add(n)?;
        let out = self.buf.get(self.pos..end)?;
        self.pos = end;
        Some(out)
    }

    /// The next `N` bytes as an array.
    pub(crate) fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        self.take(N)?.try_into().ok()
    }

    /// One byte.
    pub(crate) fn u8(&mut self) -> Option<u8> {
        self.array::<1>().map(|b| b[0])
    }

    /// A little-endian `u16`.
    pub(crate) fn u16(&mut self) -> Option<u16> {
        self.array().map(u16::from_le_bytes)
    }

    /// A little-endian `u64`.
    pub(crate) fn u64(&mut self) -> Option<u64> {
        self.array().map(u64::from_le_bytes)
    }

    /// Everything not read yet.
    pub(crate) fn rest(&mut self) -> &'a [u8] {
        let out = self.buf.get(self.pos..).unwrap_or(&[]);
        self.pos = self.buf.len();
        out
    }
}

/// Bytes as text: invalid UTF-8 replaced (PX4 strings are ASCII), trailing NUL
/// bytes dropped (writers that zero-fill a fixed buffer leave them).
pub(crate) fn text(bytes: &[u8]) -> String {
    let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |i| i + 1);
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_little_endian_and_stops_at_the_end() {
        let mut c = Cursor::new(&[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]);
        assert_eq!(c.u8(), Some(1));
        assert_eq!(c.u16(), Some(0x0302));
        assert_eq!(c.u64(), Some(0x0b0a_0908_0706_0504));
        assert_eq!(c.u8(), None);
        assert_eq!(c.rest(), &[] as &[u8]);
        let mut c = Cursor::new(&[1, 2]);
        assert_eq!(c.take(usize::MAX), None);
        assert_eq!(c.rest(), &[1, 2]);
        assert_eq!(text(b"abc\0\0"), "abc");
        assert_eq!(text(b"\0"), "");
    }
}
