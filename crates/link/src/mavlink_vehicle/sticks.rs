//! Pilot sticks from MANUAL_CONTROL and RC_CHANNELS_OVERRIDE.
//!
//! RC_CHANNELS_OVERRIDE carries PWM in µs on ArduPilot's default channel map
//! (`RCMAP_*`: 1 roll, 2 pitch, 3 throttle, 4 yaw). Roll, pitch and yaw pass the
//! seed 001 §4.2.1 mapping with its deadband about the trim (Table 4.2: ranges
//! 999/1503/2015, 992/1508/2016 and 992/1505/2016 µs, deadband ±30 µs; the
//! `StickMap` of `rotorlab_vehicle::identified`); the throttle is linear from 1000 µs
//! (0) to its trim `RC3_TRIM` (0.5, default the middle, 1508 µs) and on to 2016 µs (1).
//! A ground station flying seed 001's laws sets the trim to the identified hover
//! throttle (Table 4.5: 1380 µs), so its collective offsets mean the same here. A low pitch PWM is stick forward (ArduCopter's pitch channel).
//! A channel of 0 or 65535 µs is "not overridden" (MAVLink): it reads as released.
//!
//! MANUAL_CONTROL (PX4's convention): `x` forward, `y` right, `r` yaw right in
//! −1000..1000; `z` throttle in 0..1000; 32767 marks an axis as invalid (released).

use rotorlab_vehicle::identified::StickMap;

use super::autopilot::Sticks;

/// The seed 001 Table 4.2 stick maps (fractions of full stick: `full_scale` 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RcMap {
    /// Channel 1.
    pub roll: StickMap,
    /// Channel 2.
    pub pitch: StickMap,
    /// Channel 4.
    pub yaw: StickMap,
    /// Channel 3: lowest, centre (`RC3_TRIM`) and highest throttle PWM \[µs\].
    pub throttle_us: (f64, f64, f64),
}

const fn map(min_us: f64, bias_us: f64, max_us: f64) -> StickMap {
    StickMap {
        min_us,
        max_us,
        bias_us,
        deadband_us: 30.0,
        full_scale: 1.0,
        offset: false,
    }
}

impl Default for RcMap {
    fn default() -> Self {
        Self {
            roll: map(999.0, 1503.0, 2015.0),
            pitch: map(992.0, 1508.0, 2016.0),
            yaw: map(992.0, 1505.0, 2016.0),
            throttle_us: (1000.0, 1508.0, 2016.0),
        }
    }
}

/// A PWM value that says "not overridden".
fn released(us: u16) -> bool {
    us == 0 || us == u16::MAX
}

impl RcMap {
    /// The sticks of channels 1..4 \[µs\].
    #[must_use]
    pub fn sticks(&self, ch: [u16; 4]) -> Sticks {
        let f = |m: &StickMap, us: u16| {
            if released(us) {
                0.0
            } else {
                m.fraction(f64::from(us))
            }
        };
        let (lo, trim, hi) = self.throttle_us;
        let throttle = if released(ch[2]) {
            0.5
        } else {
            let us = f64::from(ch[2]).clamp(lo, hi);
            if us <= trim {
                0.5 * (us - lo) / (trim - lo)
            } else {
                0.5 + 0.5 * (us - trim) / (hi - trim)
            }
        };
        Sticks {
            roll: f(&self.roll, ch[0]),
            pitch: -f(&self.pitch, ch[1]),
            throttle,
            yaw: f(&self.yaw, ch[3]),
        }
    }
}

/// The sticks of a MANUAL_CONTROL message.
#[must_use]
pub fn from_manual_control(x: i16, y: i16, z: i16, r: i16) -> Sticks {
    let axis = |v: i16, centre: f64| {
        if v == i16::MAX {
            centre
        } else {
            f64::from(v) / 1000.0
        }
    };
    Sticks {
        pitch: axis(x, 0.0).clamp(-1.0, 1.0),
        roll: axis(y, 0.0).clamp(-1.0, 1.0),
        throttle: axis(z, 0.5).clamp(0.0, 1.0),
        yaw: axis(r, 0.0).clamp(-1.0, 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trims_are_released_and_full_sticks_are_full() {
        let m = RcMap::default();
        // Table 4.2 trims: released sticks; throttle at the default trim is centred.
        let s = m.sticks([1503, 1508, 1508, 1505]);
        assert_eq!((s.roll, s.pitch, s.yaw, s.throttle), (0.0, 0.0, 0.0, 0.5));
        // With the trim at the identified hover (1380 µs): 1380 is centre, 1190 a quarter.
        let h = RcMap {
            throttle_us: (1000.0, 1380.0, 2016.0),
            ..m
        };
        assert_eq!(h.sticks([0, 0, 1380, 0]).throttle, 0.5);
        assert!((h.sticks([0, 0, 1190, 0]).throttle - 0.25).abs() < 1e-12);
        assert!((h.sticks([0, 0, 1698, 0]).throttle - 0.75).abs() < 1e-12);
        // Inside the ±30 µs deadband: still released.
        let s = m.sticks([1530, 1480, 1000, 1534]);
        assert_eq!((s.roll, s.pitch, s.yaw, s.throttle), (0.0, 0.0, 0.0, 0.0));
        // Full stick: ±1; low pitch PWM is forward.
        let s = m.sticks([2015, 992, 2016, 992]);
        assert!((s.roll - 1.0).abs() < 1e-12);
        assert!((s.pitch - 1.0).abs() < 1e-12);
        assert!((s.throttle - 1.0).abs() < 1e-12);
        assert!((s.yaw + 1.0).abs() < 1e-12);
        // Not overridden: released, throttle centred.
        assert_eq!(m.sticks([0, u16::MAX, 0, 0]), Sticks::CENTRED);
    }

    #[test]
    fn manual_control_axes() {
        let s = from_manual_control(500, -1000, 1000, i16::MAX);
        assert_eq!(
            s,
            Sticks {
                pitch: 0.5,
                roll: -1.0,
                throttle: 1.0,
                yaw: 0.0
            }
        );
        // Out of range values clamp.
        let s = from_manual_control(i16::MIN, 3000, -5, 0);
        assert_eq!((s.pitch, s.roll, s.throttle), (-1.0, 1.0, 0.0));
    }
}
