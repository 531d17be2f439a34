//! Seed 004 (`004_d4713ef186febe84.txt`) §4: LQR with reference scaling N̄ flown on the
//! eq. (10) model as a plant (`vehicles/seed004-attitude.toml`,
//! `scenarios/seed004-lqr-own-model.toml`).
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use nalgebra::DMatrix;
use rotorlab_sim::Scenario;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// 2 % settling time [s] of each angle of `ẋ = (A − BK) x` from 10° (exact matrix
/// exponential steps of 10 ms): the reference the flown plant is compared with.
fn predicted_settling(q: &DMatrix<f64>) -> [f64; 3] {
    let text = rotorlab_vehicle::identified::builtin_model_text("seed004-attitude").unwrap();
    let rotorlab_lti::Model::Ss(ss) = rotorlab_lti::parse_model_file(text).unwrap().model else {
        panic!()
    };
    let k = rotorlab_lti::lqr(ss.a(), ss.b(), q, &DMatrix::identity(3, 3), None)
        .unwrap()
        .k;
    let ac = ss.a() - ss.b() * &k;
    let phi = (ac * 0.01).exp();
    let mut x = nalgebra::DVector::from_vec(vec![
        10f64.to_radians(),
        0.0,
        10f64.to_radians(),
        0.0,
        10f64.to_radians(),
        0.0,
    ]);
    let mut last = [0.0; 3];
    for step in 1..=6000 {
        x = &phi * x;
        for (a, i) in [0, 2, 4].into_iter().enumerate() {
            if x[i].abs() > 0.02 * 10f64.to_radians() {
                last[a] = f64::from(step) * 0.01;
            }
        }
    }
    last
}

fn flown_settling(log: &rotorlab_sim::log::LogTable) -> [f64; 3] {
    let t = log.column("t").unwrap();
    ["roll", "pitch", "yaw"].map(|axis| {
        let v = log.column(axis).unwrap();
        t.iter()
            .zip(&v)
            .filter(|(_, a)| a.abs() > 0.02 * 10f64.to_radians())
            .map(|(t, _)| *t)
            .fold(0.0, f64::max)
    })
}

/// Regulation from [10 10 10]° with Q = I, R = I: the plant flown by the simulator settles
/// each angle within 0.05 s of the closed loop's own prediction (7.2 s roll, 6.3 s pitch,
/// 25.8 s yaw); yaw is the slowest, as the paper reports (its input effectiveness
/// 0.057643 is 60 times smaller than roll's).
#[test]
fn regulation_from_ten_degrees_matches_the_closed_loop() {
    let s = Scenario::load(&root().join("seed004-lqr-own-model.toml")).unwrap();
    let log = rotorlab_sim::run(&s).unwrap().log;
    let flown = flown_settling(&log);
    let predicted = predicted_settling(&DMatrix::identity(6, 6));
    for a in 0..3 {
        assert!(
            (flown[a] - predicted[a]).abs() < 0.05,
            "axis {a}: {} vs {}",
            flown[a],
            predicted[a]
        );
    }
    assert!(flown[2] > flown[0] && flown[2] > flown[1]);
}

/// N̄ makes a step reference exact. On roll and pitch it is nearly 1 (their stiffness
/// terms −0.048 and −0.022 are small against B K), but on yaw
/// `N̄ = (0.023 + 0.057643 k₁)/0.057643 ≈ 1.077`: a 5° yaw command settles within 0.01° of
/// 5° at 80 s with N̄, and about 7 % short without it (`u = r − Kx`, eq. 12 as printed).
#[test]
fn reference_scaling_removes_the_steady_state_error() {
    let text = std::fs::read_to_string(root().join("seed004-lqr-own-model.toml")).unwrap();
    let step = text
        .replace(
            "euler_deg = [10.0, 10.0, 10.0]",
            "euler_deg = [0.0, 0.0, 0.0]",
        )
        .replace("yaw_deg = 0.0", "yaw_deg = 5.0")
        .replace("duration_s = 40.0", "duration_s = 80.0");
    let run = |t: &str| {
        let s = Scenario::from_toml_str("s4.toml", t, &root()).unwrap();
        let log = rotorlab_sim::run(&s).unwrap().log;
        log.column("yaw")
            .unwrap()
            .last()
            .copied()
            .unwrap()
            .to_degrees()
    };
    let scaled = run(&step);
    assert!((scaled - 5.0).abs() < 0.01, "{scaled}");
    let raw = run(&step.replace(
        "kind = \"state_feedback\"",
        "kind = \"state_feedback\"\nreference_scaling = false",
    ));
    assert!(raw < 0.95 * 5.0 && raw > 0.9 * 5.0, "{raw}");
}

/// The rotor-vehicle cascade cannot fly the linear model, nor state feedback a rotor
/// vehicle: one line naming the key.
#[test]
fn controllers_must_match_the_linear_plant() {
    let text = std::fs::read_to_string(root().join("seed004-lqr-own-model.toml")).unwrap();
    let e = Scenario::from_toml_str(
        "a.toml",
        &text.replace("kind = \"state_feedback\"", "kind = \"attitude_pid\""),
        &root(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("controller.kind") && e.contains("state_feedback"),
        "{e}"
    );
    let e = Scenario::from_toml_str(
        "b.toml",
        &text.replace("vehicle = \"seed004-attitude\"", "vehicle = \"f450\""),
        &root(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("controller.kind") && e.contains("linear attitude plant"),
        "{e}"
    );
}
