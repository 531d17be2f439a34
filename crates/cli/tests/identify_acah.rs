//! `rotorlab identify acah` on a record of seed 001's longitudinal model
//! (`models/iris-plus-long.toml` with u in ft/s, τ = 0.175 s) driven by a 240 s Tischler
//! sweep from 0.1 rad/s: the six gains come back within 5 %, the delay within one sample,
//! and the model and table are written. (With a 90 s sweep from 0.3 rad/s the slow
//! modes — X_u, and the attitude pole near −0.12 1/s set by K_I — lie below the band:
//! K_I and K_P trade off, K_P lands 22 % off with a small bound, and K_I, K_I_in, X_u
//! are flagged; `crates/sysid/tests/acah_seed001.rs`.)
#![allow(clippy::expect_used, clippy::unwrap_used)]

mod identify_common;

use identify_common::ok;
use nalgebra::DMatrix;
use rotorlab_lti::{Domain, InputHold, LsimOptions, StateSpace, lsim};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};

/// Seed 001 Table 3.1: X_u, K_D, K_P, K_I, K_D_in, K_P_in, K_I_in, τ.
const TRUTH: [f64; 8] = [
    -0.1081, 6.88, 10.931, 1.235, 0.0053854, 0.0069518, 0.001443, 0.175,
];

#[test]
fn the_seed001_structure_is_identified_from_a_sweep_record() {
    let [xu, kd, kp, ki, kdi, kpi, kii, tau] = TRUTH;
    let a = DMatrix::from_row_slice(
        4,
        4,
        &[
            xu, -32.513, 0.0, 0.0, 0.0, -kd, 1.0, 0.0, 0.0, -kp, 0.0, 1.0, 0.0, -ki, 0.0, 0.0,
        ],
    );
    let b = DMatrix::from_row_slice(4, 1, &[0.0, kdi, kpi, kii]);
    let c = DMatrix::from_row_slice(2, 4, &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let sys = StateSpace::new(a, b, c, DMatrix::zeros(2, 1), Domain::Continuous)
        .unwrap()
        .with_input_delays(vec![tau])
        .unwrap();
    let sweep = TischlerSweep::new(SweepParams {
        omega_min_rad_s: 0.1,
        omega_max_rad_s: 25.0,
        t_rec_s: 240.0,
        t_fade_s: 5.0,
        amplitude: 100.0,
        ..SweepParams::default()
    })
    .unwrap()
    .generate(0.01)
    .unwrap();
    let opts = LsimOptions {
        x0: None,
        hold: InputHold::Zoh,
    };
    let y = lsim(&sys, &sweep.t_s, std::slice::from_ref(&sweep.value), &opts)
        .unwrap()
        .y;
    let mut csv = String::from("t_s,theta_cmd,theta,u\n");
    for k in 0..sweep.t_s.len() {
        csv.push_str(&format!(
            "{},{},{},{}\n",
            sweep.t_s[k], sweep.value[k], y[0][k], y[1][k]
        ));
    }
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rec.csv");
    std::fs::write(&rec, csv).unwrap();
    let out = dir.path().join("acah");
    let o = ok(&[
        "identify",
        "acah",
        rec.to_str().unwrap(),
        "--input",
        "theta_cmd",
        "--output",
        "theta",
        "--speed",
        "u",
        "--g",
        "32.513",
        "--trim",
        "0",
        "--omega-min",
        "0.4",
        "--omega-max",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.stdout.contains("J = "), "{}", o.stdout);
    let table = std::fs::read_to_string(out.join("acah.csv")).unwrap();
    let rows: Vec<Vec<String>> = table
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let value = |name: &str| -> (f64, bool) {
        let r = rows.iter().find(|r| r[0] == name).unwrap();
        (r[1].parse().unwrap(), r[5] == "1")
    };
    for (name, truth) in [
        ("K_D", kd),
        ("K_P", kp),
        ("K_I", ki),
        ("K_D_in", kdi),
        ("K_P_in", kpi),
        ("K_I_in", kii),
    ] {
        let (v, suspect) = value(name);
        assert!(
            (v - truth).abs() < 0.05 * truth.abs(),
            "{name} = {v}, seed 001: {truth}"
        );
        assert!(!suspect, "{name} flagged: {table}");
    }
    // The delay within one 10 ms sample (the record's zero-order hold adds half of one).
    let (t, _) = value("tau_s");
    assert!((t - tau).abs() < 0.01, "tau = {t} s, seed 001: {tau}");
    // X_u's pole (0.108 rad/s) sits just below the analysed band: sign and size only.
    let (x, _) = value("X_u");
    assert!(
        x < 0.0 && (x - xu).abs() < 0.25 * xu.abs(),
        "X_u = {x}, seed 001: {xu}"
    );
    let model = std::fs::read_to_string(out.join("model.toml")).unwrap();
    assert!(
        model.contains("input_delay_s") && model.contains("theta_cmd"),
        "{model}"
    );
}
