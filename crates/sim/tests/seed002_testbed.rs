//! Seed 002 (`002_a62f4c029c233bfd.txt`) §4.4: an attitude controller designed on the
//! free IRIS+ flown on the 3-DOF gimbal testbed (`vehicles/iris-plus-testbed.toml`,
//! `scenarios/seed002-testbed-fl-steps.toml`). The rings add inertia to pitch and yaw
//! only (about 50 times the vehicle's own with the assumed ring numbers), so roll
//! answers as in free flight and pitch and yaw lag, as the thesis reports on its rig.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use rotorlab_sim::Scenario;

#[test]
fn roll_is_free_pitch_and_yaw_carry_the_rings() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let s = Scenario::load(&root.join("seed002-testbed-fl-steps.toml")).unwrap();
    assert!(matches!(
        s.plant,
        rotorlab_sim::scenario::PlantKind::Testbed(_)
    ));
    let out = rotorlab_sim::run(&s).unwrap();
    let log = &out.log;
    let t = log.column("t").unwrap();
    let k = t.iter().position(|x| (x - 1.5).abs() < 1e-9).unwrap();
    let deg = |name: &str| log.column(name).unwrap()[k].to_degrees();
    // 0.5 s after the 20° steps: roll within 2° of its target (18.3° measured, the
    // free-flight λ = 8.3 rad/s double pole gives 19.1°), pitch below a quarter of it
    // (2.6° measured), yaw below 3° of 10° (1.35° measured).
    assert!(deg("roll") > 18.0, "{}", deg("roll"));
    assert!(deg("pitch") < 5.0, "{}", deg("pitch"));
    assert!(deg("yaw") < 3.0, "{}", deg("yaw"));
    // Translation is locked: the position stays at the pivot.
    for c in ["x", "y", "z", "vx", "vy", "vz"] {
        assert!(log.column(c).unwrap().iter().all(|v| *v == 0.0), "{c}");
    }
}

/// Seed 002 Table 4.2's seven (λ_φ, λ_θ, λ_ψ) with feedback linearisation of the
/// testbed's own model (`scenarios/seed002-testbed-steps.toml`, one axis at a time).
/// The exact inversion leaves roll and pitch without overshoot in every column (below
/// 1 %; 0.5 % measured at most, from the saturated start) and faster as λ grows (pitch
/// rise 2.21 s → 0.53 s measured); yaw, whose torque saturates first, overshoots more
/// as λ_ψ grows (0.02 % → 28 % measured). The thesis reports the same trend, "small
/// values ... slowly response with no overshoot ... in contrast to bigger values", and
/// chose the fourth column as the compromise.
#[test]
fn table_4_2_lambda_columns_trade_speed_for_yaw_overshoot() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let text = std::fs::read_to_string(root.join("seed002-testbed-steps.toml")).unwrap();
    let columns = [
        (5.0, 1.5, 6.0),
        (8.0, 2.5, 7.5),
        (11.0, 3.0, 9.0),
        (13.0, 3.5, 10.0),
        (15.0, 4.0, 11.0),
        (17.0, 5.0, 12.5),
        (20.0, 7.0, 14.0),
    ];
    let mut last_rise = f64::INFINITY;
    let mut last_yaw_os = -1.0;
    for (lr, lp, ly) in columns {
        let t = text.replace(
            "kind = \"testbed_feedback_linearisation\"",
            &format!(
                "kind = \"testbed_feedback_linearisation\"\nlambda_roll = {lr}\nlambda_pitch = {lp}\nlambda_yaw = {ly}"
            ),
        );
        let s = Scenario::from_toml_str("lambda.toml", &t, &root).unwrap();
        let summary = rotorlab_sim::run(&s).unwrap().summary;
        let step = |axis: &str, t_s: f64| {
            summary
                .steps
                .iter()
                .find(|m| m.axis == axis && (m.t_s - t_s).abs() < 1e-9)
                .unwrap_or_else(|| panic!("no {axis} step at {t_s} s"))
                .clone()
        };
        let roll = step("roll", 1.0);
        let pitch = step("pitch", 8.0);
        let yaw = step("yaw", 20.0);
        assert!(roll.overshoot_pct < 1.0, "λ_φ {lr}: {roll:?}");
        assert!(pitch.overshoot_pct < 1.0, "λ_θ {lp}: {pitch:?}");
        let rise = pitch.rise_time_s.unwrap();
        assert!(rise < last_rise, "λ_θ {lp}: rise {rise} s");
        let os = yaw.overshoot_pct;
        assert!(os > last_yaw_os, "λ_ψ {ly}: overshoot {os} %");
        last_rise = rise;
        last_yaw_os = os;
    }
    assert!(last_yaw_os > 20.0, "{last_yaw_os}");
}
