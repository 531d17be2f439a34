//! Prediction-error identification of seed `004_d4713ef186febe84.txt`'s attitude model
//! (eq. 10, states [φ, p, θ, q, ψ, r], as read in `docs/seed-discrepancies.md`), ZOH at
//! 100 Hz, driven by PRBS inputs, 20 dB SNR output noise (σ = rms/10, ChaCha8 seeded).

#![allow(clippy::unwrap_used)]

mod common;

use common::{AXES, DT, add_noise, prbs, seed004_ab, seed004_discrete, simulate};
use nalgebra::{DMatrix, DVector};
use rotorlab_sysid::nrmse_fit_percent;
use rotorlab_sysid::pem::{FreeEntry, InnovationModel, PemOptions, PemStructure, pem_continuous};

/// An output-error structure on seed 004's block form with the entries `A[2i+1, 2i]`,
/// `A[2i+1, 2i+1]`, `B[2i+1, i]` of each axis free, started at half the true values
/// (so the start is far from the answer).
fn structure(axes: usize) -> PemStructure {
    let (a, b) = seed004_ab(axes);
    let n = a.nrows();
    let mut nominal =
        InnovationModel::output_error(a, b, DMatrix::identity(n, n), DMatrix::zeros(n, axes))
            .unwrap();
    let mut free = Vec::new();
    for i in 0..axes {
        let r = 2 * i + 1;
        free.extend([
            FreeEntry::a(r, 2 * i),
            FreeEntry::a(r, r),
            FreeEntry::b(r, i),
        ]);
        nominal.a[(r, 2 * i)] *= 0.5;
        nominal.a[(r, r)] *= 0.5;
        nominal.b[(r, i)] *= 0.5;
    }
    nominal.x0 = DVector::zeros(n);
    PemStructure { nominal, free }
}

fn assert_within_5_percent(params: &[f64], axes: usize) {
    for (i, &(a10, a11, b10)) in AXES.iter().take(axes).enumerate() {
        for (j, truth) in [a10, a11, b10].into_iter().enumerate() {
            let est = params[3 * i + j];
            let rel = (est - truth).abs() / truth.abs();
            assert!(
                rel < 0.05,
                "axis {i} parameter {j}: {est} vs {truth} ({rel:.4})"
            );
        }
    }
}

#[test]
fn roll_axis_within_5_percent_and_validates_as_the_truth() {
    // Seed 004's roll block, 60 s of a 10-bit PRBS clocked at 0.1 s. Tolerances from the
    // acceptance: A, B entries within 5 % of eq. (10); on another PRBS realisation the
    // identified model's fit within 1 %-point of the true model's fit on the same noisy data.
    let truth = seed004_discrete(1);
    let u = vec![prbs(10, 0.1, 0.0, 60.0)];
    let y = add_noise(&simulate(&truth, &u), 4);
    let res = pem_continuous(&structure(1), DT, &u, &y, &PemOptions::default()).unwrap();
    eprintln!(
        "{:?} ± {:?}, fit {:?}",
        res.params, res.std_dev, res.fit_percent
    );
    assert!(res.converged);
    assert_within_5_percent(&res.params, 1);
    // The Gauss–Newton standard deviations cover the errors (within 4σ).
    for (j, truth) in [AXES[0].0, AXES[0].1, AXES[0].2].into_iter().enumerate() {
        assert!((res.params[j] - truth).abs() < 4.0 * res.std_dev[j], "{j}");
    }
    let uv = vec![prbs(10, 0.1, 40.0, 30.0)];
    let clean = simulate(&truth, &uv);
    let yv = add_noise(&clean, 5);
    let yi = simulate(&res.state_space().unwrap(), &uv);
    for i in 0..2 {
        let fit_true = nrmse_fit_percent(&yv[i], &clean[i]);
        let fit_id = nrmse_fit_percent(&yv[i], &yi[i]);
        eprintln!("output {i}: identified {fit_id:.3} %, true {fit_true:.3} %");
        assert!(
            (fit_id - fit_true).abs() < 1.0,
            "output {i}: {fit_id} vs {fit_true}"
        );
    }
}

#[test]
fn three_axes_nine_parameters_within_5_percent() {
    // All of seed 004 eq. (10): 6 states, 3 inputs, 9 free entries; three PRBS of different
    // register lengths (uncorrelated) for 60 s; tolerance 5 % (acceptance).
    let truth = seed004_discrete(3);
    let u = vec![
        prbs(10, 0.1, 0.0, 60.0),
        prbs(11, 0.1, 0.0, 60.0),
        prbs(9, 0.1, 0.0, 60.0),
    ];
    let y = add_noise(&simulate(&truth, &u), 6);
    let res = pem_continuous(&structure(3), DT, &u, &y, &PemOptions::default()).unwrap();
    eprintln!("{:?} ± {:?}", res.params, res.std_dev);
    assert_within_5_percent(&res.params, 3);
}
