//! Scenarios: the validated, runnable form of a scenario file.
//!
//! Loading resolves the vehicle (built-in name or file relative to the
//! scenario), merges controller settings (defaults ← vehicle file's
//! `[controller]` ← scenario's `[controller]`), reads an open-loop command table,
//! and checks every value, reporting all problems at once.

mod faults;
pub mod file;
mod injection_build;
mod levels;
mod plant_kind;
mod problems;
mod sensor_build;
mod setpoint_build;
mod warnings;

pub use plant_kind::{PlantKind, mixer_config, resolve_plant, resolve_vehicle};
pub use warnings::PLAUSIBLE_WIND_MAX_M_S;

pub(crate) use problems::Problems;

pub use crate::controllers::cascade::{load_gains_file, parse_gains_file};
pub use crate::controllers::merge_tables;

use std::path::Path;

use std::sync::Arc;

use nalgebra::Vector3;
use rotorlab_control::Level;
use rotorlab_vehicle::frames::quat_from_euler_zyx;
use rotorlab_vehicle::wind::{DrydenParams, WindComponent, WindProfile};
use rotorlab_vehicle::{Integrator, MAX_ROTORS, State, VehicleParams};

use crate::disturbance::Disturbance;
use crate::error::SimError;
use crate::setpoints::{PoseSetpoint, Schedule};
use file::{DisturbanceFile, RotorStart, ScenarioFile, WindFile};

/// The identifier scenario files may carry as `format`.
pub const FORMAT: &str = "rotorlab-scenario-1";

/// The sensor stage of a scenario (`[sensor]`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorSpec {
    /// Transport delay in physics steps.
    pub delay_steps: usize,
    /// Noise standard deviations: position \[m\], velocity \[m/s\],
    /// attitude \[rad\], body rate \[rad/s\].
    pub noise: crate::sensor::NoiseStd,
    /// Onboard attitude estimation from an IMU (`[sensor.imu]`), if any.
    pub imu: Option<crate::sensor::ImuSpec>,
    /// Motion capture (`[sensor.mocap]`), if any.
    pub mocap: Option<crate::sensor::MocapSpec>,
    /// Barometric altimeter (`[sensor.baro]`), if any.
    pub baro: Option<crate::sensor::BaroSpec>,
}

/// A validated scenario, ready to [`crate::run()`].
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// Where it was loaded from (for messages).
    pub source_name: String,
    /// The rotor vehicle flown, or the airframe of an identified vehicle.
    pub vehicle: VehicleParams,
    /// The plant flown: the rotor vehicle, or an identified closed-loop vehicle.
    pub plant: PlantKind,
    /// Physics step \[s\].
    pub dt_s: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// Number of physics steps (duration / dt, rounded up).
    pub n_steps: u64,
    /// Log every k-th step.
    pub log_every: u64,
    /// Random seed.
    pub seed: u64,
    /// Controller configuration (from the controller registry).
    pub controller: Arc<dyn crate::controllers::ControllerConfig>,
    /// Sensor stage.
    pub sensor: SensorSpec,
    /// Initial state.
    pub initial: State,
    /// Setpoints.
    pub schedule: Schedule,
    /// Deterministic wind.
    pub wind: WindProfile,
    /// Dryden turbulence, if any.
    pub turbulence: Option<DrydenParams>,
    /// Force/torque disturbances.
    pub disturbances: Vec<Disturbance>,
    /// Gravity [m/s²].
    pub g_m_s2: f64,
    /// Ground plane at z = 0.
    pub ground: bool,
    /// Warnings (`key: message`): accepted values that are probably not what was
    /// meant, such as a setpoint after the end of the run (`scenario/warnings.rs`).
    pub warnings: Vec<String>,
    /// Rotor faults (`[[fault]]`, see [`crate::fault`]).
    pub faults: Vec<crate::fault::RotorFault>,
    /// The position-data failsafe (`[failsafe]`), if any.
    pub failsafe: Option<crate::failsafe::Failsafe>,
    /// Test signals added after the controller (`[[injection]]`).
    pub injections: Vec<crate::injection::Injection>,
    /// The gust estimate (`[estimator.gust]`), if any.
    pub gust: Option<rotorlab_control::gust_kf::GustKfParams>,
}

impl Scenario {
    /// Load a scenario file from disk.
    pub fn load(path: &Path) -> Result<Self, SimError> {
        let text = crate::input::read_text(path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_toml_str(&path.display().to_string(), &text, &base)
    }

    /// Parse and validate scenario text; relative paths resolve against `base_dir`.
    pub fn from_toml_str(source_name: &str, text: &str, base_dir: &Path) -> Result<Self, SimError> {
        let file: ScenarioFile = rotorlab_vehicle::toml_de::from_str(source_name, text)?;
        let (vehicle, plant) = resolve_plant(&file.vehicle, base_dir).map_err(|e| match e {
            // A missing vehicle file is a problem of the scenario: name the scenario.
            SimError::Io { message, .. } => SimError::Invalid {
                source_name: source_name.to_string(),
                problems: vec![format!("vehicle: {message}")],
            },
            other => other,
        })?;
        let registry = crate::controllers::Registry::builtin();
        Self::build_with_plant(&registry, file, vehicle, plant, source_name, base_dir)
    }

    /// Validate a parsed scenario against its vehicle with the built-in controller kinds.
    pub fn build(
        file: ScenarioFile,
        vehicle: VehicleParams,
        source_name: &str,
        base_dir: &Path,
    ) -> Result<Self, SimError> {
        Self::build_with(
            &crate::controllers::Registry::builtin(),
            file,
            vehicle,
            source_name,
            base_dir,
        )
    }

    /// Parse and validate scenario text with the controller kinds of `registry`.
    pub fn from_toml_str_with(
        registry: &crate::controllers::Registry,
        source_name: &str,
        text: &str,
        base_dir: &Path,
    ) -> Result<Self, SimError> {
        let file: ScenarioFile = rotorlab_vehicle::toml_de::from_str(source_name, text)?;
        let (vehicle, plant) = resolve_plant(&file.vehicle, base_dir)?;
        Self::build_with_plant(registry, file, vehicle, plant, source_name, base_dir)
    }

    /// Validate a parsed scenario against its vehicle; `registry` knows the controller kinds.
    pub fn build_with(
        registry: &crate::controllers::Registry,
        file: ScenarioFile,
        vehicle: VehicleParams,
        source_name: &str,
        base_dir: &Path,
    ) -> Result<Self, SimError> {
        Self::build_with_plant(
            registry,
            file,
            vehicle,
            PlantKind::Rotor,
            source_name,
            base_dir,
        )
    }

    /// [`Scenario::build_with`] for any plant kind (`vehicle`: the airframe of an
    /// identified vehicle).
    pub fn build_with_plant(
        registry: &crate::controllers::Registry,
        file: ScenarioFile,
        vehicle: VehicleParams,
        plant: PlantKind,
        source_name: &str,
        base_dir: &Path,
    ) -> Result<Self, SimError> {
        let mut p = Problems(Vec::new());
        let invalid = |p: Problems| SimError::Invalid {
            source_name: source_name.to_string(),
            problems: p.0,
        };
        if let Err(why) = rotorlab_data::text::check_name(&file.name) {
            p.add("name", why);
        }
        if let Some(f) = &file.format
            && f != FORMAT
        {
            p.add(
                "format",
                format!("`{f}` is not a scenario file: expected `{FORMAT}`"),
            );
        }
        p.positive("duration_s", file.duration_s, "s");
        let dt = file.integration.dt_s;
        let dt_ok = p.positive("integration.dt_s", dt, "s");
        let mut log_every = 1;
        if p.positive("log.rate_hz", file.log.rate_hz, "Hz") && dt_ok {
            let ratio = 1.0 / (file.log.rate_hz * dt);
            let k = ratio.round();
            if k < 1.0 || (ratio - k).abs() > 1e-9 * k {
                p.add(
                    "log.rate_hz",
                    format!("1/(rate·dt) = {ratio} must be an integer >= 1 (dt = {dt} s): choose a rate that divides {} Hz", 1.0 / dt),
                );
            } else {
                log_every = k as u64;
            }
        }
        if let Some(problem) = crate::limits::step_count_problem(file.duration_s, dt) {
            p.add("duration_s", problem);
        }
        if dt_ok {
            let tau_min = vehicle
                .rotors()
                .iter()
                .map(|r| r.time_constant_s)
                .fold(f64::INFINITY, f64::min);
            if dt > 0.5 * tau_min {
                p.add(
                    "integration.dt_s",
                    format!(
                        "{dt} s is more than half the shortest motor time constant ({tau_min} s) of vehicle {}: use dt <= {} s",
                        vehicle.name(),
                        0.5 * tau_min
                    ),
                );
            }
        }
        let g = file.environment.g_m_s2;
        p.positive("environment.g_m_s2", g, "m/s²");

        // Initial state.
        let init = &file.initial;
        let p0 = p.vec3("initial.position_m", init.position_m);
        let v0 = p.vec3("initial.velocity_m_s", init.velocity_m_s);
        let e0 = p
            .vec3("initial.euler_deg", init.euler_deg)
            .map(f64::to_radians);
        let w0 = p
            .vec3("initial.rates_deg_s", init.rates_deg_s)
            .map(f64::to_radians);
        if file.environment.ground && p0.z > 0.0 {
            p.add(
                "initial.position_m[2]",
                format!(
                    "z = {} m is below the ground (z = 0; NED, altitude = -z)",
                    p0.z
                ),
            );
        } else if file.environment.ground {
            // The contact points (feet, rotor hubs) must not start below the plane either.
            let q0 = quat_from_euler_zyx(e0.x, e0.y, e0.z);
            let lowest = p0.z
                + rotorlab_vehicle::ground::lowest_offset_m(
                    vehicle.ground().contact_points_frd_m(),
                    &q0,
                );
            if lowest > 1e-9 {
                p.add(
                    "initial.euler_deg",
                    format!(
                        "at this attitude a contact point (landing-gear foot or rotor hub) is {lowest:.4} m below the ground (z = 0); start at z <= {:.4} m or level",
                        p0.z - lowest
                    ),
                );
            }
        }
        let airborne = p0.z < 0.0 || !file.environment.ground;
        let start = init.rotors.unwrap_or(if airborne {
            RotorStart::Hover
        } else {
            RotorStart::Idle
        });
        let mut omega0 = [0.0; MAX_ROTORS];
        match start {
            RotorStart::Idle => omega0 = vehicle.omega_limits_rad_s().0,
            RotorStart::Hover => {
                match rotorlab_vehicle::hover::hover_omega_rad_s(&vehicle, g.max(0.0)) {
                    Ok(w) => omega0 = w,
                    Err(e) => p.add("initial.rotors", format!("hover start impossible: {e}")),
                }
            }
        }
        let initial = State {
            p_ned: p0,
            v_ned: v0,
            q_ned_from_frd: quat_from_euler_zyx(e0.x, e0.y, e0.z),
            w_frd: w0,
            omega_rad_s: omega0,
        };
        let initial_sp = PoseSetpoint {
            p_ned: p0,
            yaw: e0.z,
        };

        // Setpoints.
        let schedule = match (&file.waypoints, file.setpoints.is_empty()) {
            (Some(_), false) => {
                p.add(
                    "waypoints",
                    "give either [[setpoint]] steps or [waypoints], not both",
                );
                Schedule::Steps {
                    initial: initial_sp.reference(),
                    entries: vec![],
                }
            }
            (Some(w), true) => {
                p.non_negative("waypoints.start_s", w.start_s, "s");
                p.positive("waypoints.acceptance_radius_m", w.acceptance_radius_m, "m");
                p.non_negative("waypoints.hold_s", w.hold_s, "s");
                if w.points_m.is_empty() {
                    p.add("waypoints.points_m", "needs at least one point");
                }
                let yaw = w.yaw_deg.map_or(e0.z, f64::to_radians);
                p.finite("waypoints.yaw_deg", yaw);
                let points = w
                    .points_m
                    .iter()
                    .enumerate()
                    .map(|(i, pt)| PoseSetpoint {
                        p_ned: p.vec3(&format!("waypoints.points_m[{i}]"), *pt),
                        yaw,
                    })
                    .collect();
                Schedule::Waypoints {
                    initial: initial_sp,
                    start_s: w.start_s,
                    radius_m: w.acceptance_radius_m,
                    hold_s: w.hold_s,
                    points,
                }
            }
            (None, _) => setpoint_build::schedule(&file.setpoints, initial_sp, &mut p),
        };

        // Wind, turbulence, disturbances.
        let mut wind = WindProfile::default();
        for (i, w) in file.wind.iter().enumerate() {
            let key = format!("wind[{i}]");
            let c = match w {
                WindFile::Constant { velocity_ned_m_s } => WindComponent::Constant {
                    v_ned: p.vec3(&format!("{key}.velocity_ned_m_s"), *velocity_ned_m_s),
                },
                WindFile::Step {
                    t_s,
                    velocity_ned_m_s,
                } => {
                    p.finite(&format!("{key}.t_s"), *t_s);
                    WindComponent::Step {
                        t_s: *t_s,
                        v_ned: p.vec3(&format!("{key}.velocity_ned_m_s"), *velocity_ned_m_s),
                    }
                }
                WindFile::Ramp {
                    t_start_s,
                    t_end_s,
                    velocity_ned_m_s,
                } => {
                    if p.finite(&format!("{key}.t_start_s"), *t_start_s)
                        && p.finite(&format!("{key}.t_end_s"), *t_end_s)
                        && t_end_s <= t_start_s
                    {
                        p.add(&format!("{key}.t_end_s"), "must be after t_start_s");
                    }
                    WindComponent::Ramp {
                        t_start_s: *t_start_s,
                        t_end_s: *t_end_s,
                        v_ned: p.vec3(&format!("{key}.velocity_ned_m_s"), *velocity_ned_m_s),
                    }
                }
                WindFile::Gust {
                    t_start_s,
                    rise_s,
                    hold_s,
                    fall_s,
                    velocity_ned_m_s,
                } => {
                    p.finite(&format!("{key}.t_start_s"), *t_start_s);
                    p.non_negative(&format!("{key}.rise_s"), *rise_s, "s");
                    p.non_negative(&format!("{key}.hold_s"), *hold_s, "s");
                    p.non_negative(&format!("{key}.fall_s"), *fall_s, "s");
                    WindComponent::Gust {
                        t_start_s: *t_start_s,
                        rise_s: *rise_s,
                        hold_s: *hold_s,
                        fall_s: *fall_s,
                        v_ned: p.vec3(&format!("{key}.velocity_ned_m_s"), *velocity_ned_m_s),
                    }
                }
            };
            wind.components.push(c);
        }
        let turbulence = file.turbulence.as_ref().map(|t| {
            p.non_negative(
                "turbulence.wind_speed_20ft_m_s",
                t.wind_speed_20ft_m_s,
                "m/s",
            );
            let mean = wind.at(0.0);
            let altitude = t.altitude_m.unwrap_or((-p0.z).max(3.05));
            p.positive("turbulence.altitude_m", altitude, "m");
            let airspeed = t.airspeed_m_s.unwrap_or(mean.norm().max(1.0));
            p.positive("turbulence.airspeed_m_s", airspeed, "m/s");
            DrydenParams {
                wind_speed_20ft_m_s: t.wind_speed_20ft_m_s,
                altitude_m: altitude,
                airspeed_m_s: airspeed,
                mean_wind_ned: mean,
            }
        });
        let mut disturbances = Vec::new();
        for (i, d) in file.disturbances.iter().enumerate() {
            let key = format!("disturbance[{i}]");
            let (t_s, duration_s, force, torque) = match d {
                DisturbanceFile::Force {
                    t_s,
                    duration_s,
                    force_ned_n,
                } => (
                    *t_s,
                    *duration_s,
                    p.vec3(&format!("{key}.force_ned_n"), *force_ned_n),
                    Vector3::zeros(),
                ),
                DisturbanceFile::Torque {
                    t_s,
                    duration_s,
                    torque_frd_nm,
                } => (
                    *t_s,
                    *duration_s,
                    Vector3::zeros(),
                    p.vec3(&format!("{key}.torque_frd_nm"), *torque_frd_nm),
                ),
            };
            p.non_negative(&format!("{key}.t_s"), t_s, "s");
            p.positive(&format!("{key}.duration_s"), duration_s, "s");
            disturbances.push(Disturbance {
                t_start_s: t_s,
                t_end_s: t_s + duration_s,
                force_ned_n: force,
                torque_frd_nm: torque,
            });
        }

        let faults = faults::faults(&file.faults, &vehicle, &mut p);

        // Sensor.
        let sensor = sensor_build::sensor_spec(&file.sensor, dt, &mut p);

        // Controller.
        let ctx = crate::controllers::ControllerContext {
            vehicle: &vehicle,
            g_m_s2: g,
            dt_s: if dt_ok { dt } else { f64::NAN },
            base_dir,
            starts_on_ground: !airborne && v0 == nalgebra::Vector3::zeros(),
            identified: plant.identified(),
            testbed: plant.testbed(),
            linear: plant.linear(),
        };
        let controller = match registry.configure(&ctx, &file.controller) {
            Ok(c) => Some(c),
            Err(problems) => {
                p.0.extend(
                    problems
                        .iter()
                        .map(|m| rotorlab_vehicle::toml_de::one_line(m)),
                );
                None
            }
        };
        let injections = injection_build::injections(
            &file.injections,
            &plant.input_labels(&vehicle),
            &plant,
            base_dir,
            &mut p,
        );
        let gust = file.estimator.gust.as_ref().and_then(|f| {
            crate::gust::params(f, &plant, &vehicle, g)
                .map_err(|e| p.0.extend(e))
                .ok()
        });
        let plant_warnings = plant_kind::check(
            &plant,
            &file,
            controller.as_ref().map(|c| c.commands()),
            dt,
            &mut p,
        );
        let failsafe = file
            .failsafe
            .as_ref()
            .map(|f| crate::failsafe::Failsafe::check(f, &mut p.0));
        if let (Some(c), Some(fs)) = (&controller, &failsafe)
            && !c.levels().contains(&fs.level())
        {
            p.add(
                "failsafe.action",
                format!(
                    "the {} controller does not take {} setpoints",
                    c.kind(),
                    fs.level().as_str()
                ),
            );
        }
        if let Some(c) = &controller {
            if let Some(why) = levels::implicit_hold_refused(c.as_ref(), &schedule) {
                p.add("setpoint", why);
            }
            for level in levels::schedule_levels_explicit(&schedule) {
                if !c.levels().contains(&level) {
                    p.add(
                        "setpoint",
                        format!(
                            "the {} controller does not take {} setpoints",
                            c.kind(),
                            level.as_str()
                        ),
                    );
                }
            }
        }

        if !p.0.is_empty() {
            return Err(invalid(p));
        }
        let Some(controller) = controller else {
            return Err(invalid(Problems(vec![
                "controller: could not be built".into(),
            ])));
        };
        // Round up, with a relative tolerance so 20 s / 1 ms is 20 000 steps, not 20 001.
        let n_steps = ((file.duration_s / dt) * (1.0 - 1e-12)).ceil().max(1.0) as u64;
        let mut warnings = warnings::warnings(&file);
        warnings.extend(controller.warnings());
        warnings.extend(plant_warnings);
        Ok(Self {
            name: file.name,
            source_name: source_name.to_string(),
            vehicle,
            plant,
            dt_s: dt,
            integrator: file.integration.method,
            n_steps,
            log_every,
            seed: file.seed,
            controller,
            sensor,
            initial,
            schedule,
            wind,
            turbulence,
            disturbances,
            g_m_s2: g,
            ground: file.environment.ground,
            warnings,
            faults,
            failsafe,
            injections,
            gust,
        })
    }

    /// `true` when the controller takes setpoints (the log then has setpoint columns).
    #[must_use]
    pub fn has_position_controller(&self) -> bool {
        !self.controller.levels().is_empty()
    }

    /// The setpoint levels the schedule uses.
    #[must_use]
    pub fn levels(&self) -> Vec<Level> {
        if self.has_position_controller() {
            self.schedule.levels()
        } else {
            Vec::new()
        }
    }
}
