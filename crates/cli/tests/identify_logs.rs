//! `rotorlab identify tf` on the shared PX4 logs (`../shared/data/ulog/`): each is refused
//! before any estimate with the reason of `rotorlab_sysid::log_check`. The logs are not part
//! of the repository; each test prints a note and skips when they are absent.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

struct Out {
    code: i32,
    stdout: String,
    stderr: String,
}

fn rotorlab(args: &[&str]) -> Out {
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

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The shared PX4 logs, when this checkout sits next to `../shared`.
fn shared_log(name: &str) -> Option<PathBuf> {
    let p = repo().join("../shared/data/ulog").join(name);
    if p.is_file() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} is absent (the shared PX4 logs are not part of the repository)",
            p.display()
        );
        None
    }
}

fn refused(log: &Path, input: &str, output: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("id");
    let o = rotorlab(&[
        "identify",
        "tf",
        s(log),
        "--input",
        input,
        "--output",
        output,
        "--num",
        "0",
        "--den",
        "2",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.code, 1, "{}", o.stdout);
    assert_eq!(
        o.stderr
            .lines()
            .filter(|l| l.starts_with("error: "))
            .count(),
        1,
        "{}",
        o.stderr
    );
    assert!(!out.join("model.toml").exists());
    o.stderr
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap()
        .to_string()
}

#[test]
fn a_log_never_armed_is_refused() {
    let Some(log) = shared_log("sample.ulg") else {
        return;
    };
    let e = refused(
        &log,
        "actuator_controls_0.control[0]",
        "vehicle_attitude.rollspeed",
    );
    assert!(e.starts_with("error: sample.ulg: never armed (vehicle_status.arming_state is 0 throughout 68.9 s): no flight to identify"), "{e}");
}

#[test]
fn a_flight_too_short_for_the_lowest_frequency_is_refused() {
    let Some(log) = shared_log("sample_log_small.ulg") else {
        return;
    };
    let e = refused(
        &log,
        "actuator_controls_0.control[0]",
        "vehicle_angular_velocity.xyz[0]",
    );
    // Airborne 22.674–23.822 s (pyulog): 4 periods in 1.149 s is 21.9 rad/s, above 20/2.
    assert!(e.contains("the armed and airborne segment 22.674–23.822 s lasts 1.149 s, too short for the lowest frequency"), "{e}");
    // Asking for a lower frequency says how long the flight would have to be.
    let e = rotorlab(&[
        "identify",
        "tf",
        s(&log),
        "--input",
        "actuator_controls_0.control[0]",
        "--output",
        "vehicle_angular_velocity.xyz[0]",
        "--num",
        "0",
        "--den",
        "2",
        "--omega-min",
        "1",
        "--out",
        "/nonexistent/x",
    ]);
    assert!(
        e.stderr
            .contains("too short for the lowest frequency 1 rad/s, which needs 25.1 s"),
        "{}",
        e.stderr
    );
}

#[test]
fn a_hover_without_excitation_is_refused() {
    let Some(log) = shared_log("sample_px4_events.ulg") else {
        return;
    };
    let e = refused(
        &log,
        "vehicle_torque_setpoint.xyz[0]",
        "vehicle_angular_velocity.xyz[0]",
    );
    assert!(
        e.contains("insufficient excitation") || e.contains("no coherent octave"),
        "{e}"
    );
}
