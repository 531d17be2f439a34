//! The ground station with a motion-capture link: ATT_POS_MOCAP poses from a capture
//! system replace the simulated capture, and when the system falls silent the safety
//! switch trips and stays tripped. The vehicle (`MavlinkVehicle`), the ground station
//! and the capture system run in this process on loopback.
#![allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]

use std::net::UdpSocket;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use mavlink::MavHeader;
use mavlink::dialects::common::{ATT_POS_MOCAP_DATA, MavMessage};
use rotorlab_link::frames::Geodetic;
use rotorlab_link::groundstation::{GroundStation, MocapModel, StationOptions};
use rotorlab_link::mavlink_vehicle::{AutopilotParams, MavlinkOptions, MavlinkVehicle};
use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;

const LOOP: &str = "format = \"rotorlab-scenario-1\"\nname = \"gs-external-mocap\"\n\
    vehicle = \"iris-plus-identified\"\nduration_s = 4.0\n[integration]\ndt_s = 0.001\n\
    [initial]\nposition_m = [0.0, 0.0, -1.5]\n[controller]\nkind = \"trc\"\n[[setpoint]]\n\
    t_s = 0.0\nlevel = \"velocity\"\nvelocity_ned_m_s = [0.0, 0.0, 0.0]\n";

fn free_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

#[test]
fn poses_from_a_motion_capture_link_replace_the_simulated_capture() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let vehicle_s = Scenario::load(&repo.join("scenarios/mavlink-iris.toml")).unwrap();
    let loop_s = Scenario::from_toml_str("external.toml", LOOP, &repo.join("scenarios")).unwrap();
    let (port, mocap_port) = (free_port(), free_port());
    let started = Arc::new(AtomicBool::new(false));
    let done = Arc::new(AtomicBool::new(false));
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut said: Vec<String> = Vec::new();
    std::thread::scope(|sc| {
        // The vehicle at 3× real time, until the ground station is done.
        let d = Arc::clone(&done);
        let vs = &vehicle_s;
        sc.spawn(move || {
            let options = MavlinkOptions {
                address: format!("udpout:127.0.0.1:{port}"),
                speed: 3.0,
                max_time_s: Some(300.0),
                idle_timeout_s: 1.0,
                home: Geodetic {
                    lat_deg: 47.397742,
                    lon_deg: 8.545594,
                    alt_m: 488.0,
                },
                // When the ground station is done (it holds), a lost link after 1 s
                // returns and lands the vehicle, which ends its run.
                params: AutopilotParams {
                    link_loss_timeout_s: 1.0,
                    rtl_return_alt_m: 2.0,
                    ..AutopilotParams::default()
                },
            };
            let mut v = MavlinkVehicle::open(vs, options).unwrap();
            let _ = v.run(&mut NullSink, &mut |_, _| {});
            d.store(true, Ordering::Relaxed);
        });
        // The capture system: a fixed pose at 100 Hz until half a second after the
        // outer loop starts.
        let st = Arc::clone(&started);
        let d = Arc::clone(&done);
        sc.spawn(move || {
            let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
            let mut stop_at: Option<Instant> = None;
            while !d.load(Ordering::Relaxed) {
                if st.load(Ordering::Relaxed) {
                    let t = *stop_at.get_or_insert(Instant::now() + Duration::from_millis(500));
                    if Instant::now() > t {
                        return;
                    }
                }
                let m = MavMessage::ATT_POS_MOCAP(ATT_POS_MOCAP_DATA {
                    q: [1.0, 0.0, 0.0, 0.0],
                    x: 0.25,
                    y: -0.5,
                    z: -1.5,
                    ..Default::default()
                });
                let mut buf = Vec::new();
                let h = MavHeader {
                    system_id: 200,
                    component_id: 1,
                    sequence: 0,
                };
                mavlink::write_v2_msg(&mut buf, h, &m).unwrap();
                let _ = sock.send_to(&buf, ("127.0.0.1", mocap_port));
                std::thread::sleep(Duration::from_millis(10));
            }
        });
        let options = StationOptions {
            address: format!("udpin:127.0.0.1:{port}"),
            takeoff_alt_m: 1.5,
            rc_rate_hz: 20.0,
            return_after: false,
            mocap: MocapModel::from_spec(None, loop_s.dt_s, 0.2),
            step_timeout_s: 60.0,
            mocap_address: Some(format!("udpin:127.0.0.1:{mocap_port}")),
        };
        let mut gs = GroundStation::open(&loop_s, options).unwrap();
        let st = Arc::clone(&started);
        let r = gs.fly(
            &mut |row| {
                rows.push(row.to_vec());
                Ok(())
            },
            &mut |m| {
                if m.contains("starting the outer loop") {
                    st.store(true, Ordering::Relaxed);
                }
                said.push(m.to_string());
            },
        );
        done.store(true, Ordering::Relaxed);
        r.unwrap();
    });
    assert!(
        said.iter()
            .any(|m| m.contains("safety switch: motion capture lost")),
        "{said:?}"
    );
    let col = |name: &str| {
        let i = rotorlab_link::groundstation::COLUMNS
            .iter()
            .position(|c| *c == name)
            .unwrap();
        rows.iter().map(|r| r[i]).collect::<Vec<f64>>()
    };
    let (x, y, safety) = (col("x"), col("y"), col("safety"));
    // While the capture system sends, the loop sees its pose, not the vehicle's.
    let good: Vec<usize> = (0..x.len()).filter(|i| safety[*i] == 0.0).collect();
    assert!(good.len() > 30, "{} good rows", good.len());
    for i in good {
        assert_eq!((x[i], y[i]), (0.25, -0.5), "row {i}");
    }
    // After it stops the switch stays tripped to the end of the loop.
    assert_eq!(safety.last().copied(), Some(1.0));
}
