//! The MAVLink vehicle endpoint (`rotorlab_link::mavlink_vehicle::Endpoint`), what a
//! ground station's datagrams reach: arbitrary bytes are parsed into frames and handled
//! with the first 32 bytes choosing the vehicle's state; then the flight modes are
//! stepped. Never a panic; every reference the autopilot gives is finite.
#![no_main]

use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;
use rotorlab_control::Reference;
use rotorlab_link::frames::{Geodetic, Home};
use rotorlab_link::mavlink_vehicle::{Autopilot, AutopilotParams, Endpoint, VehicleView};
use rotorlab_sim::Scenario;

fn scenario() -> &'static Scenario {
    static S: OnceLock<Scenario> = OnceLock::new();
    S.get_or_init(|| {
        let p =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/mavlink-iris.toml");
        Scenario::load(&p).expect("the shipped scenario loads")
    })
}

fn f(b: &[u8], i: usize) -> f64 {
    // Four bytes as a number in ±100 (finite by construction).
    let v = u32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    (f64::from(v) / f64::from(u32::MAX) - 0.5) * 200.0
}

fuzz_target!(|data: &[u8]| {
    if data.len() < 32 {
        return;
    }
    let (state, frames) = data.split_at(32);
    let view = VehicleView {
        t_s: f(state, 0).abs(),
        p_ned: Vector3::new(f(state, 4), f(state, 8), f(state, 12).min(0.0)),
        v_ned: Vector3::new(f(state, 16), f(state, 20), f(state, 24)) * 0.1,
        yaw_rad: f(state, 28) * 0.03,
    };
    let s = scenario();
    let home = Home::new(Geodetic {
        lat_deg: 47.397742,
        lon_deg: 8.545594,
        alt_m: 488.0,
    })
    .expect("home");
    let mut ep = Endpoint::new(
        Autopilot::new(AutopilotParams::default(), 13.6, 31.2),
        home,
        s.controller.clone(),
    );
    for chunk in frames.chunks(300) {
        let _ = ep.handle_bytes(chunk, &view);
        let _ = ep.mission_retry(view.t_s);
        if let Some(r) = ep.autopilot.reference(&view, Some(0.0)) {
            let finite = match r {
                Reference::Position(sp) => {
                    sp.p_ned
                        .iter()
                        .chain(sp.v_ff_ned.iter())
                        .all(|x| x.is_finite())
                        && sp.yaw.is_finite()
                }
                Reference::Velocity(v) => {
                    v.v_ned.iter().all(|x| x.is_finite()) && v.yaw_rate.is_finite()
                }
                Reference::Attitude(a) => {
                    a.roll.is_finite() && a.pitch.is_finite() && a.yaw.is_finite()
                }
                Reference::Land(l) => {
                    l.x_ned.is_finite() && l.y_ned.is_finite() && l.yaw.is_finite()
                }
                _ => true,
            };
            assert!(finite, "non-finite reference {r:?}");
        }
    }
});
