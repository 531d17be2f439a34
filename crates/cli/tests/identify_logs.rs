//! `rotorlab identify tf` on flight logs: the shared PX4 logs (`../shared/data/ulog/`) are
//! each refused before any estimate with the reason of `rotorlab_sysid::log_check` (they are
//! not part of the repository; each of those tests prints a note and skips when they are
//! absent), and a synthetic log written with `UlogWriter` is identified or refused.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

mod identify_common;

use identify_common::*;
use std::path::{Path, PathBuf};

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
    // The log has no vehicle_angular_velocity; that it never flew is still the reason given
    // (over vehicle_status's own span).
    let e = refused(
        &log,
        "actuator_controls_0.control[0]",
        "vehicle_angular_velocity.xyz[0]",
    );
    assert!(
        e.starts_with(
            "error: sample.ulg: never armed (vehicle_status.arming_state is 0 throughout 68.8 s)"
        ),
        "{e}"
    );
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

/// A synthetic flight log: armed from 5 s to 105 s, airborne from 8 s to 102 s when
/// `airborne`, a 90 s sweep (0.5–25 rad/s) from 10 s in `vehicle_torque_setpoint.xyz[0]`
/// at 100 Hz, and the roll rate of `36/(s² + 6s + 36) e^{−0.04s}` with uniform noise of
/// σ = 0.005 rad/s (about a tenth of its RMS) in
/// `vehicle_angular_velocity.xyz[0]` at 200 Hz (stamps 2.5 ms off the input's); a text
/// message stamped at 5000 s stretches the log's duration far past the data.
fn synthetic_log(path: &Path, airborne: bool) {
    use rotorlab_data::ulog::{LogLevel, TopicDef, UlogWriter};
    use rotorlab_lti::{Domain, TransferFunction};
    use rotorlab_sysid::signal::{SweepParams, TischlerSweep};
    let sweep = TischlerSweep::new(SweepParams {
        omega_min_rad_s: 0.5,
        omega_max_rad_s: 25.0,
        t_fade_s: 5.0,
        amplitude: 0.1,
        ..SweepParams::default()
    })
    .unwrap();
    let fine = 0.001;
    let u: Vec<f64> = (0..=110_000)
        .map(|k| sweep.value(k as f64 * fine - 10.0))
        .collect();
    let plant = TransferFunction::new(vec![36.0], vec![1.0, 6.0, 36.0], Domain::Continuous)
        .unwrap()
        .with_delay(0.04)
        .unwrap();
    let y = rotorlab_sysid::simulate_tf(&plant, fine, &u).unwrap();
    let sigma = 0.005;
    let mut w = UlogWriter::new(0);
    let st = w
        .add_topic(
            TopicDef::parse("vehicle_status:uint64_t timestamp;uint8_t arming_state;").unwrap(),
            0,
        )
        .unwrap();
    let ld = w
        .add_topic(
            TopicDef::parse("vehicle_land_detected:uint64_t timestamp;bool landed;").unwrap(),
            0,
        )
        .unwrap();
    let ts = w
        .add_topic(
            TopicDef::parse("vehicle_torque_setpoint:uint64_t timestamp;float[3] xyz;").unwrap(),
            0,
        )
        .unwrap();
    let av = w
        .add_topic(
            TopicDef::parse("vehicle_angular_velocity:uint64_t timestamp;float[3] xyz;").unwrap(),
            0,
        )
        .unwrap();
    for k in 0..=220 {
        let t = k as f64 * 0.5;
        let armed = (5.0..105.0).contains(&t);
        w.push(st, (t * 1e6) as u64, &[if armed { 2.0 } else { 1.0 }])
            .unwrap();
        let flying = airborne && (8.0..102.0).contains(&t);
        w.push(
            ld,
            (t * 1e6) as u64 + 100,
            &[if flying { 0.0 } else { 1.0 }],
        )
        .unwrap();
    }
    for k in 0..11_000 {
        w.push(ts, k * 10_000, &[u[k as usize * 10], 0.0, 0.0])
            .unwrap();
    }
    let mut seed = 11u64;
    for k in 0..21_990 {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let n = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * 3f64.sqrt() * sigma;
        let i = k as usize * 5 + 2;
        w.push(av, i as u64 * 1000 + 500, &[y[i] + n, 0.0, 0.0])
            .unwrap();
    }
    w.log_message(LogLevel::Info, None, 5_000_000_000, "mission item reached")
        .unwrap();
    w.write(path).unwrap();
}

#[test]
fn a_synthetic_flight_with_a_sweep_is_identified() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("flight.ulg");
    synthetic_log(&log, true);
    let out = dir.path().join("id");
    let o = rotorlab(&[
        "identify",
        "tf",
        s(&log),
        "--input",
        "vehicle_torque_setpoint.xyz[0]",
        "--output",
        "vehicle_angular_velocity.xyz[0]",
        "--num",
        "0",
        "--den",
        "2",
        "--delay-max",
        "0.1",
        "--omega-min",
        "0.4",
        "--omega-max",
        "12",
        "--out",
        s(&out),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    // The segment is the airborne time (8–102 s, bounded by the data span, which ends with
    // the input at 109.99 s, not at the text message's 5000 s).
    assert!(
        o.stderr
            .contains("longest armed and airborne segment: 8.000–102.000 s (94.000 s)"),
        "{}",
        o.stderr
    );
    assert!(o.stdout.contains("(good: J ≤ 100)"), "{}", o.stdout);
    let file =
        rotorlab_lti::parse_model_file(&std::fs::read_to_string(out.join("model.toml")).unwrap())
            .unwrap();
    assert_eq!(file.input_labels, ["vehicle_torque_setpoint_xyz_0"]);
    let rotorlab_lti::Model::Tf(fit) = &file.model else {
        panic!("{:?}", file.model)
    };
    // ω_n within 3 % of 6 rad/s and the DC gain within 3 % of 1 (ULog stores floats in
    // single precision; the 10 ms input is interpolated onto the 5 ms grid).
    let den = fit.den();
    let wn = (den[2] / den[0]).sqrt();
    let gain = fit.num()[fit.num().len() - 1] / den[2];
    assert!(
        (wn / 6.0 - 1.0).abs() < 0.03 && (gain - 1.0).abs() < 0.03,
        "ω_n {wn}, gain {gain}"
    );
    // `identify freq` of the same log (instance 0 named explicitly) prints a usable band
    // covering 1–12 rad/s at least.
    let f = dir.path().join("f");
    let o = rotorlab(&[
        "identify",
        "freq",
        s(&log),
        "--input",
        "vehicle_torque_setpoint[0].xyz[0]",
        "--output",
        "vehicle_angular_velocity.xyz[0]",
        "--omega-min",
        "0.4",
        "--omega-max",
        "12",
        "--out",
        s(&f),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let band = o
        .stdout
        .lines()
        .find_map(|l| l.strip_prefix("usable band: "))
        .unwrap();
    let (lo, hi) = band
        .split_once(" rad/s")
        .unwrap()
        .0
        .split_once('–')
        .unwrap();
    let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
    assert!(lo <= 1.0 && hi >= 12.0 - 1e-9, "{band}");
    assert!(f.join("frf.csv").is_file() && f.join("bode.png").is_file());
    // A multi-instance the log does not have is named.
    let o = rotorlab(&[
        "identify",
        "freq",
        s(&log),
        "--input",
        "vehicle_torque_setpoint[1].xyz[0]",
        "--output",
        "vehicle_angular_velocity.xyz[0]",
        "--out",
        s(&dir.path().join("x")),
    ]);
    assert_eq!(
        o.stderr.trim(),
        "error: flight.ulg: --input: the log has no topic `vehicle_torque_setpoint` with multi_id 1"
    );
}

#[test]
fn a_flight_never_airborne_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("ground.ulg");
    synthetic_log(&log, false);
    let e = refused(
        &log,
        "vehicle_torque_setpoint.xyz[0]",
        "vehicle_angular_velocity.xyz[0]",
    );
    // Armed 5–105 s, clipped to the data span 0.0025–109.99 s: 100 s.
    assert!(e.contains("ground.ulg: armed for 100.0 s but never airborne (vehicle_land_detected.landed is never 0 while armed)"), "{e}");
    // Asking for a multi-instance the log does not have still gives the flight's reason.
    let o = rotorlab(&[
        "identify",
        "freq",
        s(&log),
        "--input",
        "vehicle_torque_setpoint[1].xyz[0]",
        "--output",
        "vehicle_angular_velocity.xyz[0]",
        "--out",
        s(&dir.path().join("x")),
    ]);
    assert!(
        o.stderr
            .starts_with("error: ground.ulg: armed for 100.0 s but never airborne"),
        "{}",
        o.stderr
    );
}
