//! MAVSDK-Python (3.x, with its `mavsdk_server`) flies `rotorlab serve --mavlink`
//! through its Action and Offboard plugins (`peers/mavsdk_flight.py`): health
//! checks, take-off altitude parameter, arm, take-off, offboard to a point, return
//! to launch, landing and disarm. The vehicle's log is checked against the flight.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

mod peers;

use std::time::Duration;

use peers::{Log, Peer, finish_serve, python_with, serve};

#[test]
fn mavsdk_action_and_offboard_fly_the_vehicle() {
    let Some(py) = python_with("mavsdk") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let log_dir = dir.path().join("log");
    let peer = Peer::start(&py, "mavsdk_flight.py", &["-3", "4", "-2.5"]);
    let port_line = peer.line_starting("PORT ", Duration::from_secs(60));
    let port = port_line.trim_start_matches("PORT ").trim();
    let server = serve(
        "scenarios/mavlink-iris.toml",
        &format!("udpout:127.0.0.1:{port}"),
        &[
            "--speed",
            "4",
            "--idle-timeout-s",
            "3",
            "--log",
            log_dir.to_str().unwrap(),
        ],
    );
    let (peer_ok, lines) = peer.finish(Duration::from_secs(300));
    let (serve_ok, serve_err) = finish_serve(server, Duration::from_secs(60));
    assert!(
        peer_ok,
        "the MAVSDK flight failed: {lines:?}\nserve: {serve_err}"
    );
    assert!(serve_ok, "rotorlab serve failed: {serve_err}");

    let log = Log::read(&log_dir.join("log.csv"));
    let (x, y, z) = (log.col("x"), log.col("y"), log.col("z"));
    // The offboard point (−3, 4, −2.5) m was reached within the script's 0.3 m.
    let closest = x
        .iter()
        .zip(&y)
        .zip(&z)
        .map(|((x, y), z)| ((x + 3.0).powi(2) + (y - 4.0).powi(2) + (z + 2.5).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 0.3, "closest approach to the point {closest} m");
    // Landed within NAV_ACC_RAD = 0.5 m of home, on the ground.
    let n = x.len() - 1;
    assert!(x[n].hypot(y[n]) < 0.5, "landed at ({}, {})", x[n], y[n]);
    assert!(z[n].abs() < 0.05, "final z {}", z[n]);
    // The flight modes went as MAVSDK asked: take-off, hold, offboard, hold, return.
    let order = [
        "mode TAKEOFF",
        "mode HOLD",
        "mode OFFBOARD",
        "mode RTL",
        "landed: disarmed",
    ];
    let mut at = 0;
    for o in order {
        let i = serve_err[at..]
            .find(o)
            .unwrap_or_else(|| panic!("no `{o}` after byte {at}: {serve_err}"));
        at += i + o.len();
    }
}
