//! Pseudo-random binary sequence from a maximal-length linear feedback shift register.
//!
//! A Fibonacci LFSR of `n` bits, bit `i` (1-based) of the state: each clock the output is
//! bit `n`, the new bit 1 is the XOR of the tap bits, and the state shifts up by one.
//! With the taps of a primitive polynomial (Xilinx application note XAPP052, "Efficient shift registers, LFSR counters")
//! the state visits all `2ⁿ − 1` non-zero values, so one period has `2ⁿ − 1` bits:
//! `2ⁿ⁻¹` ones and `2ⁿ⁻¹ − 1` zeros (Golomb, *Shift Register Sequences*, 1967). The
//! output holds `+A` for a one and `−A` for a zero for one clock period `Δt_clock`, so its
//! power is flat to within 3 dB up to about `0.44/Δt_clock` Hz (the first lobe of the
//! `sinc²` envelope).

use super::Signal;
use crate::SysidError;
use crate::error::{finite, positive};

/// Feedback taps (1-based bit numbers) of a maximal-length LFSR with `n` bits, 2 ≤ n ≤ 24
/// (XAPP052; each is checked by a test to give period `2ⁿ − 1`).
#[must_use]
pub fn lfsr_taps(register_len: u32) -> Option<&'static [u32]> {
    Some(match register_len {
        2 => &[2, 1],
        3 => &[3, 2],
        4 => &[4, 3],
        5 => &[5, 3],
        6 => &[6, 5],
        7 => &[7, 6],
        8 => &[8, 6, 5, 4],
        9 => &[9, 5],
        10 => &[10, 7],
        11 => &[11, 9],
        12 => &[12, 6, 4, 1],
        13 => &[13, 4, 3, 1],
        14 => &[14, 5, 3, 1],
        15 => &[15, 14],
        16 => &[16, 15, 13, 4],
        17 => &[17, 14],
        18 => &[18, 11],
        19 => &[19, 6, 2, 1],
        20 => &[20, 17],
        21 => &[21, 19],
        22 => &[22, 21],
        23 => &[23, 18],
        24 => &[24, 23, 22, 17],
        _ => return None,
    })
}

/// One period (`2ⁿ − 1` bits) of the maximal-length sequence of an `n`-bit LFSR started
/// from the all-ones state.
///
/// # Errors
/// [`SysidError::Invalid`] for a register length outside 2 … 24.
pub fn prbs_period_bits(register_len: u32) -> Result<Vec<bool>, SysidError> {
    let taps = lfsr_taps(register_len).ok_or_else(|| {
        SysidError::invalid(
            "register_len",
            format!("must be within 2 … 24, found {register_len}"),
        )
    })?;
    let n = register_len;
    let mask = (1u32 << n) - 1;
    let mut state = mask;
    let period = (1usize << n) - 1;
    let mut bits = Vec::with_capacity(period);
    for _ in 0..period {
        bits.push((state >> (n - 1)) & 1 == 1);
        let feedback = taps
            .iter()
            .fold(0, |acc, &t| acc ^ ((state >> (t - 1)) & 1));
        state = ((state << 1) | feedback) & mask;
    }
    Ok(bits)
}

/// A PRBS input: register length `n`, clock period `Δt_clock`, amplitude `A`.
#[derive(Debug, Clone, PartialEq)]
pub struct Prbs {
    bits: Vec<bool>,
    clock_period_s: f64,
    amplitude: f64,
}

impl Prbs {
    /// A PRBS of an `register_len`-bit register clocked every `clock_period_s` \[s\], values `±amplitude`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a register length outside 2 … 24, a clock period not > 0
    /// or a non-finite amplitude.
    pub fn new(register_len: u32, clock_period_s: f64, amplitude: f64) -> Result<Self, SysidError> {
        positive("clock_period_s", clock_period_s)?;
        finite("amplitude", amplitude)?;
        Ok(Self {
            bits: prbs_period_bits(register_len)?,
            clock_period_s,
            amplitude,
        })
    }

    /// Length of one period `(2ⁿ − 1) Δt_clock` \[s\].
    #[must_use]
    pub fn period_s(&self) -> f64 {
        self.bits.len() as f64 * self.clock_period_s
    }

    /// The value at `t_s ≥ 0` (`+A` for a one, `−A` for a zero); periodic; 0 before 0.
    #[must_use]
    pub fn value(&self, t_s: f64) -> f64 {
        if t_s < 0.0 || self.bits.is_empty() {
            return 0.0;
        }
        let k = (t_s / self.clock_period_s + 1e-9).floor() as usize % self.bits.len();
        if self.bits[k] {
            self.amplitude
        } else {
            -self.amplitude
        }
    }

    /// The PRBS sampled every `dt_s` over `[0, duration_s]`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a duration or step that is not finite and > 0.
    pub fn generate(&self, duration_s: f64, dt_s: f64) -> Result<Signal, SysidError> {
        Signal::sample(duration_s, dt_s, |t| self.value(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Period of the state sequence from all-ones: the first return to the start.
    fn state_period(n: u32) -> usize {
        let taps = lfsr_taps(n).unwrap();
        let mask = (1u32 << n) - 1;
        let mut state = mask;
        for k in 1..=(1usize << n) {
            let fb = taps
                .iter()
                .fold(0, |acc, &t| acc ^ ((state >> (t - 1)) & 1));
            state = ((state << 1) | fb) & mask;
            if state == mask {
                return k;
            }
        }
        0
    }

    #[test]
    fn every_register_is_maximal_length() {
        // A maximal-length LFSR returns to its start after exactly 2ⁿ − 1 clocks (Golomb 1967).
        for n in 2..=24 {
            assert_eq!(state_period(n), (1usize << n) - 1, "n = {n}");
        }
    }

    #[test]
    fn one_period_is_balanced() {
        // Golomb's balance property: 2ⁿ⁻¹ ones and 2ⁿ⁻¹ − 1 zeros per period (exact).
        for n in [3, 7, 10, 15] {
            let bits = prbs_period_bits(n).unwrap();
            let ones = bits.iter().filter(|b| **b).count();
            assert_eq!(bits.len(), (1 << n) - 1);
            assert_eq!(ones, 1 << (n - 1), "n = {n}");
        }
        assert!(prbs_period_bits(1).is_err());
    }

    #[test]
    fn signal_is_periodic_with_two_level_autocorrelation() {
        // n = 7, clock 0.05 s: period 127 × 0.05 = 6.35 s (exact to 1e-12).
        let p = Prbs::new(7, 0.05, 1.0).unwrap();
        assert!((p.period_s() - 6.35).abs() < 1e-12);
        let s = p.generate(12.7, 0.05).unwrap();
        assert!(
            s.value[..127]
                .iter()
                .zip(&s.value[127..254])
                .all(|(a, b)| a == b)
        );
        // Mean over one period is A/(2ⁿ − 1) and the circular autocorrelation at a lag of
        // one clock is −A²/(2ⁿ − 1) (two-level property, Golomb 1967), exact to 1e-12.
        let x = &s.value[..127];
        let mean: f64 = x.iter().sum::<f64>() / 127.0;
        assert!((mean - 1.0 / 127.0).abs() < 1e-12);
        let r1: f64 = (0..127).map(|k| x[k] * x[(k + 1) % 127]).sum::<f64>() / 127.0;
        assert!((r1 + 1.0 / 127.0).abs() < 1e-12, "{r1}");
    }
}
