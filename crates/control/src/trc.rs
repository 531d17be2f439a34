//! The model-based translational-rate-command (TRC) controller of seed
//! `001_4e85cbc9babbdfaf.txt` §4.2: a ground-station outer loop around the
//! vehicle's own attitude (ACAH) and yaw-rate (RCAH) loops, commanding RC sticks.
//!
//! Velocities are in the heading frame (seed 001 §4.1.3: `T_hf/I = [cos ψ, sin ψ;
//! −sin ψ, cos ψ]`). Each horizontal command passes a first-order command filter
//! `u_cmd = u_input/(τ s + 1)`, `u̇_cmd = s u_input/(τ s + 1)` (Figure 4.4, τ = 0.7 s),
//! and the law is feed-forward plus PI on the velocity error (§4.2.1, the damping
//! terms dropped as the thesis does):
//!
//! `θ_cmd = −(k_θ u̇_cmd + K_P,θ Δu + K_I,θ ∫Δu) / g`,
//! `φ_cmd = +(k_φ v̇_cmd + K_P,φ Δv + K_I,φ ∫Δv) / g`, `Δu = u_cmd − u`.
//!
//! The PI gains of Table 4.3 (1803, 127; 1245, 88) were designed on the identified
//! models, whose input is in PWM units rather than radians (docs/seed-discrepancies.md),
//! so `θ_cmd`, `φ_cmd` are in the channel's model input unit; the feed-forward
//! `u̇/g` is an angle and is converted by `k_θ`, `k_φ`, the model units per radian of
//! the channel (its inverse DC attitude gain). The commands become PWM by the
//! inverse of the autopilot's stick mapping, which cancels its deadband (§4.2.1,
//! "a reverse deadband is applied to negate it"), and saturate at the PWM limits;
//! the integrators stop while their channel saturates (anti-windup).
//!
//! The thesis flies the TRC with the onboard altitude hold; on a vehicle whose
//! throttle is STAB mode's direct collective the vertical axis here is the
//! dynamic-inversion law of §4.3.1 on the vertical velocity alone,
//! `δ_T = δ_T,bias + (ẇ_cmd + K_P,w Δw − Z_w w) / Z_δ`, and the yaw stick commands
//! the yaw rate of the reference directly.

use nalgebra::Vector3;

use crate::MAX_ROTORS;
use crate::error::ControlError;
use crate::heading_frame::{CommandFilter, hf_from_ned, ned_from_hf, yaw_of};
use crate::interface::{Controller, Level, Measurement, Reference, RotorCommand, Telemetry};

/// The ground station's inverse of the autopilot's stick mapping for one RC channel
/// (seed 001 §4.2.1: `PWM_cmd = Δ_cmd + (PWM_bias ± PWM_deadband)`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickInverse {
    /// Lowest PWM \[µs\].
    pub min_us: f64,
    /// Highest PWM \[µs\].
    pub max_us: f64,
    /// Trim PWM \[µs\].
    pub bias_us: f64,
    /// Deadband half-width \[µs\].
    pub deadband_us: f64,
    /// Model input at full stick.
    pub full_scale: f64,
    /// Direct channel: PWM = bias + model input.
    pub offset: bool,
}

impl StickInverse {
    /// PWM \[µs\] commanding `model_input`, and whether it saturated.
    #[must_use]
    pub fn pwm(&self, model_input: f64) -> (f64, bool) {
        if self.offset {
            let p = self.bias_us + model_input;
            let c = p.clamp(self.min_us, self.max_us);
            return (c, c != p);
        }
        let f = model_input / self.full_scale;
        let c = f.clamp(-1.0, 1.0);
        let upper = self.bias_us + self.deadband_us;
        let lower = self.bias_us - self.deadband_us;
        let pwm = if c > 0.0 {
            upper + c * (self.max_us - upper)
        } else if c < 0.0 {
            lower + c * (lower - self.min_us)
        } else {
            self.bias_us
        };
        (pwm, c != f)
    }
}

/// TRC gains (seed 001 Table 4.3 and §4.2; vertical from Table 4.5/4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrcGains {
    /// Command-filter time constant τ \[s\] (0.7).
    pub tau_s: f64,
    /// `K_P,θ`, `K_I,θ` (model units·m/s² per m/s, per m).
    pub kp_long: f64,
    /// See `kp_long`.
    pub ki_long: f64,
    /// `K_P,φ`, `K_I,φ`.
    pub kp_lat: f64,
    /// See `kp_lat`.
    pub ki_lat: f64,
    /// g of the law \[m/s²\] (the thesis uses 9.81).
    pub g_m_s2: f64,
    /// Pitch-channel model units per radian (feed-forward conversion).
    pub units_per_rad_pitch: f64,
    /// Roll-channel model units per radian.
    pub units_per_rad_roll: f64,
    /// Vertical velocity gain `K_P,w` \[1/s\].
    pub kp_w_per_s: f64,
    /// Heave damping `Z_w` \[1/s\].
    pub zw_per_s: f64,
    /// Throttle sensitivity `Z_δ` \[m/s² per µs\] (negative: more throttle climbs).
    pub zdelta_m_s2_per_us: f64,
}

/// The TRC controller (module documentation). RC commands are returned in a
/// [`RotorCommand`] with `n = 4`: roll, pitch, throttle, yaw PWM \[µs\].
#[derive(Debug, Clone)]
pub struct Trc {
    gains: TrcGains,
    sticks: [StickInverse; 4],
    /// Command filter of u, v, w \[m/s\] (heading frame, w down).
    filter: CommandFilter,
    int_u: f64,
    int_v: f64,
    last: Telemetry,
}

impl Trc {
    /// A TRC with `gains` and the four channels' stick maps (roll, pitch, throttle, yaw).
    ///
    /// # Errors
    /// [`ControlError::InvalidGains`] for a non-positive τ, g or unit conversion, a
    /// zero `Z_δ`, or non-finite gains.
    pub fn new(gains: TrcGains, sticks: [StickInverse; 4]) -> Result<Self, ControlError> {
        let g = &gains;
        let all = [
            g.tau_s,
            g.kp_long,
            g.ki_long,
            g.kp_lat,
            g.ki_lat,
            g.g_m_s2,
            g.units_per_rad_pitch,
            g.units_per_rad_roll,
            g.kp_w_per_s,
            g.zw_per_s,
            g.zdelta_m_s2_per_us,
        ];
        if let Some(v) = all.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite {
                field: "trc gains",
                value: *v,
            });
        }
        let positive = [
            ("trc.tau_s", g.tau_s),
            ("trc.g_m_s2", g.g_m_s2),
            ("trc.units_per_rad_pitch", g.units_per_rad_pitch),
            ("trc.units_per_rad_roll", g.units_per_rad_roll),
        ];
        for (field, value) in positive {
            if value <= 0.0 {
                return Err(ControlError::OutOfRange {
                    field,
                    value,
                    expected: "> 0".into(),
                });
            }
        }
        if g.zdelta_m_s2_per_us == 0.0 {
            return Err(ControlError::OutOfRange {
                field: "trc.zdelta_m_s2_per_us",
                value: 0.0,
                expected: "≠ 0".into(),
            });
        }
        Ok(Self {
            gains,
            sticks,
            filter: CommandFilter::new(gains.tau_s),
            int_u: 0.0,
            int_v: 0.0,
            last: Telemetry::unavailable(0.0),
        })
    }

    /// One step of `dt_s` \[s\]: heading-frame velocity input `input_hf` \[m/s\]
    /// (w down), yaw-rate command \[rad/s\], measured velocity NED and heading.
    fn step(
        &mut self,
        input_hf: Vector3<f64>,
        yaw_rate: f64,
        v_ned: Vector3<f64>,
        yaw: f64,
        dt_s: f64,
    ) -> [f64; 4] {
        let g = self.gains;
        let meas = hf_from_ned(&v_ned, yaw);
        let (cmd, cmd_dot) = self.filter.step(input_hf, meas, dt_s);
        let du = cmd.x - meas.x;
        let dv = cmd.y - meas.y;
        let dw = cmd.z - meas.z;
        let theta = -(g.units_per_rad_pitch * cmd_dot.x + g.kp_long * du + g.ki_long * self.int_u)
            / g.g_m_s2;
        let phi =
            (g.units_per_rad_roll * cmd_dot.y + g.kp_lat * dv + g.ki_lat * self.int_v) / g.g_m_s2;
        let dthr = (cmd_dot.z + g.kp_w_per_s * dw - g.zw_per_s * meas.z) / g.zdelta_m_s2_per_us;
        let (roll_pwm, roll_sat) = self.sticks[0].pwm(phi);
        let (pitch_pwm, pitch_sat) = self.sticks[1].pwm(theta);
        let (thr_pwm, _) = self.sticks[2].pwm(dthr);
        let (yaw_pwm, _) = self.sticks[3].pwm(yaw_rate);
        // Conditional integration: hold an integrator while its channel saturates.
        if !pitch_sat {
            self.int_u += du * dt_s;
        }
        if !roll_sat {
            self.int_v += dv * dt_s;
        }
        self.last.v_sp_ned = ned_from_hf(&cmd, yaw);
        [roll_pwm, pitch_pwm, thr_pwm, yaw_pwm]
    }
}

/// The TRC with its step time, as a [`Controller`] at the velocity setpoint level.
#[derive(Debug, Clone)]
pub struct TrcController {
    trc: Trc,
    dt_s: f64,
}

impl TrcController {
    /// Run `trc` every `dt_s` \[s\].
    #[must_use]
    pub fn new(trc: Trc, dt_s: f64) -> Self {
        Self { trc, dt_s }
    }
}

impl Controller for TrcController {
    fn update(
        &mut self,
        meas: &Measurement,
        reference: &Reference,
    ) -> Result<RotorCommand, ControlError> {
        let Reference::Velocity(v) = reference else {
            return Err(ControlError::UnsupportedLevel {
                controller: "trc",
                level: reference.level().as_str(),
            });
        };
        let yaw = yaw_of(&meas.q_ned_from_frd);
        let input_hf = hf_from_ned(&v.v_ned, yaw);
        let pwm = self
            .trc
            .step(input_hf, v.yaw_rate, meas.v_ned, yaw, self.dt_s);
        self.trc.last.t = meas.t;
        let mut omega = [0.0; MAX_ROTORS];
        omega[..4].copy_from_slice(&pwm);
        Ok(RotorCommand {
            omega_rad_s: omega,
            n: 4,
        })
    }

    fn accepts(&self, level: Level) -> bool {
        level == Level::Velocity
    }

    fn telemetry(&self) -> Telemetry {
        self.trc.last
    }

    fn reset(&mut self) {
        self.trc.filter.reset();
        self.trc.int_u = 0.0;
        self.trc.int_v = 0.0;
        self.trc.last = Telemetry::unavailable(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interface::VelocitySetpoint;

    /// Seed 001 Table 4.2 sticks (roll, pitch, throttle, yaw) with the full scales of
    /// vehicles/iris-plus-identified.toml.
    fn sticks() -> [StickInverse; 4] {
        let s = |min_us, max_us, bias_us, deadband_us, full_scale, offset| StickInverse {
            min_us,
            max_us,
            bias_us,
            deadband_us,
            full_scale,
            offset,
        };
        [
            s(999.0, 2015.0, 1503.0, 30.0, 482.0, false),
            s(992.0, 2016.0, 1508.0, 30.0, 478.0, false),
            s(1000.0, 2016.0, 1380.0, 0.0, 1.0, true),
            s(992.0, 2016.0, 1505.0, 30.0, std::f64::consts::PI, false),
        ]
    }

    fn gains() -> TrcGains {
        TrcGains {
            tau_s: 0.7,
            kp_long: 1803.0,
            ki_long: 127.0,
            kp_lat: 1245.0,
            ki_lat: 88.0,
            g_m_s2: 9.81,
            units_per_rad_pitch: 1.235 / 0.001443,
            units_per_rad_roll: 1.235 / 0.0040072,
            kp_w_per_s: 2.2,
            zw_per_s: -0.46,
            zdelta_m_s2_per_us: -0.021 * 0.3048,
        }
    }

    /// First step of a 1 m/s north command from hover (dt = 1 ms): the filter moves
    /// u_cmd by 1 − e^{−dt/τ} and gives u̇_cmd = 1/τ, so
    /// θ_cmd = −(k_θ/τ + K_P (1 − e^{−dt/τ}))/g model units, and the inverse deadband
    /// puts it below the band: PWM = 1478 + θ_cmd · (1478 − 992)/478.
    #[test]
    fn first_step_is_feed_forward_through_the_inverse_deadband() {
        let g = gains();
        let mut c = TrcController::new(Trc::new(g, sticks()).unwrap(), 1e-3);
        let meas = Measurement::at_rest(0.0, Vector3::zeros());
        let r = Reference::Velocity(VelocitySetpoint {
            v_ned: Vector3::new(1.0, 0.0, 0.0),
            yaw_rate: 0.0,
        });
        let out = c.update(&meas, &r).unwrap();
        let du = 1.0 - (-1e-3_f64 / 0.7).exp();
        let theta = -(g.units_per_rad_pitch / 0.7 + 1803.0 * du) / 9.81;
        let expect = 1478.0 + theta / 478.0 * (1478.0 - 992.0);
        assert!(
            (out.omega_rad_s[1] - expect).abs() < 1e-9,
            "{} vs {expect}",
            out.omega_rad_s[1]
        );
        // Nothing asked of roll, throttle (level, w = 0) or yaw: the trims.
        assert_eq!(out.omega_rad_s[0], 1503.0);
        assert_eq!(out.omega_rad_s[2], 1380.0);
        assert_eq!(out.omega_rad_s[3], 1505.0);
        assert_eq!(out.n, 4);
    }

    /// A large command saturates the stick and freezes the integrator: after 1 s of a
    /// 50 m/s command the pitch stick sits at its lower limit and the integral of the
    /// velocity error has not grown.
    #[test]
    fn saturation_holds_the_integrator() {
        let mut c = TrcController::new(Trc::new(gains(), sticks()).unwrap(), 1e-3);
        let meas = Measurement::at_rest(0.0, Vector3::zeros());
        let r = Reference::Velocity(VelocitySetpoint {
            v_ned: Vector3::new(50.0, 0.0, 0.0),
            yaw_rate: 0.0,
        });
        let mut last = [0.0; MAX_ROTORS];
        for _ in 0..1000 {
            last = c.update(&meas, &r).unwrap().omega_rad_s;
        }
        assert_eq!(last[1], 992.0);
        assert_eq!(c.trc.int_u, 0.0);
    }

    #[test]
    fn bad_gains_are_refused() {
        let mut g = gains();
        g.tau_s = 0.0;
        assert!(Trc::new(g, sticks()).is_err());
        let mut g = gains();
        g.zdelta_m_s2_per_us = 0.0;
        assert!(Trc::new(g, sticks()).is_err());
    }
}
