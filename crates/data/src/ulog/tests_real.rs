//! The reader on three real PX4 logs in `../shared/data/ulog/` (skipped, with a
//! note, where that directory is absent). Every expected number was read from the
//! same files with pyulog 1.2 (`ulog_info`, `ulog_messages`, `ulog_params` and its
//! Python API), independently of this reader.

use std::path::PathBuf;

use super::*;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/ulog")
}

fn load(name: &str) -> Option<Ulog> {
    let path = dir().join(name);
    if !path.is_file() {
        eprintln!(
            "skipped: {} is absent (the shared ULog samples are not checked out)",
            path.display()
        );
        return None;
    }
    Some(Ulog::read(&path).unwrap())
}

fn column(log: &Ulog, topic: &str, name: &str) -> Vec<f64> {
    log.table(topic, 0).unwrap().column(name).unwrap()
}

/// Intervals `[t_start, t_end]` \[s\] over which `pred(value)` holds, from the
/// samples of a state topic (each state lasts until the next sample that changes it;
/// a state still on at the end lasts to the last sample).
fn intervals(t: &[f64], v: &[f64], pred: impl Fn(f64) -> bool) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for (ti, vi) in t.iter().zip(v) {
        match (start, pred(*vi)) {
            (None, true) => start = Some(*ti),
            (Some(s), false) => {
                out.push((s, *ti));
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(last)) = (start, t.last()) {
        out.push((s, *last));
    }
    out
}

fn airborne(log: &Ulog) -> Vec<(f64, f64)> {
    let t = column(log, "vehicle_land_detected", TIME_COLUMN);
    intervals(&t, &column(log, "vehicle_land_detected", "landed"), |v| {
        v == 0.0
    })
}

fn armed(log: &Ulog) -> Vec<(f64, f64)> {
    // vehicle_status.arming_state: 2 = ARMED (PX4's ARMING_STATE_ARMED).
    let t = column(log, "vehicle_status", TIME_COLUMN);
    intervals(&t, &column(log, "vehicle_status", "arming_state"), |v| {
        v == 2.0
    })
}

/// Topics with at least one message (what `ulog_info` lists).
fn with_data(log: &Ulog) -> Vec<Topic> {
    log.topics()
        .into_iter()
        .filter(|t| t.n_messages > 0)
        .collect()
}

/// Interval lists equal within 1 µs (times are µs counts scaled to seconds).
fn assert_close(got: &[(f64, f64)], want: &[(f64, f64)]) {
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-6 && (g.1 - w.1).abs() < 1e-6,
            "{got:?} vs {want:?}"
        );
    }
}

fn count(log: &Ulog, topic: &str) -> usize {
    log.topic(topic, 0).map_or(0, |t| t.n_messages)
}

#[test]
fn sample_a_real_board_never_armed() {
    let Some(log) = load("sample.ulg") else {
        return;
    };
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(log.version(), 0);
    assert_eq!(log.topics().len(), 43, "subscriptions");
    assert_eq!(with_data(&log).len(), 15);
    assert_eq!(
        (log.start_timestamp_us(), log.last_timestamp_us()),
        (112_500_176, 181_493_506)
    );
    assert!((log.duration_s() - 68.993_33).abs() < 1e-9);
    assert_eq!(log.info_text("ver_hw"), Some("AUAV_X21"));
    assert_eq!(log.info().len(), 4);
    assert_eq!(log.parameters().len(), 493);
    assert_eq!(log.parameter("MC_ROLLRATE_P"), Some(f64::from(0.14f32)));
    assert_eq!(log.parameter("SYS_AUTOSTART"), Some(10020.0));
    let changed = log.changed_parameters();
    assert_eq!(changed.len(), 6);
    assert_eq!(
        (changed[0].timestamp_us, changed[0].name.as_str()),
        (158_196_367, "COM_AUTOS_PAR")
    );
    assert_eq!(changed[1].value, UlogValue::Float(1.0));
    let m = log.messages();
    assert_eq!(m.len(), 4);
    assert_eq!(
        (m[0].timestamp_us, m[0].level, m[0].tag),
        (158_215_813, LogLevel::Error, None)
    );
    assert_eq!(m[0].text, "[sensors] no barometer found on /dev/baro0 (2)");
    let d: Vec<_> = log.dropouts().iter().map(|d| d.duration_ms).collect();
    assert_eq!(d, [0, 26, 31, 62]);
    assert_eq!(count(&log, "vehicle_attitude"), 6461);
    assert_eq!(count(&log, "sensor_combined"), 17070);
    let t = log.table("vehicle_rates_setpoint", 0).unwrap();
    assert_eq!(t.columns(), ["t_s", "roll", "pitch", "yaw", "thrust"]);
    let row = t.row(10).unwrap();
    assert_eq!(row[0], 112.747_586);
    assert_eq!(row[1] as f32, -0.333_109_32);
    // Never armed: arming_state is 0 (INIT) in all 294 messages; no land detector logged.
    assert!(armed(&log).is_empty());
    assert!(
        column(&log, "vehicle_status", "arming_state")
            .iter()
            .all(|v| *v == 0.0)
    );
    assert_eq!(
        count(&log, "vehicle_land_detected"),
        0,
        "subscribed, never logged"
    );
}

#[test]
fn sample_log_small_a_one_second_hop() {
    let Some(log) = load("sample_log_small.ulg") else {
        return;
    };
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    let topics = with_data(&log);
    assert_eq!(topics.len(), 70);
    let mut names: Vec<_> = topics.iter().map(|t| t.name.as_str()).collect();
    names.dedup();
    assert_eq!(names.len(), 55);
    // The `mission` topic's one message is stamped 1194.367328 s; ulog_info's
    // duration (1174.058 s) counts it, the periodic topics span 6.5 s.
    assert!((log.duration_s() - 1_174.058_246).abs() < 1e-9);
    assert_eq!(log.info_text("ver_hw"), Some("CUBEPILOT_CUBEORANGE"));
    assert_eq!(
        log.info().get("ver_sw_release"),
        Some(&UlogValue::UInt(17_498_624))
    );
    assert_eq!(log.multi_info().len(), 3);
    assert_eq!(log.parameters().len(), 980);
    assert_eq!(log.parameter("IMU_GYRO_RATEMAX"), Some(400.0));
    assert_eq!(log.parameter("MPC_THR_HOVER"), Some(f64::from(0.45f32)));
    assert_eq!(log.sync_count(), 12);
    assert_eq!(log.dropouts()[0].duration_ms, 30);
    let texts: Vec<_> = log.messages().iter().map(|m| m.text.as_str()).collect();
    assert_eq!(
        texts,
        [
            "[commander] Takeoff detected",
            "[commander] Landing detected",
            "[commander] Disarmed by landing"
        ]
    );
    let av = log.topic("vehicle_angular_velocity", 0).unwrap();
    assert_eq!(av.n_messages, 1812);
    // 28 bytes logged (ulog_info's size) + 4 bytes of trailing padding in the format.
    assert_eq!(av.message_size, 32);
    let t = log.table("vehicle_angular_velocity", 0).unwrap();
    assert_eq!(
        t.columns(),
        ["t_s", "timestamp_sample", "xyz[0]", "xyz[1]", "xyz[2]"]
    );
    assert_eq!(t.row(10).unwrap()[0], 20.522_642);
    assert_eq!(t.row(10).unwrap()[1], 20_522_235.0);
    assert_eq!(t.row(10).unwrap()[2] as f32, 0.003_029_006_3);
    assert_eq!(log.topic("actuator_outputs", 1).unwrap().n_messages, 65);
    // Armed 20.220673 → 25.829736 s; airborne (landed = 0) 22.673775 → 23.822439 s.
    assert_close(&armed(&log), &[(20.220_673, 25.829_736)]);
    let air = airborne(&log);
    assert_close(&air, &[(22.673_775, 23.822_439)]);
    assert!((air[0].1 - air[0].0 - 1.148_664).abs() < 1e-9);
}

#[test]
fn sample_px4_events_sitl_flies_eleven_seconds() {
    let Some(log) = load("sample_px4_events.ulg") else {
        return;
    };
    assert!(log.warnings().is_empty(), "{:?}", log.warnings());
    assert_eq!(with_data(&log).len(), 69);
    assert!((log.duration_s() - 31.136).abs() < 1e-9);
    assert_eq!(log.info_text("ver_hw"), Some("PX4_SITL"));
    assert_eq!(log.flag_bits().map(|f| f.compat[0]), Some(1));
    assert_eq!(log.parameters().len(), 875);
    assert_eq!(log.parameter("IMU_GYRO_RATEMAX"), Some(800.0));
    assert_eq!(log.parameter("MC_ROLLRATE_K"), Some(f64::from(1.05f32)));
    let q = log.default_parameters();
    assert_eq!(q.iter().filter(|p| p.system_default).count(), 62);
    assert_eq!(q.iter().filter(|p| p.config_default).count(), 26);
    assert_eq!(log.multi_info()["excluded_optional_topics"].len(), 40);
    assert_eq!(log.messages().len(), 18);
    assert_eq!(
        log.messages()[9].text,
        "[commander] Armed by internal command\t"
    );
    assert_eq!(log.messages()[9].timestamp_us, 1_710_773_365_282_000);
    assert_eq!(count(&log, "vehicle_torque_setpoint"), 1558);
    assert_eq!(count(&log, "vehicle_rates_setpoint"), 1548);
    let t = log.table("vehicle_torque_setpoint", 0).unwrap();
    let row = t.row(10).unwrap();
    assert_eq!(row[0], 1_710_773_350.534);
    assert_eq!(row[2] as f32, -0.002_849_232_6);
    let fields = &log.topic("vehicle_rates_setpoint", 0).unwrap().fields;
    assert_eq!(
        fields
            .last()
            .map(|f| (f.name.as_str(), f.type_name.as_str())),
        Some(("reset_integral", "bool"))
    );
    assert_close(&armed(&log), &[(1_710_773_365.282, 1_710_773_380.486)]);
    let air = airborne(&log);
    assert_close(&air, &[(1_710_773_367.086, 1_710_773_378.478)]);
    assert!((air[0].1 - air[0].0 - 11.392).abs() < 1e-6);
}

/// A real log cut at any of a few points reads without error; the cut is a
/// warning and every message before it is kept.
#[test]
fn truncated_real_log_keeps_what_came_before() {
    let path = dir().join("sample_log_small.ulg");
    let Ok(bytes) = std::fs::read(&path) else {
        eprintln!("skipped: {} is absent", path.display());
        return;
    };
    let full = Ulog::from_bytes(&bytes).unwrap();
    let n_full = full.topic("sensor_combined", 0).unwrap().n_messages;
    for cut in [bytes.len() - 1, bytes.len() / 2 + 7, bytes.len() / 3] {
        let log = Ulog::from_bytes(&bytes[..cut]).unwrap();
        assert_eq!(log.warnings().len(), 1, "{:?}", log.warnings());
        assert!(
            log.warnings()[0].contains("cut off")
                || log.warnings()[0].contains("inside a message header")
        );
        let n = log.topic("sensor_combined", 0).map_or(0, |t| t.n_messages);
        assert!(n <= n_full && n > 0, "{n}");
        // The kept messages are the first ones of the full log, unchanged.
        let a = log.table("sensor_combined", 0).unwrap();
        let b = full.table("sensor_combined", 0).unwrap();
        assert_eq!(a.row(n - 1), b.row(n - 1));
    }
}
