//! Comparing an estimated frequency response with a known linear model (the
//! identification tests).
#![allow(clippy::expect_used)] // test helper: a failed expectation is a test failure

use nalgebra::{Complex, DMatrix, DVector};
use rotorlab_sysid::freq::FrfEstimate;

/// `e_outᵀ (jωI − A)⁻¹ B e_in` of a continuous state-space model, states out of `a`, `b`.
pub fn state_response(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    state: usize,
    input: usize,
    w: f64,
) -> Complex<f64> {
    let n = a.nrows();
    let m = DMatrix::<Complex<f64>>::from_fn(n, n, |i, k| {
        let v = Complex::new(a[(i, k)], 0.0);
        if i == k { Complex::new(0.0, w) - v } else { -v }
    });
    let rhs = DVector::<Complex<f64>>::from_fn(n, |i, _| Complex::new(b[(i, input)], 0.0));
    m.lu()
        .solve(&rhs)
        .expect("jωI − A is regular off the poles")[state]
}

/// Assert the estimate is within `mag_db` and `phase_deg` of `truth` wherever its
/// coherence is at least `coherence_min`; returns the lowest and highest frequency
/// checked \[rad/s\].
pub fn assert_close(
    est: &FrfEstimate,
    coherence_min: f64,
    truth: impl Fn(f64) -> Complex<f64>,
    mag_db: f64,
    phase_deg: f64,
) -> (f64, f64) {
    let mut checked = Vec::new();
    for i in 0..est.omega_rad_s.len() {
        if est.coherence[i].is_nan() || est.coherence[i] < coherence_min {
            continue;
        }
        let w = est.omega_rad_s[i];
        let g = truth(w);
        let mag = 20.0 * g.norm().log10();
        let dphase = (est.phase_deg[i] - g.arg().to_degrees() + 540.0).rem_euclid(360.0) - 180.0;
        assert!(
            (est.mag_db[i] - mag).abs() < mag_db,
            "{w} rad/s: {} dB vs {mag} dB",
            est.mag_db[i]
        );
        assert!(
            dphase.abs() < phase_deg,
            "{w} rad/s: phase off by {dphase} deg"
        );
        checked.push(w);
    }
    let lo = checked
        .first()
        .copied()
        .expect("some frequency is coherent");
    let hi = checked.last().copied().expect("some frequency is coherent");
    (lo, hi)
}
