//! The MAVLink vehicle under a bad link: a proxy between a scripted ground station
//! and `MavlinkVehicle` drops 20 % of the datagrams both ways, holds some back for
//! 200 ms (latency spikes), duplicates and reorders others; and a ground station that
//! vanishes in flight. The flights still end landed and disarmed, nothing panics,
//! and the log is continuous.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mavlink::dialects::common::{
    COMMAND_ACK_DATA, COMMAND_LONG_DATA, HEARTBEAT_DATA, MavAutopilot, MavCmd, MavFrame,
    MavLandedState, MavMessage, MavModeFlag, MavResult, MavState, MavType, PositionTargetTypemask,
    SET_POSITION_TARGET_LOCAL_NED_DATA,
};
use mavlink::{MavHeader, MavlinkReader};
use rotorlab_link::frames::Geodetic;
use rotorlab_link::mavlink_vehicle::{AutopilotParams, Ended, MavlinkOptions, MavlinkVehicle};
use rotorlab_sim::{LogTable, Scenario};

fn scenario() -> Scenario {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/mavlink-iris.toml");
    Scenario::load(&p).unwrap()
}

/// A small deterministic generator (SplitMix64) for the proxy's faults.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What the proxy does to each datagram.
#[derive(Clone, Copy)]
struct Faults {
    drop: f64,
    spike: f64,
    duplicate: f64,
    reorder: f64,
}

/// Forward datagrams between `vehicle_side` and the ground station at `gcs`, with
/// `faults`, until `stop`.
fn proxy(
    vehicle_side: UdpSocket,
    gcs_side: UdpSocket,
    gcs: SocketAddr,
    faults: Faults,
    stop: Arc<AtomicBool>,
) {
    vehicle_side.set_nonblocking(true).unwrap();
    gcs_side.set_nonblocking(true).unwrap();
    let mut rng = Rng(7);
    let mut vehicle: Option<SocketAddr> = None;
    // (release time, to the ground station?, bytes)
    let mut held: Vec<(Instant, bool, Vec<u8>)> = Vec::new();
    let mut buf = [0u8; 2048];
    while !stop.load(Ordering::Relaxed) {
        let mut got = Vec::new();
        if let Ok((n, from)) = vehicle_side.recv_from(&mut buf) {
            vehicle = Some(from);
            got.push((true, buf[..n].to_vec()));
        }
        if let Ok((n, _)) = gcs_side.recv_from(&mut buf) {
            got.push((false, buf[..n].to_vec()));
        }
        for (to_gcs, bytes) in got {
            if rng.uniform() < faults.drop {
                continue;
            }
            let now = Instant::now();
            let delay = if rng.uniform() < faults.spike {
                Duration::from_millis(200)
            } else if rng.uniform() < faults.reorder {
                Duration::from_millis(15)
            } else {
                Duration::ZERO
            };
            if rng.uniform() < faults.duplicate {
                held.push((
                    now + delay + Duration::from_millis(3),
                    to_gcs,
                    bytes.clone(),
                ));
            }
            held.push((now + delay, to_gcs, bytes));
        }
        let now = Instant::now();
        let (due, later): (Vec<_>, Vec<_>) = held.into_iter().partition(|(t, _, _)| *t <= now);
        held = later;
        for (_, to_gcs, bytes) in due {
            if to_gcs {
                let _ = gcs_side.send_to(&bytes, gcs);
            } else if let Some(v) = vehicle {
                let _ = vehicle_side.send_to(&bytes, v);
            }
        }
        std::thread::sleep(Duration::from_micros(300));
    }
}

/// A scripted ground station on a UDP socket.
struct Gcs {
    sock: UdpSocket,
    to: SocketAddr,
    seq: u8,
    last_heartbeat: Instant,
    heartbeats: bool,
    armed: bool,
    landed: Option<MavLandedState>,
    pos: [f32; 3],
    acks: Vec<(MavCmd, MavResult)>,
    texts: Vec<String>,
}

impl Gcs {
    fn send(&mut self, m: &MavMessage) {
        let h = MavHeader {
            system_id: 255,
            component_id: 190,
            sequence: self.seq,
        };
        self.seq = self.seq.wrapping_add(1);
        let mut buf = Vec::new();
        mavlink::write_v2_msg(&mut buf, h, m).unwrap();
        let _ = self.sock.send_to(&buf, self.to);
    }

    /// Read what arrived for `d`, sending heartbeats at 5 Hz meanwhile.
    fn pump(&mut self, d: Duration) {
        let end = Instant::now() + d;
        let mut buf = [0u8; 2048];
        while Instant::now() < end {
            if self.heartbeats && self.last_heartbeat.elapsed() > Duration::from_millis(200) {
                self.last_heartbeat = Instant::now();
                self.send(&MavMessage::HEARTBEAT(HEARTBEAT_DATA {
                    custom_mode: 0,
                    mavtype: MavType::MAV_TYPE_GCS,
                    autopilot: MavAutopilot::MAV_AUTOPILOT_INVALID,
                    base_mode: MavModeFlag::empty(),
                    system_status: MavState::MAV_STATE_ACTIVE,
                    mavlink_version: 3,
                }));
            }
            let Ok(n) = self.sock.recv(&mut buf) else {
                continue;
            };
            let mut r = MavlinkReader::new(&buf[..n]);
            while let Ok((_, m)) = r.read_any_message::<MavMessage>() {
                match m {
                    MavMessage::HEARTBEAT(h) => {
                        self.armed = h
                            .base_mode
                            .contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED)
                    }
                    MavMessage::EXTENDED_SYS_STATE(e) => self.landed = Some(e.landed_state),
                    MavMessage::LOCAL_POSITION_NED(p) => self.pos = [p.x, p.y, p.z],
                    MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
                        command, result, ..
                    }) => self.acks.push((command, result)),
                    MavMessage::STATUSTEXT(s) => {
                        self.texts.push(s.text.to_str().unwrap_or("").to_string())
                    }
                    _ => {}
                }
            }
        }
    }

    /// Send a command until it is acknowledged (a real ground station retries).
    fn command(&mut self, command: MavCmd, p: [f32; 7]) -> MavResult {
        for _ in 0..40 {
            self.acks.clear();
            self.send(&MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                param1: p[0],
                param2: p[1],
                param3: p[2],
                param4: p[3],
                param5: p[4],
                param6: p[5],
                param7: p[6],
                command,
                target_system: 1,
                target_component: 1,
                confirmation: 0,
            }));
            self.pump(Duration::from_millis(150));
            if let Some((_, r)) = self.acks.iter().find(|(c, _)| *c == command) {
                return *r;
            }
        }
        panic!("{command:?} never acknowledged");
    }

    fn wait(&mut self, what: &str, timeout: Duration, f: impl Fn(&Self) -> bool) {
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            self.pump(Duration::from_millis(50));
            if f(self) {
                return;
            }
        }
        panic!(
            "{what}: timed out at {:?}; texts {:?}",
            self.pos, self.texts
        );
    }
}

/// Fly `script` against the vehicle behind a proxy with `faults`; the log and report.
fn fly(
    faults: Faults,
    speed: f64,
    params: AutopilotParams,
    script: impl FnOnce(&mut Gcs) + Send,
) -> (
    LogTable,
    rotorlab_link::mavlink_vehicle::Report,
    Vec<String>,
) {
    let s = scenario();
    let gcs_sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    gcs_sock
        .set_read_timeout(Some(Duration::from_millis(5)))
        .unwrap();
    let vehicle_side = UdpSocket::bind("127.0.0.1:0").unwrap();
    let gcs_side = UdpSocket::bind("127.0.0.1:0").unwrap();
    let vehicle_port = vehicle_side.local_addr().unwrap().port();
    let gcs_side_addr = gcs_side.local_addr().unwrap();
    let gcs_addr = gcs_sock.local_addr().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let options = MavlinkOptions {
        address: format!("udpout:127.0.0.1:{vehicle_port}"),
        speed,
        max_time_s: Some(200.0),
        idle_timeout_s: 1.0,
        home: Geodetic {
            lat_deg: 47.397742,
            lon_deg: 8.545594,
            alt_m: 488.0,
        },
        params,
    };
    let mut vehicle = MavlinkVehicle::open(&s, options).unwrap();
    let mut log = LogTable::new(rotorlab_sim::run::log_columns(&s)).unwrap();
    let mut events = Vec::new();
    let report = std::thread::scope(|sc| {
        let st = Arc::clone(&stop);
        sc.spawn(move || proxy(vehicle_side, gcs_side, gcs_addr, faults, st));
        let st = Arc::clone(&stop);
        sc.spawn(move || {
            let mut g = Gcs {
                sock: gcs_sock,
                to: gcs_side_addr,
                seq: 0,
                last_heartbeat: Instant::now() - Duration::from_secs(1),
                heartbeats: true,
                armed: false,
                landed: None,
                pos: [0.0; 3],
                acks: Vec::new(),
                texts: Vec::new(),
            };
            script(&mut g);
            st.store(true, Ordering::Relaxed);
        });
        let r = vehicle.run(&mut log, &mut |t, text| {
            events.push(format!("{t:.3} {text}"))
        });
        stop.store(true, Ordering::Relaxed);
        r
    })
    .unwrap();
    (log, report, events)
}

fn arm_and_take_off(g: &mut Gcs, alt_m: f32) {
    g.wait("first telemetry", Duration::from_secs(20), |g| {
        g.landed.is_some()
    });
    assert_eq!(
        g.command(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    let nan = f32::NAN;
    assert_eq!(
        g.command(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [0.0, 0.0, 0.0, nan, nan, nan, 488.0 + alt_m]
        ),
        MavResult::MAV_RESULT_ACCEPTED
    );
    g.wait("climb", Duration::from_secs(60), |g| {
        g.pos[2] < -(alt_m - 0.2)
    });
}

/// The log's time column advances by one log period every row: nothing lost or torn.
fn assert_continuous(log: &LogTable, period_s: f64) {
    let t = log.column("t").unwrap();
    for w in t.windows(2).take(t.len().saturating_sub(2)) {
        assert!(
            (w[1] - w[0] - period_s).abs() < 1e-9,
            "log step {} → {}",
            w[0],
            w[1]
        );
    }
}

#[test]
fn a_lossy_late_duplicating_link_still_flies_the_whole_flight() {
    let faults = Faults {
        drop: 0.2,
        spike: 0.02,
        duplicate: 0.05,
        reorder: 0.1,
    };
    let params = AutopilotParams {
        rtl_return_alt_m: 3.0,
        ..AutopilotParams::default()
    };
    let (log, report, events) = fly(faults, 2.0, params, |g| {
        arm_and_take_off(g, 2.0);
        let target = SET_POSITION_TARGET_LOCAL_NED_DATA {
            x: 3.0,
            y: -1.0,
            z: -2.0,
            type_mask: PositionTargetTypemask::from_bits_truncate(0b1101_1111_1000),
            coordinate_frame: MavFrame::MAV_FRAME_LOCAL_NED,
            target_system: 1,
            target_component: 1,
            ..Default::default()
        };
        for _ in 0..10 {
            g.send(&MavMessage::SET_POSITION_TARGET_LOCAL_NED(target.clone()));
            g.pump(Duration::from_millis(50));
        }
        assert_eq!(
            g.command(
                MavCmd::MAV_CMD_DO_SET_MODE,
                [1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            ),
            MavResult::MAV_RESULT_ACCEPTED
        );
        let end = Instant::now() + Duration::from_secs(60);
        while Instant::now() < end {
            g.send(&MavMessage::SET_POSITION_TARGET_LOCAL_NED(target.clone()));
            g.pump(Duration::from_millis(50));
            let d =
                ((g.pos[0] - 3.0).powi(2) + (g.pos[1] + 1.0).powi(2) + (g.pos[2] + 2.0).powi(2))
                    .sqrt();
            if d < 0.3 {
                break;
            }
        }
        assert_eq!(
            g.command(MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH, [0.0; 7]),
            MavResult::MAV_RESULT_ACCEPTED
        );
        g.wait("landed and disarmed", Duration::from_secs(90), |g| {
            !g.armed && g.landed == Some(MavLandedState::MAV_LANDED_STATE_ON_GROUND)
        });
    });
    assert_eq!(report.ended, Ended::Idle, "{events:?}");
    assert_continuous(&log, 0.02);
    let (x, y, z) = (
        log.column("x").unwrap(),
        log.column("y").unwrap(),
        log.column("z").unwrap(),
    );
    let closest = x
        .iter()
        .zip(&y)
        .zip(&z)
        .map(|((x, y), z)| ((x - 3.0).powi(2) + (y + 1.0).powi(2) + (z + 2.0).powi(2)).sqrt())
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 0.3, "closest approach {closest} m");
    let n = x.len() - 1;
    assert!(
        x[n].hypot(y[n]) < 0.5 && z[n].abs() < 0.05,
        "landed at ({}, {}, {})",
        x[n],
        y[n],
        z[n]
    );
    assert!(
        events.iter().any(|e| e.ends_with("landed: disarmed")),
        "{events:?}"
    );
    // The duplicated and re-sent commands were answered, none refused.
    assert_eq!(report.counters.refused, 0, "{events:?}");
}

#[test]
fn a_vanished_ground_station_triggers_the_return_and_landing() {
    let none = Faults {
        drop: 0.0,
        spike: 0.0,
        duplicate: 0.0,
        reorder: 0.0,
    };
    let mut params = AutopilotParams {
        rtl_return_alt_m: 3.0,
        ..AutopilotParams::default()
    };
    params.set("COM_DL_LOSS_T", 1.0).unwrap();
    let (log, report, events) = fly(none, 4.0, params, |g| {
        arm_and_take_off(g, 2.0);
        // Vanish: no heartbeats, nothing read.
        g.heartbeats = false;
    });
    assert_eq!(report.ended, Ended::Idle, "{events:?}");
    assert_continuous(&log, 0.02);
    let lost = events
        .iter()
        .position(|e| e.ends_with("ground station link lost"))
        .expect("link loss");
    let rtl = events
        .iter()
        .position(|e| e.ends_with("mode RTL"))
        .expect("RTL");
    let landed = events
        .iter()
        .position(|e| e.ends_with("landed: disarmed"))
        .expect("landing");
    assert!(lost < rtl && rtl < landed, "{events:?}");
    let z = log.column("z").unwrap();
    assert!(z[z.len() - 1].abs() < 0.05);
}
