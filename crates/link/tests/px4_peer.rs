//! A scripted PX4 SITL peer against the PX4 link's TCP server on an ephemeral
//! loopback port, written from the protocol as PX4's `simulator_mavlink` speaks it
//! (`src/modules/simulation/simulator_mavlink/SimulatorMavlink.cpp`): it connects as
//! a TCP client, sends a HEARTBEAT, reads HIL_SENSOR / HIL_GPS / HIL_STATE_QUATERNION
//! and answers each HIL_SENSOR with one HIL_ACTUATOR_CONTROLS (lockstep flag set).
//!
//! The scenarios: the IRIS+ with physics dt 1 ms and the link's default 4 ms frames
//! (4 physics steps per frame) and default sensor noise; the server answers as fast
//! as the peer (no pacing). Every socket read has a 5 s timeout; the server ends a
//! run 300 ms after the last message and stops 1 s after the last connection, so no
//! test can hang.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use std::io::Write;
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use mavlink::dialects::common::{
    HEARTBEAT_DATA, HIL_GPS_DATA, HIL_SENSOR_DATA, HIL_STATE_QUATERNION_DATA, MavMessage,
};
use rotorlab_link::frames::{Geodetic, Home};
use rotorlab_link::px4_hil::lockstep::DEFAULT_HOME;
use rotorlab_link::px4_hil::messages::{actuator_controls_message, encode};
use rotorlab_link::px4_hil::sensors::isa_pressure_pa;
use rotorlab_link::px4_hil::{
    ActuatorMap, Counters, Ended, Event, LockstepOptions, Px4Lockstep, Px4Server, ServerOptions,
};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;

const FRAME_US: u64 = 4000;
const G: f64 = 9.80665;

fn scenario(initial: &str) -> Scenario {
    let text = format!(
        "name = \"px4-peer\"\nvehicle = \"iris-plus\"\nduration_s = 600.0\nseed = 3\n\
         [integration]\nmethod = \"rk4\"\ndt_s = 0.001\n{initial}"
    );
    Scenario::from_toml_str("peer.toml", &text, std::path::Path::new(".")).unwrap()
}

fn ground() -> Scenario {
    scenario("")
}

fn airborne() -> Scenario {
    scenario("[initial]\nposition_m = [0.0, 0.0, -2.0]\n")
}

/// The control of each rotor that holds its initial (hover) speed, times `factor`.
fn hover_controls(s: &Scenario, factor: f64) -> [f32; 16] {
    let m = ActuatorMap::for_vehicle(&s.vehicle, None).unwrap();
    let w = Px4Lockstep::new(s, m.clone(), LockstepOptions::default())
        .unwrap()
        .simulation()
        .truth()
        .omega_rad_s;
    let mut u = [0.0_f32; 16];
    for i in 0..4 {
        u[i] = m.control_for_omega(i, w[i] * factor).unwrap() as f32;
    }
    u
}

/// What the peer has read.
#[derive(Default)]
struct Seen {
    gps: Vec<HIL_GPS_DATA>,
    truth: Vec<HIL_STATE_QUATERNION_DATA>,
}

struct Peer {
    stream: TcpStream,
    reader: mavlink::MavlinkReader<TcpStream>,
    seq: u8,
    seen: Seen,
}

impl Peer {
    /// Connect as PX4 does and send its first HEARTBEAT.
    fn connect(addr: SocketAddr) -> Self {
        let stream = TcpStream::connect(addr).unwrap();
        stream.set_nodelay(true).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(5)))
            .unwrap();
        let reader = mavlink::MavlinkReader::new(stream.try_clone().unwrap());
        let mut p = Self {
            stream,
            reader,
            seq: 0,
            seen: Seen::default(),
        };
        p.send(&MavMessage::HEARTBEAT(HEARTBEAT_DATA::default()));
        p
    }

    fn send(&mut self, msg: &MavMessage) {
        let mut bytes = Vec::new();
        encode(msg, self.seq, &mut bytes).unwrap();
        self.seq = self.seq.wrapping_add(1);
        self.stream.write_all(&bytes).unwrap();
    }

    fn send_raw(&mut self, bytes: &[u8]) {
        self.stream.write_all(bytes).unwrap();
    }

    fn answer(&mut self, controls: [f32; 16], armed: bool) {
        self.send(&actuator_controls_message(0, controls, armed));
    }

    /// The next HIL_SENSOR (GPS and ground truth on the way are kept); `None` when
    /// nothing arrives within the read timeout.
    fn try_sensor(&mut self) -> Option<HIL_SENSOR_DATA> {
        loop {
            match self.reader.read_any_message::<MavMessage>() {
                Ok((_, MavMessage::HIL_SENSOR(d))) => return Some(d),
                Ok((_, MavMessage::HIL_GPS(d))) => self.seen.gps.push(d),
                Ok((_, MavMessage::HIL_STATE_QUATERNION(d))) => self.seen.truth.push(d),
                Ok(_) => {}
                Err(_) => return None,
            }
        }
    }

    fn sensor(&mut self) -> HIL_SENSOR_DATA {
        self.try_sensor().expect("a HIL_SENSOR within 5 s")
    }

    /// Read HIL_SENSORs until none arrives for 300 ms; how many.
    fn drain(&mut self) -> u64 {
        self.stream
            .set_read_timeout(Some(Duration::from_millis(300)))
            .unwrap();
        let mut n = 0;
        while self.try_sensor().is_some() {
            n += 1;
        }
        n
    }
}

/// Run the server until it idles, in a scoped thread, with `script` as the peer.
fn with_server(
    s: &Scenario,
    script: impl FnOnce(SocketAddr),
) -> (Counters, Vec<Ended>, Vec<Event>) {
    let options = ServerOptions {
        idle_timeout: Duration::from_millis(300),
        start_timeout: Some(Duration::from_secs(1)),
        speed: None,
    };
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::scope(|scope| {
        // The simulation is not `Send`: the server is built on its own thread.
        let handle = scope.spawn(move || {
            let m = ActuatorMap::for_vehicle(&s.vehicle, None).unwrap();
            let l = Px4Lockstep::new(s, m, LockstepOptions::default()).unwrap();
            let mut server = Px4Server::bind("127.0.0.1:0".parse().unwrap(), l, options).unwrap();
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
        script(addr);
        handle.join().unwrap()
    })
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// Lockstep and the sensors at rest on the ground (disarmed, 1 s = 250 frames):
/// - every HIL_SENSOR is exactly 4000 µs after the one before, starting at 0; the
///   server flew one frame per answer (`frames` = answers) and, once the peer stops
///   answering, sends only what it flew before the first answer (`free_frames`);
/// - accelerometer: mean z = −g within 0.03 m/s² (white noise 4e-3 m/s²/√Hz at
///   250 Hz is σ = 0.063 m/s² per sample, 0.004 over 250; the bias walk 6e-3 m/s³/√Hz
///   adds ≤ 0.006 in 1 s), x and y within 0.03 of 0, every sample within 0.5 m/s²
///   (8σ) of the truth;
/// - barometer: mean abs_pressure = ISA at the home altitude 488 m within 0.05 hPa
///   (σ 1.2 Pa per sample, so the mean is within 0.002 hPa; 0.05 hPa ≈ 0.4 m);
///   temperature ISA 11.98 °C within 0.01 °C;
/// - GPS: 10 Hz (11 fixes from t = 0 to 1 s, ±1), fix type 3, 10 satellites; every
///   fix decodes to within 2.5 m of the home (5σ of the 0.3 m / 0.5 m noise) and the
///   mean distance is below 1 m (≈ 0.6 m expected for that noise).
#[test]
fn lockstep_and_sensors_at_rest() {
    let s = ground();
    let (c, ends, events) = with_server(&s, |addr| {
        let mut p = Peer::connect(addr);
        let first = p.sensor();
        assert_eq!(first.time_usec, 0);
        let mut prev = first.time_usec;
        let (mut ax, mut ay, mut az, mut pr) = (vec![], vec![], vec![], vec![]);
        for _ in 0..250 {
            p.answer([0.0; 16], false);
            let d = p.sensor();
            assert_eq!(d.time_usec, prev + FRAME_US, "one frame per HIL_SENSOR");
            prev = d.time_usec;
            assert!((f64::from(d.zacc) + G).abs() < 0.5, "{d:?}");
            ax.push(f64::from(d.xacc));
            ay.push(f64::from(d.yacc));
            az.push(f64::from(d.zacc));
            pr.push(f64::from(d.abs_pressure));
            assert!((f64::from(d.temperature) - (288.15 - 0.0065 * 488.0 - 273.15)).abs() < 0.01);
        }
        assert!(mean(&ax).abs() < 0.03 && mean(&ay).abs() < 0.03);
        assert!((mean(&az) + G).abs() < 0.03, "{}", mean(&az));
        assert!(
            (mean(&pr) - isa_pressure_pa(488.0) / 100.0).abs() < 0.05,
            "{}",
            mean(&pr)
        );
        let gps = &p.seen.gps;
        assert!((10..=12).contains(&gps.len()), "{}", gps.len());
        let home = Home::new(DEFAULT_HOME).unwrap();
        let north: Vec<f64> = gps
            .iter()
            .map(|g| {
                assert_eq!((g.fix_type, g.satellites_visible), (3, 10));
                home.ned_from_geodetic(&Geodetic {
                    lat_deg: f64::from(g.lat) * 1e-7,
                    lon_deg: f64::from(g.lon) * 1e-7,
                    alt_m: f64::from(g.alt) * 1e-3,
                })
                .norm()
            })
            .collect();
        assert!(north.iter().all(|d| *d < 2.5), "{north:?}");
        assert!(mean(&north) < 1.0, "{}", mean(&north));
        let extra = p.drain();
        // The free frames flown before the first answer arrive, then nothing.
        assert!(extra <= 5, "{extra}");
    });
    assert_eq!(c.frames, 250);
    assert_eq!(c.heartbeats, 1);
    assert!(c.free_frames <= 5, "{c:?}");
    assert_eq!((c.restarts, c.not_lockstep), (0, 0));
    // The run ends idle; the peer's closing its socket may be seen first (which of the
    // two comes first depends on the scheduling of the two threads).
    assert!(
        ends == vec![Ended::Idle] || ends == vec![Ended::Disconnected, Ended::Idle],
        "{ends:?}"
    );
    assert!(matches!(
        events[0],
        Event::Connected {
            restarted: false,
            ..
        }
    ));
    assert!(events.iter().any(|e| matches!(e, Event::Lockstep { .. })));
}

/// The altitude of the ground-truth message \[m\].
fn truth_alt(t: &HIL_STATE_QUATERNION_DATA) -> f64 {
    f64::from(t.alt) * 1e-3
}

/// Armed at 2 m with each rotor's hover control, the vehicle holds its height
/// (ground truth within 0.1 m after 0.2 s); with every rotor 5 % faster (thrust
/// +10 %, ≈ 1 m/s² up before drag and motor lag) for 2 s it climbs more than 1 m,
/// and the barometer's mean pressure over the last 0.1 s is more than 10 Pa below
/// the first 0.1 s (ISA: −11.3 Pa/m at 490 m; noise 1.2 Pa per sample).
#[test]
fn climbs_when_throttle_is_above_hover() {
    let s = airborne();
    let hover = hover_controls(&s, 1.0);
    let climb = hover_controls(&s, 1.05);
    with_server(&s, |addr| {
        let mut p = Peer::connect(addr);
        p.sensor();
        for _ in 0..50 {
            p.answer(hover, true);
            p.sensor();
        }
        let alt0 = truth_alt(p.seen.truth.last().unwrap());
        assert!((alt0 - 490.0).abs() < 0.1, "{alt0}");
        let mut pr = Vec::new();
        for _ in 0..500 {
            p.answer(climb, true);
            pr.push(f64::from(p.sensor().abs_pressure) * 100.0);
        }
        let alt1 = truth_alt(p.seen.truth.last().unwrap());
        assert!(alt1 - alt0 > 1.0, "climbed {} m", alt1 - alt0);
        let drop = mean(&pr[..25]) - mean(&pr[475..]);
        assert!(drop > 10.0, "{drop} Pa");
        let gps = p.seen.gps.last().unwrap();
        assert!(f64::from(gps.alt) * 1e-3 - alt0 > 0.5, "{gps:?}");
        assert!(gps.vd < 0, "climbing: vd < 0 ({})", gps.vd);
    });
}

/// PX4 restarting: a second connection resets the simulation (its first HIL_SENSOR
/// is at 0 µs again, frames count from there); each run ends `Disconnected` when
/// its peer leaves, and the server ends `Idle` when no third connection comes; one
/// restart counted.
#[test]
fn reconnect_resets_the_simulation() {
    let s = ground();
    let (c, ends, events) = with_server(&s, |addr| {
        {
            let mut p = Peer::connect(addr);
            p.sensor();
            for _ in 0..100 {
                p.answer([0.0; 16], false);
                p.sensor();
            }
        }
        let mut p = Peer::connect(addr);
        let again = p.sensor();
        assert_eq!(again.time_usec, 0, "a fresh run");
        p.answer([0.0; 16], false);
        assert_eq!(p.sensor().time_usec, FRAME_US);
    });
    assert_eq!(c.restarts, 1);
    assert_eq!(
        ends,
        vec![Ended::Disconnected, Ended::Disconnected, Ended::Idle]
    );
    assert!(events.iter().any(|e| matches!(
        e,
        Event::Connected {
            restarted: true,
            ..
        }
    )));
    assert!(
        events
            .iter()
            .any(|e| matches!(e, Event::Disconnected { .. }))
    );
}

/// Garbage on the socket — text, random bytes, a MAVLink frame cut short and one
/// with a broken checksum — is skipped: the next valid answer flies exactly one frame
/// (the decoder retries a failed candidate from its second byte, so no valid frame
/// behind the garbage is lost).
/// A peer that sends only garbage and leaves ends its run without a panic.
#[test]
fn malformed_bytes_are_ignored() {
    let s = ground();
    let (c, ends, _) = with_server(&s, |addr| {
        {
            let mut p = Peer::connect(addr);
            let mut prev = p.sensor().time_usec;
            for _ in 0..5 {
                p.answer([0.0; 16], false);
                prev = p.sensor().time_usec;
            }
            p.send_raw(b"this is not MAVLink\n");
            let noise: Vec<u8> = (0..2000u32)
                .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
                .collect();
            p.send_raw(&noise);
            let mut frame = Vec::new();
            encode(
                &actuator_controls_message(0, [0.0; 16], false),
                9,
                &mut frame,
            )
            .unwrap();
            p.send_raw(&frame[..frame.len() / 2]);
            let mut bad = frame.clone();
            let last = bad.len() - 1;
            bad[last] ^= 0xff;
            p.send_raw(&bad);
            p.answer([0.0; 16], false);
            let next = p.try_sensor().expect("a HIL_SENSOR after the garbage");
            assert_eq!(next.time_usec, prev + FRAME_US);
        }
        let mut p = TcpStream::connect(addr).unwrap();
        p.write_all(&[0xfd; 600]).unwrap();
    });
    assert_eq!(c.frames, 6);
    assert_eq!(c.restarts, 1);
    assert_eq!(ends.last(), Some(&Ended::Idle));
}
