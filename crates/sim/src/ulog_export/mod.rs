//! A run's log as a PX4 ULog (`.ulg`) with PX4's topic and field names and units, so
//! PX4 Flight Review, PlotJuggler and pyulog open rotorlab flights.
//!
//! [`UlogExport`] is a [`LogSink`]: it takes the rows of the log schema
//! ([`rotorlab_data::log`]) as the run produces them and turns each into uORB
//! messages, written by [`rotorlab_data::ulog::UlogWriter`]. The messages are held in
//! memory until [`UlogExport::to_bytes`] (see "Memory" below).
//!
//! Topics (every one at the log rate unless said otherwise; the full mapping is in
//! `docs/ulog.md`, "Export from rotorlab simulate"):
//!
//! | topic | from |
//! |---|---|
//! | `vehicle_attitude` | `q` = `qw,qx,qy,qz` (Hamilton, `q_ned_from_frd`, as PX4's) |
//! | `vehicle_angular_velocity` | `xyz` = `p,q,r` (FRD, rad/s) |
//! | `vehicle_local_position` | `x..vz` (NED), `heading` = `yaw`, valid flags, `dist_bottom` = −z over a ground plane |
//! | `vehicle_local_position_setpoint`, `trajectory_setpoint` | `x_sp..yaw_sp`, `vx_sp..yaw_rate_sp`; NaN where a group is absent (when the log has either group) |
//! | `vehicle_attitude_setpoint` | `q_d` from `roll_sp, pitch_sp, yaw_sp` (ZYX), `thrust_body[2]` = −`thrust_sp` / max thrust (with a position controller) |
//! | `vehicle_rates_setpoint` | `roll,pitch,yaw` = `p_sp,q_sp,r_sp` (at the rate level) |
//! | `actuator_outputs` | `output[k−1]` = `omega_cmd_k` in **rad/s** (not PWM), `noutputs` = N |
//! | `vehicle_status` | armed, offboard, rotary wing; at the first row, then every 1 s |
//! | `vehicle_land_detected` | from the contact points over the ground plane; at the first row, on a change, every 1 s |
//!
//! Memory: the export holds every message until the file is made, so with the file's
//! bytes at the end it peaks at about [`PEAK_BYTES_PER_MESSAGE`] per message;
//! [`check_memory`] refuses a run above a limit before it starts.
//!
//! Timestamps: `timestamp` = [`START_US`] + model time in µs (rounded), so the log
//! reads as one that began 1 s after boot; `timestamp_sample` = `timestamp` (the
//! truth is sampled at the step's time). The header's start time is [`START_US`].

mod topics;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rotorlab_data::log::LogLayout;
use rotorlab_data::ulog::{LogLevel, TopicDef, TopicId, UlogValue, UlogWriter};

use crate::Scenario;
use crate::error::SimError;
use crate::log::LogSink;
use topics::{
    ACTUATOR_OUTPUTS, ANGULAR_VELOCITY, ARMING_STATE_ARMED, ATTITUDE, ATTITUDE_SETPOINT,
    LAND_DETECTED, LOCAL_POSITION, LOCAL_POSITION_SETPOINT, N_OUTPUTS, NAVIGATION_STATE_OFFBOARD,
    RATES_SETPOINT, STATUS, TRAJECTORY_SETPOINT, VEHICLE_TYPE_ROTARY_WING,
};

/// Timestamp of model time 0 \[µs\] (and the header's start time).
pub const START_US: u64 = 1_000_000;
/// Period of `vehicle_status` and `vehicle_land_detected` between changes \[µs\].
pub const STATUS_PERIOD_US: u64 = 1_000_000;
/// A contact point at most this far above the ground plane touches it \[m\].
pub const CONTACT_TOLERANCE_M: f64 = 0.05;
/// Landed: touching the ground and slower than this \[m/s\].
pub const LANDED_SPEED_M_S: f64 = 0.3;
/// `sys_name` info of an exported log.
pub const SYS_NAME: &str = "rotorlab";
/// `ver_hw` info of an exported log.
pub const VER_HW: &str = "ROTORLAB_SIM";

/// Peak memory per message of an export, an upper estimate \[bytes\]: the writer's
/// entry (40 bytes, up to twice that in its growing list), the message's own
/// allocation (at most 73 bytes of data, rounded up, with a 16-byte heap header:
/// 96) and, while the file is made, its bytes (up to 76, twice that in the growing buffer).
pub const PEAK_BYTES_PER_MESSAGE: u64 = 384;

/// Messages per logged row of a run with `layout`: the topics written at the log
/// rate (`vehicle_status` and `vehicle_land_detected`, at 1 Hz and on changes, are
/// counted as one more).
#[must_use]
pub fn messages_per_row(layout: &LogLayout) -> u64 {
    let setpoints = layout.position || layout.velocity;
    4 + 2 * u64::from(setpoints)
        + u64::from(layout.position)
        + u64::from(layout.rate)
        + u64::from(layout.n_rotors > 0)
}

/// The export's estimated peak memory for `scenario` \[bytes\].
#[must_use]
pub fn estimated_memory_bytes(scenario: &Scenario) -> u64 {
    let layout = crate::run::log_layout(scenario);
    crate::limits::log_rows(scenario)
        .saturating_mul(messages_per_row(&layout))
        .saturating_mul(PEAK_BYTES_PER_MESSAGE)
}

/// Refuse a run whose export would hold more than `max_mb` megabytes (10⁶ bytes) in memory.
///
/// # Errors
/// [`SimError::Invalid`] naming the scenario, the estimate and how to lower it.
pub fn check_memory(scenario: &Scenario, max_mb: f64) -> Result<(), SimError> {
    let mb = estimated_memory_bytes(scenario) as f64 / 1e6;
    if mb > max_mb {
        return Err(SimError::Invalid {
            source_name: scenario.source_name.clone(),
            problems: vec![format!(
                "ULog export: about {mb:.0} MB in memory ({} rows) would exceed the {max_mb} MB limit; lower log.rate_hz or duration_s, raise --max-log-mb, or leave out --ulog",
                crate::limits::log_rows(scenario)
            )],
        });
    }
    Ok(())
}

fn err(e: rotorlab_data::DataError) -> SimError {
    SimError::Io {
        path: "ULog export".into(),
        message: e.to_string(),
    }
}

/// Column index of the first column of each optional group of the log schema.
#[derive(Debug, Clone, Copy)]
struct Groups {
    omega_cmd: usize,
    pose_sp: Option<usize>,
    attitude_sp: Option<usize>,
    velocity_sp: Option<usize>,
    rate_sp: Option<usize>,
}

impl Groups {
    fn of(layout: &LogLayout) -> Self {
        let names = layout.names();
        let at = |n: &str| names.iter().position(|c| c == n);
        Self {
            omega_cmd: at("omega_cmd_1").unwrap_or(17 + layout.n_rotors),
            pose_sp: at("x_sp"),
            attitude_sp: at("thrust_sp"),
            velocity_sp: at("vx_sp"),
            rate_sp: at("p_sp"),
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Ids {
    attitude: TopicId,
    rates: TopicId,
    local: TopicId,
    local_sp: Option<TopicId>,
    trajectory: Option<TopicId>,
    attitude_sp: Option<TopicId>,
    rates_sp: Option<TopicId>,
    outputs: Option<TopicId>,
    status: TopicId,
    land: TopicId,
}

fn add(w: &mut UlogWriter, (name, fields): (&str, &[(&str, &str)])) -> Result<TopicId, SimError> {
    let def = TopicDef::new(name, fields).map_err(err)?;
    w.add_topic(def, 0).map_err(err)
}

/// The log rows of one run as a PX4 ULog (module docs).
#[derive(Debug, Clone)]
pub struct UlogExport {
    writer: UlogWriter,
    width: usize,
    n_rotors: usize,
    groups: Groups,
    ids: Ids,
    ground: bool,
    contact_frd_m: Vec<Vector3<f64>>,
    max_thrust_n: f64,
    system_type: f64,
    next_status_us: u64,
    landed: Option<bool>,
    takeoff_us: u64,
    rows: u64,
    last_t_s: f64,
}

impl UlogExport {
    /// An export for the log of `scenario` (its [`crate::run::log_layout`]): info
    /// `sys_name` = `rotorlab`, `ver_sw` (this crate's version), `ver_hw`,
    /// `sys_uuid` (a hash of the vehicle name), `vehicle_name`, `scenario_name`,
    /// `seed`; parameter `MAV_TYPE`; one INFO message naming the scenario at model
    /// time 0.
    ///
    /// # Errors
    /// [`SimError::Io`] if a topic or info cannot be written (not expected for the schema).
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        let layout = crate::run::log_layout(scenario);
        let vehicle = scenario.vehicle.name();
        let mut w = UlogWriter::new(START_US);
        let text = |s: &str| UlogValue::Text(s.to_string());
        let info = [
            ("sys_name", text(SYS_NAME)),
            ("ver_sw", text(env!("CARGO_PKG_VERSION"))),
            ("ver_hw", text(VER_HW)),
            (
                "sys_uuid",
                text(&format!(
                    "{:016x}",
                    crate::streams::fnv1a(vehicle.as_bytes())
                )),
            ),
            ("vehicle_name", text(vehicle)),
            ("scenario_name", text(&scenario.name)),
            ("seed", UlogValue::UInt(scenario.seed)),
        ];
        for (k, v) in info {
            w.info(k, v).map_err(err)?;
        }
        let mav_type = topics::mav_type(scenario.vehicle.n_rotors());
        w.parameter("MAV_TYPE", UlogValue::Int(mav_type))
            .map_err(err)?;
        let setpoints = layout.position || layout.velocity;
        let ids = Ids {
            attitude: add(&mut w, ATTITUDE)?,
            rates: add(&mut w, ANGULAR_VELOCITY)?,
            local: add(&mut w, LOCAL_POSITION)?,
            local_sp: setpoints
                .then(|| add(&mut w, LOCAL_POSITION_SETPOINT))
                .transpose()?,
            trajectory: setpoints
                .then(|| add(&mut w, TRAJECTORY_SETPOINT))
                .transpose()?,
            attitude_sp: layout
                .position
                .then(|| add(&mut w, ATTITUDE_SETPOINT))
                .transpose()?,
            rates_sp: layout
                .rate
                .then(|| add(&mut w, RATES_SETPOINT))
                .transpose()?,
            outputs: (layout.n_rotors > 0)
                .then(|| add(&mut w, ACTUATOR_OUTPUTS))
                .transpose()?,
            status: add(&mut w, STATUS)?,
            land: add(&mut w, LAND_DETECTED)?,
        };
        w.log_message(
            LogLevel::Info,
            None,
            START_US,
            &format!(
                "[rotorlab] scenario {}: vehicle {vehicle}, seed {}",
                scenario.name, scenario.seed
            ),
        )
        .map_err(err)?;
        Ok(Self {
            writer: w,
            width: layout.width(),
            n_rotors: layout.n_rotors,
            groups: Groups::of(&layout),
            ids,
            ground: scenario.ground,
            contact_frd_m: scenario.vehicle.ground().contact_points_frd_m().to_vec(),
            max_thrust_n: scenario.vehicle.max_thrust_n(),
            system_type: mav_type as f64,
            next_status_us: START_US,
            landed: None,
            takeoff_us: 0,
            rows: 0,
            last_t_s: 0.0,
        })
    }

    /// The timestamp of model time `t_s` \[µs\]: [`START_US`] + `t_s`·10⁶, rounded
    /// (negative or non-finite times map to [`START_US`]).
    #[must_use]
    pub fn timestamp_us(t_s: f64) -> u64 {
        let us = (t_s * 1e6).round();
        if us.is_finite() && us > 0.0 {
            START_US.saturating_add(us as u64)
        } else {
            START_US
        }
    }

    /// Add a logged string at model time `t_s` \[s\] (a crash, a divergence).
    ///
    /// # Errors
    /// [`SimError::Io`] for a text over 65000 bytes.
    pub fn message(&mut self, level: LogLevel, t_s: f64, text: &str) -> Result<(), SimError> {
        self.writer
            .log_message(level, None, Self::timestamp_us(t_s), text)
            .map_err(err)
    }

    /// Rows taken so far.
    #[must_use]
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Model time of the last row taken \[s\] (0 before the first).
    #[must_use]
    pub fn last_t_s(&self) -> f64 {
        self.last_t_s
    }

    /// The ULog file's bytes.
    ///
    /// # Errors
    /// [`SimError::Io`] if a message does not fit (not expected for the schema).
    pub fn to_bytes(&self) -> Result<Vec<u8>, SimError> {
        self.writer.to_bytes().map_err(err)
    }

    /// Whether the lowest contact point is on the ground plane, and whether the
    /// vehicle is landed (on it and slower than [`LANDED_SPEED_M_S`]).
    fn contact(&self, z: f64, q: [f64; 4], v: [f64; 3]) -> (bool, bool) {
        if !self.ground {
            return (false, false);
        }
        let r = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let lowest = self
            .contact_frd_m
            .iter()
            .map(|p| (r * p).z)
            .fold(0.0_f64, f64::max);
        let touching = z + lowest >= -CONTACT_TOLERANCE_M;
        let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        (touching, touching && speed < LANDED_SPEED_M_S)
    }

    fn push_row(&mut self, row: &[f64]) -> Result<(), SimError> {
        let ts = Self::timestamp_us(row[0]);
        let tsf = ts as f64;
        let g = self.groups;
        let grp = |start: Option<usize>, k: usize| start.map_or(f64::NAN, |i| row[i + k]);
        let (x, y, z, vx, vy, vz) = (row[1], row[2], row[3], row[4], row[5], row[6]);
        let q = [row[7], row[8], row[9], row[10]];
        let yaw = row[13];
        let flag = |ok: bool| if ok { 1.0 } else { 0.0 };
        let ids = self.ids;
        let w = &mut self.writer;
        w.push(ids.attitude, ts, &[tsf, q[0], q[1], q[2], q[3]])
            .map_err(err)?;
        w.push(ids.rates, ts, &[tsf, row[14], row[15], row[16]])
            .map_err(err)?;
        let ground = self.ground;
        w.push(
            ids.local,
            ts,
            &[
                tsf,
                flag(x.is_finite() && y.is_finite()),
                flag(z.is_finite()),
                flag(vx.is_finite() && vy.is_finite()),
                flag(vz.is_finite()),
                x,
                y,
                z,
                vx,
                vy,
                vz,
                vz,
                yaw,
                0.0,
                0.0,
                flag(ground),
                if ground { -z } else { f64::NAN },
            ],
        )
        .map_err(err)?;
        let pos = [grp(g.pose_sp, 0), grp(g.pose_sp, 1), grp(g.pose_sp, 2)];
        let yaw_sp = grp(g.pose_sp, 3);
        let vel = [
            grp(g.velocity_sp, 0),
            grp(g.velocity_sp, 1),
            grp(g.velocity_sp, 2),
        ];
        let yawspeed = grp(g.velocity_sp, 3);
        if let Some(id) = ids.local_sp {
            let v = [
                pos[0], pos[1], pos[2], yaw_sp, yawspeed, vel[0], vel[1], vel[2],
            ];
            w.push(id, ts, &v).map_err(err)?;
        }
        if let Some(id) = ids.trajectory {
            let v = [
                pos[0], pos[1], pos[2], vel[0], vel[1], vel[2], yaw_sp, yawspeed,
            ];
            w.push(id, ts, &v).map_err(err)?;
        }
        let thrust = thrust_body(grp(g.attitude_sp, 0), self.max_thrust_n);
        if let Some(id) = ids.attitude_sp {
            let q_d = quat_zyx(grp(g.attitude_sp, 1), grp(g.attitude_sp, 2), yaw_sp);
            let v = [
                q_d[0], q_d[1], q_d[2], q_d[3], thrust[0], thrust[1], thrust[2],
            ];
            w.push(id, ts, &v).map_err(err)?;
        }
        if let Some(id) = ids.rates_sp {
            let v = [
                grp(g.rate_sp, 0),
                grp(g.rate_sp, 1),
                grp(g.rate_sp, 2),
                thrust[0],
                thrust[1],
                thrust[2],
            ];
            w.push(id, ts, &v).map_err(err)?;
        }
        if let Some(id) = ids.outputs {
            let n = self.n_rotors.min(N_OUTPUTS);
            let mut v = [0.0; N_OUTPUTS + 1];
            v[0] = n as f64;
            v[1..=n].copy_from_slice(&row[g.omega_cmd..g.omega_cmd + n]);
            w.push(id, ts, &v).map_err(err)?;
        }
        let (touching, landed) = self.contact(z, q, [vx, vy, vz]);
        if self.takeoff_us == 0 && !landed {
            self.takeoff_us = ts;
        }
        let periodic = ts >= self.next_status_us;
        if periodic {
            let v = [
                START_US as f64,
                self.takeoff_us as f64,
                ARMING_STATE_ARMED,
                START_US as f64,
                NAVIGATION_STATE_OFFBOARD,
                NAVIGATION_STATE_OFFBOARD,
                VEHICLE_TYPE_ROTARY_WING,
                0.0,
                self.system_type,
            ];
            self.writer.push(ids.status, ts, &v).map_err(err)?;
        }
        if periodic || self.landed != Some(landed) {
            let v = [flag(touching), flag(landed), flag(landed)];
            self.writer.push(ids.land, ts, &v).map_err(err)?;
            self.landed = Some(landed);
        }
        if periodic {
            self.next_status_us = ts.saturating_add(STATUS_PERIOD_US);
        }
        Ok(())
    }
}

/// `thrust_body` of a collective thrust `thrust_n` \[N\] along −z_body, normalised by
/// the vehicle's maximum thrust (PX4's `[-1, 1]` thrust command).
fn thrust_body(thrust_n: f64, max_thrust_n: f64) -> [f64; 3] {
    if thrust_n.is_finite() && max_thrust_n > 0.0 {
        [0.0, 0.0, -thrust_n / max_thrust_n]
    } else {
        [f64::NAN; 3]
    }
}

/// `q_ned_from_frd` `[w, x, y, z]` of Euler ZYX angles \[rad\]; NaN if any is not finite.
fn quat_zyx(roll: f64, pitch: f64, yaw: f64) -> [f64; 4] {
    if !(roll.is_finite() && pitch.is_finite() && yaw.is_finite()) {
        return [f64::NAN; 4];
    }
    let q = UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    [q.w, q.i, q.j, q.k]
}

impl LogSink for UlogExport {
    fn push(&mut self, row: &[f64]) -> Result<(), SimError> {
        if row.len() != self.width {
            return Err(SimError::Io {
                path: "ULog export".into(),
                message: format!(
                    "row has {} values, the log has {} columns",
                    row.len(),
                    self.width
                ),
            });
        }
        self.push_row(row)?;
        self.rows += 1;
        self.last_t_s = row[0];
        Ok(())
    }
}

#[cfg(test)]
mod tests;
