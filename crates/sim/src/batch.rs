//! The batch run: a [`Simulation`] flown from start to end with the scenario's
//! controller, its log streamed into a [`LogSink`] (rows every `log_every` steps and
//! at the final time) and its metrics computed online ([`crate::metrics`]).
//!
//! The run ends at the end time (`outcome` completed), at a crash (the end of the
//! step in which a contact point reached the ground too fast or too tilted; the
//! final row is the state at that time; `crashed`), or at a divergence (the last
//! finite state; no final row; `diverged`).

use nalgebra::Vector3;
use rotorlab_control::{Controller, Reference};
use rotorlab_vehicle::frames::{euler_zyx_from_quat, yaw_from_quat};

use crate::error::SimError;
use crate::log::{LogLayout, LogSample, LogSink, LogTable};
use crate::metrics::{Axis, Divergence, Outcome, Recorder, Summary};
use crate::run::{Simulation, StepRecord, log_layout};
use crate::scenario::Scenario;

/// A completed run.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The log (columns documented in [`crate::log`]).
    pub log: LogTable,
    /// Metrics.
    pub summary: Summary,
}

/// A failed run: the error and whatever was logged before it.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// What went wrong (usually [`SimError::NonFinite`]).
    pub error: SimError,
    /// Rows logged before the failure.
    pub partial_log: LogTable,
}

/// The `[x_sp, y_sp, z_sp, yaw_sp]` log columns of a reference: position
/// level as given; attitude level NaN, NaN, the altitude's z (or NaN), yaw;
/// velocity level the controller's heading setpoint; otherwise NaN.
fn pose_columns(r: &Reference, yaw_sp_telemetry: f64) -> [f64; 4] {
    use rotorlab_control::VerticalSetpoint;
    match r {
        Reference::Position(sp) => [sp.p_ned.x, sp.p_ned.y, sp.p_ned.z, sp.yaw],
        Reference::Attitude(a) => {
            let z = match a.vertical {
                VerticalSetpoint::Altitude { z_ned } => z_ned,
                VerticalSetpoint::Thrust { .. } => f64::NAN,
            };
            [f64::NAN, f64::NAN, z, a.yaw]
        }
        Reference::Velocity(_) => [f64::NAN, f64::NAN, f64::NAN, yaw_sp_telemetry],
        Reference::Land(l) => [l.x_ned, l.y_ned, f64::NAN, l.yaw],
        Reference::Rate(_) | Reference::Actuators(_) => [f64::NAN; 4],
    }
}

/// Fill `row` with the log columns of `layout` ([`crate::run::log_layout`]) for one
/// step record; the controller gives the telemetry columns of a position level.
/// Shared by the batch run and lockstep drivers (an external autopilot's flight).
pub fn log_row(
    row: &mut Vec<f64>,
    rec: &StepRecord,
    layout: &LogLayout,
    controller: &dyn Controller,
) {
    let st = &rec.truth;
    let q = st.q_ned_from_frd;
    let (roll, pitch, yaw) = euler_zyx_from_quat(&q);
    let tel = layout.position.then(|| controller.telemetry());
    let velocity_sp = match rec.reference {
        Reference::Velocity(v) => Some([v.v_ned.x, v.v_ned.y, v.v_ned.z, v.yaw_rate]),
        _ => None,
    };
    let rate_sp = match rec.reference {
        Reference::Rate(r) => Some([r.w_frd.x, r.w_frd.y, r.w_frd.z]),
        _ => None,
    };
    layout.fill_row(
        &LogSample {
            t: rec.t,
            p_ned: st.p_ned.into(),
            v_ned: st.v_ned.into(),
            q_wxyz: [q.w, q.i, q.j, q.k],
            euler_rpy: [roll, pitch, yaw],
            w_frd: st.w_frd.into(),
            omega_rad_s: &st.omega_rad_s[..st.n_rotors],
            pose_sp: tel.map(|t| pose_columns(&rec.reference, t.yaw_sp)),
            omega_cmd_rad_s: &rec.omega_cmd_rad_s,
            attitude_sp: tel.map(|t| [t.thrust_sp, t.roll_sp, t.pitch_sp]),
            wind_ned: rec.wind_ned.into(),
            velocity_sp,
            rate_sp,
            wind_est: rec.wind_est_ned.map(|w| [w.x, w.y]),
            rc_us: layout.rc.then(|| {
                let u = &rec.omega_cmd_rad_s;
                [u[0], u[1], u[2], u[3]]
            }),
        },
        row,
    );
}

/// The axes of the step metrics: x, y, z (m), yaw, roll, pitch (deg).
fn metric_axes() -> Vec<Axis> {
    let mut a = Axis::pose();
    a.push(Axis::degrees("roll"));
    a.push(Axis::degrees("pitch"));
    a
}

/// Per metric axis (order of [`metric_axes`]) the setpoint the reference gives it, if any.
fn axis_setpoints(r: &Reference) -> [Option<f64>; 6] {
    use rotorlab_control::VerticalSetpoint;
    match r {
        Reference::Position(sp) => [
            Some(sp.p_ned.x),
            Some(sp.p_ned.y),
            Some(sp.p_ned.z),
            Some(sp.yaw),
            None,
            None,
        ],
        Reference::Attitude(a) => {
            let z = match a.vertical {
                VerticalSetpoint::Altitude { z_ned } => Some(z_ned),
                VerticalSetpoint::Thrust { .. } => None,
            };
            [None, None, z, Some(a.yaw), Some(a.roll), Some(a.pitch)]
        }
        _ => [None; 6],
    }
}

fn record_metrics(rec_m: &mut Recorder, r: &StepRecord, n: usize, position: bool, dt: f64) {
    let st = &r.truth;
    let body_z = st.q_ned_from_frd * Vector3::z();
    let sum_w3: f64 = st.omega_rad_s[..n].iter().map(|w| w * w * w).sum();
    rec_m.record_power(body_z.z, sum_w3, dt);
    let sp = if position {
        axis_setpoints(&r.reference)
    } else {
        [None; 6]
    };
    // Roll and pitch are read only by their tracks, which need them only while the
    // reference sets them (attitude level); yaw alone costs one arctangent.
    let (roll, pitch, yaw) = if sp[4].is_some() || sp[5].is_some() {
        euler_zyx_from_quat(&st.q_ned_from_frd)
    } else {
        (f64::NAN, f64::NAN, yaw_from_quat(&st.q_ned_from_frd))
    };
    if let (Some(x), Some(y), Some(z), Some(psi)) = (sp[0], sp[1], sp[2], sp[3]) {
        rec_m.record_tracking(
            [x - st.p_ned.x, y - st.p_ned.y, z - st.p_ned.z],
            rotorlab_vehicle::frames::wrap_pi(psi - yaw),
        );
    }
    let meas = [st.p_ned.x, st.p_ned.y, st.p_ned.z, yaw, roll, pitch];
    let samples: [(f64, Option<f64>); 6] = std::array::from_fn(|a| (meas[a], sp[a]));
    rec_m.record_axes(r.k, r.t, &samples);
}

/// Fly the scenario from start to end, streaming the log into `sink` (rows every
/// `log_every` steps and at the final time); memory does not grow with model time.
/// A crash ([`Simulation::crash`]) ends the run at the end of its step: the final
/// row is the state at the crash time and the summary's `outcome` is `crashed`.
///
/// # Errors
/// The first error of the run (divergence, controller, the sink's I/O); the rows
/// pushed before it are in the sink.
pub fn run_to<S: LogSink + ?Sized>(s: &Scenario, sink: &mut S) -> Result<Summary, SimError> {
    match run_to_summary(s, sink)? {
        (_, Some(error)) => Err(error),
        (summary, None) => Ok(summary),
    }
}

/// [`run_to`], with a summary also for a run that diverges: `(summary, None)` for a
/// completed or crashed run; `(summary, Some(SimError::NonFinite))` for a diverged
/// one, its metrics and `model_time_s` up to the last finite state and `outcome`
/// `diverged` (the log has no final row then).
///
/// # Errors
/// Any other error of the run (building the controller, a failing controller, the
/// sink's I/O); the rows pushed before it are in the sink.
pub fn run_to_summary<S: LogSink + ?Sized>(
    s: &Scenario,
    sink: &mut S,
) -> Result<(Summary, Option<SimError>), SimError> {
    match &s.plant {
        crate::scenario::PlantKind::Rotor => run_vehicle_to_summary(s, &s.vehicle, sink),
        crate::scenario::PlantKind::Identified(v) => {
            use rotorlab_vehicle::Plant;
            let yaw = rotorlab_vehicle::frames::yaw_from_quat(&s.initial.q_ned_from_frd);
            let x0 = v.rest_state(s.initial.p_ned, yaw, &v.trim_command_us());
            run_plant_to_summary(s, v.as_ref(), x0, sink)
        }
        crate::scenario::PlantKind::Testbed(t) => {
            let i = &s.initial;
            let x0 = t
                .state_from_attitude(&i.q_ned_from_frd, &i.w_frd, &i.omega_rad_s)
                .ok_or_else(|| SimError::Invalid {
                    source_name: s.source_name.clone(),
                    problems: vec![
                        "initial.euler_deg: the testbed's inner ring cannot start at ±90° pitch"
                            .into(),
                    ],
                })?;
            run_plant_to_summary(s, t.as_ref(), x0, sink)
        }
        crate::scenario::PlantKind::LinearAttitude(l) => {
            let i = &s.initial;
            let (roll, pitch, yaw) = euler_zyx_from_quat(&i.q_ned_from_frd);
            let x0 = l.state_at([roll, pitch, yaw], i.w_frd.into(), i.p_ned);
            run_plant_to_summary(s, l.as_ref(), x0, sink)
        }
    }
}

/// [`run_to_summary`] with another vehicle as the plant: the scenario's controller,
/// built for `s.vehicle` (its gains, hover thrust and allocation), flies `plant`
/// from `s.initial`. This is how a Monte Carlo campaign flies a dispersed vehicle
/// with the controller designed for the nominal one (`crate::campaign`).
///
/// # Errors
/// As [`run_to_summary`].
pub fn run_vehicle_to_summary<S: LogSink + ?Sized>(
    s: &Scenario,
    plant: &rotorlab_vehicle::VehicleParams,
    sink: &mut S,
) -> Result<(Summary, Option<SimError>), SimError> {
    run_plant_to_summary(s, plant, s.initial, sink)
}

/// [`run_to_summary`] on any plant from `initial` (the loop is generic: static dispatch).
///
/// # Errors
/// As [`run_to_summary`].
pub fn run_plant_to_summary<P: rotorlab_vehicle::Plant, S: LogSink + ?Sized>(
    s: &Scenario,
    plant: &P,
    initial: P::State,
    sink: &mut S,
) -> Result<(Summary, Option<SimError>), SimError> {
    let mut sim = Simulation::with_plant(s, plant, initial)?;
    let layout = log_layout(s);
    let n = layout.n_rotors;
    let position = layout.position;
    let mut rec = Recorder::new(((1e-3 / s.dt_s).round() as u64).max(1), metric_axes());
    let mut row: Vec<f64> = Vec::with_capacity(layout.width());
    let started = std::time::Instant::now();
    let mut taken = s.n_steps;
    let mut diverged = None;
    for k in 0..s.n_steps {
        let r = match sim.advance() {
            Ok(r) => r,
            Err(e @ SimError::NonFinite { .. }) => {
                taken = k;
                diverged = Some(e);
                break;
            }
            Err(e) => return Err(e),
        };
        record_metrics(&mut rec, &r, n, position, s.dt_s);
        if k.is_multiple_of(s.log_every) {
            log_row(&mut row, &r, &layout, sim.controller());
            sink.push(&row)?;
        }
        if sim.crash().is_some() {
            taken = k + 1;
            break;
        }
    }
    if diverged.is_none() {
        let last = sim.final_record()?;
        record_metrics(&mut rec, &last, n, position, 0.0);
        // The final time is always logged, whether or not it falls on the log period.
        log_row(&mut row, &last, &layout, sim.controller());
        sink.push(&row)?;
    }
    let wall = started.elapsed().as_secs_f64();
    let (steps, rms, rms_yaw, max_tilt) = rec.finish();
    let divergence = match &diverged {
        Some(SimError::NonFinite { t, field, .. }) => Some(Divergence {
            t_s: *t,
            field: field.clone(),
        }),
        _ => None,
    };
    let outcome = if divergence.is_some() {
        Outcome::Diverged
    } else if sim.crash().is_some() {
        Outcome::Crashed
    } else {
        Outcome::Completed
    };
    let summary = Summary {
        scenario: s.name.clone(),
        vehicle: plant.name().to_string(),
        seed: s.seed,
        outcome,
        crash: sim.crash().cloned(),
        divergence,
        failsafe_t_s: sim.failsafe_time(),
        integrator: format!("{:?}", s.integrator),
        dt_s: s.dt_s,
        steps,
        rms_tracking_error_m: rms,
        rms_yaw_error_deg: rms_yaw,
        max_tilt_deg: max_tilt,
        energy_proxy_rad3_s2: rec.energy(),
        model_time_s: taken as f64 * s.dt_s,
        physics_steps: taken,
        wall_time_s: wall,
        steps_per_second: if wall > 0.0 {
            taken as f64 / wall
        } else {
            f64::INFINITY
        },
    };
    Ok((summary, diverged))
}

/// Fly the scenario from start to end, keeping the log in memory ([`run_to`] into a
/// [`LogTable`]); for tests and short runs.
pub fn run(s: &Scenario) -> Result<RunOutput, Box<RunFailure>> {
    let mut log = log_layout(s).table();
    // Reserve for short runs only; long runs grow as they go.
    log.reserve_rows(
        usize::try_from(s.n_steps / s.log_every + 2)
            .unwrap_or(0)
            .min(1 << 20),
    );
    match run_to(s, &mut log) {
        Ok(summary) => Ok(RunOutput { log, summary }),
        Err(error) => Err(Box::new(RunFailure {
            error,
            partial_log: log,
        })),
    }
}
