//! The outer-loop dynamic-inversion controller with position hold of seed
//! `001_4e85cbc9babbdfaf.txt` §4.3, commanding RC sticks of a vehicle whose onboard
//! loops are ACAH in roll and pitch, RCAH in yaw and STAB's direct collective.
//!
//! Inverting the simplified model `u̇ = X_u u − gθ`, `v̇ = Y_v v + gφ`,
//! `ẇ = Z_w w + Z_δ (δ_T − δ_T,bias)` (§4.3.1, X_u and Y_v dropped as the thesis does)
//! with velocity and position error feedback gives
//!
//! `θ_cmd = −(u̇_cmd + K_P,u Δu + K_P,x Δx + K_I,x ∫Δx) / g`,
//! `φ_cmd = +(v̇_cmd + K_P,v Δv + K_P,y Δy + K_I,y ∫Δy) / g`,
//! `δ_T = δ_T,bias + (ẇ_cmd + K_P,w Δw + K_P,z Δz + K_I,z ∫Δz − Z_w w) / Z_δ`,
//!
//! all errors in the heading frame. The velocity command (the pilot's stick, here the
//! velocity setpoint) passes the command filter of §4.2.1 and is integrated into the
//! commanded position; the position error is formed in the inertial frame and rotated
//! into the heading frame ("the pilot's commanded position is firstly converted into
//! the inertial frame ... then the position error is transformed back into the vehicle
//! heading frame"), and so is its integral. A position setpoint is "Go to Position"
//! (the thesis's Go Home): the commanded position jumps to it with zero commanded
//! velocity, and the heading is brought to the setpoint's yaw by a yaw-rate command
//! `r_cmd = K_ψ (ψ_sp − ψ)`.
//!
//! The angles are converted into each channel's model input by its units per radian
//! and into PWM by the inverse stick map ([`crate::trc::StickInverse`]); the position
//! integrators stop while their channel saturates.

use nalgebra::Vector3;

use crate::MAX_ROTORS;
use crate::error::ControlError;
use crate::heading_frame::{CommandFilter, hf_from_ned, ned_from_hf, yaw_of};
use crate::interface::{Controller, Level, Measurement, Reference, RotorCommand, Telemetry};
use crate::trc::StickInverse;

/// Gains of the dynamic inversion (seed 001 Table 4.6 with its swapped columns read
/// back, docs/seed-discrepancies.md; vertical model from Table 4.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynInvGains {
    /// Command-filter time constant \[s\].
    pub tau_s: f64,
    /// Horizontal `K_P,u` \[1/s\], `K_P,x` \[1/s²\], `K_I,x` \[1/s³\].
    pub kp_vel_xy: f64,
    /// See `kp_vel_xy`.
    pub kp_pos_xy: f64,
    /// See `kp_vel_xy`.
    pub ki_pos_xy: f64,
    /// Vertical `K_P,w`, `K_P,z`, `K_I,z`.
    pub kp_vel_z: f64,
    /// See `kp_vel_z`.
    pub kp_pos_z: f64,
    /// See `kp_vel_z`.
    pub ki_pos_z: f64,
    /// g of the law \[m/s²\].
    pub g_m_s2: f64,
    /// Heave damping `Z_w` \[1/s\].
    pub zw_per_s: f64,
    /// Throttle sensitivity `Z_δ` \[m/s² per µs\].
    pub zdelta_m_s2_per_us: f64,
    /// Heading gain `K_ψ` \[1/s\] of a position setpoint's yaw.
    pub k_yaw_per_s: f64,
    /// Roll and pitch channel model units per radian.
    pub units_per_rad_roll: f64,
    /// See `units_per_rad_roll`.
    pub units_per_rad_pitch: f64,
}

/// The dynamic-inversion position-hold controller (module documentation); RC
/// commands in a [`RotorCommand`] with `n = 4` (roll, pitch, throttle, yaw PWM, µs).
#[derive(Debug, Clone)]
pub struct DynInvHold {
    gains: DynInvGains,
    sticks: [StickInverse; 4],
    dt_s: f64,
    filter: CommandFilter,
    /// Commanded position, NED \[m\] (set at the first step).
    p_cmd: Option<Vector3<f64>>,
    /// Integral of the position error, NED \[m s\].
    int_p: Vector3<f64>,
    last: Telemetry,
}

impl DynInvHold {
    /// A controller stepping every `dt_s` \[s\].
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] or [`ControlError::OutOfRange`] for unusable gains.
    pub fn new(
        gains: DynInvGains,
        sticks: [StickInverse; 4],
        dt_s: f64,
    ) -> Result<Self, ControlError> {
        let g = &gains;
        let all = [
            ("dynamic_inversion.tau_s", g.tau_s, true),
            ("dynamic_inversion.g_m_s2", g.g_m_s2, true),
            (
                "dynamic_inversion.units_per_rad_roll",
                g.units_per_rad_roll,
                true,
            ),
            (
                "dynamic_inversion.units_per_rad_pitch",
                g.units_per_rad_pitch,
                true,
            ),
            ("dynamic_inversion.kp_vel_xy", g.kp_vel_xy, false),
            ("dynamic_inversion.kp_pos_xy", g.kp_pos_xy, false),
            ("dynamic_inversion.ki_pos_xy", g.ki_pos_xy, false),
            ("dynamic_inversion.kp_vel_z", g.kp_vel_z, false),
            ("dynamic_inversion.kp_pos_z", g.kp_pos_z, false),
            ("dynamic_inversion.ki_pos_z", g.ki_pos_z, false),
            ("dynamic_inversion.k_yaw_per_s", g.k_yaw_per_s, false),
        ];
        for (field, value, strict) in all {
            if !value.is_finite() {
                return Err(ControlError::NonFinite { field, value });
            }
            if (strict && value <= 0.0) || value < 0.0 {
                return Err(ControlError::OutOfRange {
                    field,
                    value,
                    expected: if strict { "> 0" } else { "≥ 0" }.into(),
                });
            }
        }
        if !g.zw_per_s.is_finite()
            || !g.zdelta_m_s2_per_us.is_finite()
            || g.zdelta_m_s2_per_us == 0.0
        {
            return Err(ControlError::OutOfRange {
                field: "dynamic_inversion.zdelta_m_s2_per_us",
                value: g.zdelta_m_s2_per_us,
                expected: "finite and ≠ 0 (with a finite zw_per_s)".into(),
            });
        }
        Ok(Self {
            gains,
            sticks,
            dt_s,
            filter: CommandFilter::new(gains.tau_s),
            p_cmd: None,
            int_p: Vector3::zeros(),
            last: Telemetry::unavailable(0.0),
        })
    }

    /// The commanded position, NED \[m\], once the controller has run.
    #[must_use]
    pub fn commanded_position(&self) -> Option<Vector3<f64>> {
        self.p_cmd
    }
}

impl Controller for DynInvHold {
    fn update(
        &mut self,
        meas: &Measurement,
        reference: &Reference,
    ) -> Result<RotorCommand, ControlError> {
        let g = self.gains;
        let dt = self.dt_s;
        let yaw = yaw_of(&meas.q_ned_from_frd);
        let v_hf = hf_from_ned(&meas.v_ned, yaw);
        let p_cmd = *self.p_cmd.get_or_insert(meas.p_ned);
        let (cmd_hf, cmd_dot_hf, r_cmd, p_next) = match reference {
            Reference::Velocity(v) => {
                let input = hf_from_ned(&v.v_ned, yaw);
                let (c, cd) = self.filter.step(input, v_hf, dt);
                // The commanded position integrates the commanded velocity (inertial).
                (c, cd, v.yaw_rate, p_cmd + ned_from_hf(&c, yaw) * dt)
            }
            Reference::Position(sp) => {
                self.filter.reset();
                let e = crate::yaw_path::wrap_pi(sp.yaw - yaw);
                (
                    Vector3::zeros(),
                    Vector3::zeros(),
                    g.k_yaw_per_s * e,
                    sp.p_ned,
                )
            }
            other => {
                return Err(ControlError::UnsupportedLevel {
                    controller: "dynamic_inversion",
                    level: other.level().as_str(),
                });
            }
        };
        let dv = cmd_hf - v_hf;
        let dp = hf_from_ned(&(p_cmd - meas.p_ned), yaw);
        let ip = hf_from_ned(&self.int_p, yaw);
        let ax = cmd_dot_hf.x + g.kp_vel_xy * dv.x + g.kp_pos_xy * dp.x + g.ki_pos_xy * ip.x;
        let ay = cmd_dot_hf.y + g.kp_vel_xy * dv.y + g.kp_pos_xy * dp.y + g.ki_pos_xy * ip.y;
        let az = cmd_dot_hf.z + g.kp_vel_z * dv.z + g.kp_pos_z * dp.z + g.ki_pos_z * ip.z;
        let theta = -ax / g.g_m_s2;
        let phi = ay / g.g_m_s2;
        let dthr = (az - g.zw_per_s * v_hf.z) / g.zdelta_m_s2_per_us;
        let (roll_pwm, roll_sat) = self.sticks[0].pwm(phi * g.units_per_rad_roll);
        let (pitch_pwm, pitch_sat) = self.sticks[1].pwm(theta * g.units_per_rad_pitch);
        let (thr_pwm, thr_sat) = self.sticks[2].pwm(dthr);
        let (yaw_pwm, _) = self.sticks[3].pwm(r_cmd);
        // Integrate the inertial position error, holding it while a channel saturates.
        let e_ned = p_cmd - meas.p_ned;
        let mut e_hf = hf_from_ned(&e_ned, yaw);
        if pitch_sat {
            e_hf.x = 0.0;
        }
        if roll_sat {
            e_hf.y = 0.0;
        }
        if thr_sat {
            e_hf.z = 0.0;
        }
        self.int_p += ned_from_hf(&e_hf, yaw) * dt;
        self.p_cmd = Some(p_next);
        self.last.t = meas.t;
        self.last.v_sp_ned = ned_from_hf(&cmd_hf, yaw);
        self.last.roll_sp = phi;
        self.last.pitch_sp = theta;
        let mut omega = [0.0; MAX_ROTORS];
        omega[..4].copy_from_slice(&[roll_pwm, pitch_pwm, thr_pwm, yaw_pwm]);
        Ok(RotorCommand {
            omega_rad_s: omega,
            n: 4,
        })
    }

    fn accepts(&self, level: Level) -> bool {
        matches!(level, Level::Velocity | Level::Position)
    }

    fn telemetry(&self) -> Telemetry {
        self.last
    }

    fn reset(&mut self) {
        self.filter.reset();
        self.p_cmd = None;
        self.int_p = Vector3::zeros();
        self.last = Telemetry::unavailable(0.0);
    }
}
