//! Reading input files safely: only regular files, and only up to a size limit, so a
//! path like `/dev/zero` or a FIFO gives a clear error instead of exhausting memory or
//! blocking. Every loader of rotorlab (vehicle, scenario, model, gains, CSV) reads
//! through [`read_text`]; binary flight logs (ULog) through [`read_bytes_limited`].

use std::io::Read;
use std::path::Path;

use crate::DataError;

/// Largest text input rotorlab reads (vehicle, scenario, model, gains files and CSV
/// tables): 256 MiB — far above any real file, far below the machine's memory.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Read a UTF-8 text file of at most [`MAX_INPUT_BYTES`]; errors name the path.
///
/// # Errors
/// [`DataError::Io`]: missing, not a regular file (directory, device, FIFO,
/// socket), too large, unreadable or not UTF-8.
pub fn read_text(path: &Path) -> Result<String, DataError> {
    read_text_limited(path, MAX_INPUT_BYTES)
}

/// [`read_text`] with another size limit \[bytes\].
///
/// # Errors
/// As [`read_text`].
pub fn read_text_limited(path: &Path, limit: u64) -> Result<String, DataError> {
    let bytes = read_bytes_limited(path, limit)?;
    String::from_utf8(bytes).map_err(|e| {
        DataError::io(
            path,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Read a binary file (a ULog flight log) of at most `limit` bytes, with the same
/// checks as [`read_text`]: regular files only, the size checked before and while
/// reading; errors name the path.
///
/// # Errors
/// [`DataError::Io`]: missing, not a regular file, too large or unreadable.
pub fn read_bytes_limited(path: &Path, limit: u64) -> Result<Vec<u8>, DataError> {
    let err = |message: String| DataError::io(path, message);
    // `metadata` follows symlinks: a link to a regular file is read, a link to a
    // device is refused like the device.
    let meta = std::fs::metadata(path).map_err(|e| err(e.to_string()))?;
    if !meta.is_file() {
        return Err(err("not a regular file".into()));
    }
    if meta.len() > limit {
        return Err(err(format!(
            "file is {} bytes, more than the {limit}-byte limit",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| err(e.to_string()))?;
    if bytes.len() as u64 > limit {
        return Err(err(format!(
            "file grew beyond the {limit}-byte limit while reading"
        )));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_devices_directories_and_big_files() {
        let e = read_text(Path::new("/dev/zero")).unwrap_err().to_string();
        assert_eq!(e, "/dev/zero: not a regular file");
        let dir = tempfile::tempdir().unwrap();
        let e = read_text(dir.path()).unwrap_err().to_string();
        assert!(e.ends_with(": not a regular file"), "{e}");
        let e = read_text(Path::new("/no/such/file.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/no/such/file.toml: "), "{e}");
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "x = 1\n").unwrap();
        assert_eq!(read_text(&p).unwrap(), "x = 1\n");
        let e = read_text_limited(&p, 3).unwrap_err().to_string();
        assert!(
            e.ends_with("file is 6 bytes, more than the 3-byte limit"),
            "{e}"
        );
        let bin = dir.path().join("b.csv");
        std::fs::write(&bin, [b'a', 0xff, b'b']).unwrap();
        let e = read_text(&bin).unwrap_err().to_string();
        assert!(
            e.ends_with("not UTF-8 text (invalid byte at offset 1)"),
            "{e}"
        );
    }

    #[test]
    fn refuses_a_fifo() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo works");
        let e = read_text(&fifo).unwrap_err().to_string();
        assert!(e.ends_with(": not a regular file"), "{e}");
    }
}
