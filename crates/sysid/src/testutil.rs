//! Deterministic random numbers for tests (SplitMix64, Steele, Lea & Flood 2014).

/// SplitMix64 state.
pub(crate) struct SplitMix(pub u64);

impl SplitMix {
    /// Next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub(crate) fn gaussian(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_has_unit_variance() {
        // 20 000 draws: mean within 4σ/√n = 0.028 of 0, variance within 0.05 of 1.
        let mut r = SplitMix(1);
        let x: Vec<f64> = (0..20_000).map(|_| r.gaussian()).collect();
        let mean = x.iter().sum::<f64>() / 2e4;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2e4;
        assert!(
            mean.abs() < 0.028 && (var - 1.0).abs() < 0.05,
            "{mean} {var}"
        );
    }
}
