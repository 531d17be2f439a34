//! The fixed-step run loop, built on lockstep stepping.
//!
//! Each physics step k (t = k·dt): the sensor turns the plant's truth into a
//! measurement; the reference comes from the schedule; the controller sees the
//! measurement and reference and returns actuator commands, held over the step
//! ([`Simulation::advance`]) — or an external driver supplies the command
//! itself ([`Simulation::step_with`]); wind (profile + Dryden, sampled once
//! per step) and disturbances; the plant is advanced ([`Plant::step`]). The
//! batch [`run`] logs every `log_every` steps (and the final time) and is a loop
//! of `advance`. A non-finite state stops the run with the time, the field and
//! the last finite state; the rows logged so far are returned with the error.
//! A ground contact the plant classifies as a crash ([`Plant::step_contact`])
//! is recorded ([`Simulation::crash`]) and ends the batch run after its step.
//!
//! An outside decider of the reference (a ground station talking to the vehicle's
//! flight modes) flies the scenario's controller with
//! [`Simulation::advance_with_reference`] instead of the schedule ([`external`]).
//!
//! The loop is generic over the [`Plant`] (static dispatch: the rotor vehicle's
//! step inlines into it); the controller and the sensor are trait objects.

mod external;

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;
use rotorlab_control::{Allocator, Controller, Measurement, Reference, RotorCommand};
use rotorlab_vehicle::dynamics::Environment;
use rotorlab_vehicle::plant::{Input, MAX_INPUTS};
use rotorlab_vehicle::wind::Dryden;
use rotorlab_vehicle::{CrashCause, MAX_ROTORS, Plant, RotorHealth, Truth, VehicleParams};

pub use crate::batch::{RunFailure, RunOutput, run, run_to, run_to_summary};
use crate::error::SimError;
use crate::fault::{FaultInformed, View, health_at};
use crate::log::LogLayout;
use crate::metrics::Crash;
use crate::scenario::Scenario;
use crate::sensor::{DelayLine, Sensor, StateSensor};
use crate::setpoints::ScheduleRunner;

/// Build the scenario's controller (a fresh one, in its initial state).
///
/// # Errors
/// [`SimError::Controller`] with the controller's construction error.
///
/// With a fault that is detected (`detected_after_s`), the controller is wrapped in
/// [`FaultInformed`], which re-allocates with the known rotor health from then on.
pub fn make_controller(s: &Scenario) -> Result<Box<dyn Controller>, SimError> {
    let err = |e: rotorlab_control::ControlError| SimError::Controller {
        source_name: s.source_name.clone(),
        message: e.to_string(),
    };
    let c = s.controller.build(s.dt_s).map_err(err)?;
    if !s.faults.iter().any(|f| f.detected_after_s.is_some()) {
        return Ok(c);
    }
    let nominal = Allocator::new(&crate::scenario::mixer_config(&s.vehicle)).map_err(err)?;
    Ok(Box::new(FaultInformed::new(c, nominal, s.faults.clone())))
}

/// Build the scenario's sensor stage (`[sensor]`), noise on its own stream.
#[must_use]
pub fn make_sensor(s: &Scenario) -> Box<dyn Sensor> {
    let rng = (!s.sensor.noise.is_zero())
        .then(|| crate::streams::stream(s.seed, crate::streams::SENSOR_NOISE));
    let mut sensor: Box<dyn Sensor> =
        Box::new(StateSensor::new(s.sensor.noise, rng, s.sensor.delay_steps));
    if let Some(spec) = &s.sensor.mocap {
        sensor = Box::new(crate::sensor::MocapSensor::new(
            sensor,
            spec.clone(),
            s.dt_s,
            crate::streams::stream(s.seed, crate::streams::SENSOR_MOCAP),
        ));
    }
    if let Some(spec) = s.sensor.baro {
        sensor = Box::new(crate::sensor::BaroSensor::new(
            sensor,
            crate::sensor::BaroSpec {
                g_m_s2: s.g_m_s2,
                ..spec
            },
            s.dt_s,
            crate::streams::stream(s.seed, crate::streams::SENSOR_BARO),
        ));
    }
    if let Some(spec) = s.sensor.imu {
        sensor = Box::new(crate::sensor::ImuFilterSensor::new(
            sensor,
            spec,
            s.dt_s,
            s.g_m_s2,
            crate::streams::stream(s.seed, crate::streams::SENSOR_IMU),
            crate::streams::stream(s.seed, crate::streams::SENSOR_HEADING),
        ));
    }
    sensor
}

/// The log schema of a scenario's run (see [`crate::log`]).
#[must_use]
pub fn log_layout(s: &Scenario) -> LogLayout {
    let levels = s.levels();
    let rc = s.plant.identified().is_some();
    let rotors = matches!(
        s.plant,
        crate::scenario::PlantKind::Rotor | crate::scenario::PlantKind::Testbed(_)
    );
    LogLayout {
        n_rotors: if rotors { s.vehicle.n_rotors() } else { 0 },
        position: s.has_position_controller(),
        velocity: levels.contains(&rotorlab_control::Level::Velocity),
        rate: levels.contains(&rotorlab_control::Level::Rate),
        rc,
        gust: s.gust.is_some(),
    }
}

/// Log column names for a scenario (see [`crate::log`]).
#[must_use]
pub fn log_columns(s: &Scenario) -> Vec<String> {
    log_layout(s).names()
}

/// The allocation pseudo-inverse of the scenario's vehicle when an injection adds a
/// wrench, else `None`.
fn wrench_map(s: &Scenario) -> Result<Option<nalgebra::SMatrix<f64, MAX_ROTORS, 4>>, SimError> {
    use crate::injection::InjectionPoint;
    if !s
        .injections
        .iter()
        .any(|i| matches!(i.point, InjectionPoint::Wrench(_)))
    {
        return Ok(None);
    }
    let a = Allocator::new(&crate::scenario::mixer_config(&s.vehicle)).map_err(|e| {
        SimError::Controller {
            source_name: s.source_name.clone(),
            message: e.to_string(),
        }
    })?;
    Ok(Some(*a.pseudo_inverse()))
}

/// One delay line per input of `plant` when any input is delayed (delays rounded to
/// whole steps of `dt_s`), else `None`.
fn input_delay_lines<P: Plant>(plant: &P, dt_s: f64) -> Option<Vec<DelayLine<f64>>> {
    let d = plant.input_delays_s();
    if d.iter().all(|x| *x <= 0.0) || dt_s.is_nan() || dt_s <= 0.0 {
        return None;
    }
    Some(
        d.iter()
            .map(|x| DelayLine::new((x / dt_s).round().max(0.0) as usize))
            .collect(),
    )
}

/// What one step saw, before the state was advanced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepRecord {
    /// Step index.
    pub k: u64,
    /// Model time \[s\].
    pub t: f64,
    /// The plant's truth at `t`.
    pub truth: Truth,
    /// The reference at `t` (from the schedule; for [`Simulation::step_with`]
    /// the schedule's reference though no controller used it).
    pub reference: Reference,
    /// The clamped actuator commands held over the step (rotor speeds \[rad/s\]
    /// for the rotor vehicle).
    pub omega_cmd_rad_s: [f64; MAX_ROTORS],
    /// The wind over the step, NED \[m/s\].
    pub wind_ned: Vector3<f64>,
    /// The gust estimator's wind, NED \[m/s\], when one runs.
    pub wind_est_ned: Option<Vector3<f64>>,
}

/// A scenario in flight: plant state, sensor, controller, schedule and random streams.
///
/// Drive it with [`Simulation::advance`] (the scenario's controller decides)
/// or [`Simulation::step_with`] (an external autopilot or script decides), one
/// physics step per call; read [`Simulation::truth`] and
/// [`Simulation::measurement`] in between.
pub struct Simulation<'a, P: Plant = VehicleParams> {
    scenario: &'a Scenario,
    plant: &'a P,
    controller: Box<dyn Controller>,
    sensor: Box<dyn Sensor>,
    runner: ScheduleRunner,
    dryden: Option<Dryden>,
    turbulence_rng: ChaCha8Rng,
    state: P::State,
    k: u64,
    /// Measurement, reference and wind of step `k` once computed (inputs are
    /// computed once per step, whoever asks first).
    pending: Option<Pending>,
    /// The clamped command held over the previous step (zero before the first).
    last_input: Input,
    /// The first ground contact classified as a crash, if any.
    crash: Option<Crash>,
    /// The failsafe's latched reference and the time it took over, once triggered.
    failsafe: Option<(f64, Reference)>,
    /// Rotor health acting now, and the degraded plant flown while it is not healthy.
    health: RotorHealth,
    faulted: Option<P>,
    /// Transport delays of the plant's inputs ([`Plant::input_delays_s`]), if any.
    input_delay: Option<Vec<DelayLine<f64>>>,
    /// The gust estimator (`[estimator.gust]`), if any.
    gust: Option<rotorlab_control::gust_kf::GustKf>,
    /// The allocation's pseudo-inverse, when a wrench injection needs it.
    wrench_to_omega_sq: Option<nalgebra::SMatrix<f64, MAX_ROTORS, 4>>,
}

#[derive(Debug, Clone, Copy)]
struct Pending {
    truth: Truth,
    meas: Measurement,
    reference: Reference,
    env: Environment,
    wind_est: Option<Vector3<f64>>,
}

impl<P: Plant> std::fmt::Debug for Simulation<'_, P> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("scenario", &self.scenario.name)
            .field("plant", &self.plant.name())
            .field("k", &self.k)
            .finish()
    }
}

impl<'a> Simulation<'a, VehicleParams> {
    /// Start the scenario with its own vehicle at its initial state.
    ///
    /// # Errors
    /// The controller cannot be built, or the turbulence parameters are invalid.
    pub fn new(scenario: &'a Scenario) -> Result<Self, SimError> {
        Self::with_plant(scenario, &scenario.vehicle, scenario.initial)
    }
}

impl<'a, P: Plant> Simulation<'a, P> {
    /// Start the scenario's schedule, controller, sensor, wind and disturbances
    /// on another plant, from `initial`.
    ///
    /// # Errors
    /// The controller cannot be built, or the turbulence parameters are invalid.
    pub fn with_plant(
        scenario: &'a Scenario,
        plant: &'a P,
        initial: P::State,
    ) -> Result<Self, SimError> {
        let controller = make_controller(scenario)?;
        let dryden = scenario
            .turbulence
            .as_ref()
            .map(|p| Dryden::new(p, scenario.dt_s))
            .transpose()?;
        Ok(Self {
            scenario,
            plant,
            controller,
            sensor: make_sensor(scenario),
            runner: ScheduleRunner::new(scenario.schedule.clone()),
            dryden,
            turbulence_rng: crate::streams::stream(scenario.seed, crate::streams::TURBULENCE),
            state: initial,
            k: 0,
            pending: None,
            last_input: [0.0; MAX_INPUTS],
            crash: None,
            failsafe: None,
            health: RotorHealth::default(),
            faulted: None,
            input_delay: input_delay_lines(plant, scenario.dt_s),
            wrench_to_omega_sq: wrench_map(scenario)?,
            gust: scenario.gust.map(rotorlab_control::gust_kf::GustKf::new),
        })
    }

    /// Replace the sensor stage (before the first step).
    #[must_use]
    pub fn with_sensor(mut self, sensor: Box<dyn Sensor>) -> Self {
        self.sensor = sensor;
        self
    }

    /// The current plant state.
    #[must_use]
    pub fn state(&self) -> &P::State {
        &self.state
    }

    /// The plant's truth now.
    #[must_use]
    pub fn truth(&self) -> Truth {
        self.plant.truth(&self.state)
    }

    /// Model time of the current step \[s\].
    #[must_use]
    pub fn time(&self) -> f64 {
        self.k as f64 * self.scenario.dt_s
    }

    /// Index of the current step.
    #[must_use]
    pub fn step_index(&self) -> u64 {
        self.k
    }

    /// The measurement of the current step (taken once per step).
    pub fn measurement(&mut self) -> Measurement {
        self.pending_copy().meas
    }

    /// The schedule's reference for the current step.
    pub fn reference(&mut self) -> Reference {
        self.pending_copy().reference
    }

    /// The first ground contact that was a crash ([`Plant::step_contact`]), once one
    /// happened. Stepping may continue after it (a lockstep driver decides); the
    /// batch [`run_to`] stops there.
    #[must_use]
    pub fn crash(&self) -> Option<&Crash> {
        self.crash.as_ref()
    }

    /// When the failsafe took over the reference \[s\], once it did.
    #[must_use]
    pub fn failsafe_time(&self) -> Option<f64> {
        self.failsafe.map(|(t, _)| t)
    }

    /// The controller (for telemetry).
    #[must_use]
    pub fn controller(&self) -> &dyn Controller {
        self.controller.as_ref()
    }

    /// Compute the current step's sensor, schedule and environment once
    /// ([`Simulation::compute_pending`]); callers then read `self.pending` in place.
    fn ensure_pending(&mut self) {
        if self.pending.is_none() {
            let p = self.compute_pending();
            self.pending = Some(p);
        }
    }

    /// A copy of the current step's pending data (computed on first use).
    fn pending_copy(&mut self) -> Pending {
        match self.pending {
            Some(p) => p,
            None => {
                let p = self.compute_pending();
                self.pending = Some(p);
                p
            }
        }
    }

    /// The error for a step whose pending data is missing (not reachable: every
    /// caller computes it first).
    fn no_pending(&self) -> SimError {
        SimError::Controller {
            source_name: self.scenario.source_name.clone(),
            message: format!(
                "t = {} s: the step's measurement was not taken",
                self.time()
            ),
        }
    }

    /// Sensor, schedule and environment of the current step.
    fn compute_pending(&mut self) -> Pending {
        let s = self.scenario;
        let t = self.time();
        let truth = self.plant.truth(&self.state);
        let mut wind = s.wind.at(t);
        if let Some(d) = self.dryden.as_mut() {
            wind += d.step(&mut self.turbulence_rng);
        }
        let (f_ext, m_ext) = crate::disturbance::over_step(&s.disturbances, t, s.dt_s);
        let env = Environment {
            wind_ned: wind,
            f_ext_ned: f_ext,
            m_ext_frd: m_ext,
            g_m_s2: s.g_m_s2,
            ground_z_ned: s.ground.then_some(0.0),
        };
        let reference = self.runner.at(t, &truth.p_ned);
        let f = if self.sensor.needs_specific_force() {
            // The accelerometer sees the command held over the previous step.
            Some(
                self.active_plant()
                    .specific_force_frd(&self.state, &self.last_input, &env),
            )
        } else {
            None
        };
        let meas = self.sensor.measure(t, &truth, f);
        if let Some(fs) = &s.failsafe
            && self.failsafe.is_none()
            && self.sensor.data_age_s(t) > fs.data_timeout_s
        {
            let hover = s.vehicle.mass_kg() * s.g_m_s2;
            self.failsafe = Some((t, fs.reference(&meas, hover)));
        }
        let reference = self.failsafe.map_or(reference, |(_, r)| r);
        let wind_est = self.gust.as_mut().map(|kf| {
            let (roll, pitch, yaw) =
                rotorlab_vehicle::frames::euler_zyx_from_quat(&meas.q_ned_from_frd);
            kf.step(&meas.v_ned, roll, pitch, yaw, s.dt_s)
        });
        Pending {
            truth,
            meas,
            reference,
            env,
            wind_est,
        }
    }

    /// One physics step with the scenario's controller deciding the command.
    ///
    /// # Errors
    /// [`SimError::Controller`] if the controller fails (a broken link);
    /// [`SimError::NonFinite`] if the state diverges.
    pub fn advance(&mut self) -> Result<StepRecord, SimError> {
        let mut cmd = self.controller_command()?;
        if !self.scenario.injections.is_empty() {
            self.inject(&mut cmd);
        }
        self.step_with(&cmd)
    }

    /// Add the scenario's injections at the current time to `cmd` ([`crate::injection`]).
    fn inject(&self, cmd: &mut RotorCommand) {
        use crate::injection::InjectionPoint;
        let t = self.time();
        let mut wrench = [0.0; 4];
        for inj in &self.scenario.injections {
            match inj.point {
                InjectionPoint::Input(i) => cmd.omega_rad_s[i] += inj.at(t),
                InjectionPoint::Wrench(j) => wrench[j] += inj.at(t),
            }
        }
        if let Some(pinv) = &self.wrench_to_omega_sq
            && wrench.iter().any(|w| *w != 0.0)
        {
            let dw = nalgebra::Vector4::from(wrench);
            let d_sq = pinv * dw;
            for (w, d) in cmd.omega_rad_s.iter_mut().zip(d_sq.iter()) {
                *w = (*w * *w + d).max(0.0).sqrt();
            }
        }
    }

    /// The scenario controller's command for the current step.
    fn controller_command(&mut self) -> Result<RotorCommand, SimError> {
        self.ensure_pending();
        let Some(p) = &self.pending else {
            return Err(self.no_pending());
        };
        let source = &self.scenario.source_name;
        self.controller
            .update(&p.meas, &p.reference)
            .map_err(|e| SimError::Controller {
                source_name: source.clone(),
                message: format!("t = {} s: {e}", p.meas.t),
            })
    }

    /// One physics step with `command` held over it (an external driver's
    /// decision); the scenario's controller is not consulted.
    ///
    /// # Errors
    /// [`SimError::NonFinite`] if the state diverges (the state is then left as it was).
    pub fn step_with(&mut self, command: &RotorCommand) -> Result<StepRecord, SimError> {
        self.ensure_pending();
        self.update_faults();
        let Some(p) = &self.pending else {
            return Err(self.no_pending());
        };
        // Borrow the fields apart (the delay lines are advanced below).
        let plant: &P = self.faulted.as_ref().unwrap_or(self.plant);
        let n = plant.n_inputs();
        let mut u: Input = [0.0; MAX_INPUTS];
        u[..n].copy_from_slice(&command.omega_rad_s[..n]);
        let u = plant.clamp_input(&u);
        let s = self.scenario;
        let t = self.time();
        let mut applied = u;
        if let Some(lines) = self.input_delay.as_mut() {
            for (a, line) in applied.iter_mut().zip(lines.iter_mut()) {
                *a = line.push(*a);
            }
        }
        let (next, contact) =
            plant.step_contact(&self.state, &applied, &p.env, s.dt_s, s.integrator);
        if let Some(field) = self.plant.first_non_finite(&next) {
            return Err(SimError::NonFinite {
                t: t + s.dt_s,
                field,
                last_state: self.plant.describe(&self.state),
            });
        }
        let rec = StepRecord {
            k: self.k,
            t,
            truth: p.truth,
            reference: p.reference,
            omega_cmd_rad_s: u,
            wind_ned: p.env.wind_ned,
            wind_est_ned: p.wind_est,
        };
        if self.crash.is_none()
            && let Some(c) = contact
            && let Some(cause) = c.crash
        {
            self.crash = Some(Crash {
                t_s: t + s.dt_s,
                speed_m_s: c.speed_m_s,
                tilt_deg: c.tilt_rad.to_degrees(),
                cause: match cause {
                    CrashCause::ImpactSpeed => "impact_speed",
                    CrashCause::Tilt => "tilt",
                }
                .to_string(),
            });
        }
        self.state = next;
        self.k += 1;
        self.pending = None;
        self.last_input = u;
        Ok(rec)
    }

    /// The plant flown now: the scenario's, or its degraded copy while a fault acts.
    #[inline]
    fn active_plant(&self) -> &P {
        self.faulted.as_ref().unwrap_or(self.plant)
    }

    /// Switch to the degraded plant when the rotor health of the current time
    /// changes ([`crate::fault`]); a plant without rotors ignores faults.
    fn update_faults(&mut self) {
        if self.scenario.faults.is_empty() {
            return;
        }
        let h = health_at(&self.scenario.faults, self.time(), View::Actual);
        if h != self.health {
            self.health = h;
            self.faulted = if h.is_healthy() {
                None
            } else {
                self.plant.with_rotor_health(&h)
            };
        }
    }

    /// One physics step (as [`Simulation::advance`]).
    ///
    /// # Errors
    /// As [`Simulation::advance`].
    pub fn step(&mut self) -> Result<StepRecord, SimError> {
        self.advance()
    }

    /// The record of the current time with the controller's command, without
    /// advancing the state (the final row of a log).
    ///
    /// # Errors
    /// As [`Simulation::advance`] for a failing controller.
    pub fn final_record(&mut self) -> Result<StepRecord, SimError> {
        let cmd = self.controller_command()?;
        let Some(p) = self.pending else {
            return Err(self.no_pending());
        };
        let n = self.plant.n_inputs();
        let mut u: Input = [0.0; MAX_INPUTS];
        u[..n].copy_from_slice(&cmd.omega_rad_s[..n]);
        Ok(StepRecord {
            k: self.k,
            t: self.time(),
            truth: p.truth,
            reference: p.reference,
            omega_cmd_rad_s: self.active_plant().clamp_input(&u),
            wind_ned: p.env.wind_ned,
            wind_est_ned: p.wind_est,
        })
    }
}
