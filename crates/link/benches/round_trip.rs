//! One lockstep round trip over loopback: a servo packet in, one physics frame
//! (one RK4 step of the IRIS+ at 1 kHz, frame rate 1000 Hz), the JSON state out and
//! read back by the sending peer — target < 100 µs median.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::net::UdpSocket;
use std::time::Duration;

use divan::Bencher;
use rotorlab_link::ardupilot_json::{Lockstep, MotorMap, Server, ServerOptions, ServoPacket};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;

fn main() {
    divan::main();
}

const SCENARIO: &str = "name = \"bench\"\nvehicle = \"iris-plus\"\nduration_s = 3600.0\n\
                        [integration]\nmethod = \"rk4\"\ndt_s = 0.001\n[initial]\nposition_m = [0.0, 0.0, -2.0]\n";

#[divan::bench(sample_count = 200, sample_size = 20)]
fn packet_step_reply(b: Bencher) {
    let s = Scenario::from_toml_str("bench.toml", SCENARIO, std::path::Path::new(".")).unwrap();
    let motors = MotorMap::for_vehicle(&s.vehicle, None).unwrap();
    let hover = Lockstep::new(&s, motors.clone()).unwrap();
    let w0 = hover.simulation().truth().omega_rad_s;
    let pwm: Vec<u16> = (0..4)
        .map(|i| motors.pwm_for_omega(i, w0[i]).unwrap().round() as u16)
        .collect();
    let options = ServerOptions {
        idle_timeout: Duration::from_millis(500),
        start_timeout: Some(Duration::from_secs(5)),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let s = &s;
    std::thread::scope(|scope| {
        // The simulation is not `Send`: the server is built on its own thread.
        scope.spawn(move || {
            let mut server = Server::bind(
                "127.0.0.1:0".parse().unwrap(),
                Lockstep::new(s, motors).unwrap(),
                options,
            )
            .unwrap();
            tx.send(server.local_addr().unwrap()).unwrap();
            let _ = server.run(&mut NullSink, &mut |_| {});
        });
        let addr = rx.recv_timeout(Duration::from_secs(10)).unwrap();
        let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
        peer.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
        let mut buf = [0u8; 1024];
        let mut frame = 0u32;
        b.bench_local(|| {
            let pkt = ServoPacket::new16(1000, frame, &pwm).to_bytes();
            peer.send_to(&pkt, addr).unwrap();
            let n = peer.recv(&mut buf).unwrap();
            frame += 1;
            divan::black_box(n)
        });
    });
}

const SITL_RATE: &str = "name = \"bench-sitl\"\nvehicle = \"iris-plus\"\nduration_s = 3600.0\n\
                         [integration]\nmethod = \"rk4\"\ndt_s = 0.000833333333333333\n[initial]\nposition_m = [0.0, 0.0, -2.0]\n\
                         [controller]\nkind = \"cascade\"\n[controller.rates]\nposition_hz = 50.0\nvelocity_hz = 100.0\n\
                         attitude_hz = 240.0\nrate_hz = 1200.0\n";

/// A 400 Hz autopilot loop against ArduPilot SITL's default 1200 Hz physics: one
/// frame is three RK4 steps. `serve` sustains `(1/400 s) / median` times real time
/// (≥ 50× needs a median ≤ 50 µs).
#[divan::bench(sample_count = 200, sample_size = 20)]
fn frame_400hz_three_steps(b: Bencher) {
    let s =
        Scenario::from_toml_str("bench-sitl.toml", SITL_RATE, std::path::Path::new(".")).unwrap();
    let motors = MotorMap::for_vehicle(&s.vehicle, None).unwrap();
    let hover = Lockstep::new(&s, motors.clone()).unwrap();
    let w0 = hover.simulation().truth().omega_rad_s;
    let pwm: Vec<u16> = (0..4)
        .map(|i| motors.pwm_for_omega(i, w0[i]).unwrap().round() as u16)
        .collect();
    let options = ServerOptions {
        idle_timeout: Duration::from_millis(500),
        start_timeout: Some(Duration::from_secs(5)),
    };
    let (tx, rx) = std::sync::mpsc::channel();
    let s = &s;
    std::thread::scope(|scope| {
        scope.spawn(move || {
            let mut server = Server::bind(
                "127.0.0.1:0".parse().unwrap(),
                Lockstep::new(s, motors).unwrap(),
                options,
            )
            .unwrap();
            tx.send(server.local_addr().unwrap()).unwrap();
            let _ = server.run(&mut NullSink, &mut |_| {});
        });
        let addr = rx.recv_timeout(Duration::from_secs(10)).unwrap();
        let peer = UdpSocket::bind("127.0.0.1:0").unwrap();
        peer.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
        let mut buf = [0u8; 1024];
        let mut frame = 0u32;
        b.bench_local(|| {
            let pkt = ServoPacket::new16(400, frame, &pwm).to_bytes();
            peer.send_to(&pkt, addr).unwrap();
            let n = peer.recv(&mut buf).unwrap();
            frame += 1;
            divan::black_box(n)
        });
    });
}

/// The MAVLink endpoint free-running (no ground station, `--speed 1000`, the
/// scenario of `scenarios/mavlink-iris.toml`: 500 Hz physics, telemetry at its
/// default rates) for 10 s of simulated time; its speed-up is 10 s / the time.
#[divan::bench(sample_count = 5)]
fn mavlink_endpoint_10s_unpaced() {
    let p =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/mavlink-iris.toml");
    let s = Scenario::load(&p).unwrap();
    let sink_port = UdpSocket::bind("127.0.0.1:0").unwrap();
    let options = rotorlab_link::mavlink_vehicle::MavlinkOptions {
        address: format!("udpout:{}", sink_port.local_addr().unwrap()),
        speed: 1000.0,
        max_time_s: Some(10.0),
        idle_timeout_s: 100.0,
        home: rotorlab_link::frames::Geodetic {
            lat_deg: 47.397742,
            lon_deg: 8.545594,
            alt_m: 488.0,
        },
        params: rotorlab_link::mavlink_vehicle::AutopilotParams::default(),
    };
    let mut v = rotorlab_link::mavlink_vehicle::MavlinkVehicle::open(&s, options).unwrap();
    let r = v.run(&mut NullSink, &mut |_, _| {}).unwrap();
    divan::black_box(r);
}
