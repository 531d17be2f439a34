//! `[[injection]]`: signals added after the controller (seed 001 §3.3), on a rotor
//! vehicle's allocation and with clear errors for bad tables.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use rotorlab_sim::Scenario;

const BASE: &str = r#"
format = "rotorlab-scenario-1"
name = "inject"
vehicle = "iris-plus"
duration_s = 3.0
[initial]
position_m = [0.0, 0.0, -2.0]
"#;

fn scenario(dir: &std::path::Path, csv: &str, at: &str) -> Result<Scenario, String> {
    std::fs::write(dir.join("sig.csv"), csv).unwrap();
    let text =
        format!("{BASE}[[injection]]\nsignal_csv = \"sig.csv\"\nat = \"{at}\"\nstart_s = 1.0\n");
    Scenario::from_toml_str("inject.toml", &text, dir).map_err(|e| e.to_string())
}

/// A 0.2 s pulse of +0.5 N·m roll torque through the allocation's pseudo-inverse rolls
/// the hovering IRIS+ right (positive roll, FRD) before the cascade brings it back:
/// J_xx = 0.0218 kg m² (vehicles/iris-plus.toml), so the pulse alone gives
/// ½·(0.5/0.0218)·0.2² = 0.46 rad without feedback; with the cascade the peak must still
/// exceed 1°, and the vehicle is level again (within 0.5°) at the end.
#[test]
fn a_torque_pulse_rolls_the_rotor_vehicle() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(
        dir.path(),
        "t_s,tau\n0,0.5\n0.2,0.5\n0.2001,0\n",
        "torque_x_nm",
    )
    .unwrap();
    let log = rotorlab_sim::run(&s).unwrap().log;
    let roll = log.column("roll").unwrap();
    let peak = roll.iter().fold(0.0_f64, |m, r| m.max(*r));
    assert!(peak.to_degrees() > 1.0, "{}", peak.to_degrees());
    assert!(roll.last().unwrap().to_degrees().abs() < 0.5);
    // Nothing before the start.
    let t = log.column("t").unwrap();
    assert!(
        t.iter()
            .zip(&roll)
            .filter(|(t, _)| **t < 1.0)
            .all(|(_, r)| r.abs() < 1e-9)
    );
}

#[test]
fn bad_injections_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let e = scenario(dir.path(), "t_s,x\n0,1\n1,2\n", "rc_pitch_us").unwrap_err();
    assert!(
        e.contains("injection[0].at") && e.contains("omega_cmd_1"),
        "{e}"
    );
    let e = scenario(dir.path(), "t_s,x\n0,1\n0,2\n", "omega_cmd_1").unwrap_err();
    assert!(
        e.contains("injection[0].signal_csv") && e.contains("sig.csv:3"),
        "{e}"
    );
    let e = scenario(dir.path(), "t_s\n0\n1\n", "omega_cmd_1").unwrap_err();
    assert!(e.contains("injection[0].signal_csv"), "{e}");
}
