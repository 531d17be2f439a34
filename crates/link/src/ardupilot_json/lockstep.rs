//! The lockstep state machine: one servo packet in, physics for one frame, one state
//! reply out — independent of the socket, so it can be driven and tested directly.
//!
//! Frame counting (`libraries/SITL/SIM_JSON.cpp`, `libraries/SITL/examples/JSON/readme.md`):
//! ArduPilot sends the servos with its `frame_count`, then waits for a state; it adds 1
//! to the count only after it has read a state, and when no state arrives for about a
//! second it sends the same frame again. Its clock follows the `timestamp` of the
//! replies (it adds their difference), so physics time is the master. Hence, with `L`
//! the last frame count stepped:
//!
//! | frame_count `c` | meaning | action |
//! |---|---|---|
//! | first of a run | start | step one frame, reply |
//! | `c = L` | duplicate (our reply was lost or late) | reply the last state again, no step |
//! | `c > L` | next frame; `c − L − 1` frames never arrived | step **one** frame, reply; the gap is counted as lost |
//! | `c < L`, `c = 0` or `L − c >` [`REORDER_WINDOW`] | the autopilot restarted | reset the simulation, then as a start |
//! | `c < L`, otherwise | a late (reordered) packet | ignored and counted, no reply |
//!
//! A gap is stepped as one frame, not as the missing frames: the autopilot has not
//! seen states for frames it never sent us, and its clock advances by our timestamps
//! only, so one frame per received packet keeps its clock and the physics equal.
//!
//! A frame lasts `1/frame_rate`. It is flown as `n = round((1/frame_rate)/dt)` physics
//! steps of the scenario's `dt` (at least 1), the servo command held over them. When
//! `1/frame_rate` is not a whole multiple of `dt` the frame is `n·dt` instead (the
//! readme allows the physics to choose its step; ArduPilot adapts its rate to the
//! timestamps it receives): [`Lockstep::frame_mismatch`] reports it. ArduPilot's SITL
//! default `SIM_RATE_HZ` is 1200 (`libraries/SITL/SITL.cpp`), so `dt_s = 1/1200 s` or
//! `1/2400 s` matches it exactly.
//!
//! Sensor stage: the reply's gyro and accelerometer are the truth (body rates; the
//! mean specific force over the frame, `Δv_ned/Δt − g` rotated into the body at the
//! frame's end, which includes the ground's reaction while the vehicle stands) unless
//! the scenario has `[sensor.imu]`, whose noise, turn-on biases and bias random walks
//! ([`rotorlab_sim::sensor::Imu`], sampled once per frame, its own random stream
//! [`IMU_STREAM`]) are then added. Position, velocity and attitude are the truth:
//! ArduPilot runs its own estimator on the IMU, GPS and compass it derives from them.

use nalgebra::Vector3;
use rotorlab_sim::batch::log_row;
use rotorlab_sim::log::{LogLayout, LogSink};
use rotorlab_sim::sensor::Imu;
use rotorlab_sim::{Scenario, Simulation};

use super::motors::MotorMap;
use super::packet::ServoPacket;
use super::reply::{ImuReply, StateReply};
use crate::LinkError;
use crate::frames::{ardupilot_imu, ardupilot_quaternion};

/// How far back a frame count may go and still be a late packet rather than a
/// restart (frames).
pub const REORDER_WINDOW: u32 = 64;

/// The random stream of the reply's IMU (`rotorlab_sim::streams::stream(seed, name)`).
pub const IMU_STREAM: &str = "link.ardupilot_json.imu";

/// What a packet is, given the last frame stepped (module docs' table).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameKind {
    /// The first frame of a run.
    Start,
    /// The next frame, after `lost` frames that never arrived.
    Next {
        /// Frames skipped.
        lost: u32,
    },
    /// The frame already stepped.
    Duplicate,
    /// The autopilot restarted.
    Restart,
    /// An older frame arriving late.
    Stale,
}

/// Counts of what the link saw, for the report at the end of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Frames stepped (starts and next frames).
    pub frames: u64,
    /// Duplicates answered without stepping.
    pub duplicates: u64,
    /// Frames skipped by the autopilot's counter (sum of the gaps).
    pub lost: u64,
    /// Late packets ignored.
    pub stale: u64,
    /// Datagrams that were not servo packets.
    pub malformed: u64,
    /// Restarts of the autopilot.
    pub restarts: u64,
}

/// One run of the scenario driven by servo packets.
#[derive(Debug)]
pub struct Lockstep<'a> {
    scenario: &'a Scenario,
    motors: MotorMap,
    sim: Simulation<'a>,
    imu: Option<Imu>,
    layout: LogLayout,
    row: Vec<f64>,
    last_frame: Option<u32>,
    reply: Vec<u8>,
    state: Option<StateReply>,
    counters: Counters,
    mismatch: Option<(u16, u64)>,
}

impl<'a> Lockstep<'a> {
    /// A run of `scenario` from its initial state, rotors driven through `motors`.
    ///
    /// # Errors
    /// [`LinkError::Sim`] when the scenario's simulation cannot be built.
    pub fn new(scenario: &'a Scenario, motors: MotorMap) -> Result<Self, LinkError> {
        let layout = rotorlab_sim::run::log_layout(scenario);
        Ok(Self {
            scenario,
            motors,
            sim: Simulation::new(scenario)?,
            imu: None,
            row: Vec::with_capacity(layout.width()),
            layout,
            last_frame: None,
            reply: Vec::with_capacity(512),
            state: None,
            counters: Counters::default(),
            mismatch: None,
        })
    }

    /// Back to the scenario's initial state (a restart); the counters are kept.
    ///
    /// # Errors
    /// As [`Lockstep::new`].
    pub fn reset(&mut self) -> Result<(), LinkError> {
        self.sim = Simulation::new(self.scenario)?;
        self.imu = None;
        self.last_frame = None;
        self.reply.clear();
        self.state = None;
        Ok(())
    }

    /// A restart of the autopilot: counted, then [`Lockstep::reset`].
    ///
    /// # Errors
    /// As [`Lockstep::new`].
    pub fn restart(&mut self) -> Result<(), LinkError> {
        self.counters.restarts += 1;
        self.reset()
    }

    /// Classify `frame_count` against the last frame stepped (module docs' table).
    #[must_use]
    pub fn classify(&self, frame_count: u32) -> FrameKind {
        match self.last_frame {
            None => FrameKind::Start,
            Some(l) if frame_count == l => FrameKind::Duplicate,
            Some(l) if frame_count > l => FrameKind::Next {
                lost: frame_count - l - 1,
            },
            Some(l) if frame_count == 0 || l - frame_count > REORDER_WINDOW => FrameKind::Restart,
            Some(_) => FrameKind::Stale,
        }
    }

    /// Count a datagram that was not a servo packet.
    pub fn count_malformed(&mut self) {
        self.counters.malformed += 1;
    }

    /// Handle one packet: step and reply, reply again, reset and step, or ignore
    /// (module docs). Returns the reply to send (`\n{json}\n`), or `None` for an
    /// ignored packet. Log rows go to `sink` every `log_every` physics steps.
    ///
    /// # Errors
    /// [`LinkError::Sim`] if the physics diverges; [`LinkError::NonFinite`] for a state
    /// that cannot be sent; the sink's error.
    pub fn handle(
        &mut self,
        pkt: &ServoPacket,
        sink: &mut dyn LogSink,
    ) -> Result<Option<&[u8]>, LinkError> {
        match self.classify(pkt.frame_count) {
            FrameKind::Duplicate => {
                self.counters.duplicates += 1;
                return Ok(Some(&self.reply));
            }
            FrameKind::Stale => {
                self.counters.stale += 1;
                return Ok(None);
            }
            FrameKind::Restart => {
                self.restart()?;
            }
            FrameKind::Next { lost } => self.counters.lost += u64::from(lost),
            FrameKind::Start => {}
        }
        self.step_frame(pkt, sink)?;
        self.last_frame = Some(pkt.frame_count);
        self.counters.frames += 1;
        Ok(Some(&self.reply))
    }

    /// Physics steps per frame at `frame_rate_hz` (at least 1).
    #[must_use]
    pub fn steps_per_frame(&self, frame_rate_hz: u16) -> u64 {
        let ratio = 1.0 / (f64::from(frame_rate_hz) * self.scenario.dt_s);
        // Bounded: frame_rate ≥ 1 Hz and a validated dt.
        (ratio.round().max(1.0)) as u64
    }

    fn step_frame(&mut self, pkt: &ServoPacket, sink: &mut dyn LogSink) -> Result<(), LinkError> {
        let dt = self.scenario.dt_s;
        let n = self.steps_per_frame(pkt.frame_rate_hz);
        let frame_s = 1.0 / f64::from(pkt.frame_rate_hz);
        if ((n as f64) * dt - frame_s).abs() > 1e-9 * frame_s.max(1.0) && self.mismatch.is_none() {
            self.mismatch = Some((pkt.frame_rate_hz, n));
        }
        let cmd = self.motors.command(pkt);
        let v0 = self.sim.truth().v_ned;
        let log_every = self.scenario.log_every.max(1);
        let mut wind = Vector3::zeros();
        for _ in 0..n {
            let rec = self.sim.step_with(&cmd)?;
            wind = rec.wind_ned;
            if rec.k.is_multiple_of(log_every) {
                log_row(&mut self.row, &rec, &self.layout, self.sim.controller());
                sink.push(&self.row)?;
            }
        }
        let truth = self.sim.truth();
        let span = n as f64 * dt;
        let g_ned = Vector3::new(0.0, 0.0, self.scenario.g_m_s2);
        let f_frd = truth.q_ned_from_frd.inverse() * ((truth.v_ned - v0) / span - g_ned);
        let (gyro, accel) = match (&mut self.imu, self.scenario.sensor.imu) {
            (Some(imu), _) => {
                let s = imu.sample(&truth.w_frd, &f_frd);
                ardupilot_imu(&s.gyro_frd, &s.accel_frd)
            }
            (None, Some(spec)) => {
                let rng = rotorlab_sim::streams::stream(self.scenario.seed, IMU_STREAM);
                let mut imu = Imu::new(spec, span, rng);
                let s = imu.sample(&truth.w_frd, &f_frd);
                self.imu = Some(imu);
                ardupilot_imu(&s.gyro_frd, &s.accel_frd)
            }
            (None, None) => ardupilot_imu(&truth.w_frd, &f_frd),
        };
        let has_wind = wind.norm() > 0.0;
        let state = StateReply {
            timestamp: self.sim.time(),
            imu: ImuReply {
                gyro,
                accel_body: accel,
            },
            position: truth.p_ned.into(),
            velocity: truth.v_ned.into(),
            quaternion: ardupilot_quaternion(&truth.q_ned_from_frd),
            airspeed: has_wind.then(|| (truth.v_ned - wind).norm()),
        };
        state.encode(&mut self.reply)?;
        self.state = Some(state);
        Ok(())
    }

    /// The last state replied, if any.
    #[must_use]
    pub fn last_state(&self) -> Option<&StateReply> {
        self.state.as_ref()
    }

    /// The last frame count stepped in this run.
    #[must_use]
    pub fn last_frame(&self) -> Option<u32> {
        self.last_frame
    }

    /// The counters so far.
    #[must_use]
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The first frame rate seen whose frame is not a whole number of physics steps:
    /// `(frame_rate_hz, steps flown per frame)`.
    #[must_use]
    pub fn frame_mismatch(&self) -> Option<(u16, u64)> {
        self.mismatch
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
