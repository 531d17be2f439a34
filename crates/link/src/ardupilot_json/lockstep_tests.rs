//! The lockstep state machine driven directly (no socket): frame classification, the
//! sensor stage, and frames that are not a whole number of physics steps.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rotorlab_sim::Scenario;
use rotorlab_sim::log::{LogTable, NullSink};

use super::*;

fn scenario(extra: &str) -> Scenario {
    let text = format!(
        "name = \"lockstep\"\nvehicle = \"iris-plus\"\nduration_s = 60.0\nseed = 5\n\
         [integration]\nmethod = \"rk4\"\ndt_s = 0.001\n[log]\nrate_hz = 100.0\n{extra}"
    );
    Scenario::from_toml_str("lockstep.toml", &text, std::path::Path::new(".")).unwrap()
}

fn lockstep(s: &Scenario) -> Lockstep<'_> {
    Lockstep::new(s, MotorMap::for_vehicle(&s.vehicle, None).unwrap()).unwrap()
}

fn idle(frame: u32, rate_hz: u16) -> ServoPacket {
    ServoPacket::new16(rate_hz, frame, &[1000; 4])
}

/// The module docs' table: first → start; same → duplicate; +1 → next (0 lost); +4 →
/// next with 3 lost; 0 → restart; 65 back → restart; 64 back → stale.
#[test]
fn frame_counts_are_classified_as_documented() {
    let s = scenario("");
    let mut l = lockstep(&s);
    assert_eq!(l.classify(7), FrameKind::Start);
    l.handle(&idle(100, 1000), &mut NullSink).unwrap();
    assert_eq!(l.classify(100), FrameKind::Duplicate);
    assert_eq!(l.classify(101), FrameKind::Next { lost: 0 });
    assert_eq!(l.classify(104), FrameKind::Next { lost: 3 });
    assert_eq!(l.classify(0), FrameKind::Restart);
    assert_eq!(l.classify(100 - REORDER_WINDOW - 1), FrameKind::Restart);
    assert_eq!(l.classify(100 - REORDER_WINDOW), FrameKind::Stale);
    assert_eq!(l.classify(99), FrameKind::Stale);
}

/// Without `[sensor.imu]` the reply's IMU is the truth: on the ground with idle
/// motors the accelerometer reads (0, 0, −g) exactly (the ground's support) and the
/// gyro zero. With `[sensor.imu]` (biases only, no noise) the gyro reads the turn-on
/// bias (1, −1, 0.5) deg/s and the accelerometer the truth plus its bias
/// (0.1, −0.2, 0.3) m/s², within 1e-12.
#[test]
fn imu_is_the_truth_or_the_scenario_sensor_model() {
    let truth = scenario("");
    let mut l = lockstep(&truth);
    l.handle(&idle(0, 1000), &mut NullSink).unwrap();
    let r = l.last_state().unwrap();
    assert_eq!(r.imu.accel_body, [0.0, 0.0, -9.80665]);
    assert_eq!(r.imu.gyro, [0.0; 3]);

    let biased = scenario(
        "[sensor.imu]\ngyro_bias_deg_s = [1.0, -1.0, 0.5]\naccel_bias_m_s2 = [0.1, -0.2, 0.3]\n",
    );
    let mut l = lockstep(&biased);
    for k in 0..10 {
        l.handle(&idle(k, 1000), &mut NullSink).unwrap();
    }
    let r = l.last_state().unwrap();
    for (got, want) in r.imu.gyro.iter().zip([1.0, -1.0, 0.5]) {
        assert!(
            (got - want * std::f64::consts::PI / 180.0).abs() < 1e-12,
            "{r:?}"
        );
    }
    for (got, want) in r.imu.accel_body.iter().zip([0.1, -0.2, 0.3 - 9.80665]) {
        assert!((got - want).abs() < 1e-12, "{r:?}");
    }
}

/// A 300 Hz frame with a 1 ms physics step is 3.33 steps: it is flown as 3 steps
/// (timestamps 3 ms apart within 1e-12 s) and reported once as a mismatch; 500 Hz is
/// exactly 2 steps and is not.
#[test]
fn frames_that_are_not_whole_steps_are_rounded_and_reported() {
    let s = scenario("");
    let mut l = lockstep(&s);
    assert_eq!(l.steps_per_frame(500), 2);
    l.handle(&idle(0, 500), &mut NullSink).unwrap();
    assert_eq!(l.frame_mismatch(), None);
    l.handle(&idle(1, 300), &mut NullSink).unwrap();
    l.handle(&idle(2, 300), &mut NullSink).unwrap();
    assert_eq!(l.frame_mismatch(), Some((300, 3)));
    let t = l.last_state().unwrap().timestamp;
    assert!((t - 0.008).abs() < 1e-12, "{t}");
    assert_eq!(l.steps_per_frame(1), 1000);
    assert_eq!(l.steps_per_frame(u16::MAX), 1);
}

/// The log gets a row every 10 physics steps (100 Hz at 1 ms) with the columns of
/// `rotorlab simulate`: 25 frames of 2 steps → rows at t = 0, 0.01, ..., 0.04 s.
#[test]
fn log_rows_follow_the_scenario_log_rate() {
    let s = scenario("");
    let mut l = lockstep(&s);
    let mut table = LogTable::new(rotorlab_sim::run::log_columns(&s)).unwrap();
    for k in 0..25 {
        l.handle(&idle(k, 500), &mut table).unwrap();
    }
    assert_eq!(table.n_rows(), 5);
    let t = table.column("t").unwrap();
    for (i, ti) in t.iter().enumerate() {
        assert!((ti - 0.01 * i as f64).abs() < 1e-12, "{t:?}");
    }
}
