//! Running the built `rotorlab` binary from the repository root, shared by the
//! identification tests (`identify_cli.rs`, `identify_logs.rs`, `identify_physical.rs`).
#![allow(dead_code, clippy::expect_used, clippy::unwrap_used)] // each test binary uses some

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What a run printed and its exit status.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `rotorlab args...` in the repository root.
pub fn rotorlab(args: &[&str]) -> Out {
    let o = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("run rotorlab");
    Out {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

/// [`rotorlab`], which must succeed.
pub fn ok(args: &[&str]) -> Out {
    let o = rotorlab(args);
    assert_eq!(o.code, 0, "rotorlab {args:?} failed: {}", o.stderr);
    o
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
