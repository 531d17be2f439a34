//! `rotorlab identify pem` and `identify n4sid` on a record of seed 004's roll axis
//! (`004_d4713ef186febe84.txt` eq. 10: φ̇ = p, ṗ = −0.048 φ − 4.92 p + 3.3047 u), PRBS
//! input at 100 Hz, noise-free, written as CSV.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::process::Command;

use nalgebra::DMatrix;
use rotorlab_lti::{Discretization, Domain, Lti, StateSpace, c2d, parse_model_file};

fn roll_axis() -> StateSpace {
    StateSpace::new(
        DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -0.048, -4.92]),
        DMatrix::from_row_slice(2, 1, &[0.0, 3.3047]),
        DMatrix::identity(2, 2),
        DMatrix::zeros(2, 1),
        Domain::Continuous,
    )
    .unwrap()
}

fn record(dir: &std::path::Path) {
    let u = rotorlab_sysid::signal::Prbs::new(9, 0.1, 0.2)
        .unwrap()
        .generate(60.0, 0.01)
        .unwrap();
    let d = c2d(&roll_axis(), 0.01, Discretization::Zoh).unwrap();
    let y = rotorlab_sysid::simulate_ss(&d, std::slice::from_ref(&u.value), None).unwrap();
    let mut csv = String::from("t_s,u,roll,p\n");
    for k in 0..u.value.len() {
        csv.push_str(&format!(
            "{},{},{},{}\n",
            u.t_s[k], u.value[k], y[0][k], y[1][k]
        ));
    }
    std::fs::write(dir.join("roll.csv"), csv).unwrap();
}

fn run(args: &[&str], dir: &std::path::Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorlab"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

/// PEM started at half the true values recovers the continuous A[1,0], A[1,1], B[1,0] on
/// noise-free data: the written (discrete) model equals the ZOH discretisation of the
/// truth to 1e-4 in every entry.
#[test]
fn pem_recovers_the_roll_axis() {
    let dir = tempfile::tempdir().unwrap();
    record(dir.path());
    let start = r#"
kind = "ss"
a = [[0.0, 1.0], [-0.024, -2.46]]
b = [[0.0], [1.65]]
c = [[1.0, 0.0], [0.0, 1.0]]
d = [[0.0], [0.0]]
domain = { kind = "continuous" }
"#;
    std::fs::write(dir.path().join("start.toml"), start).unwrap();
    let (ok, text) = run(
        &[
            "identify",
            "pem",
            "roll.csv",
            "--inputs",
            "u",
            "--outputs",
            "roll,p",
            "--model",
            "start.toml",
            "--free",
            "a[1,0],a[1,1],b[1,0]",
            "--continuous",
            "--out",
            "pem",
        ],
        dir.path(),
    );
    assert!(ok, "{text}");
    let m = parse_model_file(&std::fs::read_to_string(dir.path().join("pem/model.toml")).unwrap())
        .unwrap();
    let got = m.model.to_ss().unwrap();
    let truth = c2d(&roll_axis(), 0.01, Discretization::Zoh).unwrap();
    assert!((got.a() - truth.a()).abs().max() < 1e-4, "{}", got.a());
    assert!((got.b() - truth.b()).abs().max() < 1e-4, "{}", got.b());
}

/// N4SID with the order left to the singular values finds two states, stable, fitting the
/// record to better than 99 %.
#[test]
fn n4sid_finds_a_stable_second_order_model() {
    let dir = tempfile::tempdir().unwrap();
    record(dir.path());
    let (ok, text) = run(
        &[
            "identify",
            "n4sid",
            "roll.csv",
            "--inputs",
            "u",
            "--outputs",
            "roll,p",
            "--out",
            "ss",
        ],
        dir.path(),
    );
    assert!(ok, "{text}");
    assert!(
        text.contains("order 2") && text.contains("stable"),
        "{text}"
    );
    for line in text.lines().filter(|l| l.contains("fit ")) {
        let f: f64 = line
            .split("fit ")
            .nth(1)
            .unwrap()
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(f > 99.0, "{line}");
    }
    let m = parse_model_file(&std::fs::read_to_string(dir.path().join("ss/model.toml")).unwrap())
        .unwrap();
    assert_eq!(m.model.to_ss().unwrap().nstates(), 2);
}

#[test]
fn bad_free_entries_are_named() {
    let dir = tempfile::tempdir().unwrap();
    record(dir.path());
    std::fs::write(dir.path().join("start.toml"), "kind = \"ss\"\na = [[0.5]]\nb = [[1.0]]\nc = [[1.0]]\nd = [[0.0]]\ndomain = { kind = \"discrete\", dt = 0.01 }\n").unwrap();
    let (ok, text) = run(
        &[
            "identify",
            "pem",
            "roll.csv",
            "--inputs",
            "u",
            "--outputs",
            "roll",
            "--model",
            "start.toml",
            "--free",
            "q[0,0]",
            "--out",
            "o",
        ],
        dir.path(),
    );
    assert!(!ok && text.contains("--free"), "{text}");
}
