//! The PX4 lockstep machine driven directly (no socket): one frame per actuator
//! message, the sensors at rest, the frame period check and the restart.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mavlink::dialects::common::MavMessage;
use rotorlab_sim::Scenario;
use rotorlab_sim::log::NullSink;

use super::*;
use crate::px4_hil::messages::actuator_controls_message;
use crate::px4_hil::sensors::isa_pressure_pa;

fn scenario() -> Scenario {
    let text = "name = \"px4\"\nvehicle = \"iris-plus\"\nduration_s = 60.0\nseed = 5\n\
                [integration]\nmethod = \"rk4\"\ndt_s = 0.001\n[log]\nrate_hz = 100.0\n";
    Scenario::from_toml_str("px4.toml", text, std::path::Path::new(".")).unwrap()
}

fn lockstep(s: &Scenario, o: LockstepOptions) -> Px4Lockstep<'_> {
    Px4Lockstep::new(s, ActuatorMap::for_vehicle(&s.vehicle, None).unwrap(), o).unwrap()
}

/// All messages in `bytes`.
fn decode(bytes: &[u8]) -> Vec<MavMessage> {
    let mut r = mavlink::MavlinkReader::new(bytes);
    let mut out = Vec::new();
    while let Ok((_, m)) = r.read_any_message::<MavMessage>() {
        out.push(m);
    }
    out
}

fn sensor_time(msgs: &[MavMessage]) -> u64 {
    msgs.iter()
        .find_map(|m| match m {
            MavMessage::HIL_SENSOR(d) => Some(d.time_usec),
            _ => None,
        })
        .unwrap()
}

/// Start sends HIL_SENSOR at 0 µs plus HIL_GPS and HIL_STATE_QUATERNION; each actuator
/// message flies 4 physics steps of 1 ms and the next HIL_SENSOR is 4000 µs later
/// (exactly); a heartbeat flies nothing.
#[test]
fn one_frame_per_actuator_message() {
    let s = scenario();
    let mut l = lockstep(&s, LockstepOptions::default());
    assert_eq!(l.steps_per_frame(), 4);
    let mut out = Vec::new();
    l.start(&mut out).unwrap();
    let first = decode(&out);
    assert_eq!(sensor_time(&first), 0);
    assert!(first.iter().any(|m| matches!(m, MavMessage::HIL_GPS(_))));
    assert!(
        first
            .iter()
            .any(|m| matches!(m, MavMessage::HIL_STATE_QUATERNION(_)))
    );
    for k in 1..=30u64 {
        out.clear();
        let h = l
            .handle(
                &actuator_controls_message(0, [0.0; 16], false),
                &mut NullSink,
                &mut out,
            )
            .unwrap();
        assert_eq!(h, Handled::Stepped);
        assert_eq!(sensor_time(&decode(&out)), 4000 * k);
        assert_eq!(l.simulation().step_index(), 4 * k);
    }
    out.clear();
    let hb = MavMessage::HEARTBEAT(mavlink::dialects::common::HEARTBEAT_DATA::default());
    assert_eq!(
        l.handle(&hb, &mut NullSink, &mut out).unwrap(),
        Handled::Ignored
    );
    assert!(out.is_empty());
    let c = l.counters();
    assert_eq!((c.frames, c.heartbeats, c.free_frames), (30, 1, 0));
}

/// On the ground, disarmed, without noise: accel (0, 0, −g) within f32 rounding
/// (1e-5 m/s²), gyro 0, mag the world field (level, heading north), pressure ISA at
/// the home altitude 488 m within 0.01 Pa (f32 of ~955 hPa); the GPS sent every 25th
/// frame (10 Hz at 4 ms frames).
#[test]
fn sensors_at_rest_without_noise() {
    let s = scenario();
    let mut o = LockstepOptions::default();
    o.sensors.imu = rotorlab_sim::sensor::ImuSpec::default();
    o.sensors.mag_noise_density = 0.0;
    o.sensors.baro_noise_pa = 0.0;
    o.sensors.gps.noise_horizontal_m = 0.0;
    o.sensors.gps.noise_vertical_m = 0.0;
    o.sensors.gps.noise_velocity_m_s = 0.0;
    let mut l = lockstep(&s, o);
    let mut out = Vec::new();
    l.start(&mut out).unwrap();
    let mut gps = 0;
    for _ in 0..100 {
        out.clear();
        l.free_frame(&mut NullSink, &mut out).unwrap();
        for m in decode(&out) {
            match m {
                MavMessage::HIL_SENSOR(d) => {
                    assert!(d.xacc.abs() < 1e-5 && d.yacc.abs() < 1e-5, "{d:?}");
                    assert!((f64::from(d.zacc) + 9.80665).abs() < 1e-5, "{d:?}");
                    assert_eq!([d.xgyro, d.ygyro, d.zgyro], [0.0; 3]);
                    let mag = [d.xmag, d.ymag, d.zmag].map(f64::from);
                    for (m, w) in mag.iter().zip(o.sensors.mag_ned_gauss.iter()) {
                        assert!((m - w).abs() < 1e-6, "{mag:?}");
                    }
                    let p = f64::from(d.abs_pressure) * 100.0;
                    assert!((p - isa_pressure_pa(488.0)).abs() < 0.01, "{p}");
                    assert_eq!(d.fields_updated.bits(), 0x1FF | 0x1A00);
                }
                MavMessage::HIL_GPS(g) => {
                    gps += 1;
                    assert_eq!((g.lat, g.lon, g.alt), (473_977_420, 85_455_940, 488_000));
                    assert_eq!((g.fix_type, g.satellites_visible), (3, 10));
                }
                _ => {}
            }
        }
    }
    assert_eq!(gps, 4, "frames 25, 50, 75, 100");
    assert_eq!(l.counters().free_frames, 100);
}

/// A frame of 2.5 ms with dt 1 ms is refused with a one-line error; a restart puts
/// the time back to 0 and counts.
#[test]
fn frame_check_and_restart() {
    let s = scenario();
    let o = LockstepOptions {
        frame_s: 0.0025,
        ..LockstepOptions::default()
    };
    let e = Px4Lockstep::new(&s, ActuatorMap::for_vehicle(&s.vehicle, None).unwrap(), o)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("PX4 link: the frame period 0.0025 s"), "{e}");
    let mut l = lockstep(&s, LockstepOptions::default());
    let mut out = Vec::new();
    l.start(&mut out).unwrap();
    for _ in 0..10 {
        l.free_frame(&mut NullSink, &mut out).unwrap();
    }
    assert_eq!(l.time_us(), 40_000);
    l.restart().unwrap();
    assert_eq!((l.time_us(), l.counters().restarts), (0, 1));
}
