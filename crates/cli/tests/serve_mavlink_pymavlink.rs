//! pymavlink flies `rotorlab serve --mavlink`: arm, take off to 2 m, OFFBOARD to a
//! local NED point, return to launch, land, automatic disarm
//! (`peers/pymavlink_flight.py`). The telemetry it received is checked against the
//! vehicle's own log, and the log against the flight that was asked for.
#![allow(clippy::expect_used, clippy::unwrap_used)]

mod peers;

use std::time::Duration;

use peers::{Log, Peer, finish_serve, python_with, serve};

#[test]
fn pymavlink_takes_off_flies_offboard_returns_and_lands() {
    let Some(py) = python_with("pymavlink") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let telemetry = dir.path().join("telemetry.csv");
    let log_dir = dir.path().join("log");
    let peer = Peer::start(
        &py,
        "pymavlink_flight.py",
        &[telemetry.to_str().unwrap(), "5", "3", "-2"],
    );
    let port_line = peer.line_starting("PORT ", Duration::from_secs(30));
    let port = port_line.trim_start_matches("PORT ").trim();
    let server = serve(
        "scenarios/mavlink-iris.toml",
        &format!("udpout:127.0.0.1:{port}"),
        &[
            "--speed",
            "4",
            "--idle-timeout-s",
            "2",
            "--log",
            log_dir.to_str().unwrap(),
        ],
    );
    let (peer_ok, lines) = peer.finish(Duration::from_secs(300));
    let (serve_ok, serve_err) = finish_serve(server, Duration::from_secs(60));
    assert!(
        peer_ok,
        "the pymavlink flight failed: {lines:?}\nserve: {serve_err}"
    );
    assert!(serve_ok, "rotorlab serve failed: {serve_err}");
    let summary: serde_json::Value =
        serde_json::from_str(lines.last().expect("summary line")).expect("summary JSON");

    let log = Log::read(&log_dir.join("log.csv"));
    let (x, y, z) = (log.col("x"), log.col("y"), log.col("z"));
    // The offboard point (5, 3, −2) m was reached: within the script's 0.3 m.
    let closest = x
        .iter()
        .zip(&y)
        .zip(&z)
        .map(|((x, y), z)| ((x - 5.0).powi(2) + (y - 3.0).powi(2) + (z + 2.0).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 0.3, "closest approach to the point {closest} m");
    // RTL climbs to RTL_RETURN_ALT = 10 m (higher than the 2 m flown), within 0.5 m.
    let top = z.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((top + 10.0).abs() < 0.5, "highest point z = {top} m");
    // Landed at home: the RTL lands within NAV_ACC_RAD = 0.5 m of it, on the ground.
    let n = x.len() - 1;
    assert!(x[n].hypot(y[n]) < 0.5, "landed at ({}, {})", x[n], y[n]);
    assert!(z[n].abs() < 0.05, "final z {}", z[n]);
    let max_alt = summary["max_alt_m"].as_f64().unwrap();
    assert!(
        (max_alt + top).abs() < 0.05,
        "telemetry max altitude {max_alt} vs log {top}"
    );

    // Every LOCAL_POSITION_NED sample matches the log at its time_boot_ms: the log is
    // at 50 Hz, speeds stay below 3 m/s, so interpolation errs by less than 2 cm.
    let text = std::fs::read_to_string(&telemetry).unwrap();
    let mut checked = 0;
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
        let t = v[0] / 1000.0;
        for (name, got) in [("x", v[1]), ("y", v[2]), ("z", v[3])] {
            let want = log.at(name, t);
            assert!(
                (got - want).abs() < 0.02,
                "telemetry {name} = {got} at t = {t} s, log {want}"
            );
        }
        checked += 1;
    }
    assert!(checked > 200, "only {checked} telemetry samples");
    assert!(serve_err.contains("landed: disarmed"), "{serve_err}");
}
