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
