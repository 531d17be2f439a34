//! `rotorlab serve SCENARIO --ardupilot-json ADDR --log DIR` end to end: a scripted
//! ArduPilot peer (16-channel servo packets, `libraries/SITL/SIM_JSON.h` layout) flies
//! `scenarios/sitl-iris.toml` for 600 frames at 1200 Hz with the motors at 1000 µs, a
//! restart, then goes quiet; the command prints its start, restart and idle lines,
//! exits 0 and leaves the first run's log.csv in DIR and the second's in DIR/restart-1.
//! Sockets are on 127.0.0.1, every read times out after 5 s, and the process is killed
//! after 60 s, so the test cannot hang.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::net::UdpSocket;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn servo_packet(frame: u32, pwm_us: u16) -> Vec<u8> {
    let mut b = Vec::with_capacity(40);
    b.extend_from_slice(&18458u16.to_le_bytes());
    b.extend_from_slice(&1200u16.to_le_bytes());
    b.extend_from_slice(&frame.to_le_bytes());
    for ch in 0..16 {
        b.extend_from_slice(&(if ch < 4 { pwm_us } else { 0 }).to_le_bytes());
    }
    b
}

/// The state reply to `frame`, sent until one arrives (the server may still be
/// binding when the first packet goes out; a retry is what ArduPilot does too). Once
/// a reply has arrived the read timeout is 5 s, so later frames are sent once.
fn exchange(peer: &UdpSocket, frame: u32) -> serde_json::Value {
    let mut buf = [0u8; 2048];
    for _ in 0..100 {
        peer.send(&servo_packet(frame, 1000)).unwrap();
        if let Ok(n) = peer.recv(&mut buf) {
            let text = std::str::from_utf8(&buf[..n]).unwrap();
            peer.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
            return serde_json::from_str(text.trim()).unwrap();
        }
        // Refused (nothing bound yet) or no reply: wait a little before resending.
        std::thread::sleep(Duration::from_millis(50));
    }
    panic!("no reply to frame {frame}");
}

#[test]
fn serve_flies_restarts_idles_and_writes_the_logs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sitl");
    // An ephemeral port for the server: bound here, released, handed to the command.
    let port = UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let addr = format!("127.0.0.1:{port}");
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args([
            "serve",
            root.join("scenarios/sitl-iris.toml").to_str().unwrap(),
            "--ardupilot-json",
            &addr,
            "--log",
            out.to_str().unwrap(),
            "--idle-timeout-s",
            "0.5",
        ])
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
    peer.connect(&addr).unwrap();
    peer.set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    // Motors at 1000 µs (idle speed, far below hover): the IRIS+ stays on the ground,
    // its accelerometer reading the ground's support, (0, 0, −g) within 1e-6 m/s².
    for k in 0..600 {
        let v = exchange(&peer, k);
        let a = &v["imu"]["accel_body"];
        assert!(
            (a[2].as_f64().unwrap() + 9.80665).abs() < 1e-6,
            "frame {k}: {v}"
        );
        assert!(v["position"][2].as_f64().unwrap().abs() < 1e-9, "{v}");
    }
    // ArduPilot restarts: frame 0 again, then 240 frames (0.2 s).
    for k in 0..240 {
        let v = exchange(&peer, k);
        let t = v["timestamp"].as_f64().unwrap();
        assert!((t - f64::from(k + 1) / 1200.0).abs() < 1e-9, "{t}");
    }
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("serve did not end after going idle");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    assert!(status.success(), "{stderr}");
    for line in [
        "start: ArduPilot at 127.0.0.1:",
        "restart: ",
        "idle: ",
        "served 840 frames",
    ] {
        assert!(stderr.contains(line), "`{line}` in:\n{stderr}");
    }
    // 100 Hz logs: 600 frames of 1/1200 s = 0.5 s → 50 rows (+ header); 240 → 20.
    let rows = |p: &Path| std::fs::read_to_string(p).unwrap().lines().count() - 1;
    assert_eq!(rows(&out.join("log.csv")), 50, "{stderr}");
    assert_eq!(rows(&out.join("restart-1/log.csv")), 20, "{stderr}");
}

/// A bad address or idle timeout is one `error:` line and a non-zero exit, before
/// anything is bound.
#[test]
fn serve_refuses_bad_arguments() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let scenario = root.join("scenarios/sitl-iris.toml");
    for extra in [
        vec!["--ardupilot-json", "localhost"],
        vec!["--ardupilot-json", "127.0.0.1:0", "--idle-timeout-s", "0"],
        vec!["--ardupilot-json", "127.0.0.1:0", "--motor-map", "1,2,2,3"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
            .arg("serve")
            .arg(&scenario)
            .args(&extra)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra:?}");
        assert!(
            err.starts_with("error: ") && err.lines().count() == 1,
            "{err}"
        );
    }
}
