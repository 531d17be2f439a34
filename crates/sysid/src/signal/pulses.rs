//! Pulse inputs for time-domain identification: the step of seed
//! `000_0c5d9b5842edcee3.txt` §VI (step responses of the AR.Drone fitted to
//! transfer functions), the doublet and the 3-2-1-1 (Tischler & Remple, *Aircraft and
//! Rotorcraft System Identification*, 2nd ed., on flight-test inputs; the book is seed 001's reference \[30\]).
//!
//! A pulse of width `Δt` starts at `t₀`; the shapes are, in units of `Δt`:
//! step `+A` from `t₀` on; doublet `+A` for 1, `−A` for 1; 3-2-1-1 `+A` for 3, `−A` for 2,
//! `+A` for 1, `−A` for 1; zero elsewhere. Intervals are closed at the start and open
//! at the end.

use super::Signal;
use crate::SysidError;
use crate::error::{finite, positive};

/// The shape of a [`Pulse`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PulseShape {
    /// `+A` from `t₀` on (seed 000 §VI).
    Step,
    /// `+A` for `Δt`, then `−A` for `Δt`.
    Doublet,
    /// `+A` 3Δt, `−A` 2Δt, `+A` Δt, `−A` Δt.
    ThreeTwoOneOne,
}

impl PulseShape {
    /// The (length in `Δt`, sign) segments of the shape; the step has one open-ended segment.
    fn segments(self) -> &'static [(f64, f64)] {
        match self {
            Self::Step => &[(f64::INFINITY, 1.0)],
            Self::Doublet => &[(1.0, 1.0), (1.0, -1.0)],
            Self::ThreeTwoOneOne => &[(3.0, 1.0), (2.0, -1.0), (1.0, 1.0), (1.0, -1.0)],
        }
    }
}

/// A step, doublet or 3-2-1-1 of amplitude `A` and pulse width `Δt`, starting at `t₀`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pulse {
    shape: PulseShape,
    amplitude: f64,
    width_s: f64,
    start_s: f64,
}

impl Pulse {
    /// A pulse of `shape`, amplitude `amplitude`, width `width_s` \[s\] (the step ignores
    /// it but it must still be > 0), starting at `start_s` \[s\].
    ///
    /// # Errors
    /// [`SysidError::Invalid`] for a non-finite amplitude or start, or a width not > 0.
    pub fn new(
        shape: PulseShape,
        amplitude: f64,
        width_s: f64,
        start_s: f64,
    ) -> Result<Self, SysidError> {
        finite("amplitude", amplitude)?;
        positive("width_s", width_s)?;
        finite("start_s", start_s)?;
        Ok(Self {
            shape,
            amplitude,
            width_s,
            start_s,
        })
    }

    /// Time the pulse returns to zero for good \[s\] (infinite for a step).
    #[must_use]
    pub fn end_s(&self) -> f64 {
        let units: f64 = self.shape.segments().iter().map(|s| s.0).sum();
        self.start_s + units * self.width_s
    }

    /// The value at `t_s`.
    #[must_use]
    pub fn value(&self, t_s: f64) -> f64 {
        // A relative tolerance of 1e-9 of a width keeps t = t₀ + kΔt on the grid in its segment.
        let mut u = (t_s - self.start_s) / self.width_s + 1e-9;
        if u < 0.0 {
            return 0.0;
        }
        for &(len, sign) in self.shape.segments() {
            if u < len {
                return sign * self.amplitude;
            }
            u -= len;
        }
        0.0
    }

    /// The pulse sampled every `dt_s` over `[0, duration_s]`.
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

    #[test]
    fn shapes_have_their_segments_and_zero_mean() {
        // 3-2-1-1 of width 0.5 s from 1 s: +3Δt −2Δt +Δt −Δt (Tischler & Remple):
        // 7 widths in all, net area (3 − 2 + 1 − 1)·A·Δt = 0.5; exact on a 0.01 s grid to 1e-9.
        let p = Pulse::new(PulseShape::ThreeTwoOneOne, 2.0, 0.5, 1.0).unwrap();
        assert!((p.end_s() - 4.5).abs() < 1e-12);
        assert_eq!(p.value(0.99), 0.0);
        assert_eq!(p.value(1.0), 2.0);
        assert_eq!(p.value(2.49), 2.0);
        assert_eq!(p.value(2.5), -2.0);
        assert_eq!(p.value(3.49), -2.0);
        assert_eq!(p.value(3.6), 2.0);
        assert_eq!(p.value(4.4), -2.0);
        assert_eq!(p.value(4.5), 0.0);
        let s = p.generate(6.0, 0.01).unwrap();
        let area: f64 = s.value.iter().sum::<f64>() * 0.01;
        assert!((area - 2.0 * 0.5).abs() < 1e-9, "{area}");
        // The doublet has zero net area (+A Δt − A Δt).
        let d = Pulse::new(PulseShape::Doublet, 1.0, 0.3, 0.5).unwrap();
        let s = d.generate(2.0, 0.01).unwrap();
        assert!(s.value.iter().sum::<f64>().abs() < 1e-9);
        assert_eq!(s.value.iter().filter(|v| **v > 0.0).count(), 30);
    }

    #[test]
    fn step_stays_on() {
        let p = Pulse::new(PulseShape::Step, 0.1, 1.0, 2.0).unwrap();
        assert!(p.end_s().is_infinite());
        assert_eq!(p.value(1.999), 0.0);
        assert_eq!(p.value(2.0), 0.1);
        assert_eq!(p.value(1e6), 0.1);
        assert!(Pulse::new(PulseShape::Step, 0.1, 0.0, 2.0).is_err());
    }
}
