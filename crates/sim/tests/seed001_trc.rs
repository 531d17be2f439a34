//! Seed 001 (`001_4e85cbc9babbdfaf.txt`) §4.2: the model-based TRC flying the
//! identified IRIS+ (`vehicles/iris-plus-identified.toml`) through its RC channels,
//! `scenarios/seed001-trc-velocity-step.toml`.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use rotorlab_sim::Scenario;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn at(log: &rotorlab_sim::log::LogTable, name: &str, t: f64) -> f64 {
    let ts = log.column("t").unwrap();
    let k = ts
        .iter()
        .position(|x| (x - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no row at t = {t}"));
    log.column(name).unwrap()[k]
}

/// The 1 m/s longitudinal step: the velocity follows it with the integrator removing
/// the error (within 2 % at 15 s after the step; 1.5 % measured, the slow outer-loop
/// pole of Table 4.3, −0.07 1/s), with no lateral or vertical motion (the channels are
/// decoupled: exactly zero), and back to hover within 1 cm/s 10 s after the stop.
#[test]
fn trc_tracks_a_velocity_step_on_the_identified_iris() {
    let s = Scenario::load(&root().join("seed001-trc-velocity-step.toml")).unwrap();
    let log = rotorlab_sim::run(&s).unwrap().log;
    let vx_end = at(&log, "vx", 16.0);
    assert!((vx_end - 1.0).abs() < 0.02, "{vx_end}");
    // Rise: 90 % of the step within 3.5 s (measured 2.4 s: the 0.7 s command filter,
    // the 0.175 s delay and the attitude loop).
    assert!(at(&log, "vx", 4.5) > 0.9, "{}", at(&log, "vx", 4.5));
    for name in ["vy", "vz", "roll"] {
        let m = log
            .column(name)
            .unwrap()
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        assert_eq!(m, 0.0, "{name}");
    }
    assert!(
        at(&log, "vx", 26.0).abs() < 0.01,
        "{}",
        at(&log, "vx", 26.0)
    );
}

/// The pitch stick moves at the step (t = 1 s) but the attitude answers only after
/// the identified longitudinal delay τ_long = 0.175 s (seed 001 Table 3.1).
#[test]
fn the_identified_delay_holds_the_attitude_back() {
    let s = Scenario::load(&root().join("seed001-trc-velocity-step.toml")).unwrap();
    let log = rotorlab_sim::run(&s).unwrap().log;
    assert!(at(&log, "rc_pitch_us", 1.0) < 1478.0);
    assert_eq!(at(&log, "pitch", 1.17), 0.0);
    assert!(at(&log, "pitch", 1.19) < 0.0);
}

/// The heading-frame transform (seed 001 §4.1.3): a north velocity command at heading
/// 90° gives the same north motion as at heading 0 (to 1e-9 m/s), the pitch channel
/// idle and the roll channel doing the work.
#[test]
fn the_heading_frame_transform_turns_the_command() {
    let text = std::fs::read_to_string(root().join("seed001-trc-velocity-step.toml")).unwrap();
    let north = rotorlab_sim::run(&Scenario::from_toml_str("a.toml", &text, &root()).unwrap())
        .unwrap()
        .log;
    let turned = text.replace(
        "position_m = [0.0, 0.0, -1.5]",
        "position_m = [0.0, 0.0, -1.5]\neuler_deg = [0.0, 0.0, 90.0]",
    );
    let east = rotorlab_sim::run(&Scenario::from_toml_str("b.toml", &turned, &root()).unwrap())
        .unwrap()
        .log;
    // Roll and pitch channels have different models, so the north response differs a
    // little; the pitch stick stays inside the deadband (1508 ± 30 µs: no command; the
    // inverse deadband puts a vanishing command at the band's edge).
    let vx_e = at(&east, "vx", 16.0);
    assert!((vx_e - 1.0).abs() < 0.05, "{vx_e}");
    assert!(at(&east, "vy", 16.0).abs() < 1e-9);
    assert!(
        east.column("rc_pitch_us")
            .unwrap()
            .iter()
            .all(|p| (p - 1508.0).abs() <= 30.0 + 1e-9)
    );
    assert!(at(&north, "vy", 16.0).abs() < 1e-12);
}

/// A rotor-speed controller on the identified vehicle, and the TRC on a rotor
/// vehicle, are refused with one line naming the key.
#[test]
fn controllers_must_match_the_plant() {
    let text = std::fs::read_to_string(root().join("seed001-trc-velocity-step.toml")).unwrap();
    let e = Scenario::from_toml_str(
        "a.toml",
        &text.replace("kind = \"trc\"", "kind = \"cascade\""),
        &root(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("controller.kind") && e.contains("rotor speeds"),
        "{e}"
    );
    let e = Scenario::from_toml_str(
        "b.toml",
        &text.replace(
            "vehicle = \"iris-plus-identified\"",
            "vehicle = \"iris-plus\"",
        ),
        &root(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("controller.kind") && e.contains("identified vehicle"),
        "{e}"
    );
}

/// Seed 001 §5 velocity doublets (`scenarios/seed001-doublets.toml`: +A for 2 s, −A for
/// 2 s, A = 0.5, 2 and 5 m/s). The TRC is nearly linear up to 2 m/s — the first peak is the
/// same fraction of the command at 0.5 and 2 m/s (within 1 %; 0.88 measured), the reverse
/// peak within 2 % (0.778 and 0.770: the stick deadband) — and back in
/// hover (below 5 cm/s) 12 s after each; at 5 m/s the sticks reach their 30° limit and the
/// reverse half falls short (below 70 % of the small-signal fraction; 0.475 against 0.77
/// measured).
#[test]
fn doublets_are_linear_until_the_sticks_saturate() {
    let s = Scenario::load(&root().join("seed001-doublets.toml")).unwrap();
    let log = rotorlab_sim::run(&s).unwrap().log;
    let t = log.column("t").unwrap();
    let vx = log.column("vx").unwrap();
    let window = |t0: f64| -> Vec<(f64, f64)> {
        t.iter()
            .zip(&vx)
            .filter(|(t, _)| **t >= t0 && **t < t0 + 15.0)
            .map(|(t, v)| (*t, *v))
            .collect()
    };
    let mut ratios = Vec::new();
    for (a, t0) in [(0.5, 2.0), (2.0, 17.0), (5.0, 32.0)] {
        let w = window(t0);
        let peak = w.iter().fold(f64::NEG_INFINITY, |m, (_, v)| m.max(*v)) / a;
        let trough = w.iter().fold(f64::INFINITY, |m, (_, v)| m.min(*v)) / a;
        let end = w
            .iter()
            .filter(|(t, _)| *t > t0 + 12.0)
            .fold(0.0_f64, |m, (_, v)| m.max(v.abs()));
        assert!(end < 0.05, "A = {a}: {end} m/s 12 s after the doublet");
        ratios.push((peak, trough));
    }
    assert!(
        (ratios[0].0 - ratios[1].0).abs() < 0.01 * ratios[0].0,
        "{ratios:?}"
    );
    assert!(
        (ratios[0].1 - ratios[1].1).abs() < 0.02 * ratios[0].1.abs(),
        "{ratios:?}"
    );
    assert!(ratios[2].1.abs() < 0.7 * ratios[0].1.abs(), "{ratios:?}");
}
