//! `rotorlab serve --mavlink serial:PATH:BAUD` speaks MAVLink on a serial line (the
//! link of a radio or a USB cable): on a pseudo-terminal made by a Python standard
//! library peer, the vehicle's HEARTBEAT arrives.
#![allow(clippy::expect_used, clippy::unwrap_used)]

mod peers;

use std::time::Duration;

use peers::{Peer, finish_serve, python_with, serve};

#[test]
fn the_vehicle_sends_its_heartbeat_on_a_serial_line() {
    let Some(py) = python_with("pty") else {
        return;
    };
    let peer = Peer::start(&py, "serial_heartbeat.py", &[]);
    let line = peer.line_starting("PTY ", Duration::from_secs(20));
    let path = line.trim_start_matches("PTY ").trim().to_string();
    let vehicle = serve(
        "scenarios/mavlink-iris.toml",
        &format!("serial:{path}:57600"),
        &["--max-time-s", "3", "--speed", "1"],
    );
    let got = peer.line_starting("HEARTBEAT ", Duration::from_secs(30));
    // System 1 (the vehicle endpoint's id).
    assert_eq!(got.trim(), "HEARTBEAT 1");
    let (ok, err) = finish_serve(vehicle, Duration::from_secs(30));
    assert!(ok, "{err}");
    let (peer_ok, lines) = peer.finish(Duration::from_secs(10));
    assert!(peer_ok, "{lines:?}");
}
