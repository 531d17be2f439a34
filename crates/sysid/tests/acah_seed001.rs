//! Structured ACAH fit of seed `001_4e85cbc9babbdfaf.txt` §3.2.1 to frequency responses of
//! `models/iris-plus-long.toml` (states `[u, θ, x₂, x₃]`, input delay 0.175 s) estimated from
//! a sweep with 20 dB SNR output noise (σ = rms/10 per output, ChaCha8 seeded), with
//! Cramér–Rao bounds and insensitivities (Tischler & Remple ch. 11–12).

#![allow(clippy::unwrap_used)]

mod common;

use common::add_noise;
use nalgebra::DMatrix;
use rotorlab_lti::{Domain, InputHold, LsimOptions, StateSpace, lsim};
use rotorlab_sysid::fit::{ACAH_NAMES, AcahFit, AcahLongitudinal, FitData, LmOptions, fit_acah};
use rotorlab_sysid::freq::{FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};

/// Start of the fit, relative to the truth.
const START: f64 = 1.2;

/// `models/iris-plus-long.toml` (seed 001 §4.2.2, Table 3.1), `u` in ft/s.
fn truth() -> AcahLongitudinal {
    AcahLongitudinal {
        x_u: -0.1081,
        g: 32.513,
        kd: 6.88,
        kp: 10.931,
        ki: 1.235,
        kd_in: 0.0053854,
        kp_in: 0.0069518,
        ki_in: 0.001443,
        tau_s: 0.175,
    }
}

/// Fit from a sweep of `t_rec_s` seconds over `omega_min`–25 rad/s, responses analysed
/// over `[omega_lo, 12]` rad/s, started 20 % off the truth.
fn fit_from_sweep(t_rec_s: f64, omega_min: f64, omega_lo: f64) -> AcahFit {
    let dt = 0.01;
    let m = truth();
    let (a, b) = m.matrices();
    let c = DMatrix::from_row_slice(2, 4, &[0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let sys = StateSpace::new(a, b, c, DMatrix::zeros(2, 1), Domain::Continuous)
        .unwrap()
        .with_input_delays(vec![m.tau_s])
        .unwrap();
    let sweep = TischlerSweep::new(SweepParams {
        omega_min_rad_s: omega_min,
        omega_max_rad_s: 25.0,
        t_rec_s,
        t_fade_s: 5.0,
        amplitude: 100.0,
        ..SweepParams::default()
    })
    .unwrap()
    .generate(dt)
    .unwrap();
    let opts = LsimOptions {
        x0: None,
        hold: InputHold::Zoh,
    };
    let y = lsim(&sys, &sweep.t_s, std::slice::from_ref(&sweep.value), &opts)
        .unwrap()
        .y;
    let y = add_noise(&y, 11);
    let frf = FrfOptions {
        omega_min_rad_s: omega_lo,
        omega_max_rad_s: 12.0,
        n_points: 40,
        ..FrfOptions::for_record(t_rec_s).unwrap()
    };
    let data: Vec<FitData> = y
        .iter()
        .map(|out| {
            let seg = [Segment {
                input: &sweep.value,
                output: out,
            }];
            let est = estimate_frf(&seg, dt, &frf).unwrap();
            FitData::from_estimate(&est, omega_lo, 12.0).unwrap()
        })
        .collect();
    let start = AcahLongitudinal::from_vec(
        m.g,
        &m.to_vec().iter().map(|v| START * v).collect::<Vec<_>>(),
    );
    let fit = fit_acah(&data[0], &data[1], &start, 0.5, LmOptions::default()).unwrap();
    for (j, name) in ACAH_NAMES.iter().enumerate() {
        eprintln!(
            "{name:7} {:>12.6} (true {:>10.6}) CR% {:>8.2} I% {:>7.2} {}",
            fit.model.to_vec()[j],
            m.to_vec()[j],
            fit.cr_percent[j],
            fit.insensitivity_percent[j],
            if fit.suspect[j] { "suspect" } else { "" }
        );
    }
    eprintln!("J = {} (θ {}, u {})", fit.cost, fit.cost_theta, fit.cost_u);
    fit
}

/// Index of a parameter in [`ACAH_NAMES`].
fn at(name: &str) -> usize {
    ACAH_NAMES.iter().position(|n| *n == name).unwrap()
}

#[test]
fn long_sweep_bounds_rank_the_parameters() {
    // 90 s sweep, 0.4–12 rad/s analysed. The slow modes (X_u = −0.108 1/s, the closed-loop
    // attitude pole near −0.12 1/s set by K_I) lie below the band, so X_u, K_I, K_I,in must
    // be flagged (CR% > 20, CIFER's guideline), while the gains acting in the band have
    // CR% < 10 and are not flagged; measured CR%: well excited ≤ 6.5, flagged ≥ 41.
    // The flagged set's smallest CR% is more than 4 times the excited set's largest.
    let fit = fit_from_sweep(90.0, 0.3, 0.4);
    assert!(
        fit.cost_theta < 100.0 && fit.cost_u < 100.0,
        "J ≤ 100 (Tischler & Remple)"
    );
    let well = ["K_D", "K_P", "K_D_in", "K_P_in", "tau_s"];
    let poor = ["X_u", "K_I", "K_I_in"];
    for name in well {
        let j = at(name);
        assert!(
            fit.cr_percent[j] < 10.0 && !fit.suspect[j],
            "{name}: {}",
            fit.cr_percent[j]
        );
    }
    for name in poor {
        let j = at(name);
        assert!(
            fit.cr_percent[j] > 20.0 && fit.suspect[j],
            "{name}: {}",
            fit.cr_percent[j]
        );
    }
    let worst_well = well
        .iter()
        .map(|n| fit.cr_percent[at(n)])
        .fold(0.0, f64::max);
    let best_poor = poor
        .iter()
        .map(|n| fit.cr_percent[at(n)])
        .fold(f64::INFINITY, f64::min);
    assert!(best_poor > 4.0 * worst_well, "{best_poor} vs {worst_well}");
    // The best-determined parameters are also near the truth: K_D and K_D,in within 5 %,
    // τ within 10 ms (measured 3.7 %, 3.2 %, 4.9 ms).
    let v = fit.model.to_vec();
    let t = truth().to_vec();
    for name in ["K_D", "K_D_in"] {
        let j = at(name);
        assert!((v[j] - t[j]).abs() < 0.05 * t[j].abs(), "{name}: {}", v[j]);
    }
    assert!(
        (fit.model.tau_s - 0.175).abs() < 0.010,
        "{}",
        fit.model.tau_s
    );
}

#[test]
fn short_record_leaves_x_u_unidentified() {
    // 30 s sweep from 1 rad/s, 1.5–12 rad/s analysed: X_u is flagged, its insensitivity
    // above CIFER's I% = 10 (measured I% 15.3, CR% 21.0) while τ and K_D,in, which set the high-frequency phase and gain, keep CR% < 5
    // (measured 2.8 and 2.5).
    let fit = fit_from_sweep(30.0, 1.0, 1.5);
    let j = at("X_u");
    assert!(
        fit.cr_percent[j] > 20.0 && fit.suspect[j],
        "{}",
        fit.cr_percent[j]
    );
    for name in ["tau_s", "K_D_in"] {
        let j = at(name);
        assert!(fit.cr_percent[j] < 5.0, "{name}: {}", fit.cr_percent[j]);
    }
}
