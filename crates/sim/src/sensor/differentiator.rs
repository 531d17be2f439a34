//! The first-order filtered differentiator `s/(τ s + 1)` of the sensor stages (seed
//! `001_4e85cbc9babbdfaf.txt` §4.2: the velocity from motion capture), and the
//! zero-order-hold blend of a first-order low-pass.
//!
//! Sampled every `T`, as the backward difference through the low-pass `1/(τ s + 1)`,
//! exact under zero-order hold of the difference:
//!
//! ```text
//! r_k = r_{k−1} + (1 − e^{−T/τ}) ((x_k − x_{k−1})/T − r_{k−1})
//! ```
//!
//! which follows a ramp's slope exactly in steady state at any `T` (unlike
//! `rotorlab_control::filter`'s exact discretisation of `N s/(s+N)` on a held input,
//! whose ramp gain is `T/((1 − e^{−T/τ}) τ)`).

use std::ops::{Add, Div, Mul, Sub};

/// `1 − e^{−dt/τ}`: the weight of a new sample in a first-order low-pass of time
/// constant τ sampled every dt (1 for τ = 0: no filtering).
#[must_use]
pub fn zoh_blend(dt: f64, tau: f64) -> f64 {
    if tau > 0.0 {
        -(-dt / tau).exp_m1()
    } else {
        1.0
    }
}

/// The filtered differentiator of a signal `T` (a scalar or a vector).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differentiator<T> {
    prev: Option<T>,
    rate: T,
    period_s: f64,
    beta: f64,
}

impl<T> Differentiator<T>
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T> + Div<f64, Output = T>,
{
    /// Sampled every `period_s` \[s\] (> 0) with time constant `tau_s` \[s\]; `zero` is
    /// the rate before the first sample.
    #[must_use]
    pub fn new(zero: T, period_s: f64, tau_s: f64) -> Self {
        Self {
            prev: None,
            rate: zero,
            period_s,
            beta: zoh_blend(period_s, tau_s),
        }
    }

    /// Take the sample `x`; the filtered rate (zero change at the first sample).
    pub fn update(&mut self, x: T) -> T {
        let prev = self.prev.replace(x).unwrap_or(x);
        self.rate = self.rate + ((x - prev) / self.period_s - self.rate) * self.beta;
        self.rate
    }

    /// Restart at sample `x` with rate `rate` (after a gap in the samples: the next
    /// update differences against `x`).
    pub fn restart(&mut self, x: T, rate: T) {
        self.prev = Some(x);
        self.rate = rate;
    }

    /// The current rate.
    #[must_use]
    pub fn rate(&self) -> T {
        self.rate
    }
}
