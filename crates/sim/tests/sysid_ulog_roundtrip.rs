//! A sweep flown in rotorlab, exported as a PX4 ULog, read back and identified: the roll
//! rate response of the nonlinear IRIS+ under its cascade (the injection after the
//! controller, seed `001_4e85cbc9babbdfaf.txt` §3.3) against the vehicle's own physics.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

mod common;

use rotorlab_data::ulog::Ulog;
use rotorlab_sim::Scenario;
use rotorlab_sim::linearize::{InputKind, LinearizeOptions, linearize_hover};
use rotorlab_sim::ulog_export::UlogExport;
use rotorlab_sysid::freq::{FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};

/// Through the ULog topics PX4 uses (`actuator_outputs.output[i]` for the commanded rotor
/// speeds, `vehicle_angular_velocity.xyz[0]`), the estimated p/τ_x is within 1 dB and 5° of
/// the hover linearisation of the vehicle (wrench inputs through the motor lag,
/// `rotorlab linearize iris-plus --inputs wrench --rotor-states`) wherever the coherence is
/// at least 0.9 over 2–30 rad/s, and that band covers more than two octaves (the worst
/// deviation measured, −0.5 dB at 2 rad/s, is the estimator's own bias: the same input
/// through the exact linear model gives it too). (The bare rigid body with motor lag
/// `1/(J_xx s (τ_m s + 1))` is exactly what the linearisation gives here.) The log runs at the physics
/// rate: sampled at 200 Hz, the commanded torque, which changes every 1 ms step, aliases,
/// and the estimate falls 1.5 dB short at 2 rad/s (measured).
#[test]
fn flown_sweep_through_ulog_identifies_the_roll_rate_response() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = TischlerSweep::new(SweepParams {
        omega_min_rad_s: 0.5,
        omega_max_rad_s: 60.0,
        t_rec_s: 90.0,
        t_fade_s: 3.0,
        amplitude: 0.05,
        ..SweepParams::default()
    })
    .unwrap()
    .generate(0.001)
    .unwrap();
    std::fs::write(
        dir.path().join("sweep.csv"),
        sweep.to_table("tau_x", "N m").unwrap().to_csv_string(),
    )
    .unwrap();
    let text = r#"
format = "rotorlab-scenario-1"
name = "roll-sweep"
vehicle = "iris-plus"
duration_s = 94.0
[log]
rate_hz = 1000.0
[initial]
position_m = [0.0, 0.0, -5.0]
[[injection]]
signal_csv = "sweep.csv"
at = "torque_x_nm"
start_s = 2.0
"#;
    let s = Scenario::from_toml_str("sweep.toml", text, dir.path()).unwrap();
    let mut export = UlogExport::new(&s).unwrap();
    rotorlab_sim::run::run_to(&s, &mut export).unwrap();
    let log = Ulog::from_bytes(&export.to_bytes().unwrap()).unwrap();
    let outputs = log.table("actuator_outputs", 0).unwrap();
    let rates = log.table("vehicle_angular_velocity", 0).unwrap();
    let t = outputs.column("t_s").unwrap();
    assert_eq!(t.len(), rates.column("t_s").unwrap().len());
    // τ_x commanded = Σ E[1][i] ω_cmd,i² (the allocation's roll row).
    let e = *s.vehicle.allocation().control();
    let n = s.vehicle.n_rotors();
    let omega: Vec<Vec<f64>> = (0..n)
        .map(|i| outputs.column(&format!("output[{i}]")).unwrap())
        .collect();
    let p = rates.column("xyz[0]").unwrap();
    let t0 = t[0];
    let keep: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] - t0 >= 2.0 && t[k] - t0 < 92.0)
        .collect();
    let tau: Vec<f64> = keep
        .iter()
        .map(|&k| (0..n).map(|i| e[(1, i)] * omega[i][k] * omega[i][k]).sum())
        .collect();
    let out: Vec<f64> = keep.iter().map(|&k| p[k]).collect();
    let mut opts = FrfOptions::for_record(90.0).unwrap();
    opts.omega_min_rad_s = 2.0;
    opts.omega_max_rad_s = 30.0;
    let est = estimate_frf(
        &[Segment {
            input: &tau,
            output: &out,
        }],
        0.001,
        &opts,
    )
    .unwrap();
    let lin = linearize_hover(
        &s.vehicle,
        &LinearizeOptions {
            inputs: InputKind::Wrench,
            include_rotor_states: true,
            ..LinearizeOptions::default()
        },
    )
    .unwrap();
    let (a, b) = (lin.ss.a(), lin.ss.b());
    let p_index = lin.ss.state_labels().iter().position(|l| l == "p").unwrap();
    // p/τ_x of the linearised vehicle: e_pᵀ (jωI − A)⁻¹ B e_τx.
    let linearised = |w: f64| common::frf::state_response(a, b, p_index, 1, w);
    let (lo, hi) = common::frf::assert_close(&est, 0.9, linearised, 1.0, 5.0);
    assert!(hi / lo > 4.0, "coherent band {lo}..{hi} rad/s");
}
