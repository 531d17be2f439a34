//! The ground station's flight: connect, configure, arm, take off, fly the outer loop
//! on motion capture through RC overrides, then return.
//!
//! Time is the vehicle's clock (`time_boot_ms` of its pose telemetry), so the loop
//! runs the same at any `--speed` of the vehicle. Per pose received: the motion
//! capture ([`super::mocap`]) may produce a measurement; the scenario's controller
//! (`trc` or `dynamic_inversion`, built for the identified vehicle's channels) is
//! stepped every `dt_s` up to that time with the newest measurement and the schedule's
//! reference; the scenario's `[[injection]]` signals on plant inputs are added to the
//! channels (seed 001 §3.3: a sweep on top of the command with authority K); every
//! `1/rc_rate_hz` the four channels go out as RC_CHANNELS_OVERRIDE (1 roll, 2 pitch,
//! 3 throttle, 4 yaw). With a motion-capture link (`mocap_address`) its ATT_POS_MOCAP or
//! VISION_POSITION_ESTIMATE poses are the captures instead of the simulated ones. On bad
//! capture data the safety switch releases the override
//! (the pilot's direct attitude mode, seed 001 §4.1.3) until the data is good again.

use std::time::{Duration, Instant};

use mavlink::dialects::common::{MavCmd, MavMessage, MavType};
use mavlink::{MavConnection, MavlinkVersion};
use nalgebra::{UnitQuaternion, Vector3};
use rotorlab_control::{Controller, Measurement, Reference};
use rotorlab_sim::Scenario;
use rotorlab_sim::injection::InjectionPoint;
use rotorlab_sim::setpoints::ScheduleRunner;

use super::mocap::{MocapModel, MocapTracker, Pose};
use crate::LinkError;

mod link_io;

/// The columns of the ground station's log (one row per capture).
pub const COLUMNS: [&str; 24] = [
    "t",
    "t_loop",
    "x",
    "y",
    "z",
    "yaw",
    "vx",
    "vy",
    "vz",
    "vx_sp",
    "vy_sp",
    "vz_sp",
    "yaw_rate_sp",
    "rc_roll_us",
    "rc_pitch_us",
    "rc_throttle_us",
    "rc_yaw_us",
    "inj_roll_us",
    "inj_pitch_us",
    "inj_throttle_us",
    "inj_yaw_us",
    "safety",
    "roll",
    "pitch",
];

/// How the ground station flies.
#[derive(Debug, Clone)]
pub struct StationOptions {
    /// The link (`udpin:127.0.0.1:14550`: listen for the vehicle).
    pub address: String,
    /// Take-off altitude above home \[m\] before the outer loop starts.
    pub takeoff_alt_m: f64,
    /// RC override rate \[Hz\] (seed 001 §5.1: 20).
    pub rc_rate_hz: f64,
    /// Return (RTL) after the loop, else hold.
    pub return_after: bool,
    /// Motion capture model.
    pub mocap: MocapModel,
    /// Wall-clock limit for any waiting step \[s\].
    pub step_timeout_s: f64,
    /// A motion-capture system's link (ATT_POS_MOCAP or VISION_POSITION_ESTIMATE in
    /// local NED): its poses replace the simulated capture. `None`: simulate it from
    /// the vehicle's pose telemetry.
    pub mocap_address: Option<String>,
}

/// The ground station.
pub struct GroundStation<'a> {
    scenario: &'a Scenario,
    conn: Box<dyn MavConnection<MavMessage> + Send + Sync>,
    /// The motion-capture system's link, if one is given.
    mocap_conn: Option<Box<dyn MavConnection<MavMessage> + Send + Sync>>,
    /// The newest pose from it (position NED, attitude) and a count of poses received.
    external: Option<(Vector3<f64>, UnitQuaternion<f64>)>,
    external_count: u64,
    controller: Box<dyn Controller>,
    options: StationOptions,
    /// The vehicle is ArduPilot (else a PX4-style endpoint).
    ardupilot: bool,
    last_heartbeat: Instant,
    pose: Option<Pose>,
    q: UnitQuaternion<f64>,
    w_frd: Vector3<f64>,
    armed: bool,
    /// The vehicle's reported roll and pitch \[rad\].
    att: (f64, f64),
    /// The vehicle's reported vertical speed (NED) [m/s].
    vz: f64,
    /// The vehicle's STATUSTEXT lines not yet told.
    texts: Vec<String>,
}

impl std::fmt::Debug for GroundStation<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GroundStation")
            .field("address", &self.options.address)
            .finish()
    }
}

fn io(what: &str, e: impl std::fmt::Display) -> LinkError {
    LinkError::Io {
        what: what.to_string(),
        message: e.to_string(),
    }
}

impl<'a> GroundStation<'a> {
    /// Open the link and build the scenario's controller.
    ///
    /// # Errors
    /// The link cannot be opened; the controller cannot be built.
    pub fn open(scenario: &'a Scenario, options: StationOptions) -> Result<Self, LinkError> {
        let mut conn = mavlink::connect::<MavMessage>(&options.address)
            .map_err(|e| io(&format!("--connect {}", options.address), e))?;
        conn.set_protocol_version(MavlinkVersion::V2);
        conn.set_allow_recv_any_version(true);
        let controller = rotorlab_sim::run::make_controller(scenario)?;
        let mocap_conn = match &options.mocap_address {
            Some(a) => {
                let c = mavlink::connect::<MavMessage>(a)
                    .map_err(|e| io(&format!("--mocap {a}"), e))?;
                Some(Box::new(c) as Box<dyn MavConnection<MavMessage> + Send + Sync>)
            }
            None => None,
        };
        Ok(Self {
            scenario,
            conn: Box::new(conn),
            mocap_conn,
            external: None,
            external_count: 0,
            controller,
            options,
            ardupilot: false,
            last_heartbeat: Instant::now() - Duration::from_secs(10),
            pose: None,
            q: UnitQuaternion::identity(),
            w_frd: Vector3::zeros(),
            armed: false,
            att: (0.0, 0.0),
            vz: 0.0,
            texts: Vec::new(),
        })
    }

    /// Fly: connect, configure, take off, the outer loop for the scenario's duration,
    /// then return (or hold). `row` receives each log row; `say` the progress.
    ///
    /// # Errors
    /// A step the vehicle does not answer or refuses; a failing controller.
    pub fn fly(
        &mut self,
        row: &mut dyn FnMut(&[f64]) -> Result<(), LinkError>,
        say: &mut dyn FnMut(&str),
    ) -> Result<(), LinkError> {
        self.wait(
            "the vehicle's HEARTBEAT",
            |_, m| matches!(m, MavMessage::HEARTBEAT(h) if h.mavtype != MavType::MAV_TYPE_GCS),
        )?;
        say(if self.ardupilot {
            "connected to ArduPilot"
        } else {
            "connected to a PX4-style vehicle"
        });
        let ident = self.scenario.plant.identified().ok_or_else(|| {
            io(
                "scenario",
                "the vehicle must be an identified vehicle (its channels and stick maps)",
            )
        })?;
        if !self.ardupilot {
            // The stick scaling of seed 001 Table 4.2 on the vehicle: θ_max, ψ̇_max and
            // the hover throttle as centre stick.
            let tilt = ident
                .channel(rotorlab_vehicle::identified::PITCH)
                .max_angle_rad()
                .unwrap_or(30f64.to_radians());
            let yaw = ident.channel(rotorlab_vehicle::identified::YAW).stick();
            let thr = ident
                .channel(rotorlab_vehicle::identified::THROTTLE)
                .stick();
            self.param("MPC_MAN_TILT_MAX", tilt.to_degrees() as f32)?;
            self.param("MPC_MAN_Y_MAX", yaw.full_scale.to_degrees() as f32)?;
            self.param("RC3_TRIM", thr.bias_us as f32)?;
        }
        // The pose at the capture rate, and the attitude for the log (ArduPilot honours
        // the same command; it streams none of them unasked).
        for id in [30.0, 31.0, 32.0] {
            let us = self.options.mocap.period_s as f32 * 1e6;
            self.command(
                MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL,
                [id, us, 0.0, 0.0, 0.0, 0.0, 0.0],
            )?;
        }
        self.wait("position telemetry", |s, _| s.pose.is_some())?;
        let home_alt = 0.0;
        if self.ardupilot {
            self.set_mode("guided")?;
        }
        // An autopilot refuses to arm until its estimator is ready (ArduCopter: about
        // 40 s after boot, once the EKF uses GPS): ask again every second.
        let end = Instant::now() + Duration::from_secs_f64(self.options.step_timeout_s);
        let mut last_refusal: Option<String> = None;
        loop {
            match self.command(
                MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            ) {
                Ok(()) => break,
                Err(e) if Instant::now() > end => return Err(e),
                Err(e) => {
                    // Tell each distinct refusal once (the autopilot's reason).
                    let text = e.to_string();
                    if last_refusal.as_deref() != Some(text.as_str()) {
                        say(&format!("arming: {text}; asking again"));
                        last_refusal = Some(text);
                    }
                    let pause = Instant::now() + Duration::from_secs(1);
                    while Instant::now() < pause {
                        self.poll()?;
                    }
                }
            }
        }
        for t in std::mem::take(&mut self.texts) {
            say(&format!("vehicle: {t}"));
        }
        say("armed");
        let alt = self.options.takeoff_alt_m as f32;
        let p7 = if self.ardupilot { alt } else { f32::NAN };
        if !self.ardupilot {
            self.param("MIS_TAKEOFF_ALT", alt)?;
        }
        self.command(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [0.0, 0.0, 0.0, f32::NAN, f32::NAN, f32::NAN, p7],
        )?;
        let target_z = home_alt - self.options.takeoff_alt_m;
        // At the altitude and no longer climbing: the capture's velocity starts from
        // rest, so a loop started in the climb would first push the throttle down.
        self.wait("take-off", |s, _| {
            s.pose.is_some_and(|p| (p.p_ned.z - target_z).abs() < 0.15) && s.vz.abs() < 0.1
        })?;
        for t in std::mem::take(&mut self.texts) {
            say(&format!("vehicle: {t}"));
        }
        say("at the take-off altitude: starting the outer loop");
        let trims = [0, 1, 2, 3].map(|i| ident.channel(i).stick().bias_us.round() as u16);
        self.rc(trims)?;
        self.set_mode("stabilized")?;
        self.outer_loop(row, say)?;
        self.rc([0; 4])?;
        if self.options.return_after {
            self.set_mode("rtl")?;
            say("returning");
            let t = self.options.step_timeout_s;
            self.options.step_timeout_s = t.max(120.0);
            self.wait("landing", |s, _| !s.armed)?;
            say("landed and disarmed");
        } else {
            self.set_mode("hold")?;
        }
        Ok(())
    }

    fn outer_loop(
        &mut self,
        row: &mut dyn FnMut(&[f64]) -> Result<(), LinkError>,
        say: &mut dyn FnMut(&str),
    ) -> Result<(), LinkError> {
        let s = self.scenario;
        let dt = s.dt_s;
        let mut tracker = MocapTracker::new(
            self.options.mocap.clone(),
            rotorlab_sim::streams::stream(s.seed, "link.groundstation.mocap"),
        );
        let mut schedule = ScheduleRunner::new(s.schedule.clone());
        let t0 = self.pose.map_or(0.0, |p| p.t_s);
        let mut t_ctrl = t0;
        let mut next_rc = t0;
        let mut meas: Option<Measurement> = None;
        let mut cmd = [0.0f64; 4];
        let mut safety = false;
        let mut last_pose_t = f64::NEG_INFINITY;
        let mut external_seen = self.external_count;
        let end = t0 + s.n_steps as f64 * dt;
        let wall_end = Instant::now()
            + Duration::from_secs_f64(self.options.step_timeout_s + s.n_steps as f64 * dt * 2.0);
        while t_ctrl < end {
            if Instant::now() > wall_end {
                return Err(io("outer loop", "the vehicle's telemetry stopped"));
            }
            self.poll()?;
            let Some(pose) = self.pose else { continue };
            if pose.t_s <= last_pose_t {
                continue;
            }
            last_pose_t = pose.t_s;
            // Motion capture in the loop's time (its dropout windows are the scenario's).
            let now = pose.t_s - t0;
            if self.mocap_conn.is_some() {
                // A capture system's pose, taken when it arrives (the vehicle's clock).
                if self.external_count > external_seen
                    && let Some((p, q)) = self.external
                {
                    external_seen = self.external_count;
                    tracker.offer(
                        Pose {
                            t_s: now,
                            p_ned: p,
                            q_ned_from_frd: q,
                        },
                        false,
                    );
                }
            } else {
                tracker.offer(Pose { t_s: now, ..pose }, true);
            }
            if let Some(m) = tracker.arrived(now, self.w_frd) {
                meas = Some(m);
            }
            // Before the first capture arrives there is nothing to switch from.
            let bad = meas.is_some() && tracker.bad(now);
            if bad != safety {
                safety = bad;
                say(if bad {
                    "safety switch: motion capture lost, override released"
                } else {
                    "motion capture good again: override resumed"
                });
                if bad {
                    self.rc([0; 4])?;
                    self.controller.reset();
                }
            }
            let Some(m) = meas else { continue };
            let mut reference = Reference::Position(rotorlab_control::Setpoint::hold(m.p_ned, 0.0));
            while t_ctrl + dt <= pose.t_s + 1e-9 && t_ctrl < end {
                let tl = t_ctrl - t0;
                reference = schedule.at(tl, &m.p_ned);
                let mm = Measurement { t: tl, ..m };
                // A controller integrating on stale data would wind up: hold it while
                // the override is released.
                if safety {
                    t_ctrl += dt;
                    continue;
                }
                let out = self
                    .controller
                    .update(&mm, &reference)
                    .map_err(|e| io("controller", e))?;
                cmd.copy_from_slice(&out.omega_rad_s[..4]);
                t_ctrl += dt;
            }
            let tl = t_ctrl - t0;
            let mut inj = [0.0f64; 4];
            for i in &s.injections {
                if let InjectionPoint::Input(k) = i.point
                    && k < 4
                {
                    inj[k] += i.at(tl);
                }
            }
            let ch = [0, 1, 2, 3].map(|k| (cmd[k] + inj[k]).round().clamp(800.0, 2200.0) as u16);
            if !safety && pose.t_s + 1e-9 >= next_rc {
                next_rc = pose.t_s + 1.0 / self.options.rc_rate_hz;
                self.rc(ch)?;
            }
            let (vsp, yr) = match reference {
                Reference::Velocity(v) => (v.v_ned, v.yaw_rate),
                _ => (Vector3::from_element(f64::NAN), f64::NAN),
            };
            let (_, _, yaw) = m.q_ned_from_frd.euler_angles();
            row(&[
                pose.t_s,
                tl,
                m.p_ned.x,
                m.p_ned.y,
                m.p_ned.z,
                yaw,
                m.v_ned.x,
                m.v_ned.y,
                m.v_ned.z,
                vsp.x,
                vsp.y,
                vsp.z,
                yr,
                f64::from(ch[0]),
                f64::from(ch[1]),
                f64::from(ch[2]),
                f64::from(ch[3]),
                inj[0],
                inj[1],
                inj[2],
                inj[3],
                f64::from(u8::from(safety)),
                self.att.0,
                self.att.1,
            ])?;
        }
        say("outer loop done");
        Ok(())
    }
}
