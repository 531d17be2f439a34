//! Benchmarks of identification (`cargo bench -p rotorlab-sysid --bench freq`).
//!
//! Targets: the composite frequency response of a 90 s, 100 Hz record (one input and one
//! output channel) over five window lengths < 50 ms; a fourth-order transfer function
//! with delay fitted to it < 200 ms.

// Benchmark setup: a failed unwrap is a broken benchmark, not a library path.
#![allow(clippy::unwrap_used)]

use divan::Bencher;
use rotorlab_lti::{Domain, TransferFunction};
use rotorlab_sysid::fit::{FitData, TfFitOptions, fit_tf};
use rotorlab_sysid::freq::{FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};
use rotorlab_sysid::simulate_tf;

fn main() {
    divan::main();
}

const DT: f64 = 0.01;

/// `9/(s² + 3.6s + 9) · 225/(s² + 12s + 225) · e^{−0.04 s}`: modes at 3 and 15 rad/s.
fn fourth_order() -> TransferFunction {
    let a = [1.0, 3.6, 9.0];
    let b = [1.0, 12.0, 225.0];
    let mut den = vec![0.0; 5];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            den[i + j] += x * y;
        }
    }
    TransferFunction::new(vec![9.0 * 225.0], den, Domain::Continuous)
        .unwrap()
        .with_delay(0.04)
        .unwrap()
}

/// A 90 s Tischler sweep (0.2–30 rad/s, seed 001 §3.3) and the fourth-order response.
fn record() -> (Vec<f64>, Vec<f64>) {
    let p = SweepParams {
        omega_min_rad_s: 0.2,
        omega_max_rad_s: 30.0,
        t_fade_s: 5.0,
        ..SweepParams::default()
    };
    let u = TischlerSweep::new(p).unwrap().generate(DT).unwrap().value;
    let y = simulate_tf(&fourth_order(), DT, &u).unwrap();
    (u, y)
}

fn options() -> FrfOptions {
    FrfOptions {
        omega_min_rad_s: 0.4,
        omega_max_rad_s: 25.0,
        n_points: 100,
        ..FrfOptions::default()
    }
}

#[divan::bench]
fn frf_90s_100hz_5_windows(bencher: Bencher) {
    let (u, y) = record();
    let seg = [Segment {
        input: &u,
        output: &y,
    }];
    let opts = options();
    bencher.bench(|| estimate_frf(divan::black_box(&seg), DT, &opts).unwrap());
}

#[divan::bench]
fn fit_fourth_order_with_delay(bencher: Bencher) {
    let (u, y) = record();
    let est = estimate_frf(
        &[Segment {
            input: &u,
            output: &y,
        }],
        DT,
        &options(),
    )
    .unwrap();
    let data = FitData::from_estimate(&est, 0.4, 25.0).unwrap();
    let opts = TfFitOptions {
        num_degree: 0,
        den_degree: 4,
        tau_max_s: 0.2,
        ..TfFitOptions::default()
    };
    bencher.bench(|| fit_tf(divan::black_box(&data), &opts).unwrap());
}
