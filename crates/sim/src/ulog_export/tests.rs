//! Write → read: runs exported with [`UlogExport`] and read back with
//! [`rotorlab_data::ulog::Ulog`] carry the log's values (single precision: within
//! 1e-6 · max(1, |value|), the f32 rounding is 6e-8 relative), PX4's names, monotonic
//! timestamps and unit quaternions.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;

use rotorlab_data::Table;
use rotorlab_data::ulog::{LogLevel, Ulog, UlogValue};

use super::*;
use crate::log::{LogTable, Tee};

const HEAD: &str = "vehicle = \"iris-plus\"\n";
const TABLES: &str = "[integration]\ndt_s = 0.001\n[log]\nrate_hz = 100.0\n";

/// Fly the IRIS+ with the top-level keys `top` and the tables `tables` (after a 1 ms
/// step and a 100 Hz log) into a table and an export; the export read back.
fn fly(name: &str, top: &str, tables: &str) -> (Table, Ulog) {
    let text = format!("name = \"{name}\"\n{HEAD}{top}{TABLES}{tables}");
    let s = Scenario::from_toml_str(&format!("{name}.toml"), &text, Path::new(".")).unwrap();
    let mut sink = Tee(
        crate::run::log_layout(&s).table(),
        UlogExport::new(&s).unwrap(),
    );
    crate::batch::run_to(&s, &mut sink).unwrap();
    let Tee(table, export) = sink;
    assert_eq!(export.rows(), table.n_rows() as u64);
    let log = Ulog::from_bytes(&export.to_bytes().unwrap()).unwrap();
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    (table, log)
}

fn close(got: f64, want: f64, what: &str) {
    let tol = 1e-6 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol || (got.is_nan() && want.is_nan()),
        "{what}: {got} vs {want} (tolerance {tol:e})"
    );
}

/// `(ULog field, log column)` pairs compared row for row.
fn compare(log: &Ulog, csv: &LogTable, topic: &str, pairs: &[(&str, &str)]) {
    let t = log.table(topic, 0).unwrap();
    assert_eq!(t.n_rows(), csv.n_rows(), "{topic}: one message per log row");
    let n = csv.n_rows();
    for i in [0, n / 3, 2 * n / 3, n - 1] {
        let (got, want) = (t.row(i).unwrap(), csv.row(i).unwrap());
        let at = |tab: &Table, row: &[f64], c: &str| row[tab.index_of(c).unwrap()];
        close(
            at(&t, got, "t_s") - START_US as f64 * 1e-6,
            at(csv, want, "t"),
            &format!("{topic} t_s row {i}"),
        );
        for (field, column) in pairs {
            close(
                at(&t, got, field),
                at(csv, want, column),
                &format!("{topic}.{field} vs {column}, row {i}"),
            );
        }
    }
}

fn strictly_increasing(log: &Ulog, topic: &str) {
    let ts = log.timestamps_us(topic, 0).unwrap();
    assert!(!ts.is_empty(), "{topic} has messages");
    assert!(
        ts.windows(2).all(|w| w[0] < w[1]),
        "{topic}: timestamps increase"
    );
    assert!(ts[0] >= START_US);
}

/// A position step (the shape of `scenarios/iris-step.toml`, 3 s long): every topic of
/// a position run, values equal to the log's, PX4's info and the opening message.
#[test]
fn position_run_reads_back_with_the_logs_values() {
    let (csv, log) = fly(
        "ulog-step",
        "duration_s = 3.0\nseed = 1\n",
        "[initial]\nposition_m = [0, 0, -2]\n[[setpoint]]\nt_s = 0.5\nposition_m = [1, 0, -2]\nyaw_deg = 30\n",
    );
    let names: Vec<String> = log.topics().into_iter().map(|t| t.name).collect();
    for want in [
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
        assert!(names.iter().any(|n| n == want), "{want} in {names:?}");
        strictly_increasing(&log, want);
    }
    assert!(!names.iter().any(|n| n == "vehicle_rates_setpoint"));
    let q = [
        ("q[0]", "qw"),
        ("q[1]", "qx"),
        ("q[2]", "qy"),
        ("q[3]", "qz"),
    ];
    compare(&log, &csv, "vehicle_attitude", &q);
    let xyz = [("xyz[0]", "p"), ("xyz[1]", "q"), ("xyz[2]", "r")];
    compare(&log, &csv, "vehicle_angular_velocity", &xyz);
    let local = [
        ("x", "x"),
        ("y", "y"),
        ("z", "z"),
        ("vx", "vx"),
        ("vy", "vy"),
        ("vz", "vz"),
        ("heading", "yaw"),
    ];
    compare(&log, &csv, "vehicle_local_position", &local);
    let sp = [
        ("x", "x_sp"),
        ("y", "y_sp"),
        ("z", "z_sp"),
        ("yaw", "yaw_sp"),
    ];
    compare(&log, &csv, "vehicle_local_position_setpoint", &sp);
    let traj = [
        ("position[0]", "x_sp"),
        ("position[1]", "y_sp"),
        ("position[2]", "z_sp"),
        ("yaw", "yaw_sp"),
    ];
    compare(&log, &csv, "trajectory_setpoint", &traj);
    let out: Vec<(String, String)> = (1..=4)
        .map(|k| (format!("output[{}]", k - 1), format!("omega_cmd_{k}")))
        .collect();
    let out: Vec<(&str, &str)> = out.iter().map(|(a, b)| (a.as_str(), b.as_str())).collect();
    compare(&log, &csv, "actuator_outputs", &out);

    let att = log.table("vehicle_attitude", 0).unwrap();
    for i in 0..att.n_rows() {
        let r = att.row(i).unwrap();
        let first = att.index_of("q[0]").unwrap();
        let norm = r[first..first + 4]
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        assert!((norm - 1.0).abs() < 1e-6, "|q| = {norm} at row {i}");
    }
    // Setpoint attitude: the ZYX quaternion of (roll_sp, pitch_sp, yaw_sp).
    let sp = log.table("vehicle_attitude_setpoint", 0).unwrap();
    let i = csv.n_rows() - 1;
    let c = |n: &str| csv.row(i).unwrap()[csv.index_of(n).unwrap()];
    let want = quat_zyx(c("roll_sp"), c("pitch_sp"), c("yaw_sp"));
    for (k, w) in want.iter().enumerate() {
        close(sp.row(i).unwrap()[1 + k], *w, "q_d");
    }
    let thrust = sp.row(i).unwrap()[sp.index_of("thrust_body[2]").unwrap()];
    let max = crate::Scenario::from_toml_str(
        "v.toml",
        &format!("name = \"v\"\n{HEAD}duration_s = 1.0\n{TABLES}"),
        Path::new("."),
    )
    .unwrap()
    .vehicle
    .max_thrust_n();
    close(thrust, -c("thrust_sp") / max, "thrust_body[2]");
    assert!(thrust < -0.2 && thrust > -0.8, "hover thrust {thrust}");

    let outputs = log.table("actuator_outputs", 0).unwrap();
    assert_eq!(outputs.column("noutputs").unwrap()[0], 4.0);
    assert_eq!(outputs.column("output[4]").unwrap()[0], 0.0);
    let status = log.table("vehicle_status", 0).unwrap();
    assert_eq!(status.n_rows(), 4, "at 0, 1, 2 and 3 s");
    assert_eq!(status.column("arming_state").unwrap(), vec![2.0; 4]);
    assert_eq!(status.column("nav_state").unwrap(), vec![14.0; 4]);
    assert_eq!(status.column("system_type").unwrap(), vec![2.0; 4]);
    let land = log.table("vehicle_land_detected", 0).unwrap();
    assert_eq!(land.column("landed").unwrap(), vec![0.0; 4], "airborne");
    let local = log.table("vehicle_local_position", 0).unwrap();
    assert!(local.column("xy_valid").unwrap().iter().all(|v| *v == 1.0));
    close(local.column("dist_bottom").unwrap()[0], 2.0, "dist_bottom");

    assert_eq!(log.start_timestamp_us(), START_US);
    assert_eq!(log.info_text("sys_name"), Some("rotorlab"));
    assert_eq!(log.info_text("vehicle_name"), Some("iris-plus"));
    assert_eq!(log.info_text("scenario_name"), Some("ulog-step"));
    assert_eq!(log.info_text("ver_sw"), Some(env!("CARGO_PKG_VERSION")));
    assert_eq!(log.info().get("seed"), Some(&UlogValue::UInt(1)));
    assert_eq!(log.info_text("sys_uuid").map(str::len), Some(16));
    assert_eq!(log.parameter("MAV_TYPE"), Some(2.0));
    let m = &log.messages()[0];
    assert_eq!(m.level, LogLevel::Info);
    assert_eq!(m.timestamp_us, START_US);
    assert!(m.text.contains("ulog-step"), "{}", m.text);
}

/// The rate level: `vehicle_rates_setpoint` carries `p_sp, q_sp, r_sp`; without a
/// position controller there are no position or attitude setpoint topics.
#[test]
fn rate_run_has_the_rates_setpoint() {
    let (csv, log) = fly(
        "ulog-rate",
        "duration_s = 1.0\n",
        "[initial]\nposition_m = [0, 0, -5]\n[[setpoint]]\nt_s = 0.0\nlevel = \"rate\"\nrate_frd_deg_s = [0, 0, 30]\nthrust_n = 13.5724036\n",
    );
    let pairs = [("roll", "p_sp"), ("pitch", "q_sp"), ("yaw", "r_sp")];
    compare(&log, &csv, "vehicle_rates_setpoint", &pairs);
    strictly_increasing(&log, "vehicle_rates_setpoint");
    let yaw = log.table("vehicle_rates_setpoint", 0).unwrap();
    close(
        yaw.column("yaw").unwrap()[50],
        30f64.to_radians(),
        "yaw rate",
    );
    let names: Vec<String> = log.topics().into_iter().map(|t| t.name).collect();
    let has_position = csv.index_of("x_sp").is_some();
    assert_eq!(
        names.iter().any(|n| n == "vehicle_attitude_setpoint"),
        has_position
    );
}

/// A take-off from the ground: landed at first, then airborne, with the take-off time
/// of `vehicle_status` at the first airborne row.
#[test]
fn take_off_is_detected() {
    let (csv, log) = fly(
        "ulog-takeoff",
        "duration_s = 4.0\n",
        "[initial]\nposition_m = [0, 0, 0]\n[[setpoint]]\nt_s = 0.5\nposition_m = [0, 0, -2]\n",
    );
    let land = log.table("vehicle_land_detected", 0).unwrap();
    let landed = land.column("landed").unwrap();
    assert_eq!(landed[0], 1.0, "on the ground at t = 0");
    assert_eq!(land.column("ground_contact").unwrap()[0], 1.0);
    assert_eq!(*landed.last().unwrap(), 0.0, "in the air at the end");
    let ts = log.timestamps_us("vehicle_land_detected", 0).unwrap();
    let lift = landed.iter().position(|v| *v == 0.0).unwrap();
    let t_lift = (ts[lift] - START_US) as f64 * 1e-6;
    let z = csv.column("z").unwrap();
    // Not landed once climbing faster than LANDED_SPEED_M_S or higher than the
    // contact tolerance (the feet are at or below the centre of mass).
    assert!(t_lift > 0.5 && t_lift < 4.0, "lift-off at {t_lift} s");
    let row = (t_lift * 100.0).round() as usize;
    let vz = csv.column("vz").unwrap();
    assert!(z[row] < 0.0 && (z[row] < -CONTACT_TOLERANCE_M || vz[row] < -LANDED_SPEED_M_S));
    assert!(
        z[row - 1] > -CONTACT_TOLERANCE_M,
        "on the ground before: z = {}",
        z[row - 1]
    );
    assert_eq!(landed[lift - 1], 1.0);
    let status = log.table("vehicle_status", 0).unwrap();
    let takeoff = status.column("takeoff_time").unwrap();
    assert_eq!(takeoff[0], 0.0);
    assert_eq!(*takeoff.last().unwrap(), ts[lift] as f64);
}

/// The memory estimate counts the topics written per row and refuses above the limit.
#[test]
fn memory_estimate_and_limit() {
    let text = format!("name = \"m\"\n{HEAD}duration_s = 10.0\n{TABLES}");
    let s = Scenario::from_toml_str("m.toml", &text, Path::new(".")).unwrap();
    let layout = crate::run::log_layout(&s);
    // A hovering cascade: attitude, rates, local position, two position setpoint
    // topics, the attitude setpoint, actuator outputs and one for status and land.
    assert_eq!(messages_per_row(&layout), 8);
    let rows = crate::limits::log_rows(&s);
    assert_eq!(rows, 1002);
    assert_eq!(
        estimated_memory_bytes(&s),
        1002 * 8 * PEAK_BYTES_PER_MESSAGE
    );
    assert!(check_memory(&s, 4.0).is_ok());
    let e = check_memory(&s, 1.0).unwrap_err().to_string();
    assert!(e.contains("about 3 MB") && e.contains("--ulog"), "{e}");
    // The file itself is smaller than the estimate.
    let mut export = UlogExport::new(&s).unwrap();
    crate::batch::run_to(&s, &mut export).unwrap();
    let bytes = export.to_bytes().unwrap().len() as u64;
    assert!(bytes < estimated_memory_bytes(&s) / 3, "{bytes} bytes");
}

#[test]
fn timestamps_and_setpoint_quaternions() {
    assert_eq!(UlogExport::timestamp_us(0.0), START_US);
    assert_eq!(UlogExport::timestamp_us(0.01), START_US + 10_000);
    assert_eq!(UlogExport::timestamp_us(-1.0), START_US);
    assert_eq!(UlogExport::timestamp_us(f64::NAN), START_US);
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let q = quat_zyx(0.0, 0.0, std::f64::consts::FRAC_PI_2);
    for (got, want) in q.iter().zip([h, 0.0, 0.0, h]) {
        assert!((got - want).abs() < 1e-15, "{q:?}");
    }
    assert!(quat_zyx(0.1, f64::NAN, 0.0).iter().all(|v| v.is_nan()));
    assert_eq!(thrust_body(5.0, 20.0), [0.0, 0.0, -0.25]);
    assert!(thrust_body(f64::NAN, 20.0).iter().all(|v| v.is_nan()));
    assert_eq!(topics::mav_type(6), 13);
}
