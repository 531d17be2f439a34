//! `kind = "trc"`: seed 001's model-based translational-rate-command controller
//! ([`rotorlab_control::trc`], seed `001_4e85cbc9babbdfaf.txt` §4.2), flown on an
//! identified vehicle through its RC channels, at the velocity setpoint level.
//!
//! ```toml
//! [controller]
//! kind = "trc"          # defaults below: seed 001 Table 4.3, §4.2, Tables 4.5/4.6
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
//! The stick inverses are the vehicle's own channel maps; the feed-forward unit
//! conversions are the inverse DC attitude gains of its roll and pitch channels.

use std::sync::Arc;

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
}

impl ControllerConfig for TrcConfig {
    fn kind(&self) -> &'static str {
        "trc"
    }

    fn build(&self, dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        Ok(Box::new(TrcController::new(
            Trc::new(self.gains, self.sticks)?,
            dt_s,
        )))
    }

    fn levels(&self) -> &'static [Level] {
        &[Level::Velocity]
    }

    fn commands_rc(&self) -> bool {
        true
    }
}

/// Model input units per radian of a tilt channel: 1 / (attitude per unit input at DC).
fn units_per_rad(v: &IdentifiedVehicle, channel: usize) -> Option<f64> {
    let ch = v.channel(channel);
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
        let Some(v) = ctx.identified else {
            return Err(vec![
                "controller.kind: `trc` commands RC channels; fly it on an identified vehicle (e.g. iris-plus-identified)".into(),
            ]);
        };
        let (Some(k_pitch), Some(k_roll)) = (units_per_rad(v, PITCH), units_per_rad(v, ROLL))
        else {
            return Err(vec![format!(
                "controller.kind: vehicle `{}` has a roll or pitch channel without a DC attitude gain, which the TRC feed-forward needs",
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
        Ok(Arc::new(TrcConfig { gains, sticks }))
    }
}
