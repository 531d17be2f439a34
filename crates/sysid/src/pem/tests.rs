//! Tests of the prediction-error estimate on small systems with known answers.

use nalgebra::{DMatrix, DVector};

use super::*;
use crate::testutil::SplitMix;

/// `x(k+1) = 0.9 x + 0.5 u + k e`, `y = x + e` with `e` white of σ = 0.1 and `u` ±1
/// random, 4000 samples.
fn innovation_data(k: f64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut r = SplitMix(3);
    let n = 4000;
    let u: Vec<f64> = (0..n)
        .map(|_| if r.uniform() < 0.5 { -1.0 } else { 1.0 })
        .collect();
    let mut x = 0.0;
    let mut y = Vec::with_capacity(n);
    for &uk in &u {
        let e = 0.1 * r.gaussian();
        y.push(x + e);
        x = 0.9 * x + 0.5 * uk + k * e;
    }
    (vec![u], vec![y])
}

fn first_order(a: f64, b: f64, k: f64) -> InnovationModel {
    InnovationModel {
        a: DMatrix::from_element(1, 1, a),
        b: DMatrix::from_element(1, 1, b),
        c: DMatrix::from_element(1, 1, 1.0),
        d: DMatrix::zeros(1, 1),
        k: DMatrix::from_element(1, 1, k),
        x0: DVector::zeros(1),
    }
}

#[test]
fn innovation_gain_is_estimated_and_beats_output_error() {
    // Data with K = 0.6: the PEM with K free recovers a, b, K (tolerances 4σ of the
    // reported standard deviations and 0.05 for K), σ̂² = 0.01 within 10 %; the
    // output-error fit of the same data (K fixed at 0) has a larger cost.
    let (u, y) = innovation_data(0.6);
    let free = PemStructure {
        nominal: first_order(0.5, 1.0, 0.0),
        free: vec![FreeEntry::a(0, 0), FreeEntry::b(0, 0), FreeEntry::k(0, 0)],
    };
    let res = pem(&free, 0.01, &u, &y, &PemOptions::default()).unwrap();
    eprintln!(
        "{:?} ± {:?}, σ² {}",
        res.params, res.std_dev, res.noise_variance
    );
    assert_eq!(res.names, ["A[0,0]", "B[0,0]", "K[0,0]"]);
    for (j, truth) in [0.9, 0.5, 0.6].into_iter().enumerate() {
        let tol = (4.0 * res.std_dev[j]).max(if j == 2 { 0.05 } else { 0.0 });
        assert!((res.params[j] - truth).abs() < tol, "{j}: {:?}", res.params);
    }
    assert!(
        (res.noise_variance - 0.01).abs() < 0.001,
        "{}",
        res.noise_variance
    );
    let oe = PemStructure {
        free: vec![FreeEntry::a(0, 0), FreeEntry::b(0, 0)],
        ..free
    };
    let res_oe = pem(&oe, 0.01, &u, &y, &PemOptions::default()).unwrap();
    eprintln!("V: OE {}, PEM {}", res_oe.cost, res.cost);
    assert!(
        res_oe.cost > 1.5 * res.cost,
        "{} vs {}",
        res_oe.cost,
        res.cost
    );
}

#[test]
fn initial_state_is_estimated() {
    // Noise-free data from x(0) = 2, K = 0: x0 free recovers 2 to 1e-6.
    let u = vec![vec![0.0; 50]];
    let y = vec![(0..50).map(|k| 2.0 * 0.9f64.powi(k)).collect::<Vec<_>>()];
    let s = PemStructure {
        nominal: first_order(0.9, 0.5, 0.0),
        free: vec![FreeEntry::x0(0)],
    };
    let res = pem(&s, 0.1, &u, &y, &PemOptions::default()).unwrap();
    assert!((res.params[0] - 2.0).abs() < 1e-6, "{:?}", res.params);
}

#[test]
fn an_entry_the_data_cannot_see_is_named() {
    // With u ≡ 0 (and x(0) = 1, so A is seen), B does not affect the prediction errors:
    // refused, naming B[0,0].
    let (_, y) = innovation_data(0.0);
    let u = vec![vec![0.0; y[0].len()]];
    let mut nominal = first_order(0.9, 0.5, 0.0);
    nominal.x0[0] = 1.0;
    let s = PemStructure {
        nominal,
        free: vec![FreeEntry::a(0, 0), FreeEntry::b(0, 0)],
    };
    let err = pem(&s, 0.01, &u, &y, &PemOptions::default()).unwrap_err();
    assert!(err.to_string().contains("B[0,0]"), "{err}");
    let short = pem(
        &s,
        0.01,
        &[vec![0.0; 3]],
        &[vec![0.0; 2]],
        &PemOptions::default(),
    );
    assert_eq!(
        short.unwrap_err().to_string(),
        "u[0]: has 3 samples, y[0] has 2"
    );
}
