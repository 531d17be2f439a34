//! `kind = "trc"`: seed 001's model-based translational-rate-command controller
//! ([`rotorlab_control::trc`], seed `001_4e85cbc9babbdfaf.txt` §4.2), flown on an
//! identified vehicle through its RC channels, at the velocity setpoint level.
//!
//! ```toml
//! [controller]
//! kind = "trc"          # defaults below: seed 001 Table 4.3, §4.2, Tables 4.5/4.6
//! rate_hz = 20.0        # the ground station's loop rate (seed 001 §5.1), command held between
//! tau_s = 0.7           # command filter time constant [s]
//! kp_long = 1803.0      # K_P,theta (model units·m/s² per m/s)
//! ki_long = 127.0       # K_I,theta
//! kp_lat = 1245.0       # K_P,phi
//! ki_lat = 88.0         # K_I,phi
//! g_m_s2 = 9.81         # g of the law (the thesis's value)
//! kp_w_per_s = 2.2      # vertical velocity gain: Table 4.6 vertical, its swapped columns
//!                       # read back (docs/seed-discrepancies.md): 2ζω_n + p = 2.2 1/s
//! zw_per_s = -0.46      # Z_w (Table 4.5)
//! zdelta_m_s2_per_us = -0.00640080  # Z_delta = -0.021 ft/s² per µs (Table 4.5, sign: NED)
//! ```
//!
//! The stick inverses are the vehicle's own channel maps; angles become stick inputs by
//! the ground station's mapping of §4.2.1 (`θ_cmd/θ_max` of the stick range, the
//! channel's `max_angle_deg`), or, for a channel without one, by its inverse DC attitude
//! gain.
//!
//! `kind = "dynamic_inversion"` is seed 001's outer-loop dynamic inversion with position
//! hold and Go to Position (§4.3, [`rotorlab_control::dyninv_hold`]), at the velocity
//! (pilot stick) and position (Go Home) setpoint levels:
//!
//! ```toml
//! [controller]
//! kind = "dynamic_inversion"   # defaults: Table 4.6 with its swapped columns read back
//! rate_hz = 20.0               # ground-station loop rate (seed 001 §5.1)
//! kp_vel_xy = 1.95             # K_P,u [1/s] = 2ζω_n + p with (0.75, 1.2, 0.15)
//! kp_pos_xy = 0.8325           # K_P,x [1/s²]
//! ki_pos_xy = 0.084            # K_I,x [1/s³]
//! kp_vel_z = 2.2               # K_P,w [1/s] = 2ζω_n + p with (1.0, 1.0, 0.2)
//! kp_pos_z = 1.4               # K_P,z [1/s²]
//! ki_pos_z = 0.2               # K_I,z [1/s³]
//! tau_s = 0.7                  # command filter [s]
//! k_yaw_per_s = 1.0            # heading gain of a position setpoint (assumed)
//! g_m_s2 = 9.81
//! zw_per_s = -0.46
//! zdelta_m_s2_per_us = -0.00640080
//! ```

use std::sync::Arc;

use rotorlab_control::dyninv_hold::{DynInvGains, DynInvHold};
use rotorlab_control::sampled::Sampled;
use rotorlab_control::trc::{StickInverse, Trc, TrcController, TrcGains};
use rotorlab_control::{ControlError, Controller, Level};
use rotorlab_vehicle::identified::{IdentifiedVehicle, PITCH, ROLL};
use serde::Deserialize;

use super::{ControllerConfig, ControllerContext, ControllerKind, deserialize_table};

/// The registry entry of the TRC.
#[derive(Debug, Clone, Copy)]
pub struct TrcKind;

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TrcFile {
    rate_hz: f64,
    tau_s: f64,
    kp_long: f64,
    ki_long: f64,
    kp_lat: f64,
    ki_lat: f64,
    g_m_s2: f64,
    kp_w_per_s: f64,
    zw_per_s: f64,
    zdelta_m_s2_per_us: f64,
}

impl Default for TrcFile {
    fn default() -> Self {
        Self {
            rate_hz: 20.0,
            tau_s: 0.7,
            kp_long: 1803.0,
            ki_long: 127.0,
            kp_lat: 1245.0,
            ki_lat: 88.0,
            g_m_s2: 9.81,
            kp_w_per_s: 2.2,
            zw_per_s: -0.46,
            zdelta_m_s2_per_us: -0.021 * 0.3048,
        }
    }
}

/// A validated TRC configuration.
#[derive(Debug, Clone)]
pub struct TrcConfig {
    gains: TrcGains,
    sticks: [StickInverse; 4],
    rate_hz: f64,
}

impl ControllerConfig for TrcConfig {
    fn kind(&self) -> &'static str {
        "trc"
    }

    fn build(&self, dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        let k = Sampled::steps_per_update("trc", self.rate_hz, dt_s)?;
        let inner = TrcController::new(Trc::new(self.gains, self.sticks)?, k as f64 * dt_s);
        Ok(Box::new(Sampled::new(Box::new(inner), k)))
    }

    fn levels(&self) -> &'static [Level] {
        &[Level::Velocity]
    }

    fn commands(&self) -> super::Commands {
        super::Commands::RcChannels
    }
}

/// Build once at the scenario's step, so a rate that is not a whole sub-multiple of it is
/// reported when the scenario loads (`controller.rate_hz`).
fn check_rate(
    ctx: &ControllerContext<'_>,
    config: &dyn ControllerConfig,
) -> Result<(), Vec<String>> {
    if ctx.dt_s > 0.0 && ctx.dt_s.is_finite() {
        config
            .build(ctx.dt_s)
            .map_err(|e| vec![format!("controller.rate_hz: {e}")])?;
    }
    Ok(())
}

/// Units per radian of the roll and pitch channels and the four stick inverses.
fn channel_data(v: &IdentifiedVehicle) -> Result<(f64, f64, [StickInverse; 4]), Vec<String>> {
    let (Some(k_pitch), Some(k_roll)) = (units_per_rad(v, PITCH), units_per_rad(v, ROLL)) else {
        return Err(vec![format!(
            "controller.kind: vehicle `{}` has a roll or pitch channel without a DC attitude gain, which the outer loop needs to turn angles into stick inputs",
            v.vehicle_name()
        )]);
    };
    let sticks = std::array::from_fn(|i| {
        let m = v.channel(i).stick();
        StickInverse {
            min_us: m.min_us,
            max_us: m.max_us,
            bias_us: m.bias_us,
            deadband_us: m.deadband_us,
            full_scale: m.full_scale,
            offset: m.offset,
        }
    });
    Ok((k_roll, k_pitch, sticks))
}

/// The identified vehicle of the context, or the one-line refusal.
fn identified<'a>(
    ctx: &ControllerContext<'a>,
    kind: &str,
) -> Result<&'a IdentifiedVehicle, Vec<String>> {
    ctx.identified.ok_or_else(|| {
        vec![format!(
            "controller.kind: `{kind}` commands RC channels; fly it on an identified vehicle (e.g. iris-plus-identified)"
        )]
    })
}

/// Model input units per radian of a tilt channel: the ground station's mapping
/// `full_scale / angle_max` (seed 001 §4.2.1: `Δ_cmd = θ_cmd/θ_max · |PWM range|`) when the
/// channel gives its angle at full stick, else 1 / (attitude per unit input at DC).
fn units_per_rad(v: &IdentifiedVehicle, channel: usize) -> Option<f64> {
    let ch = v.channel(channel);
    if let Some(a) = ch.max_angle_rad() {
        return Some(ch.stick().full_scale / a);
    }
    let rad_per_unit = ch.attitude(&ch.steady_state(1.0));
    (rad_per_unit.is_finite() && rad_per_unit.abs() > 0.0).then(|| 1.0 / rad_per_unit.abs())
}

impl ControllerKind for TrcKind {
    fn name(&self) -> &'static str {
        "trc"
    }

    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let f: TrcFile = deserialize_table("controller", table.clone()).map_err(|e| vec![e])?;
        let v = identified(ctx, "trc")?;
        let (k_roll, k_pitch, sticks) = channel_data(v)?;
        let gains = TrcGains {
            tau_s: f.tau_s,
            kp_long: f.kp_long,
            ki_long: f.ki_long,
            kp_lat: f.kp_lat,
            ki_lat: f.ki_lat,
            g_m_s2: f.g_m_s2,
            units_per_rad_pitch: k_pitch,
            units_per_rad_roll: k_roll,
            kp_w_per_s: f.kp_w_per_s,
            zw_per_s: f.zw_per_s,
            zdelta_m_s2_per_us: f.zdelta_m_s2_per_us,
        };
        Trc::new(gains, sticks).map_err(|e| vec![format!("controller: {e}")])?;
        let config = TrcConfig {
            gains,
            sticks,
            rate_hz: f.rate_hz,
        };
        check_rate(ctx, &config)?;
        Ok(Arc::new(config))
    }
}

/// The registry entry of the dynamic inversion with position hold.
#[derive(Debug, Clone, Copy)]
pub struct DynInvKind;

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct DynInvFile {
    rate_hz: f64,
    tau_s: f64,
    kp_vel_xy: f64,
    kp_pos_xy: f64,
    ki_pos_xy: f64,
    kp_vel_z: f64,
    kp_pos_z: f64,
    ki_pos_z: f64,
    k_yaw_per_s: f64,
    g_m_s2: f64,
    zw_per_s: f64,
    zdelta_m_s2_per_us: f64,
}

impl Default for DynInvFile {
    fn default() -> Self {
        Self {
            rate_hz: 20.0,
            tau_s: 0.7,
            kp_vel_xy: 1.95,
            kp_pos_xy: 0.8325,
            ki_pos_xy: 0.084,
            kp_vel_z: 2.2,
            kp_pos_z: 1.4,
            ki_pos_z: 0.2,
            k_yaw_per_s: 1.0,
            g_m_s2: 9.81,
            zw_per_s: -0.46,
            zdelta_m_s2_per_us: -0.021 * 0.3048,
        }
    }
}

/// A validated dynamic-inversion configuration.
#[derive(Debug, Clone)]
pub struct DynInvConfig {
    gains: DynInvGains,
    sticks: [StickInverse; 4],
    rate_hz: f64,
}

impl ControllerConfig for DynInvConfig {
    fn kind(&self) -> &'static str {
        "dynamic_inversion"
    }

    fn build(&self, dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        let k = Sampled::steps_per_update("dynamic_inversion", self.rate_hz, dt_s)?;
        let inner = DynInvHold::new(self.gains, self.sticks, k as f64 * dt_s)?;
        Ok(Box::new(Sampled::new(Box::new(inner), k)))
    }

    fn levels(&self) -> &'static [Level] {
        &[Level::Position, Level::Velocity]
    }

    fn commands(&self) -> super::Commands {
        super::Commands::RcChannels
    }
}

impl ControllerKind for DynInvKind {
    fn name(&self) -> &'static str {
        "dynamic_inversion"
    }

    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let f: DynInvFile = deserialize_table("controller", table.clone()).map_err(|e| vec![e])?;
        let v = identified(ctx, "dynamic_inversion")?;
        let (k_roll, k_pitch, sticks) = channel_data(v)?;
        let gains = DynInvGains {
            tau_s: f.tau_s,
            kp_vel_xy: f.kp_vel_xy,
            kp_pos_xy: f.kp_pos_xy,
            ki_pos_xy: f.ki_pos_xy,
            kp_vel_z: f.kp_vel_z,
            kp_pos_z: f.kp_pos_z,
            ki_pos_z: f.ki_pos_z,
            g_m_s2: f.g_m_s2,
            zw_per_s: f.zw_per_s,
            zdelta_m_s2_per_us: f.zdelta_m_s2_per_us,
            k_yaw_per_s: f.k_yaw_per_s,
            units_per_rad_roll: k_roll,
            units_per_rad_pitch: k_pitch,
        };
        DynInvHold::new(gains, sticks, 1e-3).map_err(|e| vec![format!("controller: {e}")])?;
        let config = DynInvConfig {
            gains,
            sticks,
            rate_hz: f.rate_hz,
        };
        check_rate(ctx, &config)?;
        Ok(Arc::new(config))
    }
}
