//! `rotorlab identify stand` and `rotorlab identify pendulum` run as the built binary: seed
//! 002 Table 3.1 to coefficients, row statuses and a vehicle-file fragment; pendulum
//! inertias against their formulas (seed 002 eqs. 3.3, 3.6).
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

mod identify_common;

use identify_common::*;

#[test]
fn stand_table_gives_coefficients_and_a_fragment() {
    // Seed 002 Table 3.1 (RPM, thrust, "drag" as torque); ρ = 1.225, d = 0.2413 m.
    let rows = [
        (1354.0, 0.000, 0.000),
        (2009.0, 0.315, 0.025),
        (2665.0, 1.153, 0.091),
        (3320.0, 2.088, 0.168),
        (3975.0, 2.978, 0.229),
        (4631.0, 3.830, 0.284),
        (5286.0, 4.850, 0.376),
        (5941.0, 6.157, 0.503),
        (6596.0, 7.440, 0.589),
        (7252.0, 7.895, 0.635),
        (7907.0, 7.866, 0.614),
    ];
    let mut text = String::from("rpm,thrust_n,torque_n_m\n");
    for (r, t, q) in rows {
        text.push_str(&format!("{r},{t},{q}\n"));
    }
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("stand.csv");
    std::fs::write(&table, text).unwrap();
    let frag = dir.path().join("rotor.toml");
    let o = ok(&[
        "identify",
        "stand",
        s(&table),
        "--diameter",
        "0.2413",
        "--out",
        s(&frag),
    ]);
    // Mean C_T of the seven used rows 0.1533 (sysid's test of Table 3.1, to 5e-4).
    let c_t: f64 = o
        .stdout
        .lines()
        .find_map(|l| l.strip_prefix("C_T = "))
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((c_t - 0.1533).abs() < 5e-4, "{c_t}");
    // Thrust statuses of seed 002's rows (sysid's test): PWM 1000 no thrust, 1100 and 1900
    // outliers, 2000 saturated, the rest used.
    let thrust: Vec<String> = o
        .stdout
        .lines()
        .skip(1)
        .take(11)
        .map(|l| {
            let f: Vec<&str> = l
                .split("  ")
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .collect();
            f[5].to_string()
        })
        .collect();
    let want = [
        "no thrust",
        "outlier",
        "used",
        "used",
        "used",
        "used",
        "used",
        "used",
        "used",
        "outlier",
        "saturated",
    ];
    assert_eq!(thrust, want, "{}", o.stdout);
    let v: toml::Table = std::fs::read_to_string(&frag).unwrap().parse().unwrap();
    let rd = v["rotor_defaults"].as_table().unwrap();
    let k_t = rd["thrust_coeff_n_per_rad2_s2"].as_float().unwrap();
    // k_T = C_T ρ d⁴/(4π²) within 3 % (the fits are separate means).
    let k_from_c = c_t * 1.225 * 0.2413f64.powi(4) / (4.0 * std::f64::consts::PI.powi(2));
    assert!((k_t / k_from_c - 1.0).abs() < 0.03, "{k_t} vs {k_from_c}");
    assert!(
        v["sources"].as_array().unwrap()[0]
            .as_str()
            .unwrap()
            .contains("stand.csv")
    );
}

#[test]
fn pendulum_inertia_and_support() {
    // Bifilar: I = m g D² T²/(16π² L) with m = 1.2 kg, D = 0.4 m, T = 64.52/50 s, L = 1.17 m.
    let o = ok(&[
        "identify",
        "pendulum",
        "--mass",
        "1.2",
        "--distance",
        "0.4",
        "--length",
        "1.17",
        "--time",
        "64.52",
        "--count",
        "50",
        "--support-mass",
        "0.1",
        "--support-d-out",
        "0.2",
        "--support-d-in",
        "0.1",
    ]);
    let t = 64.52 / 50.0;
    let i = 1.2 * 9.80665 * 0.16 * t * t / (16.0 * std::f64::consts::PI.powi(2) * 1.17);
    let support = 0.1 * (0.01 - 0.0025);
    let got = |key: &str| -> f64 {
        let l = o.stdout.lines().find(|l| l.starts_with(key)).unwrap();
        l.rsplit("I = ")
            .next()
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    // Printed to 7 significant digits: relative 1e-6.
    assert!((got("bifilar") / i - 1.0).abs() < 1e-6, "{}", o.stdout);
    assert!(
        (got("body") / (i - support) - 1.0).abs() < 1e-6,
        "{}",
        o.stdout
    );
    let e = rotorlab(&[
        "identify",
        "pendulum",
        "--mass",
        "1",
        "--distance",
        "0.4",
        "--length",
        "-1",
        "--period",
        "1",
    ]);
    assert!(
        e.code == 1 && e.stderr.starts_with("error: --length: "),
        "{}",
        e.stderr
    );
}
