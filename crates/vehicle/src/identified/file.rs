//! Identified-vehicle files (`kind = "identified"`): four channels, each a model
//! file (built-in name or path) with its roles and RC stick mapping.
//!
//! ```toml
//! kind = "identified"
//! name = "iris-plus-identified"
//! airframe = "iris-plus"         # the rotor vehicle the models were identified on
//! [channel.pitch]
//! model = "iris-plus-long"      # a built-in model, or a path relative to this file
//! attitude_state = "theta"      # state label of the tilt angle [rad]
//! velocity_output = "u"         # output label of the velocity [m/s]
//! pwm_min_us = 992
//! pwm_max_us = 2016
//! pwm_bias_us = 1508
//! deadband_us = 30
//! full_scale = 478              # model input at full stick
//! max_angle_deg = 30             # the autopilot's angle at full stick (ANGLE_MAX)
//! # map = "offset"             # instead: model input = PWM − pwm_bias_us (direct throttle)
//! ```
//!
//! The roll and pitch channels need `attitude_state` and `velocity_output`, the
//! throttle channel `velocity_output` (NED down), the yaw channel `rate_output`.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::channel::{Channel, ChannelRoles};
use super::stick::StickMap;
use super::{CHANNELS, IdentifiedVehicle};
use crate::error::{Problem, VehicleError};

/// `(name, file text)` of the built-in identified vehicles.
pub const BUILTIN_IDENTIFIED: &[(&str, &str)] = &[(
    "iris-plus-identified",
    include_str!("../../../../vehicles/iris-plus-identified.toml"),
)];

/// `(name, file text)` of the built-in channel models (the repository's `models/`).
pub const BUILTIN_MODELS: &[(&str, &str)] = &[
    (
        "iris-plus-long",
        include_str!("../../../../models/iris-plus-long.toml"),
    ),
    (
        "iris-plus-lat",
        include_str!("../../../../models/iris-plus-lat.toml"),
    ),
    (
        "iris-plus-yaw",
        include_str!("../../../../models/iris-plus-yaw.toml"),
    ),
    (
        "iris-plus-heave",
        include_str!("../../../../models/iris-plus-heave.toml"),
    ),
    (
        "seed004-attitude",
        include_str!("../../../../models/seed004-attitude.toml"),
    ),
];

/// Names of the built-in identified vehicles.
#[must_use]
pub fn identified_builtin_names() -> Vec<&'static str> {
    BUILTIN_IDENTIFIED.iter().map(|(n, _)| *n).collect()
}

/// The text of a built-in identified vehicle.
#[must_use]
pub fn builtin_identified_text(name: &str) -> Option<&'static str> {
    BUILTIN_IDENTIFIED
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The text of a built-in channel model.
#[must_use]
pub fn builtin_model_text(name: &str) -> Option<&'static str> {
    BUILTIN_MODELS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    kind: String,
    name: String,
    airframe: String,
    #[serde(default)]
    description: String,
    #[serde(default)]
    sources: Vec<String>,
    channel: BTreeMap<String, RawChannel>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChannel {
    model: String,
    attitude_state: Option<String>,
    velocity_output: Option<String>,
    rate_output: Option<String>,
    pwm_min_us: f64,
    pwm_max_us: f64,
    pwm_bias_us: f64,
    #[serde(default)]
    deadband_us: f64,
    full_scale: Option<f64>,
    max_angle_deg: Option<f64>,
    #[serde(default)]
    map: StickKind,
    #[serde(default)]
    sources: Vec<String>,
}

/// How a channel turns PWM into its model input.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
enum StickKind {
    /// ArduCopter's stick normalisation with deadband, times `full_scale`.
    #[default]
    Stick,
    /// `PWM − PWM_bias` (direct throttle).
    Offset,
}

/// The `kind` key of a vehicle file, if it has one (`None` for the rotor vehicle
/// files, which have none).
#[must_use]
pub fn vehicle_kind(text: &str) -> Option<String> {
    let table: toml::Table = toml::from_str(text).ok()?;
    table.get("kind")?.as_str().map(str::to_string)
}

impl IdentifiedVehicle {
    /// Parse an identified-vehicle file. `model_text(reference)` returns the text of
    /// the model a channel names (a built-in model name is tried first, then the
    /// resolver, which reads files; the pure crate does no I/O).
    ///
    /// # Errors
    /// [`VehicleError::Parse`] for bad TOML or unknown keys; [`VehicleError::Invalid`]
    /// listing every channel problem (`channel.pitch.model: ...`).
    pub fn from_toml_str(
        source_name: &str,
        text: &str,
        model_text: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<Self, VehicleError> {
        let raw: RawFile = crate::toml_de::from_str(source_name, text)?;
        let mut problems = Vec::new();
        let mut p = |key: String, message: String| problems.push(Problem { key, message });
        if raw.kind != "identified" {
            p(
                "kind".into(),
                format!("expected \"identified\", found \"{}\"", raw.kind),
            );
        }
        for k in raw.channel.keys() {
            if !CHANNELS.contains(&k.as_str()) {
                p(
                    format!("channel.{k}"),
                    format!("unknown channel; expected {}", CHANNELS.join(", ")),
                );
            }
        }
        let mut built: Vec<Option<Channel>> = Vec::new();
        for (i, name) in CHANNELS.iter().enumerate() {
            let key = format!("channel.{name}");
            let Some(rc) = raw.channel.get(*name) else {
                p(key, "missing channel".into());
                built.push(None);
                continue;
            };
            match build_channel(i, rc, model_text) {
                Ok(c) => built.push(Some(c)),
                Err(errs) => {
                    for (k, m) in errs {
                        p(format!("{key}.{k}"), m);
                    }
                    built.push(None);
                }
            }
        }
        if !problems.is_empty() {
            return Err(VehicleError::Invalid {
                source_name: source_name.to_string(),
                problems,
            });
        }
        let channels: Vec<Channel> = built.into_iter().flatten().collect();
        let channels: [Channel; 4] = channels.try_into().map_err(|_| VehicleError::Invalid {
            source_name: source_name.to_string(),
            problems: vec![Problem {
                key: "channel".into(),
                message: "four channels are required".into(),
            }],
        })?;
        let mut sources = raw.sources;
        for rc in raw.channel.values() {
            sources.extend(rc.sources.iter().cloned());
        }
        let mut v = Self::new(raw.name, raw.description, sources, channels);
        v.airframe = raw.airframe;
        Ok(v)
    }
}

/// Which roles channel `i` must (and may only) have: attitude, velocity, rate.
const ROLES: [(bool, bool, bool); 4] = [
    (true, true, false),
    (true, true, false),
    (false, true, false),
    (false, false, true),
];

fn build_channel(
    i: usize,
    rc: &RawChannel,
    model_text: &dyn Fn(&str) -> Result<String, String>,
) -> Result<Channel, Vec<(String, String)>> {
    let mut errs: Vec<(String, String)> = Vec::new();
    let offset = rc.map == StickKind::Offset;
    match (offset, rc.full_scale) {
        (false, None) => errs.push((
            "full_scale".into(),
            "missing (a stick channel needs it)".into(),
        )),
        (true, Some(_)) => errs.push((
            "full_scale".into(),
            "not used by an offset channel (its model input is PWM − pwm_bias_us)".into(),
        )),
        _ => {}
    }
    let stick = StickMap {
        min_us: rc.pwm_min_us,
        max_us: rc.pwm_max_us,
        bias_us: rc.pwm_bias_us,
        deadband_us: rc.deadband_us,
        full_scale: rc.full_scale.unwrap_or(1.0),
        offset,
    };
    for (k, m) in stick.problems() {
        errs.push((k.to_string(), m));
    }
    let text = match builtin_model_text(&rc.model) {
        Some(t) => Ok(t.to_string()),
        None => model_text(&rc.model),
    };
    let file = match text {
        Ok(t) => rotorlab_lti::parse_model_file(&t).map_err(|e| e.to_string()),
        Err(e) => Err(e),
    };
    let ss = file.and_then(|f| {
        use rotorlab_lti::Lti;
        f.model.to_ss().map_err(|e| e.to_string())
    });
    let ss = match ss {
        Ok(ss) => ss,
        Err(e) => {
            errs.push(("model".into(), crate::toml_de::one_line(&e)));
            return Err(errs);
        }
    };
    let (att, vel, rate) = ROLES[i];
    let find =
        |labels: &[String], want: &Option<String>, key: &str, needed: bool| match (want, needed) {
            (None, true) => Err((key.to_string(), "missing (this channel needs it)".into())),
            (Some(_), false) => Err((key.to_string(), "not used by this channel".into())),
            (None, false) => Ok(None),
            (Some(w), true) => labels.iter().position(|l| l == w).map(Some).ok_or_else(|| {
                (
                    key.to_string(),
                    format!("`{w}` is not one of the model's labels {labels:?}"),
                )
            }),
        };
    let roles = (
        find(ss.state_labels(), &rc.attitude_state, "attitude_state", att),
        find(
            ss.output_labels(),
            &rc.velocity_output,
            "velocity_output",
            vel,
        ),
        find(ss.output_labels(), &rc.rate_output, "rate_output", rate),
    );
    let (Ok(a), Ok(v), Ok(r)) = roles.clone() else {
        for e in [roles.0.err(), roles.1.err(), roles.2.err()]
            .into_iter()
            .flatten()
        {
            errs.push(e);
        }
        return Err(errs);
    };
    if !errs.is_empty() {
        return Err(errs);
    }
    let roles = ChannelRoles {
        attitude_state: a,
        velocity_output: v,
        rate_output: r,
    };
    let mut channel =
        Channel::new(&rc.model, &ss, roles, stick).map_err(|e| vec![("model".into(), e)])?;
    match (rc.max_angle_deg, att) {
        (Some(_), false) => {
            return Err(vec![(
                "max_angle_deg".into(),
                "only the roll and pitch channels command an angle".into(),
            )]);
        }
        (Some(a), true) if !(a.is_finite() && a > 0.0 && a < 90.0) => {
            return Err(vec![(
                "max_angle_deg".into(),
                format!("must be in (0, 90) deg, got {a}"),
            )]);
        }
        (Some(a), true) => channel.set_max_angle_rad(a.to_radians()),
        _ => {}
    }
    Ok(channel)
}
