//! Shared pieces of the identification tests: seed 004's model (eq. 10, as read in
//! `docs/seed-discrepancies.md`), PRBS inputs, simulation and seeded output noise.
#![allow(dead_code, clippy::unwrap_used)]

use nalgebra::DMatrix;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rotorlab_lti::{Discretization, Domain, StateSpace, c2d};
use rotorlab_sysid::signal::Prbs;
use rotorlab_sysid::simulate_ss;

/// Sample time of the records \[s\] (100 Hz).
pub const DT: f64 = 0.01;

/// Seed 004 eq. (10) per axis: `(A[1,0], A[1,1], B[1,0])` of `[[0, 1], [a10, a11]]`.
pub const AXES: [(f64, f64, f64); 3] = [
    (-0.048, -4.92, 3.3047),
    (-0.022, -6.88, 5.6146),
    (-0.023, -0.44, 0.057_643),
];

/// Continuous `(A, B)` of the first `axes` axes of seed 004 eq. (10), block-diagonal.
pub fn seed004_ab(axes: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = 2 * axes;
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, axes);
    for (i, &(a10, a11, b10)) in AXES.iter().take(axes).enumerate() {
        a[(2 * i, 2 * i + 1)] = 1.0;
        a[(2 * i + 1, 2 * i)] = a10;
        a[(2 * i + 1, 2 * i + 1)] = a11;
        b[(2 * i + 1, i)] = b10;
    }
    (a, b)
}

/// The discrete (ZOH at `DT`) seed 004 model of the first `axes` axes, `C = I`, `D = 0`.
pub fn seed004_discrete(axes: usize) -> StateSpace {
    let (a, b) = seed004_ab(axes);
    let n = a.nrows();
    let c = StateSpace::new(
        a,
        b,
        DMatrix::identity(n, n),
        DMatrix::zeros(n, axes),
        Domain::Continuous,
    )
    .unwrap();
    c2d(&c, DT, Discretization::Zoh).unwrap()
}

/// A PRBS of `register_len` bits clocked every `clock_s`, amplitude 1, `duration_s` long,
/// read from `offset_s` into its period (a different realisation per offset).
pub fn prbs(register_len: u32, clock_s: f64, offset_s: f64, duration_s: f64) -> Vec<f64> {
    let p = Prbs::new(register_len, clock_s, 1.0).unwrap();
    let len = (duration_s / DT).round() as usize;
    (0..len)
        .map(|k| p.value(offset_s + k as f64 * DT + 1e-9))
        .collect()
}

/// Noise-free outputs of `sys` from rest.
pub fn simulate(sys: &StateSpace, u: &[Vec<f64>]) -> Vec<Vec<f64>> {
    simulate_ss(sys, u, None).unwrap()
}

/// `y` plus white Gaussian noise of σ = rms(y)/10 per channel (20 dB SNR), ChaCha8 seeded.
pub fn add_noise(y: &[Vec<f64>], seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    y.iter()
        .map(|ch| {
            let rms = (ch.iter().map(|v| v * v).sum::<f64>() / ch.len() as f64).sqrt();
            ch.iter()
                .map(|v| {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    v + 0.1 * rms * z
                })
                .collect()
        })
        .collect()
}
