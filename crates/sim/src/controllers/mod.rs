//! The controller registry: which `[controller] kind = "..."` a scenario may
//! name, and how each kind reads and validates its own table.
//!
//! A kind is a value implementing [`ControllerKind`]: it turns the scenario's
//! `[controller]` table (every key but `kind`) into a validated
//! [`ControllerConfig`], reporting *every* problem with its key path, and the
//! config builds a fresh [`Controller`] for each run. Adding a kind is one
//! module plus one line in [`Registry::builtin`]; a library user can also
//! register their own ([`Registry::register`], shown by the toy controller in
//! `crates/sim/tests/toy_controller.rs`).
//!
//! Built in: `cascade` (the PX4-style cascade, [`cascade`]), `open_loop`
//! (replay of a rotor-speed table, [`open_loop`]), and the seed 002 attitude laws
//! `attitude_pid` and `feedback_linearisation` and seed 000's `pd_position` ([`euler`]),
//! seed 001's `trc` and `dynamic_inversion` for identified vehicles ([`trc`]), and seed
//! 002's `testbed_feedback_linearisation` on the gimbal testbed ([`testbed_fl`]), and seed
//! 004's `state_feedback` on a linear attitude plant ([`state_feedback`]).

pub mod cascade;
pub mod cascade_check;
pub mod euler;
pub mod open_loop;
pub mod state_feedback;
pub mod testbed_fl;
pub mod trc;

use std::fmt::Debug;
use std::path::Path;
use std::sync::Arc;

use rotorlab_control::{ControlError, Controller, Level};
use rotorlab_vehicle::VehicleParams;

/// What a controller commands ([`ControllerConfig::commands`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Commands {
    /// Rotor speeds \[rad/s\] (rotor vehicles and the gimbal testbed).
    RotorSpeeds,
    /// RC channels \[µs\] (identified vehicles).
    RcChannels,
    /// A linear model's own inputs (linear attitude plants).
    ModelInputs,
}

/// What a controller kind may use to configure itself.
#[derive(Debug, Clone, Copy)]
pub struct ControllerContext<'a> {
    /// The vehicle flown (its `[controller]` defaults, mass, inertia, allocation).
    pub vehicle: &'a VehicleParams,
    /// Gravitational acceleration of the scenario \[m/s²\].
    pub g_m_s2: f64,
    /// Physics step \[s\] (0 or non-finite when the scenario's own step is invalid).
    pub dt_s: f64,
    /// Folder that relative paths in the table are resolved against.
    pub base_dir: &'a Path,
    /// The vehicle starts at rest on the ground (landed).
    pub starts_on_ground: bool,
    /// The identified vehicle flown, when the plant is one (`vehicle` is then its
    /// airframe); its channels' stick mappings are what an RC-commanding controller
    /// inverts.
    pub identified: Option<&'a rotorlab_vehicle::identified::IdentifiedVehicle>,
    /// The gimbal testbed flown, when the plant is one (`vehicle` is then the vehicle
    /// in the gimbal).
    pub testbed: Option<&'a rotorlab_vehicle::GimbalTestbed>,
    /// The linear attitude plant flown, when the plant is one.
    pub linear: Option<&'a rotorlab_vehicle::linear_attitude::LinearAttitude>,
}

/// A validated controller configuration, ready to build controllers.
pub trait ControllerConfig: Debug + Send + Sync {
    /// The kind's name (as in `kind = "..."`).
    fn kind(&self) -> &'static str;

    /// A new controller in its initial state for a simulation stepping every `dt_s` \[s\].
    ///
    /// # Errors
    /// Whatever the controller's constructor reports.
    fn build(&self, dt_s: f64) -> Result<Box<dyn Controller>, ControlError>;

    /// The setpoint levels the controller takes (a scenario's `[[setpoint]]`
    /// entries at other levels are refused when it is built); none by default.
    fn levels(&self) -> &'static [Level] {
        &[]
    }

    /// What the controller's command is: rotor speeds (the default), RC channels in µs
    /// (an identified vehicle's inputs) or a linear model's inputs. A scenario refuses a
    /// controller whose commands its plant does not take.
    fn commands(&self) -> Commands {
        Commands::RotorSpeeds
    }

    /// Whether the controller reports cascade telemetry (`thrust_sp, roll_sp,
    /// pitch_sp` log columns).
    fn has_cascade_telemetry(&self) -> bool {
        false
    }

    /// Warnings of the configuration (`key: message`, one line each): accepted but
    /// probably not meant; the scenario adds them to [`crate::Scenario::warnings`].
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }

    /// The numbers a ground station may read and change in flight (MAVLink's
    /// parameter protocol), by gains-file key (`rate.kp_roll`), with their values;
    /// none by default.
    fn tunables(&self) -> Vec<(String, f64)> {
        Vec::new()
    }

    /// A copy of the configuration with the tunable `key` set to `value`, validated
    /// as the scenario file's value would be.
    ///
    /// # Errors
    /// `key: what is wrong` when `key` is not a tunable or `value` is not accepted.
    fn with_tunable(&self, key: &str, value: f64) -> Result<Arc<dyn ControllerConfig>, String> {
        let _ = value;
        Err(format!(
            "{key}: controller kind `{}` has no tunable of that name",
            self.kind()
        ))
    }
}

/// A controller kind: name plus the reader of its `[controller]` table.
pub trait ControllerKind: Sync {
    /// The name used in `kind = "..."`.
    fn name(&self) -> &'static str;

    /// Read and validate `table` (the scenario's `[controller]` without `kind`).
    ///
    /// # Errors
    /// Every problem found, each `key.path: what is wrong` on one line.
    fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>>;
}

/// The kinds a scenario may name.
#[derive(Clone)]
pub struct Registry {
    kinds: Vec<&'static dyn ControllerKind>,
}

impl Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.names()).finish()
    }
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}

impl Registry {
    /// The built-in kinds. One line per kind.
    #[must_use]
    pub fn builtin() -> Self {
        Self {
            kinds: vec![
                &cascade::CascadeKind,
                &open_loop::OpenLoopKind,
                &euler::AttitudePidKind,
                &euler::FeedbackLinKind,
                &euler::PdPositionKind,
                &trc::TrcKind,
                &trc::DynInvKind,
                &testbed_fl::TestbedFlKind,
                &state_feedback::StateFeedbackKind,
            ],
        }
    }

    /// Add a kind (replacing a built-in one of the same name).
    #[must_use]
    pub fn register(mut self, kind: &'static dyn ControllerKind) -> Self {
        self.kinds.retain(|k| k.name() != kind.name());
        self.kinds.push(kind);
        self
    }

    /// Names of the registered kinds, in registration order.
    #[must_use]
    pub fn names(&self) -> Vec<&'static str> {
        self.kinds.iter().map(|k| k.name()).collect()
    }

    /// The kind called `name`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&'static dyn ControllerKind> {
        self.kinds.iter().copied().find(|k| k.name() == name)
    }

    /// Configure the controller of a `[controller]` table: `kind` (default
    /// `"cascade"`) picks the kind, which reads the rest.
    ///
    /// # Errors
    /// Every problem, as `controller.key: ...` lines.
    pub fn configure(
        &self,
        ctx: &ControllerContext<'_>,
        table: &toml::Table,
    ) -> Result<Arc<dyn ControllerConfig>, Vec<String>> {
        let mut rest = table.clone();
        let name = match rest.remove("kind") {
            None => "cascade".to_string(),
            Some(toml::Value::String(s)) => s,
            Some(other) => {
                return Err(vec![format!(
                    "controller.kind: expected a string, found {}",
                    other.type_str()
                )]);
            }
        };
        let Some(kind) = self.get(&name) else {
            return Err(vec![format!(
                "controller.kind: unknown kind `{name}`; expected one of {}",
                self.names().join(", ")
            )]);
        };
        kind.configure(ctx, &rest)
    }
}

/// Deserialize `table` as `T`, naming the failing key as `prefix.path`.
///
/// # Errors
/// One line `prefix.path: message`.
pub fn deserialize_table<T: serde::de::DeserializeOwned>(
    prefix: &str,
    table: toml::Table,
) -> Result<T, String> {
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let full = if path.is_empty() || path == "." {
            prefix.to_string()
        } else {
            format!("{prefix}.{path}")
        };
        let message = e.inner().message().trim().to_string();
        rotorlab_vehicle::toml_de::one_line(&format!("{full}: {message}"))
    })
}

/// Deep-merge `over` into `base` (tables merge key by key; other values replace).
pub fn merge_tables(base: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// Problems of a vehicle file's `[controller]` defaults, checked by the
/// cascade kind as a scenario with no overrides would use them (each line
/// names the vehicle).
#[must_use]
pub fn check_vehicle_controller_defaults(vehicle: &VehicleParams, g_m_s2: f64) -> Vec<String> {
    if vehicle.controller_defaults().is_none() {
        return Vec::new();
    }
    let ctx = ControllerContext {
        vehicle,
        g_m_s2,
        dt_s: f64::NAN,
        base_dir: Path::new("."),
        starts_on_ground: false,
        identified: None,
        testbed: None,
        linear: None,
    };
    match cascade::CascadeKind.configure(&ctx, &toml::Table::new()) {
        Ok(_) => Vec::new(),
        Err(problems) => problems,
    }
}
