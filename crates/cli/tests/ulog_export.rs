//! `rotorlab simulate --ulog`: `scenarios/iris-step.toml` run through the binary writes
//! `flight.ulg` beside `log.csv` and `summary.json`; read back with
//! `rotorlab_data::ulog`, its topics carry the CSV log's values (single precision:
//! within 1e-6 · max(1, |value|)), its timestamps increase per topic and its
//! quaternions are unit. A diverging run keeps `flight.partial.ulg`; a later run
//! without `--ulog` moves an earlier `flight.ulg` aside. Every file is made in a
//! temporary directory.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use rotorlab_data::Table;
use rotorlab_data::ulog::{LogLevel, Ulog};

/// `timestamp` of model time 0 in an exported log \[µs\].
const START_US: f64 = 1e6;

fn rotorlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn iris_step() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/iris-step.toml")
}

fn close(got: f64, want: f64, what: &str) {
    let tol = 1e-6 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got} vs {want} (tolerance {tol:e})"
    );
}

fn value(t: &Table, row: usize, column: &str) -> f64 {
    t.row(row).unwrap()[t.index_of(column).unwrap()]
}

/// The CSV log's row at model time `t_s` (100 Hz log) against the message of `topic`
/// with the same timestamp, field by field.
fn compare_at(log: &Ulog, csv: &Table, topic: &str, t_s: f64, pairs: &[(&str, &str)]) {
    let tab = log.table(topic, 0).unwrap();
    let ts = log.timestamps_us(topic, 0).unwrap();
    let want_us = (START_US + t_s * 1e6).round() as u64;
    let i = ts.iter().position(|&t| t == want_us).unwrap();
    let row = (t_s * 100.0).round() as usize;
    close(value(csv, row, "t"), t_s, "log time");
    for (field, column) in pairs {
        close(
            value(&tab, i, field),
            value(csv, row, column),
            &format!("{topic}.{field} vs {column} at {t_s} s"),
        );
    }
}

#[test]
fn iris_step_with_ulog_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = rotorlab(&["simulate", s(&iris_step()), "--out", s(&out), "--ulog"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("flight.ulg"));
    assert_eq!(
        names(&out),
        vec![".rotorlab.lock", "flight.ulg", "log.csv", "summary.json"]
    );
    let csv = rotorlab_data::csv::read(&out.join("log.csv")).unwrap();
    let log = Ulog::read(&out.join("flight.ulg")).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(log.info_text("sys_name"), Some("rotorlab"));
    assert_eq!(log.info_text("scenario_name"), Some("iris-step"));
    assert_eq!(log.info_text("vehicle_name"), Some("iris-plus"));
    let m = &log.messages()[0];
    assert_eq!((m.level, m.timestamp_us), (LogLevel::Info, 1_000_000));
    assert!(m.text.contains("iris-step"), "{}", m.text);
    // 30 s of model time from the 1 s start.
    close(log.duration_s(), 30.0, "duration");

    for topic in [
        "vehicle_attitude",
        "vehicle_angular_velocity",
        "vehicle_local_position",
        "vehicle_local_position_setpoint",
        "trajectory_setpoint",
        "vehicle_attitude_setpoint",
        "actuator_outputs",
        "vehicle_status",
        "vehicle_land_detected",
    ] {
        let ts = log
            .timestamps_us(topic, 0)
            .unwrap_or_else(|| panic!("{topic}"));
        assert!(ts.windows(2).all(|w| w[0] < w[1]), "{topic} increases");
        let want = if topic.starts_with("vehicle_status") || topic.ends_with("land_detected") {
            31 // at 0, 1, ..., 30 s
        } else {
            csv.n_rows()
        };
        assert_eq!(ts.len(), want, "{topic} messages");
    }
    // Before the first step, in the north step, the climb and the yaw step.
    for t in [0.0, 2.37, 16.0, 23.5, 30.0] {
        let q = [
            ("q[0]", "qw"),
            ("q[1]", "qx"),
            ("q[2]", "qy"),
            ("q[3]", "qz"),
        ];
        compare_at(&log, &csv, "vehicle_attitude", t, &q);
        let w = [("xyz[0]", "p"), ("xyz[1]", "q"), ("xyz[2]", "r")];
        compare_at(&log, &csv, "vehicle_angular_velocity", t, &w);
        let p = [
            ("x", "x"),
            ("y", "y"),
            ("z", "z"),
            ("vx", "vx"),
            ("vy", "vy"),
            ("vz", "vz"),
            ("heading", "yaw"),
        ];
        compare_at(&log, &csv, "vehicle_local_position", t, &p);
        let sp = [
            ("x", "x_sp"),
            ("y", "y_sp"),
            ("z", "z_sp"),
            ("yaw", "yaw_sp"),
        ];
        compare_at(&log, &csv, "vehicle_local_position_setpoint", t, &sp);
        let u = [
            ("output[0]", "omega_cmd_1"),
            ("output[1]", "omega_cmd_2"),
            ("output[2]", "omega_cmd_3"),
            ("output[3]", "omega_cmd_4"),
        ];
        compare_at(&log, &csv, "actuator_outputs", t, &u);
    }
    let att = log.table("vehicle_attitude", 0).unwrap();
    for i in 0..att.n_rows() {
        let norm = (0..4)
            .map(|k| value(&att, i, &format!("q[{k}]")).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!((norm - 1.0).abs() < 1e-6, "|q| = {norm} at message {i}");
    }
    // The yaw step to 90 deg is flown: the setpoint and the heading end there.
    let local = log.table("vehicle_local_position", 0).unwrap();
    let heading = local.column("heading").unwrap();
    assert!((heading.last().unwrap() - 90f64.to_radians()).abs() < 0.01);
    let land = log.table("vehicle_land_detected", 0).unwrap();
    assert!(land.column("landed").unwrap().iter().all(|v| *v == 0.0));
}

/// A run that diverges keeps `flight.partial.ulg` beside `log.partial.csv`, with the
/// same rows and the error as its last logged string; a later run without `--ulog`
/// moves it aside with the other partial outputs.
#[test]
fn diverged_run_keeps_a_partial_ulog_and_a_later_run_moves_it_aside() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "name = \"bad\"\nvehicle = \"iris-plus\"\nduration_s = 1.0\n[integration]\ndt_s = 0.001\n[log]\nrate_hz = 100.0\n[initial]\nposition_m = [0, 0, -2]\n[[disturbance]]\nkind = \"force\"\nt_s = 0.5\nduration_s = 0.1\nforce_ned_n = [1e308, 0, 0]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = rotorlab(&["simulate", s(&bad), "--out", s(&out), "--ulog"]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("flight.partial.ulg"), "{e}");
    assert_eq!(
        names(&out),
        vec![
            ".rotorlab.lock",
            "flight.partial.ulg",
            "log.partial.csv",
            "summary.partial.json"
        ]
    );
    let csv = rotorlab_data::csv::read(&out.join("log.partial.csv")).unwrap();
    let log = Ulog::read(&out.join("flight.partial.ulg")).unwrap();
    let att = log.timestamps_us("vehicle_attitude", 0).unwrap();
    assert_eq!(att.len(), csv.n_rows());
    // The last row logged is the one at 0.49 s (see tests/outputs.rs).
    assert_eq!(*att.last().unwrap(), 1_490_000);
    let last = log.messages().last().unwrap();
    assert_eq!(last.level, LogLevel::Error);
    assert!(last.text.contains("diverged"), "{}", last.text);

    let o = rotorlab(&["simulate", s(&iris_step()), "--out", s(&out)]);
    assert!(o.status.success());
    assert_eq!(
        names(&out),
        vec![".rotorlab.lock", "log.csv", "previous-run", "summary.json"]
    );
    assert!(out.join("previous-run/flight.partial.ulg").is_file());
}

/// A crashed run (the IRIS+ falling from 2 m on idle rotors, as in tests/crash_exit.rs)
/// exits 3 and still writes `flight.ulg`: no setpoint topics (open loop), the ground
/// contact in the last `vehicle_land_detected`, the crash as a critical message at the
/// crash time.
#[test]
fn crashed_run_writes_the_ulog_with_the_crash() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("idle.csv"),
        "t,omega_1,omega_2,omega_3,omega_4\n0,0,0,0,0\n10,0,0,0,0\n",
    )
    .unwrap();
    let scenario = dir.path().join("fall.toml");
    std::fs::write(
        &scenario,
        "name = \"fall\"\nvehicle = \"iris-plus\"\nduration_s = 3.0\n[log]\nrate_hz = 100.0\n\
         [controller]\nkind = \"open_loop\"\nreplay_csv = \"idle.csv\"\n\
         [initial]\nposition_m = [0, 0, -2]\nrotors = \"idle\"\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let o = rotorlab(&["simulate", s(&scenario), "--out", s(&out), "--ulog"]);
    assert_eq!(o.status.code(), Some(3));
    let log = Ulog::read(&out.join("flight.ulg")).unwrap();
    let names: Vec<String> = log.topics().into_iter().map(|t| t.name).collect();
    assert!(!names.iter().any(|n| n.contains("setpoint")), "{names:?}");
    let land = log.table("vehicle_land_detected", 0).unwrap();
    assert_eq!(*land.column("ground_contact").unwrap().last().unwrap(), 1.0);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let t_crash = summary["crash"]["t_s"].as_f64().unwrap();
    let last = log.messages().last().unwrap();
    assert_eq!(last.level, LogLevel::Critical);
    assert!(last.text.contains("crashed"), "{}", last.text);
    assert_eq!(last.timestamp_us, (START_US + t_crash * 1e6).round() as u64);
    let att = log.timestamps_us("vehicle_attitude", 0).unwrap();
    assert_eq!(
        *att.last().unwrap(),
        last.timestamp_us,
        "log ends at the crash"
    );
}
