//! Which kind of plant a scenario flies, and how a vehicle reference resolves to one.
//!
//! A vehicle reference (a built-in name or a file path) is either a rotor vehicle
//! (the physical model of `rotorlab-vehicle`, files without a `kind` key) or an
//! identified closed-loop vehicle (`kind = "identified"`,
//! [`rotorlab_vehicle::identified`]). An identified vehicle names its `airframe`,
//! the rotor vehicle its models were identified on; the scenario keeps that as
//! [`super::Scenario::vehicle`] for the airframe checks of the start (contact
//! points), and flies the identified models.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::SMatrix;
use rotorlab_control::MixerConfig;
use rotorlab_vehicle::identified::{IdentifiedVehicle, builtin_identified_text, vehicle_kind};
use rotorlab_vehicle::linear_attitude::{BUILTIN_LINEAR, LinearAttitude};
use rotorlab_vehicle::testbed::BUILTIN_TESTBEDS;
use rotorlab_vehicle::testbed::file::GIMBAL_TESTBED_KIND;
use rotorlab_vehicle::{GimbalTestbed, VehicleParams};

use super::problems::Problems;
use crate::controllers::Commands;
use crate::error::SimError;

/// The plant a scenario flies.
#[derive(Debug, Clone, Default)]
pub enum PlantKind {
    /// The rotor vehicle [`super::Scenario::vehicle`] (rigid body, rotors, motors).
    #[default]
    Rotor,
    /// An identified closed-loop vehicle commanded by RC channels.
    Identified(Arc<IdentifiedVehicle>),
    /// The rotor vehicle on the 3-DOF gimbal testbed of seed 002 §3.3 (translation
    /// locked; `Scenario::vehicle` is the vehicle in the gimbal).
    Testbed(Arc<GimbalTestbed>),
    /// A linear attitude model read from a model file (seed 004 eq. 10).
    LinearAttitude(Arc<LinearAttitude>),
}

impl PlantKind {
    /// The identified vehicle, if this is one.
    #[must_use]
    pub fn identified(&self) -> Option<&IdentifiedVehicle> {
        match self {
            Self::Identified(v) => Some(v),
            Self::Rotor | Self::Testbed(_) | Self::LinearAttitude(_) => None,
        }
    }

    /// The gimbal testbed, if this is one.
    #[must_use]
    pub fn testbed(&self) -> Option<&GimbalTestbed> {
        match self {
            Self::Testbed(t) => Some(t),
            Self::Rotor | Self::Identified(_) | Self::LinearAttitude(_) => None,
        }
    }

    /// The linear attitude plant, if this is one.
    #[must_use]
    pub fn linear(&self) -> Option<&LinearAttitude> {
        match self {
            Self::LinearAttitude(l) => Some(l),
            _ => None,
        }
    }

    /// What the plant takes as commands.
    #[must_use]
    pub fn commands(&self) -> Commands {
        match self {
            Self::Rotor | Self::Testbed(_) => Commands::RotorSpeeds,
            Self::Identified(_) => Commands::RcChannels,
            Self::LinearAttitude(_) => Commands::ModelInputs,
        }
    }

    /// Labels of the plant's inputs (`vehicle`: the scenario's rotor vehicle).
    #[must_use]
    pub fn input_labels(&self, vehicle: &VehicleParams) -> Vec<String> {
        use rotorlab_vehicle::Plant;
        match self {
            Self::Rotor => vehicle.input_labels(),
            Self::Identified(v) => v.input_labels(),
            Self::Testbed(t) => t.input_labels(),
            Self::LinearAttitude(l) => l.input_labels(),
        }
    }

    /// What the plant's inputs are, for messages.
    #[must_use]
    pub fn inputs_described(&self) -> &'static str {
        match self {
            Self::Rotor | Self::Testbed(_) => "rotor speeds",
            Self::Identified(_) => "RC channel commands (µs)",
            Self::LinearAttitude(_) => "the linear model's inputs",
        }
    }
}

fn path_of(reference: &str, base_dir: &Path) -> PathBuf {
    if Path::new(reference).is_absolute() {
        PathBuf::from(reference)
    } else {
        base_dir.join(reference)
    }
}

fn not_found(reference: &str, message: String) -> String {
    format!(
        "vehicle `{}` is not a built-in ({}, {}) and the file cannot be read: {message}",
        rotorlab_vehicle::toml_de::one_line(reference),
        rotorlab_vehicle::builtin::names().join(", "),
        rotorlab_vehicle::identified::identified_builtin_names().join(", ")
    )
}

/// Resolve a rotor-vehicle reference: a built-in name, else a file path relative to `base_dir`.
///
/// # Errors
/// [`SimError::Io`] when the file cannot be read, or the vehicle file's error.
pub fn resolve_vehicle(reference: &str, base_dir: &Path) -> Result<VehicleParams, SimError> {
    if let Some(text) = rotorlab_vehicle::builtin::text(reference) {
        return Ok(VehicleParams::from_toml_str(
            &format!("vehicles/{reference}.toml"),
            text,
        )?);
    }
    let path = path_of(reference, base_dir);
    let text = crate::input::read_text(&path).map_err(|e| match e {
        SimError::Io { path, message } => SimError::Io {
            path,
            message: not_found(reference, message),
        },
        other => other,
    })?;
    Ok(VehicleParams::from_toml_str(
        &path.display().to_string(),
        &text,
    )?)
}

/// Resolve any vehicle reference to the airframe and the plant kind flown.
///
/// # Errors
/// As [`resolve_vehicle`]; an identified vehicle's model files resolve relative to
/// the vehicle file.
pub fn resolve_plant(
    reference: &str,
    base_dir: &Path,
) -> Result<(VehicleParams, PlantKind), SimError> {
    if BUILTIN_TESTBEDS.iter().any(|(n, _)| *n == reference) {
        let t = GimbalTestbed::builtin(reference)?;
        return Ok((t.vehicle().clone(), PlantKind::Testbed(Arc::new(t))));
    }
    let builtin_linear = BUILTIN_LINEAR
        .iter()
        .find(|(n, _)| *n == reference)
        .map(|(_, t)| *t);
    let (source, text, dir) = if let Some(t) = builtin_identified_text(reference).or(builtin_linear)
    {
        (format!("vehicles/{reference}.toml"), t.to_string(), None)
    } else if rotorlab_vehicle::builtin::text(reference).is_some() {
        return Ok((resolve_vehicle(reference, base_dir)?, PlantKind::Rotor));
    } else {
        let path = path_of(reference, base_dir);
        let text = crate::input::read_text(&path).map_err(|e| match e {
            SimError::Io { path, message } => SimError::Io {
                path,
                message: not_found(reference, message),
            },
            other => other,
        })?;
        let dir = path.parent().map(Path::to_path_buf);
        (path.display().to_string(), text, dir)
    };
    if vehicle_kind(&text).as_deref() == Some(GIMBAL_TESTBED_KIND) {
        let t = GimbalTestbed::from_toml_str(&source, &text)?;
        return Ok((t.vehicle().clone(), PlantKind::Testbed(Arc::new(t))));
    }
    let model_dir = dir.clone().unwrap_or_else(|| base_dir.to_path_buf());
    if vehicle_kind(&text).as_deref() == Some("linear_attitude") {
        let read_model =
            |r: &str| crate::input::read_text(&path_of(r, &model_dir)).map_err(|e| e.to_string());
        let l = LinearAttitude::from_toml_str(&source, &text, &read_model)?;
        let airframe = resolve_vehicle(l.airframe(), &model_dir)?;
        return Ok((airframe, PlantKind::LinearAttitude(Arc::new(l))));
    }
    if vehicle_kind(&text).as_deref() != Some("identified") {
        return Ok((
            VehicleParams::from_toml_str(&source, &text)?,
            PlantKind::Rotor,
        ));
    }
    let read_model =
        |r: &str| crate::input::read_text(&path_of(r, &model_dir)).map_err(|e| e.to_string());
    let v = IdentifiedVehicle::from_toml_str(&source, &text, &read_model)?;
    let airframe = resolve_vehicle(v.airframe(), &model_dir)?;
    Ok((airframe, PlantKind::Identified(Arc::new(v))))
}

/// The mixer data the controller needs, from the vehicle's allocation.
#[must_use]
pub fn mixer_config(vehicle: &VehicleParams) -> MixerConfig {
    let e = vehicle.allocation().control();
    let (lo, hi) = vehicle.omega_limits_rad_s();
    MixerConfig {
        effectiveness: SMatrix::from_fn(|r, c| e[(r, c)]),
        n: vehicle.n_rotors(),
        omega_min_rad_s: lo,
        omega_max_rad_s: hi,
    }
}

/// What the plant cannot do, as problems of the scenario: a controller whose commands
/// the plant does not take; for the identified and linear plants rotor faults and a start
/// that is not at rest (an identified vehicle also starts level); a warning when an input
/// delay is not a whole number of steps.
pub(crate) fn check(
    plant: &PlantKind,
    file: &super::file::ScenarioFile,
    controller: Option<Commands>,
    dt_s: f64,
    p: &mut Problems,
) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(c) = controller
        && c != plant.commands()
    {
        let what = match c {
            Commands::RotorSpeeds => "rotor speeds",
            Commands::RcChannels => "RC channels",
            Commands::ModelInputs => "a linear model's inputs",
        };
        let hint = match plant {
            PlantKind::Identified(_) => "use `trc` or `dynamic_inversion`",
            PlantKind::LinearAttitude(_) => "use `state_feedback`",
            PlantKind::Rotor | PlantKind::Testbed(_) => match c {
                Commands::RcChannels => {
                    "fly it on an identified vehicle (e.g. iris-plus-identified)"
                }
                _ => "fly it on a linear attitude plant (e.g. seed004-attitude)",
            },
        };
        p.add(
            "controller.kind",
            format!(
                "this controller commands {what}, but the vehicle takes {}: {hint}",
                plant.inputs_described()
            ),
        );
    }
    if matches!(plant, PlantKind::Rotor | PlantKind::Testbed(_)) {
        return warnings;
    }
    let delays = match plant {
        PlantKind::Identified(v) => {
            use rotorlab_vehicle::Plant;
            v.input_delays_s()
        }
        _ => [0.0; rotorlab_vehicle::plant::MAX_INPUTS],
    };
    if !file.faults.is_empty() {
        p.add(
            "fault",
            "rotor faults need a rotor vehicle; this vehicle has no rotors",
        );
    }
    let init = &file.initial;
    let linear = matches!(plant, PlantKind::LinearAttitude(_));
    if init.velocity_m_s != [0.0; 3] || (!linear && init.rates_deg_s != [0.0; 3]) {
        p.add(
            "initial",
            "this vehicle starts at rest in trim: velocity_m_s and rates_deg_s must be zero",
        );
    }
    if !linear && (init.euler_deg[0] != 0.0 || init.euler_deg[1] != 0.0) {
        p.add(
            "initial.euler_deg",
            "an identified vehicle starts level: only the heading (third entry) may be set",
        );
    }
    if dt_s.is_finite() && dt_s > 0.0 {
        for (i, d) in delays.iter().take(4).enumerate() {
            let k = d / dt_s;
            if (k - k.round()).abs() > 1e-6 {
                warnings.push(format!(
                    "integration.dt_s: the {} channel's delay {d} s is not a whole number of steps of {dt_s} s; it is rounded to {} s",
                    rotorlab_vehicle::identified::CHANNELS[i],
                    k.round() * dt_s
                ));
            }
        }
    }
    warnings
}
