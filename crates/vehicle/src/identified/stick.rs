//! The autopilot's stick mapping: RC PWM (µs) → the identified model's input.
//!
//! ArduCopter turns a stick PWM into a command as seed `001_4e85cbc9babbdfaf.txt`
//! §4.2.1 writes it for pitch:
//!
//! `θ_cmd = θ_max · (PWM − (PWM_bias ± PWM_deadband)) / |PWM_max/min − (PWM_bias ± PWM_deadband)|`,
//!
//! zero inside `PWM_bias ± PWM_deadband`, the upper limits for a stick above the
//! band and the lower ones below. Here the fraction of full stick multiplies the
//! channel's `full_scale` in the model's input unit (θ_max in the paper's
//! formula; for the IRIS+ models of seed 001 Table 3.1, whose input unit is PWM,
//! the width of the upper stick range).

/// One RC channel's PWM range, trim and deadband, and the model input at full stick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickMap {
    /// Lowest accepted PWM \[µs\] (`PWM_min`).
    pub min_us: f64,
    /// Highest accepted PWM \[µs\] (`PWM_max`).
    pub max_us: f64,
    /// PWM of the released stick \[µs\] (`PWM_bias`, the trim).
    pub bias_us: f64,
    /// Half-width of the band about the trim that commands nothing \[µs\].
    pub deadband_us: f64,
    /// Model input at full stick (unit of the channel model's input).
    pub full_scale: f64,
    /// Direct throttle (ArduCopter's STAB-mode collective): the model input is
    /// `PWM − PWM_bias` in µs, no deadband and no normalisation (`full_scale` unused).
    pub offset: bool,
}

impl StickMap {
    /// Problems of the map (`key: message`), none when it is usable.
    #[must_use]
    pub fn problems(&self) -> Vec<(&'static str, String)> {
        let mut out = Vec::new();
        let all = [
            ("pwm_min_us", self.min_us),
            ("pwm_max_us", self.max_us),
            ("pwm_bias_us", self.bias_us),
            ("deadband_us", self.deadband_us),
            ("full_scale", self.full_scale),
        ];
        for (k, v) in all {
            if !v.is_finite() {
                out.push((k, format!("must be finite, got {v}")));
            }
        }
        if !out.is_empty() {
            return out;
        }
        if self.deadband_us < 0.0 {
            out.push(("deadband_us", "must be ≥ 0".to_string()));
        }
        let lower = self.bias_us - self.deadband_us;
        let upper = self.bias_us + self.deadband_us;
        if !(self.min_us < lower && upper < self.max_us) {
            out.push((
                "pwm_bias_us",
                format!(
                    "the dead band {lower}..{upper} µs must lie strictly inside the range {}..{} µs",
                    self.min_us, self.max_us
                ),
            ));
        }
        if self.offset && self.deadband_us != 0.0 {
            out.push((
                "deadband_us",
                "must be 0 for an offset (direct) channel".to_string(),
            ));
        }
        if !self.offset && self.full_scale <= 0.0 {
            out.push(("full_scale", "must be > 0".to_string()));
        }
        out
    }

    /// Fraction of full stick in −1..1 for `pwm_us` (clamped to the range; 0 inside
    /// the deadband and for NaN, the released stick).
    #[must_use]
    pub fn fraction(&self, pwm_us: f64) -> f64 {
        if pwm_us.is_nan() {
            return 0.0;
        }
        let p = pwm_us.clamp(self.min_us, self.max_us);
        let upper = self.bias_us + self.deadband_us;
        let lower = self.bias_us - self.deadband_us;
        if p > upper {
            (p - upper) / (self.max_us - upper)
        } else if p < lower {
            (p - lower) / (lower - self.min_us)
        } else {
            0.0
        }
    }

    /// The model input for `pwm_us`: `fraction · full_scale`, or `PWM − PWM_bias`
    /// for an offset channel (NaN: the trim, 0).
    #[must_use]
    pub fn model_input(&self, pwm_us: f64) -> f64 {
        if self.offset {
            if pwm_us.is_nan() {
                return 0.0;
            }
            return pwm_us.clamp(self.min_us, self.max_us) - self.bias_us;
        }
        self.fraction(pwm_us) * self.full_scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seed 001 Table 4.2 pitch channel: 992 / 1508 / 2016 µs, deadband 30 µs.
    fn pitch() -> StickMap {
        StickMap {
            min_us: 992.0,
            max_us: 2016.0,
            bias_us: 1508.0,
            deadband_us: 30.0,
            full_scale: 30.0,
            offset: false,
        }
    }

    #[test]
    fn deadband_full_stick_and_midpoints() {
        let m = pitch();
        assert!(m.problems().is_empty());
        // Inside the band: nothing (seed 001 §4.2.1).
        assert_eq!(m.model_input(1508.0), 0.0);
        assert_eq!(m.model_input(1537.9), 0.0);
        // Full stick both ways: ±θ_max.
        assert!((m.model_input(2016.0) - 30.0).abs() < 1e-12);
        assert!((m.model_input(992.0) + 30.0).abs() < 1e-12);
        // Half of the upper range 1538..2016 µs: 15 deg.
        assert!((m.model_input(1777.0) - 15.0).abs() < 1e-12);
        // Beyond the range clamps; NaN is the released stick.
        assert!((m.model_input(2500.0) - 30.0).abs() < 1e-12);
        assert_eq!(m.model_input(f64::NAN), 0.0);
    }

    #[test]
    fn bad_maps_name_the_key() {
        let mut m = pitch();
        m.deadband_us = 600.0;
        assert_eq!(m.problems()[0].0, "pwm_bias_us");
        m = pitch();
        m.full_scale = 0.0;
        assert_eq!(m.problems()[0].0, "full_scale");
    }

    /// STAB-mode throttle of seed 001 Table 4.5: input = PWM − 1380 µs, clamped.
    #[test]
    fn offset_channel_is_pwm_minus_bias() {
        let m = StickMap {
            min_us: 1000.0,
            max_us: 2016.0,
            bias_us: 1380.0,
            deadband_us: 0.0,
            full_scale: 1.0,
            offset: true,
        };
        assert!(m.problems().is_empty());
        assert_eq!(m.model_input(1480.0), 100.0);
        assert_eq!(m.model_input(900.0), -380.0);
        assert_eq!(m.model_input(f64::NAN), 0.0);
    }
}
