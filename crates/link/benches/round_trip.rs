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
