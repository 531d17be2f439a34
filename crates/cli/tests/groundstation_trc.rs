//! `rotorlab groundstation` flies `rotorlab serve --mavlink` with seed 001's TRC on
//! simulated motion capture through RC overrides (both built binaries, no Python):
//! take-off, 1 m/s forward for 6 s, stop, return, land.
#![allow(clippy::expect_used, clippy::unwrap_used)]

mod peers;

use std::process::{Command, Stdio};
use std::time::Duration;

use peers::{Log, finish_serve, repo, serve};

/// Fly `scenario` with the ground station against `rotorlab serve --mavlink` at 3×;
/// the ground station's stderr and both logs.
fn fly(scenario: &str, dir: &std::path::Path) -> (String, Log, Log) {
    let gs_log = dir.join("gs");
    let veh_log = dir.join("vehicle");
    // A free UDP port for the ground station to listen on.
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let gs = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args([
            "groundstation",
            scenario,
            "--connect",
            &format!("udpin:127.0.0.1:{port}"),
            "--log",
            gs_log.to_str().unwrap(),
        ])
        .current_dir(repo())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let vehicle = serve(
        "scenarios/mavlink-iris.toml",
        &format!("udpout:127.0.0.1:{port}"),
        &[
            "--speed",
            "3",
            "--idle-timeout-s",
            "2",
            "--log",
            veh_log.to_str().unwrap(),
        ],
    );
    let (gs_ok, gs_err) = finish_serve(gs, Duration::from_secs(240));
    let (veh_ok, veh_err) = finish_serve(vehicle, Duration::from_secs(60));
    assert!(gs_ok, "groundstation failed: {gs_err}\nvehicle: {veh_err}");
    assert!(veh_ok, "serve failed: {veh_err}");
    assert!(gs_err.contains("landed and disarmed"), "{gs_err}");
    (
        gs_err,
        Log::read(&gs_log.join("log.csv")),
        Log::read(&veh_log.join("log.csv")),
    )
}

#[test]
fn the_ground_station_flies_the_trc_through_rc_overrides() {
    let dir = tempfile::tempdir().unwrap();
    let (gs_err, log, vlog) = fly("scenarios/seed001-groundstation-trc.toml", dir.path());
    assert!(!gs_err.contains("safety switch"), "{gs_err}");
    let (t, vx, z) = (log.col("t_loop"), log.col("vx"), log.col("z"));
    // 1 m/s commanded from 2 s to 8 s: the TRC's command filter (τ = 0.7 s) settles in
    // about 3τ; from 5 s to 8 s the captured forward speed stays within 0.15 m/s of it.
    let cruise: Vec<f64> = t
        .iter()
        .zip(&vx)
        .filter(|(t, _)| **t > 5.0 && **t < 8.0)
        .map(|(_, v)| *v)
        .collect();
    assert!(cruise.len() > 250);
    for v in &cruise {
        assert!((v - 1.0).abs() < 0.15, "forward speed {v} m/s in cruise");
    }
    // The vertical channel holds the take-off altitude (1.5 m) within 0.2 m.
    for z in &z {
        assert!((z + 1.5).abs() < 0.2, "altitude {} m", -z);
    }
    // After the stop the speed decays: below 0.15 m/s over the last 3 s.
    for (t, v) in t.iter().zip(&vx) {
        if *t > 11.0 {
            assert!(v.abs() < 0.15, "speed {v} m/s at {t} s after the stop");
        }
    }
    // The vehicle's log: landed at home after the return.
    let (x, y, zz) = (vlog.col("x"), vlog.col("y"), vlog.col("z"));
    let n = x.len() - 1;
    assert!(
        x[n].hypot(y[n]) < 0.5 && zz[n].abs() < 0.05,
        "landed at ({}, {}, {})",
        x[n],
        y[n],
        zz[n]
    );
}

#[test]
fn a_motion_capture_dropout_trips_the_safety_switch_and_the_loop_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let text =
        std::fs::read_to_string(repo().join("scenarios/seed001-groundstation-trc.toml")).unwrap();
    let text = text.replace(
        "position_noise_m = 0.001",
        "position_noise_m = 0.001\ndropouts = [[6.0, 6.6]]",
    );
    let path = dir.path().join("dropout.toml");
    std::fs::write(&path, text).unwrap();
    let (gs_err, log, _) = fly(path.to_str().unwrap(), dir.path());
    let lost = gs_err
        .find("safety switch: motion capture lost")
        .expect("the switch tripped");
    let back = gs_err
        .find("motion capture good again")
        .expect("the loop resumed");
    assert!(lost < back, "{gs_err}");
    let (t, safety, vx) = (log.col("t_loop"), log.col("safety"), log.col("vx"));
    // Last capture before the dropout at 5.99 s; silent for more than 0.2 s (the
    // timeout) + 0.01 s (latency): the switch is on from 6.21 s to the first capture
    // after it (6.6 s + 0.01 s latency).
    for (t, s) in t.iter().zip(&safety) {
        if *t > 6.25 && *t < 6.6 {
            assert_eq!(*s, 1.0, "safety at {t} s");
        }
        if *t < 6.15 || *t > 6.65 {
            assert_eq!(*s, 0.0, "safety at {t} s");
        }
    }
    // Resumed with the velocity across the gap: no transient beyond 1.3 m/s, and back
    // within 0.15 m/s of the 1 m/s command from 7 s to 8 s.
    for (t, v) in t.iter().zip(&vx) {
        if *t > 6.6 && *t < 8.0 {
            assert!(*v < 1.3, "{v} m/s at {t} s");
        }
        if *t > 7.0 && *t < 8.0 {
            assert!((v - 1.0).abs() < 0.15, "{v} m/s at {t} s");
        }
    }
}

#[test]
fn a_sweep_injected_on_the_pitch_channel_is_identified_from_the_ground_station_log() {
    let dir = tempfile::tempdir().unwrap();
    let (_, log, _) = fly("scenarios/seed001-groundstation-sweep.toml", dir.path());
    // The log carries the injection beside the channel it was added to.
    let inj = log.col("inj_pitch_us");
    let peak = inj.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!((peak - 120.0).abs() < 1.0, "sweep peak {peak} µs");
    let out = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args([
            "identify",
            "freq",
            dir.path().join("gs/log.csv").to_str().unwrap(),
            "--time",
            "t_loop",
            "--input",
            "rc_pitch_us",
            "--output",
            "pitch",
            "--out",
            dir.path().join("frf").to_str().unwrap(),
        ])
        .current_dir(repo())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The stick-to-pitch response is coherent (γ² ≥ 0.6) from 1 to 10 rad/s.
    let frf = Log::read(&dir.path().join("frf/frf.csv"));
    for (w, c) in frf.col("omega_rad_s").iter().zip(frf.col("coherence")) {
        if (1.0..=10.0).contains(w) {
            assert!(c >= 0.6, "coherence {c} at {w} rad/s");
        }
    }
}

#[test]
fn the_ground_station_flies_dynamic_inversion_and_goes_home() {
    let dir = tempfile::tempdir().unwrap();
    let (_, log, _) = fly("scenarios/seed001-groundstation-dyninv.toml", dir.path());
    let (t, y, z, vy) = (log.col("t_loop"), log.col("y"), log.col("z"), log.col("vy"));
    // The pilot's 0.5 m/s east from 2 s to 8 s: within 0.1 m/s of it from 4 s to 8 s.
    for (t, v) in t.iter().zip(&vy) {
        if *t > 4.0 && *t < 8.0 {
            assert!((v - 0.5).abs() < 0.1, "east speed {v} m/s at {t} s");
        }
    }
    // Position hold, then Go Home at 12 s from about 3 m east: the lightly damped
    // return (seed 001 §5.3) overshoots home by less than a quarter of the distance
    // and ends within 0.5 m of it.
    let out = y
        .iter()
        .zip(&t)
        .filter(|(_, t)| **t > 11.0 && **t < 12.0)
        .map(|(y, _)| *y)
        .fold(0.0f64, f64::max);
    assert!(out > 2.5, "{out} m east before Go Home");
    let under = y
        .iter()
        .zip(&t)
        .filter(|(_, t)| **t > 12.0)
        .map(|(y, _)| *y)
        .fold(0.0f64, f64::min);
    assert!(under > -0.25 * out, "overshoot {under} m past home");
    assert!(
        y.last().unwrap().abs() < 0.5,
        "{} m from home at the end",
        y.last().unwrap()
    );
    // Dynamic inversion holds the altitude: within 0.1 m of 1.5 m throughout.
    for z in &z {
        assert!((z + 1.5).abs() < 0.1, "altitude {} m", -z);
    }
}
