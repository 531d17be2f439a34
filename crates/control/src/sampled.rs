//! A controller run at its own sample rate: every k-th simulation step it computes a new
//! command from that step's measurement, and holds it in between (zero-order hold), as a
//! ground station's timer loop does (seed `001_4e85cbc9babbdfaf.txt` §5.1: "the system
//! is running at a fixed rate of 20Hz").

use crate::error::ControlError;
use crate::interface::{Controller, Level, Measurement, Reference, RotorCommand, Telemetry};

/// `inner` run every `every` steps, its command held in between.
pub struct Sampled {
    inner: Box<dyn Controller>,
    every: u64,
    k: u64,
    held: Option<RotorCommand>,
}

impl std::fmt::Debug for Sampled {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sampled")
            .field("every", &self.every)
            .field("k", &self.k)
            .finish()
    }
}

impl Sampled {
    /// Run `inner` (built for a step of `rate`'s period) every `every` ≥ 1 simulation steps.
    #[must_use]
    pub fn new(inner: Box<dyn Controller>, every: u64) -> Self {
        Self {
            inner,
            every: every.max(1),
            k: 0,
            held: None,
        }
    }

    /// Steps per controller update for a controller at `rate_hz` in a simulation stepping
    /// every `dt_s`.
    ///
    /// # Errors
    /// [`ControlError::LoopRate`] unless `1/(rate_hz · dt_s)` is an integer ≥ 1.
    pub fn steps_per_update(
        loop_name: &'static str,
        rate_hz: f64,
        dt_s: f64,
    ) -> Result<u64, ControlError> {
        let ratio = 1.0 / (rate_hz * dt_s);
        let k = ratio.round();
        if !ratio.is_finite() || k < 1.0 || (ratio - k).abs() > 1e-9 * k {
            return Err(ControlError::NonIntegerRateRatio {
                loop_name,
                rate_hz,
                dt_s,
                ratio,
            });
        }
        Ok(k as u64)
    }
}

impl Controller for Sampled {
    fn update(
        &mut self,
        meas: &Measurement,
        reference: &Reference,
    ) -> Result<RotorCommand, ControlError> {
        let due = self.k.is_multiple_of(self.every);
        self.k += 1;
        match (&self.held, due) {
            (Some(h), false) => Ok(*h),
            _ => {
                let c = self.inner.update(meas, reference)?;
                self.held = Some(c);
                Ok(c)
            }
        }
    }

    fn accepts(&self, level: Level) -> bool {
        self.inner.accepts(level)
    }

    fn telemetry(&self) -> Telemetry {
        self.inner.telemetry()
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.k = 0;
        self.held = None;
    }
}
