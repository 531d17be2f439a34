//! `rotorlab check` on the vehicle kinds beyond the rotor vehicle (docs/vehicle-kinds.md):
//! the shipped files pass; a bad role label is one line naming the key, exit 1.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn shipped_vehicle_kinds_check_clean() {
    for f in [
        "vehicles/iris-plus-identified.toml",
        "vehicles/iris-plus-testbed.toml",
        "vehicles/seed004-attitude.toml",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
            .arg("check")
            .arg(f)
            .current_dir(root())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{f}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains(&format!("{f}: ok")));
    }
}

#[test]
fn a_bad_channel_label_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("vehicles/iris-plus-identified.toml")).unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("attitude_state = \"theta\"", "attitude_state = \"pitch\""),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .arg("check")
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let all = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        all.contains("channel.pitch.attitude_state") && all.contains("`pitch`"),
        "{all}"
    );
}
