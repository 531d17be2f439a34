//! The lockstep state machine: sensors for time t out, actuator controls in, physics
//! for one frame, sensors for t + frame out — independent of the socket, so it can be
//! driven and tested directly.
//!
//! PX4 SITL in lockstep (`simulator_mavlink`: `handle_message_hil_sensor` sets PX4's
//! clock to `HIL_SENSOR.time_usec` of sensor `id` 0) has no clock of its own: it
//! runs its modules up to the time of each `HIL_SENSOR`, then sends its outputs as
//! `HIL_ACTUATOR_CONTROLS`. So:
//!
//! 1. On a connection, [`Px4Lockstep::start`] sends the sensors of the current time
//!    (t = 0 for a fresh run: `time_usec` = simulation time in µs).
//! 2. Until PX4's first actuator message, PX4 is still booting and sends nothing in
//!    reply; the server flies free frames ([`Px4Lockstep::free_frame`], rotors stopped
//!    as PX4 disarmed would command) at its pace, each followed by its sensors.
//! 3. From the first `HIL_ACTUATOR_CONTROLS` on, each one ([`Px4Lockstep::handle`])
//!    flies exactly one frame with its command held, then sends the next sensors; with
//!    none, nothing moves (lockstep).
//!
//! A frame lasts [`LockstepOptions::frame_s`] (PX4 SITL's default IMU rate is 250 Hz:
//! `IMU_INTEG_RATE 250` in `px4-rc.simulator`, so 4 ms), flown as a whole number of the
//! scenario's physics steps `dt_s` (anything else is refused). Every frame carries a
//! `HIL_SENSOR` (IMU, magnetometer, barometer); a `HIL_GPS` follows at the GPS rate
//! and a `HIL_STATE_QUATERNION` (ground truth) at [`LockstepOptions::groundtruth_hz`].
//!
//! The accelerometer reads the mean specific force over the frame (`Δv_ned/Δt − g`
//! rotated into the body at the frame's end, which includes the ground's reaction
//! while the vehicle stands; before the first frame, the vehicle's acceleration is
//! taken as zero) plus the IMU errors; the gyro the body rate at the frame's end plus
//! its errors. The IMU is the scenario's `[sensor.imu]` when it has one, else
//! [`super::sensors::SensorSpec::imu`].

use nalgebra::Vector3;
use rotorlab_control::RotorCommand;
use rotorlab_sim::batch::log_row;
use rotorlab_sim::log::{LogLayout, LogSink};
use rotorlab_sim::sensor::Imu;
use rotorlab_sim::streams::stream;
use rotorlab_sim::{Scenario, Simulation};

use mavlink::dialects::common::MavMessage;

use super::actuators::ActuatorMap;
use super::messages::{
    decode_actuator_controls, encode, hil_gps_message, hil_sensor_message,
    hil_state_quaternion_message,
};
use super::sensors::{Baro, Gps, Mag, SensorSpec};
use crate::LinkError;
use crate::frames::{Geodetic, HilSensor, Home, NedFrdState, hil_sensor, hil_state_quaternion};

/// Random stream names of the link's sensors (`rotorlab_sim::streams::stream`).
pub const IMU_STREAM: &str = "link.px4_hil.imu";
/// The magnetometer's random stream.
pub const MAG_STREAM: &str = "link.px4_hil.mag";
/// The barometer's random stream.
pub const BARO_STREAM: &str = "link.px4_hil.baro";
/// The GPS's random stream.
pub const GPS_STREAM: &str = "link.px4_hil.gps";

/// PX4 SITL's default home (`PX4_HOME_LAT/LON/ALT` defaults in PX4's SITL: Zurich).
pub const DEFAULT_HOME: Geodetic = Geodetic {
    lat_deg: 47.397_742,
    lon_deg: 8.545_594,
    alt_m: 488.0,
};

/// Options of a lockstep run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LockstepOptions {
    /// One frame (one `HIL_SENSOR`) \[s\]; a whole multiple of the scenario's `dt_s`.
    pub frame_s: f64,
    /// The NED origin on the earth.
    pub home: Geodetic,
    /// The sensor models.
    pub sensors: SensorSpec,
    /// Rate of `HIL_STATE_QUATERNION` (ground truth) \[Hz\].
    pub groundtruth_hz: f64,
}

impl Default for LockstepOptions {
    fn default() -> Self {
        Self {
            frame_s: 0.004,
            home: DEFAULT_HOME,
            sensors: SensorSpec::default(),
            groundtruth_hz: 50.0,
        }
    }
}

/// Counts of what the link saw, for the report at the end of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Frames flown on an actuator message (lockstep frames).
    pub frames: u64,
    /// Frames flown before PX4's first actuator message of a run.
    pub free_frames: u64,
    /// Actuator messages without PX4's lockstep flag.
    pub not_lockstep: u64,
    /// Heartbeats received (ignored).
    pub heartbeats: u64,
    /// Other messages received (ignored).
    pub other: u64,
    /// Bytes or frames that were not valid MAVLink (skipped).
    pub malformed: u64,
    /// New runs after the first (PX4 reconnected).
    pub restarts: u64,
}

/// What [`Px4Lockstep::handle`] did with a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Handled {
    /// An actuator message: one frame flown, the next sensors written.
    Stepped,
    /// Anything else: ignored.
    Ignored,
}

/// The sensor stage of one run.
#[derive(Debug, Clone)]
struct Sensors {
    imu: Imu,
    mag: Mag,
    baro: Baro,
    gps: Gps,
}

impl Sensors {
    fn new(scenario: &Scenario, o: &LockstepOptions) -> Self {
        let seed = scenario.seed;
        let spec = scenario.sensor.imu.unwrap_or(o.sensors.imu);
        Self {
            imu: Imu::new(spec, o.frame_s, stream(seed, IMU_STREAM)),
            mag: Mag::new(
                o.sensors.mag_ned_gauss,
                o.sensors.mag_noise_density,
                o.frame_s,
                stream(seed, MAG_STREAM),
            ),
            baro: Baro::new(o.sensors.baro_noise_pa, stream(seed, BARO_STREAM)),
            gps: Gps::new(o.sensors.gps, stream(seed, GPS_STREAM)),
        }
    }
}

/// One run of the scenario driven by PX4's actuator messages.
#[derive(Debug)]
pub struct Px4Lockstep<'a> {
    scenario: &'a Scenario,
    actuators: ActuatorMap,
    options: LockstepOptions,
    home: Home,
    steps_per_frame: u64,
    sim: Simulation<'a>,
    sensors: Sensors,
    layout: LogLayout,
    row: Vec<f64>,
    seq: u8,
    last_sensor: Option<(u64, HilSensor)>,
    next_truth_s: f64,
    seen_actuators: bool,
    counters: Counters,
}

impl<'a> Px4Lockstep<'a> {
    /// A run of `scenario` from its initial state, rotors driven through `actuators`.
    ///
    /// # Errors
    /// [`LinkError::Px4`] for a frame that is not a whole number of physics steps, a
    /// bad sensor setting or ground-truth rate; [`LinkError::Home`] for a bad home;
    /// [`LinkError::Sim`] when the simulation cannot be built.
    pub fn new(
        scenario: &'a Scenario,
        actuators: ActuatorMap,
        options: LockstepOptions,
    ) -> Result<Self, LinkError> {
        let dt = scenario.dt_s;
        let f = options.frame_s;
        if !(f.is_finite() && f > 0.0) {
            return Err(LinkError::Px4(format!(
                "the frame period must be a positive number of seconds (got {f})"
            )));
        }
        let ratio = f / dt;
        let n = ratio.round();
        if n < 1.0 || (ratio - n).abs() > 1e-6 {
            return Err(LinkError::Px4(format!(
                "the frame period {f} s is not a whole multiple of the scenario's dt_s = {dt} s"
            )));
        }
        options.sensors.validate()?;
        if !(options.groundtruth_hz.is_finite() && options.groundtruth_hz > 0.0) {
            return Err(LinkError::Px4(format!(
                "the ground-truth rate must be a positive number of Hz (got {})",
                options.groundtruth_hz
            )));
        }
        let home = Home::new(options.home)?;
        let layout = rotorlab_sim::run::log_layout(scenario);
        Ok(Self {
            scenario,
            actuators,
            options,
            home,
            // Bounded: n ≥ 1 and finite.
            steps_per_frame: n as u64,
            sim: Simulation::new(scenario)?,
            sensors: Sensors::new(scenario, &options),
            row: Vec::with_capacity(layout.width()),
            layout,
            seq: 0,
            last_sensor: None,
            next_truth_s: 0.0,
            seen_actuators: false,
            counters: Counters::default(),
        })
    }

    /// Back to the scenario's initial state with fresh sensors; the counters are kept.
    ///
    /// # Errors
    /// As [`Px4Lockstep::new`].
    pub fn reset(&mut self) -> Result<(), LinkError> {
        self.sim = Simulation::new(self.scenario)?;
        self.sensors = Sensors::new(self.scenario, &self.options);
        self.seq = 0;
        self.last_sensor = None;
        self.next_truth_s = 0.0;
        self.seen_actuators = false;
        Ok(())
    }

    /// A new run after PX4 reconnected: counted, then [`Px4Lockstep::reset`].
    ///
    /// # Errors
    /// As [`Px4Lockstep::new`].
    pub fn restart(&mut self) -> Result<(), LinkError> {
        self.counters.restarts += 1;
        self.reset()
    }

    /// Count bytes that were not a valid MAVLink frame.
    pub fn count_malformed(&mut self) {
        self.counters.malformed += 1;
    }

    /// The sensors of the current time, before any frame of this run (step 1 of the
    /// module docs), appended to `out` as MAVLink 2 frames.
    ///
    /// # Errors
    /// [`LinkError::Io`] if encoding fails.
    pub fn start(&mut self, out: &mut Vec<u8>) -> Result<(), LinkError> {
        let truth = self.sim.truth();
        let g_ned = Vector3::new(0.0, 0.0, self.scenario.g_m_s2);
        let f_frd = truth.q_ned_from_frd.inverse() * (-g_ned);
        self.write_sensors(&f_frd, Vector3::zeros(), out)
    }

    /// A frame before PX4's first actuator message: rotors stopped (step 2).
    ///
    /// # Errors
    /// As [`Px4Lockstep::handle`].
    pub fn free_frame(
        &mut self,
        sink: &mut dyn LogSink,
        out: &mut Vec<u8>,
    ) -> Result<(), LinkError> {
        let cmd = RotorCommand::zeros(self.actuators.channels().len());
        self.step_frame(&cmd, sink, out)?;
        self.counters.free_frames += 1;
        Ok(())
    }

    /// Handle one message from PX4 (step 3): an actuator message flies one frame and
    /// appends the next sensors to `out`; heartbeats and everything else are ignored.
    /// Log rows go to `sink` at the scenario's log rate.
    ///
    /// # Errors
    /// [`LinkError::Sim`] if the physics diverges; the sink's error; encoding errors.
    pub fn handle(
        &mut self,
        msg: &MavMessage,
        sink: &mut dyn LogSink,
        out: &mut Vec<u8>,
    ) -> Result<Handled, LinkError> {
        if let Some(a) = decode_actuator_controls(msg) {
            if !a.lockstep {
                self.counters.not_lockstep += 1;
            }
            let cmd = self.actuators.command(&a.controls, a.armed);
            self.step_frame(&cmd, sink, out)?;
            self.seen_actuators = true;
            self.counters.frames += 1;
            return Ok(Handled::Stepped);
        }
        if matches!(msg, MavMessage::HEARTBEAT(_)) {
            self.counters.heartbeats += 1;
        } else {
            self.counters.other += 1;
        }
        Ok(Handled::Ignored)
    }

    fn step_frame(
        &mut self,
        cmd: &RotorCommand,
        sink: &mut dyn LogSink,
        out: &mut Vec<u8>,
    ) -> Result<(), LinkError> {
        let n = self.steps_per_frame;
        let v0 = self.sim.truth().v_ned;
        let log_every = self.scenario.log_every.max(1);
        let mut wind = Vector3::zeros();
        for _ in 0..n {
            let rec = self.sim.step_with(cmd)?;
            wind = rec.wind_ned;
            if rec.k.is_multiple_of(log_every) {
                log_row(&mut self.row, &rec, &self.layout, self.sim.controller());
                sink.push(&self.row)?;
            }
        }
        let truth = self.sim.truth();
        let span = n as f64 * self.scenario.dt_s;
        let g_ned = Vector3::new(0.0, 0.0, self.scenario.g_m_s2);
        let f_frd = truth.q_ned_from_frd.inverse() * ((truth.v_ned - v0) / span - g_ned);
        self.write_sensors(&f_frd, wind, out)
    }

    /// `HIL_SENSOR` of now, `HIL_GPS` when due, `HIL_STATE_QUATERNION` when due.
    fn write_sensors(
        &mut self,
        f_frd: &Vector3<f64>,
        wind_ned: Vector3<f64>,
        out: &mut Vec<u8>,
    ) -> Result<(), LinkError> {
        let truth = self.sim.truth();
        let t = self.sim.time();
        let time_us = self.time_us();
        let s = &mut self.sensors;
        let imu = s.imu.sample(&truth.w_frd, f_frd);
        let mag_ned = s.mag.sample_ned();
        let reading = hil_sensor(
            &super::sensors::saturate_accel(&imu.accel_frd),
            &imu.gyro_frd,
            &truth.q_ned_from_frd,
            &mag_ned,
        );
        let alt_m = self.home.origin().alt_m - truth.p_ned.z;
        let baro = s.baro.sample(alt_m);
        let msg = hil_sensor_message(time_us, &reading, &baro);
        self.push(&msg, out)?;
        self.last_sensor = Some((time_us, reading));
        if let Some(fix) = self
            .sensors
            .gps
            .update(t, &truth.p_ned, &truth.v_ned, &self.home)
        {
            let g = *self.sensors.gps.spec();
            let msg = hil_gps_message(time_us, &fix, g.eph_m, g.epv_m, g.satellites);
            self.push(&msg, out)?;
        }
        if t + 1e-9 >= self.next_truth_s {
            let x = NedFrdState {
                p_ned: truth.p_ned,
                v_ned: truth.v_ned,
                q_ned_from_frd: truth.q_ned_from_frd,
                w_frd: truth.w_frd,
            };
            let h = hil_state_quaternion(&x, f_frd, &self.home);
            let airspeed = (truth.v_ned - wind_ned).norm();
            let msg = hil_state_quaternion_message(time_us, &h, airspeed);
            self.push(&msg, out)?;
            while self.next_truth_s <= t + 1e-9 {
                self.next_truth_s += 1.0 / self.options.groundtruth_hz;
            }
        }
        Ok(())
    }

    fn push(&mut self, msg: &MavMessage, out: &mut Vec<u8>) -> Result<(), LinkError> {
        encode(msg, self.seq, out)?;
        self.seq = self.seq.wrapping_add(1);
        Ok(())
    }

    /// The simulation time in whole µs (the `time_usec` of the next `HIL_SENSOR`).
    #[must_use]
    pub fn time_us(&self) -> u64 {
        // Non-negative and far below 2^53 µs for any run.
        (self.sim.time() * 1e6).round() as u64
    }

    /// The last `HIL_SENSOR` sent: its `time_usec` and reading.
    #[must_use]
    pub fn last_sensor(&self) -> Option<(u64, HilSensor)> {
        self.last_sensor
    }

    /// Whether PX4 has sent an actuator message in this run (lockstep has begun).
    #[must_use]
    pub fn in_lockstep(&self) -> bool {
        self.seen_actuators
    }

    /// Physics steps per frame.
    #[must_use]
    pub fn steps_per_frame(&self) -> u64 {
        self.steps_per_frame
    }

    /// The run's options.
    #[must_use]
    pub fn options(&self) -> &LockstepOptions {
        &self.options
    }

    /// The home (NED origin).
    #[must_use]
    pub fn home(&self) -> &Home {
        &self.home
    }

    /// The actuator map.
    #[must_use]
    pub fn actuators(&self) -> &ActuatorMap {
        &self.actuators
    }

    /// The counters so far.
    #[must_use]
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The simulation (for its time, truth and crash record).
    #[must_use]
    pub fn simulation(&self) -> &Simulation<'a> {
        &self.sim
    }
}

#[cfg(test)]
#[path = "lockstep_tests.rs"]
mod tests;
