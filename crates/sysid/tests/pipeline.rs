//! The whole identification path a command would take: a logged record as CSV text with
//! jittered time stamps and a trim offset → checks, resampling, trim removal → composite
//! frequency response → transfer function with delay (seed `001_4e85cbc9babbdfaf.txt`
//! §3.3–3.5), and two repeated records combined (seed `000_0c5d9b5842edcee3.txt` §VI).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rotorlab_data::Table;
use rotorlab_lti::{Domain, TransferFunction};
use rotorlab_sysid::fit::{FitData, TfFitOptions, fit_tf};
use rotorlab_sysid::freq::{FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::record::{RecordCheck, column, concatenate, remove_trim, resample};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};
use rotorlab_sysid::{SysidError, simulate_tf};

/// `θ/δ = 36/(s² + 6s + 36) e^{−0.04 s}`.
fn plant() -> TransferFunction {
    TransferFunction::new(vec![36.0], vec![1.0, 6.0, 36.0], Domain::Continuous)
        .unwrap()
        .with_delay(0.04)
        .unwrap()
}

/// A logged record: 10 s of trim then a 90 s sweep, sampled at nominally 200 Hz with
/// ±1 ms jitter on the stamps (values interpolated from a 1 kHz simulation), the output
/// offset by a trim of 0.3 rad.
fn logged_csv() -> String {
    let fine = 0.001;
    let p = SweepParams {
        omega_min_rad_s: 0.2,
        omega_max_rad_s: 20.0,
        t_fade_s: 5.0,
        ..SweepParams::default()
    };
    let sweep = TischlerSweep::new(p).unwrap();
    let u: Vec<f64> = (0..=100_000)
        .map(|k| sweep.value(k as f64 * fine - 10.0))
        .collect();
    let y = simulate_tf(&plant(), fine, &u).unwrap();
    let mut t = Table::new(vec!["t_s".into(), "delta".into(), "theta_rad".into()]).unwrap();
    let mut seed = 1u64;
    for k in 0..20_000 {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let jitter = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.002;
        let ts = (k as f64 * 0.005 + jitter).max(0.0);
        let i = (ts / fine).floor() as usize;
        let f = ts / fine - i as f64;
        let lerp = |v: &[f64]| v[i] + f * (v[i + 1] - v[i]);
        t.push_row(&[ts, lerp(&u), lerp(&y) + 0.3]);
    }
    t.to_csv_string()
}

#[test]
fn csv_record_to_transfer_function() {
    // Tolerances: ω_n within 2 %, ζ within 5 %, τ within 5 ms, J ≤ 100 (Tischler & Remple).
    let table = rotorlab_data::csv::parse("sweep.csv", &logged_csv()).unwrap();
    let check = RecordCheck {
        max_gap_s: Some(0.01),
    };
    let uniform = resample(&table, "t_s", 0.01, check).unwrap();
    let trimmed = remove_trim(&uniform, "t_s", &["theta_rad"], 5.0).unwrap();
    // The trim window's mean (0.3 rad) is gone: the first 5 s average to 0 (to 1e-12).
    let theta = column(&trimmed, "theta_rad").unwrap();
    assert!((theta[..500].iter().sum::<f64>() / 500.0).abs() < 1e-12);
    let delta = column(&trimmed, "delta").unwrap();
    let opts = FrfOptions {
        omega_min_rad_s: 0.4,
        omega_max_rad_s: 15.0,
        n_points: 40,
        ..FrfOptions::default()
    };
    let seg = [Segment {
        input: &delta,
        output: &theta,
    }];
    let est = estimate_frf(&seg, 0.01, &opts).unwrap();
    let fit = fit_tf(
        &FitData::from_estimate(&est, 0.4, 15.0).unwrap(),
        &TfFitOptions::default(),
    )
    .unwrap();
    let den = fit.tf.den();
    let wn = den[2].sqrt();
    assert!((wn / 6.0 - 1.0).abs() < 0.02, "ω_n = {wn}");
    assert!((den[1] / (2.0 * wn) / 0.5 - 1.0).abs() < 0.05, "{den:?}");
    assert!(
        (fit.tf.delay_s() - 0.04).abs() < 0.005,
        "τ = {}",
        fit.tf.delay_s()
    );
    assert!(fit.is_good(), "J = {}", fit.cost_j);
}

/// One 45 s sweep (0.5–25 rad/s, beyond the 12 rad/s analysed: a frequency the sweep
/// reaches within its last window lengths is seen only by windows ending at the record's
/// end, and its phase is biased — 12° at 13.5 rad/s for a sweep that stops at 15 rad/s) at 100 Hz and the plant's response with white output
/// noise at 20 dB SNR drawn from `seed`, as a table `t_s, delta, theta_rad`.
fn repeat(seed: u64) -> Table {
    let p = SweepParams {
        omega_min_rad_s: 0.5,
        omega_max_rad_s: 25.0,
        t_rec_s: 45.0,
        t_fade_s: 3.0,
        ..SweepParams::default()
    };
    let s = TischlerSweep::new(p).unwrap().generate(0.01).unwrap();
    let mut y = simulate_tf(&plant(), 0.01, &s.value).unwrap();
    let sigma = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64 / 100.0).sqrt();
    let mut state = seed;
    let mut uniform = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    for v in &mut y {
        let (a, b) = (uniform(), uniform());
        *v += sigma * (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos();
    }
    Table::from_columns(
        vec!["t_s".into(), "delta".into(), "theta_rad".into()],
        vec![s.t_s, s.value, y],
    )
    .unwrap()
}

#[test]
fn repeated_records_pool_their_windows() {
    // Two repeats of the same manoeuvre joined (seed 000 §VI) and estimated with windows
    // kept inside each record: twice the windows of one record, so a smaller random error
    // at most frequencies, and within 1 dB and 5° of the plant wherever γ² ≥ 0.8.
    let joined = concatenate(&[repeat(11), repeat(12)], "t_s").unwrap();
    let (u, y) = (
        column(&joined.table, "delta").unwrap(),
        column(&joined.table, "theta_rad").unwrap(),
    );
    let segs: Vec<Segment<'_>> = joined
        .ranges()
        .into_iter()
        .map(|r| Segment {
            input: &u[r.clone()],
            output: &y[r],
        })
        .collect();
    let opts = FrfOptions {
        windows_s: vec![5.0, 10.0, 20.0],
        omega_min_rad_s: 0.7,
        omega_max_rad_s: 12.0,
        n_points: 30,
        ..FrfOptions::default()
    };
    let both = estimate_frf(&segs, 0.01, &opts).unwrap();
    let one = estimate_frf(&segs[..1], 0.01, &opts).unwrap();
    assert_eq!(both.windows[0].n_windows, 2 * one.windows[0].n_windows);
    let smaller = (0..30)
        .filter(|&k| both.random_error[k] < one.random_error[k])
        .count();
    assert!(smaller >= 25, "{smaller} of 30");
    let mut n = 0;
    for (k, &w) in both.omega_rad_s.iter().enumerate() {
        if both.coherence[k] >= 0.8 {
            let g = plant().freq_eval(w);
            assert!(
                (both.mag_db[k] - 20.0 * g.norm().log10()).abs() < 1.0,
                "ω = {w}"
            );
            assert!((both.h[k] / g).arg().to_degrees().abs() < 5.0, "ω = {w}");
            n += 1;
        }
    }
    assert!(n >= 20, "{n}");
}

#[test]
fn a_bad_log_is_named() {
    let text = "t_s,delta,theta_rad\n0,0,0\n0.01,0,0\n0.01,0,0\n";
    let table = rotorlab_data::csv::parse("bad.csv", text).unwrap();
    let e = resample(&table, "t_s", 0.005, RecordCheck::default()).unwrap_err();
    assert!(matches!(e, SysidError::DuplicateTime { row: 2, .. }), "{e}");
}
