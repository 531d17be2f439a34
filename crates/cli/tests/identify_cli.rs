//! `rotorlab signal` and `rotorlab identify` run as the built binary in temporary
//! directories: a generated sweep through a known model identified back, a step fit, flag
//! errors (flight logs: `identify_logs.rs`; stand and pendulum: `identify_physical.rs`).
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use rotorlab_data::Table;
use rotorlab_lti::{Complex, Domain, Model, TransferFunction, parse_model_file};

mod identify_common;

use identify_common::*;

/// `36/(s² + 6s + 36) e^{−0.04 s}` (ω_n = 6 rad/s, ζ = 0.5, 40 ms delay).
fn plant() -> TransferFunction {
    TransferFunction::new(vec![36.0], vec![1.0, 6.0, 36.0], Domain::Continuous)
        .unwrap()
        .with_delay(0.04)
        .unwrap()
}

fn response(tf: &TransferFunction, w: f64) -> Complex {
    tf.eval_rational(Complex::new(0.0, w)) * Complex::from_polar(1.0, -w * tf.delay_s())
}

#[test]
fn a_generated_sweep_through_a_known_model_is_identified() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("sweep.csv");
    ok(&[
        "signal",
        "sweep",
        "--omega-min",
        "0.5",
        "--omega-max",
        "25",
        "--fade-in",
        "5",
        "--amplitude",
        "0.1",
        "--dt",
        "0.01",
        "--duration",
        "90",
        "--out",
        s(&sweep),
    ]);
    let t = rotorlab_data::csv::read(&sweep).unwrap();
    assert_eq!(t.columns(), ["t_s", "sweep"]);
    assert_eq!(t.n_rows(), 9001);
    let u = t.column("sweep").unwrap();
    // The fade-in holds the first 5 s below the amplitude, after it the peak is 0.1 (to 1e-3).
    let peak = u.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    assert!((peak - 0.1).abs() < 1e-3, "{peak}");
    // Output: the plant's response plus white noise at about 20 dB SNR (σ = 10 % of the
    // output RMS), from a fixed LCG so the test is repeatable.
    let y = rotorlab_sysid::simulate_tf(&plant(), 0.01, &u).unwrap();
    let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
    let mut seed = 7u64;
    let mut noise = || {
        let mut acc = 0.0;
        for _ in 0..12 {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            acc += (seed >> 11) as f64 / (1u64 << 53) as f64;
        }
        acc - 6.0
    };
    let mut rec = Table::new(vec!["t_s".into(), "delta".into(), "rate".into()]).unwrap();
    for (k, (ui, yi)) in u.iter().zip(&y).enumerate() {
        rec.push_row(&[k as f64 * 0.01, *ui, yi + 0.1 * rms * noise()]);
    }
    let data = dir.path().join("record.csv");
    std::fs::write(&data, rec.to_csv_string()).unwrap();
    let out = dir.path().join("id");
    let o = ok(&[
        "identify",
        "tf",
        s(&data),
        "--input",
        "delta",
        "--output",
        "rate",
        "--num",
        "0",
        "--den",
        "2",
        "--delay-max",
        "0.1",
        "--omega-min",
        "0.4",
        "--omega-max",
        "12",
        "--out",
        s(&out),
    ]);
    // J printed and ≤ 100 (Tischler & Remple's acceptance).
    let j: f64 = o
        .stdout
        .lines()
        .find_map(|l| l.strip_prefix("J = "))
        .and_then(|l| l.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        j <= 100.0 && o.stdout.contains("(good: J ≤ 100)"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("usable band: "), "{}", o.stdout);
    for f in ["model.toml", "frf.csv", "fit.png", "fit.svg"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let file = parse_model_file(&std::fs::read_to_string(out.join("model.toml")).unwrap()).unwrap();
    let Model::Tf(fit) = &file.model else {
        panic!("model.toml holds {:?}", file.model)
    };
    // Over the usable frequencies of frf.csv the fitted response matches the plant within
    // 1 dB and 5°.
    let frf = rotorlab_data::csv::read(&out.join("frf.csv")).unwrap();
    let (w, usable) = (
        frf.column("omega_rad_s").unwrap(),
        frf.column("usable").unwrap(),
    );
    let mut checked = 0;
    for (w, _) in w.iter().zip(&usable).filter(|(_, u)| **u == 1.0) {
        let (a, b) = (response(fit, *w), response(&plant(), *w));
        let db = 20.0 * (a.norm() / b.norm()).log10();
        let deg = (a / b).arg().to_degrees();
        assert!(
            db.abs() < 1.0 && deg.abs() < 5.0,
            "ω = {w}: {db} dB, {deg}°"
        );
        checked += 1;
    }
    assert!(checked >= 20, "only {checked} usable frequencies");
    // The model file is one `rotorlab analyze` reads.
    ok(&["analyze", s(&out.join("model.toml"))]);
}

#[test]
fn identify_freq_writes_the_response_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = dir.path().join("u.csv");
    ok(&[
        "signal",
        "sweep",
        "--omega-min",
        "0.5",
        "--omega-max",
        "20",
        "--dt",
        "0.02",
        "--duration",
        "60",
        "--name",
        "u",
        "--out",
        s(&sweep),
    ]);
    // Output = input delayed by nothing and halved: |H| = −6.02 dB, phase 0, γ² = 1.
    let t = rotorlab_data::csv::read(&sweep).unwrap();
    let u = t.column("u").unwrap();
    let mut rec = Table::new(vec!["t_s".into(), "u".into(), "y".into()]).unwrap();
    for (k, ui) in u.iter().enumerate() {
        rec.push_row(&[k as f64 * 0.02, *ui, 0.5 * ui]);
    }
    let data = dir.path().join("r.csv");
    std::fs::write(&data, rec.to_csv_string()).unwrap();
    let out = dir.path().join("f");
    let o = ok(&[
        "identify",
        "freq",
        s(&data),
        "--input",
        "u",
        "--output",
        "y",
        "--omega-min",
        "1",
        "--omega-max",
        "8",
        "--points",
        "20",
        "--trim",
        "0",
        "--out",
        s(&out),
    ]);
    assert!(
        o.stdout.contains("usable band: 1.0000–8.0000 rad/s"),
        "{}",
        o.stdout
    );
    let frf = rotorlab_data::csv::read(&out.join("frf.csv")).unwrap();
    assert_eq!(frf.n_rows(), 20);
    for (m, p) in frf
        .column("mag_db")
        .unwrap()
        .iter()
        .zip(frf.column("phase_deg").unwrap())
    {
        assert!(
            (m - 20.0 * 0.5f64.log10()).abs() < 1e-6 && p.abs() < 1e-6,
            "{m} dB {p}°"
        );
    }
    assert!(out.join("bode.png").is_file() && out.join("bode.svg").is_file());
}

#[test]
fn bad_flags_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("x.csv");
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "signal",
                "sweep",
                "--omega-min",
                "5",
                "--omega-max",
                "2",
                "--dt",
                "0.01",
                "--duration",
                "10",
            ],
            "error: --omega-max: ",
        ),
        (
            &[
                "signal",
                "sweep",
                "--fade-in",
                "20",
                "--dt",
                "0.01",
                "--duration",
                "10",
            ],
            "error: --fade-in: ",
        ),
        (
            &[
                "signal",
                "prbs",
                "--bits",
                "30",
                "--clock",
                "0.1",
                "--dt",
                "0.01",
                "--duration",
                "10",
            ],
            "error: --bits: ",
        ),
        (
            &[
                "signal",
                "doublet",
                "--width",
                "0",
                "--dt",
                "0.01",
                "--duration",
                "10",
            ],
            "error: --width: ",
        ),
        (
            &["signal", "step", "--dt", "-1", "--duration", "10"],
            "error: --dt: ",
        ),
    ];
    for (args, want) in cases {
        let mut a = args.to_vec();
        a.extend(["--out", s(&f)]);
        let o = rotorlab(&a);
        assert_eq!(o.code, 1, "{a:?}");
        assert!(o.stderr.starts_with(want), "{a:?}: {}", o.stderr);
        assert_eq!(o.stderr.lines().count(), 1, "{}", o.stderr);
    }
    assert!(!f.exists());
    // An --out directory that is a file is refused before the record is read.
    std::fs::write(&f, "x").unwrap();
    let o = rotorlab(&[
        "identify",
        "tf",
        "missing.csv",
        "--input",
        "u",
        "--output",
        "y",
        "--num",
        "0",
        "--den",
        "1",
        "--out",
        s(&f),
    ]);
    assert_eq!(
        o.stderr.trim(),
        format!(
            "error: --out: {} exists and is not a directory",
            f.display()
        )
    );
}

#[test]
fn pulses_have_their_shapes() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("p.csv");
    ok(&[
        "signal",
        "3211",
        "--width",
        "0.5",
        "--start",
        "1",
        "--amplitude",
        "2",
        "--dt",
        "0.25",
        "--duration",
        "6",
        "--out",
        s(&f),
    ]);
    let t = rotorlab_data::csv::read(&f).unwrap();
    // 3-2-1-1 of Δt = 0.5 s from 1 s: +2 for 1.5 s, −2 for 1 s, +2, −2 for 0.5 s each, then 0.
    let want = [
        0., 0., 0., 0., 2., 2., 2., 2., 2., 2., -2., -2., -2., -2., 2., 2., -2., -2., 0., 0., 0.,
        0., 0., 0., 0.,
    ];
    assert_eq!(t.column("pulse_3211").unwrap(), want);
}

#[test]
fn a_step_response_is_fitted_in_the_time_domain() {
    // A 0.2 step at 1 s into 4/(s² + 1.6s + 4) e^{−0.1 s} (ω_n = 2 rad/s, ζ = 0.4), 1 %
    // noise: seed 000 §VI judges such fits by transient, overshoot and steady state.
    let dir = tempfile::tempdir().unwrap();
    let step = dir.path().join("step.csv");
    ok(&[
        "signal",
        "step",
        "--amplitude",
        "0.2",
        "--start",
        "1",
        "--dt",
        "0.01",
        "--duration",
        "12",
        "--out",
        s(&step),
    ]);
    let u = rotorlab_data::csv::read(&step)
        .unwrap()
        .column("step")
        .unwrap();
    let truth = TransferFunction::new(vec![4.0], vec![1.0, 1.6, 4.0], Domain::Continuous)
        .unwrap()
        .with_delay(0.1)
        .unwrap();
    let y = rotorlab_sysid::simulate_tf(&truth, 0.01, &u).unwrap();
    let mut seed = 3u64;
    let mut rec = Table::new(vec!["t_s".into(), "u".into(), "y".into()]).unwrap();
    for (k, (ui, yi)) in u.iter().zip(&y).enumerate() {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let n = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.004 * 3f64.sqrt();
        rec.push_row(&[k as f64 * 0.01, *ui, yi + n]);
    }
    let data = dir.path().join("r.csv");
    std::fs::write(&data, rec.to_csv_string()).unwrap();
    let out = dir.path().join("s");
    let o = ok(&[
        "identify",
        "step",
        s(&data),
        "--input",
        "u",
        "--output",
        "y",
        "--trim",
        "0",
        "--out",
        s(&out),
    ]);
    let vaf: f64 = o
        .stdout
        .lines()
        .find_map(|l| l.strip_prefix("VAF = "))
        .and_then(|l| l.split(',').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(vaf > 0.99, "{}", o.stdout);
    let file = parse_model_file(&std::fs::read_to_string(out.join("model.toml")).unwrap()).unwrap();
    let Model::Tf(fit) = &file.model else {
        panic!("model.toml holds {:?}", file.model)
    };
    // ω_n, ζ, gain and τ within 3 %, 5 %, 2 % and 10 ms (sysid's own tolerances).
    let (num, den) = (fit.num(), fit.den());
    let (a1, a2) = (den[1] / den[0], den[2] / den[0]);
    let wn = a2.sqrt();
    let zeta = a1 / (2.0 * wn);
    let gain = num[num.len() - 1] / den[2];
    assert!((wn / 2.0 - 1.0).abs() < 0.03, "ω_n {wn}");
    assert!((zeta / 0.4 - 1.0).abs() < 0.05, "ζ {zeta}");
    assert!((gain - 1.0).abs() < 0.02, "gain {gain}");
    assert!((fit.delay_s() - 0.1).abs() < 0.01, "τ {}", fit.delay_s());
    assert!(out.join("step.png").is_file() && out.join("step.svg").is_file());
}
