//! Frequency responses of known systems driven by the Tischler sweep (seed
//! `001_4e85cbc9babbdfaf.txt` §3.3), compared with the exact `G(jω)` of
//! `rotorlab_lti::TransferFunction::freq_eval`.

use rotorlab_lti::{Domain, TransferFunction};

use super::*;
use crate::signal::{SweepParams, TischlerSweep};
use crate::simulate_tf;
use crate::testutil::SplitMix;

const DT: f64 = 0.01;

fn sweep() -> Vec<f64> {
    let p = SweepParams {
        omega_min_rad_s: 0.2,
        omega_max_rad_s: 20.0,
        t_rec_s: 90.0,
        t_fade_s: 5.0,
        amplitude: 1.0,
        ..SweepParams::default()
    };
    TischlerSweep::new(p).unwrap().generate(DT).unwrap().value
}

/// `36/(s² + 6s + 36) e^{−0.04 s}`: ω_n = 6 rad/s, ζ = 0.5, 40 ms delay.
fn plant() -> TransferFunction {
    TransferFunction::new(vec![36.0], vec![1.0, 6.0, 36.0], Domain::Continuous)
        .unwrap()
        .with_delay(0.04)
        .unwrap()
}

fn opts() -> FrfOptions {
    FrfOptions {
        omega_min_rad_s: 0.4,
        omega_max_rad_s: 15.0,
        n_points: 50,
        ..FrfOptions::default()
    }
}

/// Wrapped phase difference in degrees.
fn phase_diff_deg(a: Complex, b: Complex) -> f64 {
    (a / b).arg().to_degrees()
}

/// Largest |ΔdB| and |Δ°| against `g` over frequencies with `γ² ≥ 0.8`, and their count.
fn worst(est: &FrfEstimate, g: &TransferFunction) -> (f64, f64, usize) {
    let (mut db, mut deg, mut n) = (0.0_f64, 0.0_f64, 0);
    for (k, &w) in est.omega_rad_s.iter().enumerate() {
        if est.coherence[k] < 0.8 {
            continue;
        }
        let exact = g.freq_eval(w);
        db = db.max((est.mag_db[k] - 20.0 * exact.norm().log10()).abs());
        deg = deg.max(phase_diff_deg(est.h[k], exact).abs());
        n += 1;
    }
    (db, deg, n)
}

#[test]
fn noise_free_second_order_with_delay() {
    // Within 1 dB and 5° of the exact response wherever γ² ≥ 0.8, over at least 45 of
    // the 50 points; noise-free, the coherence is near 1 across the band.
    let u = sweep();
    let y = simulate_tf(&plant(), DT, &u).unwrap();
    let est = estimate_frf(
        &[Segment {
            input: &u,
            output: &y,
        }],
        DT,
        &opts(),
    )
    .unwrap();
    let (db, deg, n) = worst(&est, &plant());
    assert!(db < 1.0 && deg < 5.0, "worst {db} dB, {deg} deg");
    assert!(n >= 45, "only {n} points with γ² ≥ 0.8");
    let (lo, hi) = est.usable_band_rad_s.unwrap();
    assert!(lo <= 0.5 && hi >= 12.0, "usable band {lo}–{hi} rad/s");
    assert_eq!(est.windows.len(), 5);
    let table = est.to_table().unwrap();
    assert_eq!((table.n_rows(), table.columns().len()), (50, 7));
}

#[test]
fn output_noise_at_20_db_snr() {
    // White output noise with var(n) = var(y)/100 (20 dB SNR). Tolerance as above, 1 dB
    // and 5° where γ² ≥ 0.8; at least half the band stays at γ² ≥ 0.8.
    let u = sweep();
    let mut y = simulate_tf(&plant(), DT, &u).unwrap();
    let var = y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64;
    let sigma = (var / 100.0).sqrt();
    let mut rng = SplitMix(2024);
    y.iter_mut().for_each(|v| *v += sigma * rng.gaussian());
    let est = estimate_frf(
        &[Segment {
            input: &u,
            output: &y,
        }],
        DT,
        &opts(),
    )
    .unwrap();
    let (db, deg, n) = worst(&est, &plant());
    assert!(db < 1.0 && deg < 5.0, "worst {db} dB, {deg} deg");
    assert!(n >= 25, "only {n} points with γ² ≥ 0.8");
}

#[test]
fn pure_delay_has_linear_phase() {
    // y(t) = u(t − 0.1 s): |H| = 1 (0 dB) and ∠H = −ω·0.1 rad; within 0.5 dB and 2°
    // wherever γ² ≥ 0.8 (exact shift by 10 samples, no noise).
    let u = sweep();
    let y: Vec<f64> = (0..u.len())
        .map(|k| if k >= 10 { u[k - 10] } else { 0.0 })
        .collect();
    let est = estimate_frf(
        &[Segment {
            input: &u,
            output: &y,
        }],
        DT,
        &opts(),
    )
    .unwrap();
    let delay = TransferFunction::gain(1.0, Domain::Continuous)
        .unwrap()
        .with_delay(0.1)
        .unwrap();
    let (db, deg, n) = worst(&est, &delay);
    assert!(db < 0.5 && deg < 2.0, "worst {db} dB, {deg} deg");
    assert!(n >= 45, "{n}");
    // The unwrapped phase at 15 rad/s is −1.5 rad = −85.9° (to 2°).
    assert!(
        (est.phase_deg[49] + 85.94).abs() < 2.0,
        "{}",
        est.phase_deg[49]
    );
}

#[test]
fn frequencies_below_the_longest_window_are_not_reported() {
    // A 30 s record with windows of 5–15 s: nothing below 2·2π/15 = 0.838 rad/s.
    let u = sweep();
    let y = simulate_tf(&plant(), DT, &u).unwrap();
    let o = FrfOptions {
        windows_s: vec![5.0, 10.0, 15.0],
        ..opts()
    };
    let est = estimate_frf(
        &[Segment {
            input: &u[..3000],
            output: &y[..3000],
        }],
        DT,
        &o,
    )
    .unwrap();
    for (k, &w) in est.omega_rad_s.iter().enumerate() {
        if w < 0.838 {
            assert!(!est.usable[k] && est.n_windows_used[k] == 0 && est.h[k].re.is_nan());
        }
    }
    let (lo, _) = est.usable_band_rad_s.unwrap();
    assert!(lo >= 0.838, "{lo}");
    // A window longer than the record is refused.
    let long = FrfOptions {
        windows_s: vec![40.0],
        ..opts()
    };
    let e = estimate_frf(
        &[Segment {
            input: &u[..3000],
            output: &y[..3000],
        }],
        DT,
        &long,
    )
    .unwrap_err();
    assert!(e.to_string().contains("longer than every record"), "{e}");
}

#[test]
fn random_error_formula() {
    // ε_r = √(1 − γ²)/(|γ| √(2 n_d)) (Bendat & Piersol ch. 9): γ² = 0.8, n_d = 10 gives
    // √0.2/(√0.8 √20) = 0.1118 (to 1e-4); γ² = 1 gives 0; γ² = 0 infinity.
    assert!((random_error(0.8, 10.0) - 0.1118).abs() < 1e-4);
    assert_eq!(random_error(1.0, 10.0), 0.0);
    assert!(random_error(0.0, 10.0).is_infinite());
}

#[test]
fn windows_for_a_record() {
    // 90 s: 5, 8.66, 15, 25.98, 45 s (ratio 9^{1/4} = 1.732), to 1e-9.
    let o = FrfOptions::for_record(90.0).unwrap();
    let expect = [5.0, 8.660_254_04, 15.0, 25.980_762_11, 45.0];
    for (a, b) in o.windows_s.iter().zip(expect) {
        assert!((a - b).abs() < 1e-8, "{a} vs {b}");
    }
    assert!(FrfOptions::for_record(0.0).is_err());
}

#[test]
fn unrelated_output_has_low_coherence() {
    // Output independent of the input: the expected coherence is of the order of 1/n_d
    // (Bendat & Piersol ch. 9, bias of γ² estimates), so no frequency reaches γ² ≥ 0.6 and
    // no usable band is reported; the mean composite γ² stays below 0.2.
    let u = sweep();
    let mut rng = SplitMix(77);
    let y: Vec<f64> = (0..u.len()).map(|_| rng.gaussian()).collect();
    let est = estimate_frf(
        &[Segment {
            input: &u,
            output: &y,
        }],
        DT,
        &opts(),
    )
    .unwrap();
    assert!(est.usable.iter().all(|u| !u), "{:?}", est.coherence);
    assert!(est.usable_band_rad_s.is_none());
    let mean = est.coherence.iter().sum::<f64>() / est.coherence.len() as f64;
    assert!(mean < 0.2, "{mean}");
}

#[test]
fn debiasing_removes_the_floor_of_few_averages() {
    // (n γ² − 1)/(n − 1): the 1/n an unrelated output shows maps to 0, 1 stays 1, and
    // γ² = 0.6 with n = 5 becomes (3 − 1)/4 = 0.5 (exact); one window gives 0.
    assert_eq!(debiased_coherence(0.2, 5.0), 0.0);
    assert_eq!(debiased_coherence(1.0, 5.0), 1.0);
    assert!((debiased_coherence(0.6, 5.0) - 0.5).abs() < 1e-15);
    assert_eq!(debiased_coherence(1.0, 1.0), 0.0);
}
