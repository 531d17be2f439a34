//! `kind = "cascade"`: the PX4-style cascade of [`rotorlab_control::Cascade`].
//!
//! ```toml
//! [controller]
//! kind = "cascade"
//! [controller.rates]             # Hz; each 1/(rate·dt) must be an integer
//! position_hz = 50.0
//! [controller.gains.position]    # any subset of the cascade gains overrides
//! kp_xy = 1.0                    # the vehicle file's [controller.gains], then the defaults
//! [controller.model]             # the controller's nominal model vs the true vehicle
//! mass_scale = 1.0
//! [controller.attitude_lqr]      # optional: LQR attitude law from a gains file
//! gains_file = "../gains/f450-lqr.toml"
//! rate_setpoint = "zero"         # or "attitude_p"
//! ```
//!
//! A discrete attitude-LQR design (`domain = { kind = "discrete", dt = 0.05 }` in the
//! gains file) runs at its sample time: the rate-loop slot, where the LQR and the
//! allocation run, is set to `1/dt` and its output is held in between (zero-order
//! hold), so `dt` must be a multiple of `integration.dt_s`; a `controller.rates.rate_hz`
//! that differs from `1/dt` is warned about and overridden.
//!
//! Gains merge as: built-in defaults ← the vehicle file's `[controller]` ←
//! the scenario's `[controller]`. The vehicle's own tables are checked first on
//! their own, so a problem there is reported against the vehicle file.

use std::path::Path;
use std::sync::Arc;

use rotorlab_control::{
    AttitudeLqr, Cascade, CascadeGains, ControlError, Controller, Level, LoopRates,
    LqrRateSetpoint, StateFeedbackGains, VehicleModel,
};
use serde::Deserialize;

use super::{ControllerConfig, ControllerContext, ControllerKind, deserialize_table, merge_tables};
use crate::error::SimError;
use crate::scenario::mixer_config;

/// The registry entry of the cascade.
#[derive(Debug, Clone, Copy)]
pub struct CascadeKind;

/// `[controller]` of `kind = "cascade"` as written.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct CascadeFile {
    /// Loop rates \[Hz\].
    #[serde(default)]
    rates: Option<toml::Table>,
    /// Gain overrides: any subset of the cascade's gain tables.
    #[serde(default)]
    gains: Option<toml::Table>,
    /// The controller's nominal model relative to the true vehicle.
    #[serde(default)]
    model: Option<ModelFile>,
    /// LQR attitude law replacing the attitude P and rate PID.
    #[serde(default)]
    attitude_lqr: Option<AttitudeLqrFile>,
}

/// `[controller.attitude_lqr]`: fly the cascade with an LQR attitude law read
/// from a gains file written by `rotorlab design` (seed
/// `003_b9555e79c69d0d6d.txt` §2, Fig. 2b; see `rotorlab_control::lqr_attitude`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct AttitudeLqrFile {
    /// Path of the gains file, relative to the scenario file.
    gains_file: String,
    /// Rate part of the state setpoint: `"zero"` (default) or `"attitude_p"`.
    #[serde(default)]
    rate_setpoint: RateSetpointFile,
}

/// `rate_setpoint` of `[controller.attitude_lqr]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
enum RateSetpointFile {
    /// ω_sp = 0.
    #[default]
    Zero,
    /// ω_sp from the cascade's attitude P loop.
    AttitudeP,
}

/// `[controller.model]`: scale factors on the true mass and inertia.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct ModelFile {
    /// Controller mass / true mass (default 1).
    mass_scale: f64,
    /// Controller inertia / true inertia (default 1).
    inertia_scale: f64,
}

impl Default for ModelFile {
    fn default() -> Self {
        Self {
            mass_scale: 1.0,
            inertia_scale: 1.0,
        }
    }
}

/// A validated cascade configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct CascadeConfig {
    /// Gains and limits.
    pub gains: CascadeGains,
    /// Loop rates \[Hz\].
    pub rates: LoopRates,
    /// The controller's nominal model.
    pub model: VehicleModel,
    /// Allocation data of the vehicle.
    pub mixer: rotorlab_control::MixerConfig,
    /// LQR attitude law replacing attitude P + rate PID, if any.
    pub attitude_lqr: Option<AttitudeLqr>,
    /// The vehicle starts landed (take-off through spool-up and the ramp).
    pub starts_on_ground: bool,
    /// Warnings of the configuration (`key: message`).
    pub warnings: Vec<String>,
}

impl ControllerConfig for CascadeConfig {
    fn kind(&self) -> &'static str {
        "cascade"
    }

    fn build(&self, dt_s: f64) -> Result<Box<dyn Controller>, ControlError> {
        let mut c = Cascade::new(self.model, &self.mixer, self.gains, self.rates, dt_s)?;
        if self.starts_on_ground {
            c = c.starting_on_ground();
        }
        Ok(Box::new(match self.attitude_lqr {
            Some(lqr) => c.with_attitude_lqr(lqr),
            None => c,
        }))
    }

    fn levels(&self) -> &'static [Level] {
        &[
            Level::Position,
            Level::Velocity,
            Level::Attitude,
            Level::Rate,
            Level::Actuators,
            Level::Land,
        ]
    }

    fn has_cascade_telemetry(&self) -> bool {
        true
    }

    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// Every number of `[controller.gains]` by its gains-file key (`section.key`).
    fn tunables(&self) -> Vec<(String, f64)> {
        let Ok(serde_json::Value::Object(sections)) = serde_json::to_value(self.gains) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (section, v) in sections {
            if let serde_json::Value::Object(keys) = v {
                for (k, x) in keys {
                    if let Some(x) = x.as_f64() {
                        out.push((format!("{section}.{k}"), x));
                    }
                }
            }
        }
        out
    }

    fn with_tunable(&self, key: &str, value: f64) -> Result<Arc<dyn ControllerConfig>, String> {
        let unknown = || format!("{key}: not a gain of the cascade (keys such as rate.kp_roll)");
        let (section, name) = key.split_once('.').ok_or_else(unknown)?;
        let mut v = serde_json::to_value(self.gains).map_err(|e| format!("{key}: {e}"))?;
        let slot = v
            .get_mut(section)
            .and_then(|s| s.get_mut(name))
            .filter(|x| x.is_number())
            .ok_or_else(unknown)?;
        let number = serde_json::Number::from_f64(value)
            .ok_or_else(|| format!("{key}: must be a finite number, got {value}"))?;
        *slot = serde_json::Value::Number(number);
        let gains: CascadeGains = serde_json::from_value(v).map_err(|e| format!("{key}: {e}"))?;
        gains.validate().map_err(|e| format!("{key}: {e}"))?;
        Ok(Arc::new(Self {
            gains,
            ..self.clone()
        }))
    }
}

/// The vehicle file's `[controller]` defaults as `(gains, rates)` tables,
/// with problems named against the vehicle.
fn vehicle_defaults(
    ctx: &ControllerContext<'_>,
    problems: &mut Vec<String>,
) -> (toml::Table, toml::Table) {
    let mut gains_t = toml::Table::new();
    let mut rates_t = toml::Table::new();
    let name = ctx.vehicle.name();
    if let Some(vc) = ctx.vehicle.controller_defaults() {
        for (k, v) in vc {
            match (k.as_str(), v) {
                ("gains", toml::Value::Table(t)) => merge_tables(&mut gains_t, t),
                ("rates", toml::Value::Table(t)) => merge_tables(&mut rates_t, t),
                _ => problems.push(format!(
                    "vehicle {name}: controller.{k}: unknown key; expected tables `gains` and `rates`"
                )),
            }
        }
    }
    let prefix = |p: String| format!("vehicle {name}: {p}");
    if let Err(e) = deserialize_table::<CascadeGains>("controller.gains", gains_t.clone())
        .and_then(|g| g.validate().map_err(|e| format!("controller.gains: {e}")))
    {
        problems.push(prefix(e));
    }
    if let Err(e) = deserialize_table::<LoopRates>("controller.rates", rates_t.clone()) {
        problems.push(prefix(e));
    }
    (gains_t, rates_t)
}

impl ControllerKind for CascadeKind {
    fn name(&self) -> &'static str {
        "cascade"
    }

    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let mut problems = Vec::new();
        let file: CascadeFile =
            deserialize_table("controller", table.clone()).map_err(|e| vec![e])?;
        let (mut gains_t, mut rates_t) = vehicle_defaults(ctx, &mut problems);
        if !problems.is_empty() {
            return Err(problems);
        }
        if let Some(t) = &file.gains {
            merge_tables(&mut gains_t, t);
        }
        if let Some(t) = &file.rates {
            merge_tables(&mut rates_t, t);
        }
        let gains: Option<CascadeGains> = deserialize_table("controller.gains", gains_t)
            .map_err(|e| problems.push(e))
            .ok();
        let rates: Option<LoopRates> = deserialize_table("controller.rates", rates_t)
            .map_err(|e| problems.push(e))
            .ok();
        let scale = file.model.clone().unwrap_or_default();
        for (key, v) in [
            ("controller.model.mass_scale", scale.mass_scale),
            ("controller.model.inertia_scale", scale.inertia_scale),
        ] {
            if !(v.is_finite() && v > 0.0) {
                problems.push(format!("{key}: must be a finite number > 0, found {v}"));
            }
        }
        let model = VehicleModel {
            mass_kg: ctx.vehicle.mass_kg() * scale.mass_scale,
            inertia_kg_m2: ctx.vehicle.inertia_kg_m2() * scale.inertia_scale,
            g_m_s2: ctx.g_m_s2,
        };
        let attitude_lqr = file.attitude_lqr.as_ref().and_then(|a| {
            let mode = match a.rate_setpoint {
                RateSetpointFile::Zero => LqrRateSetpoint::Zero,
                RateSetpointFile::AttitudeP => LqrRateSetpoint::AttitudeP,
            };
            let path = ctx.base_dir.join(&a.gains_file);
            match load_gains_file(&path)
                .and_then(|g| Ok((attitude_lqr_from(&path, &g, mode)?, g.dt_s)))
            {
                Ok(l) => Some(l),
                Err(e) => {
                    problems.push(format!("controller.attitude_lqr.gains_file: {e}"));
                    None
                }
            }
        });
        let (Some(gains), Some(mut rates)) = (gains, rates) else {
            return Err(problems);
        };
        let mut warnings = Vec::new();
        if let Some((_, Some(ts))) = attitude_lqr {
            discrete_lqr_rate(ts, ctx.dt_s, &mut rates, &mut problems, &mut warnings);
        }
        if !problems.is_empty() {
            return Err(problems);
        }
        let attitude_lqr = attitude_lqr.map(|(l, _)| l);
        if attitude_lqr.is_none() {
            warnings.extend(super::cascade_check::unstable_loop_warnings(
                ctx.vehicle,
                &gains,
                &rates,
            ));
        }
        let config = CascadeConfig {
            gains,
            rates,
            model,
            mixer: mixer_config(ctx.vehicle),
            attitude_lqr,
            starts_on_ground: ctx.starts_on_ground,
            warnings,
        };
        // Build once here so that every controller problem is reported at load time.
        if ctx.dt_s > 0.0 && ctx.dt_s.is_finite() {
            config
                .build(ctx.dt_s)
                .map_err(|e| vec![format!("controller: {e}")])?;
        } else if let Err(e) = gains.validate() {
            return Err(vec![format!("controller.gains: {e}")]);
        }
        Ok(Arc::new(config))
    }
}

/// Run a discrete attitude LQR designed at sample time `ts` \[s\] at that time: the
/// rate-loop slot (LQR and allocation, held in between) at `1/ts`, which must divide
/// the physics rate `1/dt`; a configured rate that differs is warned about.
fn discrete_lqr_rate(
    ts: f64,
    dt: f64,
    rates: &mut LoopRates,
    problems: &mut Vec<String>,
    warnings: &mut Vec<String>,
) {
    let key = "controller.attitude_lqr.gains_file";
    if dt > 0.0 && dt.is_finite() {
        let ratio = ts / dt;
        if ratio.round() < 1.0 || (ratio - ratio.round()).abs() > 1e-9 * ratio {
            problems.push(format!(
                "{key}: the design's sample time {ts} s is not a whole multiple of integration.dt_s = {dt} s: the LQR cannot run at it"
            ));
            return;
        }
    }
    let hz = 1.0 / ts;
    if (rates.rate_hz - hz).abs() > 1e-9 * hz {
        warnings.push(format!(
            "controller.rates.rate_hz: {} Hz differs from the gains file's sample time {ts} s ({hz} Hz): the LQR attitude law and the allocation run every {ts} s with a zero-order hold",
            rates.rate_hz
        ));
    }
    rates.rate_hz = hz;
}

/// Parse and validate gains-file text (TOML, format of
/// [`rotorlab_control::gains_file`]); `source_name` names the file in errors.
///
/// # Errors
/// [`SimError::Invalid`] with one `key: why` problem (TOML syntax with line and
/// column, unknown keys, or the validation of [`StateFeedbackGains`]).
pub fn parse_gains_file(source_name: &str, text: &str) -> Result<StateFeedbackGains, SimError> {
    let invalid = |problem: String| SimError::Invalid {
        source_name: source_name.to_string(),
        problems: vec![rotorlab_vehicle::toml_de::one_line(&problem)],
    };
    let raw: rotorlab_control::RawGainsFile = toml::from_str(text).map_err(|e| {
        let at = e.span().map(|sp| {
            let (line, _) = rotorlab_lti::toml_loc::line_col(text, sp.start);
            format!(" (line {line})")
        });
        invalid(format!("{}{}", e.message().trim(), at.unwrap_or_default()))
    })?;
    StateFeedbackGains::try_from(raw).map_err(|e| invalid(e.to_string()))
}

/// Read and validate a gains file.
///
/// # Errors
/// [`SimError::Io`] if it cannot be read; as [`parse_gains_file`].
pub fn load_gains_file(path: &Path) -> Result<StateFeedbackGains, SimError> {
    let text = crate::input::read_text(path)?;
    parse_gains_file(&path.display().to_string(), &text)
}

fn attitude_lqr_from(
    path: &Path,
    g: &StateFeedbackGains,
    mode: LqrRateSetpoint,
) -> Result<AttitudeLqr, SimError> {
    AttitudeLqr::from_gains(g, mode).map_err(|e| SimError::Invalid {
        source_name: path.display().to_string(),
        problems: vec![e.to_string()],
    })
}
