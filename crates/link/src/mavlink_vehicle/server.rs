//! The endpoint's run loop: a MAVLink connection, the scenario's vehicle in real
//! time (or `speed` times faster), the flight modes choosing its reference.
//!
//! A reader thread receives messages (the `mavlink` crate's blocking connection)
//! into a channel; the loop, once per physics step, hands them to the
//! [`Endpoint`], asks the autopilot for the reference, steps the simulation
//! ([`Simulation::advance_with_reference`], or with the rotors stopped while
//! disarmed), sends the telemetry that is due and logs every `log_every` steps.
//! Pacing keeps simulation time at `speed ×` wall time (checked every step, sleeping
//! in between). The run ends when the simulation time reaches `max_time_s`, or when
//! the vehicle is disarmed and nothing has been received for `idle_timeout_s`
//! (wall clock) after a ground station was heard.

use std::sync::Arc;
use std::sync::mpsc::{self, Receiver, TryRecvError};
use std::time::{Duration, Instant};

use mavlink::dialects::common::MavMessage;
use mavlink::{MavConnection, MavHeader, MavlinkVersion};
use nalgebra::Vector3;
use rotorlab_control::Reference;
use rotorlab_sim::batch::log_row;
use rotorlab_sim::log::{LogLayout, LogSink};
use rotorlab_sim::{Scenario, Simulation};

use super::autopilot::{Autopilot, Event, VehicleView};
use super::params::AutopilotParams;
use super::protocol::{Effect, Endpoint};
use super::telemetry::VehicleState;
use crate::LinkError;
use crate::frames::{Geodetic, Home};

/// How `rotorlab serve --mavlink` runs.
#[derive(Debug, Clone)]
pub struct MavlinkOptions {
    /// The `mavlink` crate's address: `udpout:127.0.0.1:14550` (send to a ground
    /// station listening there), `udpin:127.0.0.1:14540` (listen), `tcpin:...`.
    pub address: String,
    /// Simulation time per wall time (1: real time).
    pub speed: f64,
    /// End at this simulation time \[s\], if given.
    pub max_time_s: Option<f64>,
    /// End once disarmed and silent this long (wall clock) \[s\].
    pub idle_timeout_s: f64,
    /// The home: origin of the local frame.
    pub home: Geodetic,
    /// Flight-mode settings.
    pub params: AutopilotParams,
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ended {
    /// The simulation reached `max_time_s`.
    TimeLimit,
    /// Disarmed, and the ground station went quiet.
    Idle,
    /// The connection closed (a TCP peer left) while disarmed.
    Closed,
}

/// The end-of-run report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Report {
    /// Why it ended.
    pub ended: Ended,
    /// Simulation time at the end \[s\].
    pub t_s: f64,
    /// The endpoint's counters.
    pub counters: super::protocol::Counters,
    /// Messages that could not be sent.
    pub send_errors: u64,
}

enum Incoming {
    Message(MavHeader, Box<MavMessage>),
    Closed,
}

/// The scenario's vehicle behind a MAVLink connection.
pub struct MavlinkVehicle<'a> {
    scenario: &'a Scenario,
    sim: Simulation<'a>,
    endpoint: Endpoint,
    conn: Arc<dyn MavConnection<MavMessage> + Send + Sync>,
    rx: Receiver<Incoming>,
    options: MavlinkOptions,
    layout: LogLayout,
    row: Vec<f64>,
    v_prev: Option<Vector3<f64>>,
    send_errors: u64,
    /// The id of the last chunked STATUSTEXT.
    text_id: u16,
}

impl std::fmt::Debug for MavlinkVehicle<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MavlinkVehicle")
            .field("scenario", &self.scenario.name)
            .field("address", &self.options.address)
            .finish()
    }
}

/// The collective thrust of hover and the vehicle's full thrust \[N\].
fn thrusts(s: &Scenario) -> (f64, f64) {
    (s.vehicle.mass_kg() * s.g_m_s2, s.vehicle.max_thrust_n())
}

impl<'a> MavlinkVehicle<'a> {
    /// Open the connection (for `tcpin`, wait for the client) and start the scenario.
    ///
    /// # Errors
    /// [`LinkError::Io`] when the address cannot be opened; [`LinkError::Home`] for a
    /// bad home; [`LinkError::Sim`] when the scenario cannot be flown.
    pub fn open(scenario: &'a Scenario, options: MavlinkOptions) -> Result<Self, LinkError> {
        let home = Home::new(options.home)?;
        let mut conn = mavlink::connect::<MavMessage>(&options.address)
            .map_err(|e| LinkError::io(format!("--mavlink {}", options.address), &e))?;
        conn.set_protocol_version(MavlinkVersion::V2);
        conn.set_allow_recv_any_version(true);
        let conn: Arc<dyn MavConnection<MavMessage> + Send + Sync> = Arc::new(conn);
        let (tx, rx) = mpsc::channel();
        let reader = Arc::clone(&conn);
        std::thread::spawn(move || {
            loop {
                match reader.recv() {
                    Ok((h, m)) => {
                        if tx.send(Incoming::Message(h, Box::new(m))).is_err() {
                            return;
                        }
                    }
                    Err(mavlink::error::MessageReadError::Io(e))
                        if e.kind() != std::io::ErrorKind::InvalidData =>
                    {
                        let _ = tx.send(Incoming::Closed);
                        return;
                    }
                    // A frame that does not parse (bad CRC, unknown id): skip it.
                    Err(_) => {}
                }
            }
        });
        let (hover, max) = thrusts(scenario);
        let autopilot = Autopilot::new(options.params, hover, max);
        let endpoint = Endpoint::new(autopilot, home, Arc::clone(&scenario.controller));
        let layout = rotorlab_sim::run::log_layout(scenario);
        Ok(Self {
            scenario,
            sim: Simulation::new(scenario)?,
            endpoint,
            conn,
            rx,
            options,
            row: Vec::with_capacity(layout.width()),
            layout,
            v_prev: None,
            send_errors: 0,
            text_id: 0,
        })
    }

    fn send(&mut self, msg: &MavMessage) {
        let header = MavHeader {
            system_id: u32::from(self.endpoint.system_id),
            component_id: 1,
            sequence: 0,
        };
        if self.conn.send(&header, msg).is_err() {
            self.send_errors += 1;
        }
    }

    /// Send `text` as STATUSTEXT (chunked when longer than 50 bytes).
    fn send_text(&mut self, text: &str, warning: bool) {
        self.text_id = self.text_id.wrapping_add(1).max(1);
        for m in Endpoint::status_texts(text, warning, self.text_id) {
            self.send(&m);
        }
    }

    fn apply(&mut self, effects: Vec<Effect>, state: &VehicleState) -> Result<(), LinkError> {
        for e in effects {
            match e {
                Effect::Send(m) => self.send(&m),
                Effect::Text { text, warning } => self.send_text(&text, warning),
                Effect::SendOnce(id) => {
                    if let Some(m) = self.endpoint.telemetry(id, state) {
                        self.send(&m);
                    }
                }
                Effect::Controller(cfg) => {
                    let c = cfg.build(self.scenario.dt_s).map_err(|e| {
                        LinkError::Sim(rotorlab_sim::SimError::Controller {
                            source_name: self.scenario.source_name.clone(),
                            message: e.to_string(),
                        })
                    })?;
                    self.sim.replace_controller(c);
                }
            }
        }
        Ok(())
    }

    /// The vehicle's view of itself and the telemetry state now.
    fn observe(&mut self) -> (VehicleView, VehicleState) {
        let t = self.sim.time();
        let m = self.sim.measurement();
        let dt = self.scenario.dt_s;
        let g = Vector3::new(0.0, 0.0, self.scenario.g_m_s2);
        let a_ned = self.v_prev.map_or(Vector3::zeros(), |v| (m.v_ned - v) / dt);
        let f_frd = m.q_ned_from_frd.inverse() * (a_ned - g);
        let (_, _, yaw) = m.q_ned_from_frd.euler_angles();
        let view = VehicleView {
            t_s: t,
            p_ned: m.p_ned,
            v_ned: m.v_ned,
            yaw_rad: yaw,
        };
        let state = VehicleState {
            t_s: t,
            p_ned: m.p_ned,
            v_ned: m.v_ned,
            q_ned_from_frd: m.q_ned_from_frd,
            w_frd: m.w_frd,
            f_frd,
            n_rotors: self.scenario.vehicle.n_rotors(),
        };
        (view, state)
    }

    /// Fly until the run ends, logging to `sink`; `on_event` hears the autopilot's
    /// messages (mode changes, arming, failsafes) as they are sent.
    ///
    /// # Errors
    /// [`LinkError::Sim`] when the simulation diverges or the log cannot be written.
    pub fn run(
        &mut self,
        sink: &mut dyn LogSink,
        on_event: &mut dyn FnMut(f64, &str),
    ) -> Result<Report, LinkError> {
        let start = Instant::now();
        let mut last_heard: Option<Instant> = None;
        let mut closed = false;
        let log_every = self.scenario.log_every.max(1);
        loop {
            let (view, state) = self.observe();
            // Incoming messages.
            loop {
                match self.rx.try_recv() {
                    Ok(Incoming::Message(h, m)) => {
                        if h.system_id == u32::from(self.endpoint.system_id) && h.component_id == 1
                        {
                            continue;
                        }
                        last_heard = Some(Instant::now());
                        let was_armed = self.endpoint.autopilot.armed();
                        let effects = self.endpoint.handle(&h, &m, &view);
                        if !was_armed && self.endpoint.autopilot.armed() {
                            self.sim.reset_controller();
                        }
                        self.apply(effects, &state)?;
                    }
                    Ok(Incoming::Closed) => closed = true,
                    Err(TryRecvError::Empty) => break,
                    Err(TryRecvError::Disconnected) => {
                        closed = true;
                        break;
                    }
                }
            }
            let wall = start.elapsed().as_secs_f64();
            let retries = self.endpoint.mission_retry(wall);
            self.apply(retries, &state)?;
            let silence = if closed {
                Some(f64::INFINITY)
            } else {
                last_heard.map(|t| t.elapsed().as_secs_f64())
            };
            let reference = self.endpoint.autopilot.reference(&view, silence);
            for e in self.endpoint.autopilot.take_events() {
                if let Event::Status { text, warning } = e {
                    on_event(view.t_s, &text);
                    self.send_text(&text, warning);
                } else if let Event::ItemReached(seq) = e {
                    on_event(view.t_s, &format!("mission item {seq} reached"));
                    self.send(&MavMessage::MISSION_ITEM_REACHED(
                        mavlink::dialects::common::MISSION_ITEM_REACHED_DATA { seq },
                    ));
                }
            }
            for id in self.endpoint.intervals.due(view.t_s) {
                if let Some(m) = self.endpoint.telemetry(id, &state) {
                    self.send(&m);
                }
            }
            // The end of the run.
            let disarmed = !self.endpoint.autopilot.armed();
            let ended = if self.options.max_time_s.is_some_and(|t| view.t_s >= t) {
                Some(Ended::TimeLimit)
            } else if disarmed && closed {
                Some(Ended::Closed)
            } else if disarmed && silence.is_some_and(|s| s > self.options.idle_timeout_s) {
                Some(Ended::Idle)
            } else {
                None
            };
            if let Some(ended) = ended {
                let rec = self.sim.final_record()?;
                log_row(&mut self.row, &rec, &self.layout, self.sim.controller());
                sink.push(&self.row).map_err(LinkError::Sim)?;
                return Ok(Report {
                    ended,
                    t_s: view.t_s,
                    counters: self.endpoint.counters,
                    send_errors: self.send_errors,
                });
            }
            // One physics step.
            self.v_prev = Some(view.v_ned);
            let hold =
                Reference::Position(rotorlab_control::Setpoint::hold(view.p_ned, view.yaw_rad));
            let rec = match reference {
                Some(r) => self.sim.advance_with_reference(&r)?,
                None => self.sim.step_idle(&hold)?,
            };
            if rec.k % log_every == 0 {
                log_row(&mut self.row, &rec, &self.layout, self.sim.controller());
                sink.push(&self.row).map_err(LinkError::Sim)?;
            }
            // Pacing.
            let ahead = self.sim.time() / self.options.speed - start.elapsed().as_secs_f64();
            if ahead > 0.002 {
                std::thread::sleep(Duration::from_secs_f64(ahead));
            }
        }
    }
}
