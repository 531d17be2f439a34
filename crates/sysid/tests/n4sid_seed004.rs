//! N4SID on seed `004_d4713ef186febe84.txt`'s roll axis (eq. 10, `[φ, p]` block, ZOH at
//! 100 Hz), noise-free PRBS records.

#![allow(clippy::unwrap_used)]

mod common;

use common::{DT, prbs, seed004_discrete, simulate};
use rotorlab_lti::linalg;
use rotorlab_sysid::n4sid::{N4sidOptions, n4sid};
use rotorlab_sysid::{nrmse_fit_percent, simulate_ss, theil_inequality};

#[test]
fn roll_axis_stable_and_fits_validation_data() {
    // 60 s estimation record, 30 s validation record from another part of the PRBS period.
    // Acceptance: a stable model of order 2 (chosen from the singular values) with ≥ 90 %
    // NRMSE fit on each noise-free validation output.
    let truth = seed004_discrete(1);
    let u = vec![prbs(10, 0.1, 0.0, 60.0)];
    let y = simulate(&truth, &u);
    let res = n4sid(&u, &y, DT, &N4sidOptions::default()).unwrap();
    eprintln!("σ = {:?}", &res.singular_values[..4]);
    assert_eq!(res.model.nstates(), 2);
    assert!(res.stable, "spectral radius {}", res.spectral_radius);
    // The poles match the truth's (ZOH of s = −0.00977, −4.910) to 1e-6.
    let mut got: Vec<f64> = linalg::eigenvalues(res.model.a())
        .unwrap()
        .iter()
        .map(|z| z.re)
        .collect();
    let mut want: Vec<f64> = linalg::eigenvalues(truth.a())
        .unwrap()
        .iter()
        .map(|z| z.re)
        .collect();
    got.sort_by(f64::total_cmp);
    want.sort_by(f64::total_cmp);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() < 1e-6, "{got:?} vs {want:?}");
    }
    let uv = vec![prbs(10, 0.1, 40.0, 30.0)];
    let yv = simulate(&truth, &uv);
    let yi = simulate_ss(&res.model, &uv, None).unwrap();
    for i in 0..2 {
        let fit = nrmse_fit_percent(&yv[i], &yi[i]);
        let theil = theil_inequality(&yv[i], &yi[i]);
        eprintln!("output {i}: fit {fit:.3} %, Theil {theil:.2e}");
        assert!(fit >= 90.0, "output {i}: {fit}");
    }
}

#[test]
fn roll_axis_from_noisy_data() {
    // The same records with 20 dB SNR output noise (σ = rms/10, ChaCha8 seed 4): order 2 is
    // still chosen (σ₂/σ₃ = 65) and the model is stable with ≥ 95 % fit on the noise-free
    // validation outputs (measured 99.2 % and 99.5 %). The oblique projection is
    // asymptotically unbiased for white output noise (Van Overschee & De Moor ch. 4).
    let truth = seed004_discrete(1);
    let u = vec![prbs(10, 0.1, 0.0, 60.0)];
    let y = common::add_noise(&simulate(&truth, &u), 4);
    let res = n4sid(&u, &y, DT, &N4sidOptions::default()).unwrap();
    assert_eq!(res.model.nstates(), 2, "{:?}", &res.singular_values[..4]);
    assert!(res.stable && !res.stabilized, "{}", res.spectral_radius);
    let uv = vec![prbs(10, 0.1, 40.0, 30.0)];
    let yv = simulate(&truth, &uv);
    let yi = simulate_ss(&res.model, &uv, None).unwrap();
    for i in 0..2 {
        let fit = nrmse_fit_percent(&yv[i], &yi[i]);
        assert!(fit >= 95.0, "output {i}: {fit}");
    }
}
