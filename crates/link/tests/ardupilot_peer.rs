//! A scripted ArduPilot JSON peer (written from `libraries/SITL/examples/JSON/readme.md`
//! and `libraries/SITL/SIM_JSON.h`: 40-byte servo packets, magic 18458, replies one
//! JSON line each) against the lockstep server on an ephemeral loopback port.
//!
//! The scenario: the IRIS+ at 2 m, rotors at their hover speeds, physics dt 1 ms; the
//! peer sends 500 Hz frames, so each frame is 2 physics steps (2 ms), with the hover
//! PWM of each rotor from the vehicle file's PWM map. Every socket read has a 5 s
//! timeout, and the server ends 300 ms after the last packet, so no test can hang.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use rotorlab_link::ardupilot_json::{
    Counters, Ended, Event, Lockstep, MotorMap, Server, ServerOptions, ServoPacket,
};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;
use serde_json::Value;

const RATE_HZ: u16 = 500;
const FRAME_S: f64 = 0.002;

fn scenario() -> Scenario {
    let text = "name = \"peer\"\nvehicle = \"iris-plus\"\nduration_s = 600.0\nseed = 3\n\
                [integration]\nmethod = \"rk4\"\ndt_s = 0.001\n\
                [initial]\nposition_m = [0.0, 0.0, -2.0]\n";
    Scenario::from_toml_str("peer.toml", text, std::path::Path::new(".")).unwrap()
}

/// The hover PWM of each rotor \[µs\], from the map's inverse at the initial rotor speeds.
fn hover_pwm(s: &Scenario) -> Vec<u16> {
    let m = MotorMap::for_vehicle(&s.vehicle, None).unwrap();
    let w = Lockstep::new(s, m.clone())
        .unwrap()
        .simulation()
        .truth()
        .omega_rad_s;
    (0..4)
        .map(|i| m.pwm_for_omega(i, w[i]).unwrap().round() as u16)
        .collect()
}

struct Peer {
    socket: UdpSocket,
    server: SocketAddr,
    pwm: Vec<u16>,
}

impl Peer {
    fn new(server: SocketAddr, pwm: Vec<u16>) -> Self {
        let socket = UdpSocket::bind("127.0.0.1:0").unwrap();
        socket
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        Self {
            socket,
            server,
            pwm,
        }
    }

    fn send_raw(&self, bytes: &[u8]) {
        self.socket.send_to(bytes, self.server).unwrap();
    }

    fn send(&self, frame: u32) {
        self.send_raw(&ServoPacket::new16(RATE_HZ, frame, &self.pwm).to_bytes());
    }

    /// The next reply as text and JSON (panics after the 5 s timeout).
    fn recv(&self) -> (String, Value) {
        let mut buf = [0u8; 2048];
        let (n, from) = self.socket.recv_from(&mut buf).expect("a reply within 5 s");
        assert_eq!(from, self.server, "the reply comes from the server's port");
        let text = String::from_utf8(buf[..n].to_vec()).unwrap();
        assert!(text.starts_with('\n') && text.ends_with('\n'), "{text:?}");
        let v: Value = serde_json::from_str(text.trim()).unwrap();
        (text, v)
    }

    fn exchange(&self, frame: u32) -> (String, Value) {
        self.send(frame);
        self.recv()
    }
}

fn t(v: &Value) -> f64 {
    v["timestamp"].as_f64().unwrap()
}

fn vec3(v: &Value, key: &str) -> [f64; 3] {
    let a = &v[key];
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

/// Run the server until it idles, in a scoped thread, with `script` as the peer.
/// Returns the counters, the run endings and the events.
fn with_server(script: impl FnOnce(&Peer)) -> (Counters, Vec<Ended>, Vec<Event>) {
    let s = scenario();
    let pwm = hover_pwm(&s);
    let options = ServerOptions {
        idle_timeout: Duration::from_millis(300),
        start_timeout: Some(Duration::from_secs(10)),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        let s = &s;
        // The simulation is not `Send`: the server is built on its own thread.
        let handle = scope.spawn(move || {
            let motors = MotorMap::for_vehicle(&s.vehicle, None).unwrap();
            let mut server = Server::bind(
                "127.0.0.1:0".parse().unwrap(),
                Lockstep::new(s, motors).unwrap(),
                options,
            )
            .unwrap();
            tx.send(server.local_addr().unwrap()).unwrap();
            let mut ends = Vec::new();
            let mut events = Vec::new();
            loop {
                let end = server.run(&mut NullSink, &mut |e| events.push(e)).unwrap();
                ends.push(end);
                if end == Ended::Idle {
                    return (server.counters(), ends, events);
                }
            }
        });
        let addr = rx.recv_timeout(Duration::from_secs(10)).unwrap();
        script(&Peer::new(addr, pwm));
        handle.join().unwrap()
    })
}

/// One reply per new frame, its timestamp one frame (2 ms) later each time (within
/// 1e-12 s); hovering at the hover PWM the vehicle stays at 2 m within 5 mm over
/// 0.4 s and the accelerometer reads the specific force (0, 0, −g) within
/// 0.05 m/s², the gyro within 0.1 rad/s of zero (the hover PWM is rounded to whole
/// µs as ArduPilot's are, which leaves a pitch acceleration of ≈ 0.13 rad/s²: 0.05 rad/s
/// after the 0.4 s); the quaternion is unit within 1e-12.
#[test]
fn one_reply_per_frame_and_hover_physics() {
    let (c, ends, events) = with_server(|p| {
        for k in 0..200u32 {
            let (_, v) = p.exchange(k);
            let want = f64::from(k + 1) * FRAME_S;
            assert!((t(&v) - want).abs() < 1e-12, "frame {k}: {}", t(&v));
            let pos = vec3(&v, "position");
            assert!((pos[2] + 2.0).abs() < 5e-3, "frame {k}: {pos:?}");
            let acc = vec3(&v["imu"], "accel_body");
            assert!(acc[0].abs() < 0.05 && acc[1].abs() < 0.05, "{acc:?}");
            assert!((acc[2] + 9.80665).abs() < 0.05, "{acc:?}");
            let gyro = vec3(&v["imu"], "gyro");
            assert!(gyro.iter().all(|g| g.abs() < 0.1), "{gyro:?}");
            let q: Vec<f64> = (0..4)
                .map(|i| v["quaternion"][i].as_f64().unwrap())
                .collect();
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-12);
        }
    });
    assert_eq!(c.frames, 200);
    assert_eq!(
        (c.duplicates, c.lost, c.stale, c.malformed, c.restarts),
        (0, 0, 0, 0, 0)
    );
    assert_eq!(ends, vec![Ended::Idle]);
    assert!(matches!(
        events[0],
        Event::Started {
            frame_rate_hz: 500,
            steps_per_frame: 2,
            ..
        }
    ));
}

/// A repeated frame gets the identical reply (same bytes, timestamp unchanged) and
/// does not step: the next new frame is only one frame later.
#[test]
fn duplicates_resend_the_state_without_stepping() {
    let (c, _, _) = with_server(|p| {
        for k in 0..10 {
            p.exchange(k);
        }
        let (first, v) = p.exchange(10);
        for _ in 0..3 {
            let (again, _) = p.exchange(10);
            assert_eq!(again, first);
        }
        let (_, next) = p.exchange(11);
        assert!((t(&next) - t(&v) - FRAME_S).abs() < 1e-12);
    });
    assert_eq!((c.frames, c.duplicates), (12, 3));
}

/// frame_count back to 0 resets the simulation: the reply to the new frame 0 is the
/// first frame of a fresh run (timestamp 2 ms, the initial position within 1e-6 m),
/// the run ends with `Ended::Restart`, and frames count on from there.
#[test]
fn restart_resets_the_simulation() {
    let (c, ends, events) = with_server(|p| {
        let (_, first) = p.exchange(0);
        for k in 1..300 {
            p.exchange(k);
        }
        let (_, late) = p.exchange(300);
        assert!((t(&late) - 0.602).abs() < 1e-12);
        let (_, again) = p.exchange(0);
        assert!((t(&again) - FRAME_S).abs() < 1e-12, "{}", t(&again));
        assert_eq!(vec3(&again, "position"), vec3(&first, "position"));
        let (_, next) = p.exchange(1);
        assert!((t(&next) - 2.0 * FRAME_S).abs() < 1e-12);
    });
    assert_eq!(c.restarts, 1);
    assert_eq!(c.frames, 303);
    assert_eq!(ends, vec![Ended::Restart, Ended::Idle]);
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Restarted { last_frame: 300 }))
    );
}

/// 20 % of the frames never arrive (every 5th frame count skipped): each packet that
/// arrives is one frame of physics (timestamps 2 ms apart, within 1e-12 s), and the
/// gaps are counted as lost: 39 of the 40 skipped, since the last one (frame 199) is
/// never followed by a frame that reveals it.
#[test]
fn dropped_frames_step_one_frame_per_packet() {
    let (c, _, _) = with_server(|p| {
        let mut replies = 0u32;
        for k in (0..200u32).filter(|k| k % 5 != 4) {
            let (_, v) = p.exchange(k);
            replies += 1;
            assert!((t(&v) - f64::from(replies) * FRAME_S).abs() < 1e-12);
        }
        assert_eq!(replies, 160);
    });
    assert_eq!((c.frames, c.lost), (160, 39));
}

/// A late packet (frame 11 after frame 12) is ignored without a reply: the next reply
/// the peer reads is frame 13's, one frame after frame 12's.
#[test]
fn reordered_packets_are_ignored() {
    let (c, _, _) = with_server(|p| {
        for k in 0..=10 {
            p.exchange(k);
        }
        let (_, v12) = p.exchange(12);
        p.send(11);
        let (_, v13) = p.exchange(13);
        assert!((t(&v13) - t(&v12) - FRAME_S).abs() < 1e-12);
    });
    assert_eq!((c.frames, c.stale, c.lost, c.restarts), (13, 1, 1, 0));
}

/// Garbage, a truncated packet, a wrong magic, an oversized packet and a zero frame
/// rate are ignored and counted; the link answers the next valid frame as if they had
/// not been sent.
#[test]
fn malformed_datagrams_are_counted_and_ignored() {
    let (c, _, _) = with_server(|p| {
        let (_, v0) = p.exchange(0);
        let good = ServoPacket::new16(RATE_HZ, 1, &p.pwm).to_bytes();
        p.send_raw(b"not a servo packet");
        p.send_raw(&good[..39]);
        let mut wrong = good.clone();
        wrong[0] ^= 0xff;
        p.send_raw(&wrong);
        let mut long = good.clone();
        long.extend_from_slice(&[0; 8]);
        p.send_raw(&long);
        p.send_raw(&ServoPacket::new16(0, 1, &p.pwm).to_bytes());
        let (_, v1) = p.exchange(1);
        assert!((t(&v1) - t(&v0) - FRAME_S).abs() < 1e-12);
    });
    assert_eq!((c.frames, c.malformed), (2, 5));
}

/// The 32-channel packet (magic 29569) drives the same physics as the 16-channel one:
/// identical replies for the same PWM on SERVO1..4.
#[test]
fn thirty_two_channel_packets_fly_the_same() {
    let mut replies = Vec::new();
    for channels in [16, 32] {
        let mut got = Vec::new();
        with_server(|p| {
            for k in 0..20 {
                let mut pkt = ServoPacket::new16(RATE_HZ, k, &p.pwm);
                pkt.channels = channels;
                p.send_raw(&pkt.to_bytes());
                got.push(p.recv().0);
            }
        });
        replies.push(got);
    }
    assert_eq!(replies[0], replies[1]);
}
