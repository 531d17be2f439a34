//! MAVLink messages in, the autopilot's requests and the replies out.
//!
//! [`Endpoint::handle`] takes one received message and returns what to do: messages
//! to send (COMMAND_ACK with MAV_RESULT and a STATUSTEXT for every refusal,
//! PARAM_VALUE, mission-protocol messages) and possibly a new controller
//! configuration (a changed gain). Nothing here touches a socket, so every path is
//! tested with messages built in the test. Out-of-range input (NaN setpoints, a
//! take-off below home, a mode number PX4 does not have) is refused with the reason
//! and never reaches the autopilot; messages for another system are ignored.
//!
//! Commands (COMMAND_LONG and COMMAND_INT, PX4's meaning of the parameters):
//! `COMPONENT_ARM_DISARM` (p1 1/0, p2 21196 forces), `NAV_TAKEOFF` (p7 altitude AMSL,
//! NaN → `MIS_TAKEOFF_ALT`), `NAV_LAND`, `NAV_RETURN_TO_LAUNCH`, `DO_SET_MODE` (p1
//! with MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, p2 main mode, p3 sub-mode),
//! `MISSION_START`, `SET_MESSAGE_INTERVAL`, `REQUEST_MESSAGE`,
//! `REQUEST_AUTOPILOT_CAPABILITIES`; any other is answered MAV_RESULT_UNSUPPORTED.

// Older ground stations (pymavlink scripts, QGroundControl's fallbacks) still send the
// superseded messages and frame names; they are accepted beside their replacements.
#![allow(deprecated)]

use std::sync::Arc;

use mavlink::MavHeader;
use mavlink::dialects::common::{
    COMMAND_ACK_DATA, MavCmd, MavFrame, MavMessage, MavModeFlag, MavResult, MavSeverity,
    PositionTargetTypemask, STATUSTEXT_DATA,
};
use nalgebra::Vector3;
use rotorlab_sim::controllers::ControllerConfig;

use super::autopilot::{Autopilot, PositionTarget, Refusal, Request, VehicleView};
use super::mission_proto::MissionTransfer;
use super::modes::FlightMode;
use super::sticks::{RcMap, from_manual_control};
use super::telemetry::Intervals;
use crate::frames::Home;

/// MAVLink's magic number in COMMAND_ARM_DISARM p2 that forces a disarm in flight.
pub const FORCE_DISARM: f32 = 21196.0;

/// What handling a message asks the caller to do.
#[derive(Debug, Clone)]
pub enum Effect {
    /// Send this message to the ground station.
    Send(Box<MavMessage>),
    /// Fly a controller built from this configuration from now on.
    Controller(Arc<dyn ControllerConfig>),
    /// Send the message with this id once now (REQUEST_MESSAGE).
    SendOnce(u32),
    /// Tell the ground station (STATUSTEXT, in 50-byte chunks when longer).
    Text {
        /// The text.
        text: String,
        /// A warning rather than information.
        warning: bool,
    },
}

impl Effect {
    /// Send `m`.
    #[must_use]
    pub fn send(m: MavMessage) -> Self {
        Self::Send(Box::new(m))
    }

    /// Tell the ground station `text`.
    #[must_use]
    pub fn text(text: impl Into<String>, warning: bool) -> Self {
        Self::Text {
            text: text.into(),
            warning,
        }
    }
}

/// Counts of what the endpoint received, for the end-of-run report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    /// Messages handled.
    pub received: u64,
    /// Requests refused (NACKed) or setpoints rejected.
    pub refused: u64,
    /// Messages for another system, or of a kind the endpoint does not use.
    pub ignored: u64,
}

/// The vehicle side of the MAVLink link.
#[derive(Debug)]
pub struct Endpoint {
    /// The flight-mode machine.
    pub autopilot: Autopilot,
    /// The home (origin of the local NED frame).
    pub home: Home,
    /// This vehicle's MAVLink system id.
    pub system_id: u8,
    /// The controller configuration flown (its gains are parameters).
    pub controller: Arc<dyn ControllerConfig>,
    /// Telemetry rates.
    pub intervals: Intervals,
    /// The RC override channel map.
    pub rc: RcMap,
    /// The mission upload or download under way.
    pub(super) transfer: MissionTransfer,
    /// The ground station's system and component, once heard.
    pub gcs: Option<(u8, u8)>,
    /// Counters.
    pub counters: Counters,
}

impl Endpoint {
    /// An endpoint for `autopilot` flying `controller`, at `home`, as system 1.
    #[must_use]
    pub fn new(autopilot: Autopilot, home: Home, controller: Arc<dyn ControllerConfig>) -> Self {
        Self {
            autopilot,
            home,
            system_id: 1,
            controller,
            intervals: Intervals::default(),
            rc: RcMap::default(),
            transfer: MissionTransfer::default(),
            gcs: None,
            counters: Counters::default(),
        }
    }

    /// The STATUSTEXT messages of `text`: one when it fits in 50 bytes, else 50-byte
    /// chunks sharing a non-zero `id` with `chunk_seq` 0, 1, ... (MAVLink 2's long
    /// status texts; the last chunk is shorter than 50 bytes or followed by an
    /// empty one, so the receiver knows it is the end).
    #[must_use]
    pub fn status_texts(text: &str, warning: bool, id: u16) -> Vec<MavMessage> {
        let severity = if warning {
            MavSeverity::MAV_SEVERITY_WARNING
        } else {
            MavSeverity::MAV_SEVERITY_INFO
        };
        let bytes = text.as_bytes();
        let one = |chunk: &[u8], id: u16, seq: u8| {
            let mut data = [0u8; 50];
            data[..chunk.len()].copy_from_slice(chunk);
            MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity,
                text: data.into(),
                id,
                chunk_seq: seq,
            })
        };
        if bytes.len() <= 50 {
            return vec![one(bytes, 0, 0)];
        }
        let mut out: Vec<MavMessage> = bytes
            .chunks(50)
            .take(255)
            .enumerate()
            .map(|(k, c)| one(c, id.max(1), u8::try_from(k).unwrap_or(u8::MAX)))
            .collect();
        if bytes.len().is_multiple_of(50) && out.len() < 255 {
            out.push(one(
                &[],
                id.max(1),
                u8::try_from(out.len()).unwrap_or(u8::MAX),
            ));
        }
        out
    }

    fn ack(&self, h: &MavHeader, command: MavCmd, result: MavResult) -> Effect {
        Effect::Send(Box::new(MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
            command,
            result,
            target_system: sender(h).0,
            target_component: h.component_id,
            ..Default::default()
        })))
    }

    /// The effects of a refused request: a NACK and the reason as STATUSTEXT.
    fn refuse(&mut self, h: &MavHeader, command: MavCmd, r: &Refusal) -> Vec<Effect> {
        self.counters.refused += 1;
        let (result, text) = match r {
            Refusal::NotNow(t) => (MavResult::MAV_RESULT_TEMPORARILY_REJECTED, t),
            Refusal::Denied(t) => (MavResult::MAV_RESULT_DENIED, t),
        };
        vec![
            self.ack(h, command, result),
            Effect::text(text.clone(), true),
        ]
    }

    /// Handle one message received from `h` with the vehicle's present state.
    pub fn handle(&mut self, h: &MavHeader, msg: &MavMessage, now: &VehicleView) -> Vec<Effect> {
        self.counters.received += 1;
        if let Some(target) = target_system(msg)
            && target != 0
            && target != u32::from(self.system_id)
        {
            self.counters.ignored += 1;
            return Vec::new();
        }
        match msg {
            MavMessage::HEARTBEAT(_) => {
                self.gcs = Some(sender(h));
                Vec::new()
            }
            MavMessage::COMMAND_LONG(c) => {
                let p = [
                    c.param1, c.param2, c.param3, c.param4, c.param5, c.param6, c.param7,
                ];
                self.command(h, c.command, p, now)
            }
            MavMessage::COMMAND_INT(c) => {
                let p = [
                    c.param1, c.param2, c.param3, c.param4, c.x as f32, c.y as f32, c.z,
                ];
                self.command(h, c.command, p, now)
            }
            MavMessage::SET_MODE(m) => {
                if !m
                    .base_mode
                    .contains(MavModeFlag::MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
                {
                    self.counters.refused += 1;
                    return vec![Effect::text(
                        "SET_MODE refused: only custom (PX4) modes",
                        true,
                    )];
                }
                match FlightMode::from_custom_mode(m.custom_mode) {
                    Some(mode) => self.request_quiet(Request::SetMode(mode), now),
                    None => {
                        self.counters.refused += 1;
                        vec![Effect::text(
                            format!("SET_MODE refused: no mode {:#x}", m.custom_mode),
                            true,
                        )]
                    }
                }
            }
            MavMessage::SET_POSITION_TARGET_LOCAL_NED(s) => match position_target(s, now) {
                Ok(t) => {
                    let _ = self.autopilot.request(Request::Target(t), now);
                    Vec::new()
                }
                Err(reason) => {
                    self.counters.refused += 1;
                    vec![Effect::text(&reason, true)]
                }
            },
            MavMessage::MANUAL_CONTROL(m) => {
                let s = from_manual_control(m.x, m.y, m.z, m.r);
                self.request_quiet(Request::Sticks(s), now)
            }
            MavMessage::RC_CHANNELS_OVERRIDE(r) => {
                self.rc.throttle_us.1 = self.autopilot.params.rc_throttle_trim_us;
                let s = self
                    .rc
                    .sticks([r.chan1_raw, r.chan2_raw, r.chan3_raw, r.chan4_raw]);
                self.request_quiet(Request::Sticks(s), now)
            }
            MavMessage::PARAM_REQUEST_LIST(_)
            | MavMessage::PARAM_REQUEST_READ(_)
            | MavMessage::PARAM_SET(_) => self.param_message(msg),
            MavMessage::MISSION_COUNT(_)
            | MavMessage::MISSION_ITEM_INT(_)
            | MavMessage::MISSION_ITEM(_)
            | MavMessage::MISSION_REQUEST_LIST(_)
            | MavMessage::MISSION_REQUEST_INT(_)
            | MavMessage::MISSION_REQUEST(_)
            | MavMessage::MISSION_ACK(_)
            | MavMessage::MISSION_CLEAR_ALL(_)
            | MavMessage::MISSION_SET_CURRENT(_) => self.mission_message(h, msg),
            _ => {
                self.counters.ignored += 1;
                Vec::new()
            }
        }
    }

    /// Handle every MAVLink frame in `bytes` (a datagram, or a chunk of a stream):
    /// frames that do not parse — a wrong CRC, a truncated frame, an unknown message —
    /// are skipped (the reader resynchronises on the next start byte); the effects of
    /// the others, in order.
    pub fn handle_bytes(&mut self, bytes: &[u8], now: &VehicleView) -> Vec<Effect> {
        let mut reader = mavlink::MavlinkReader::new(bytes);
        let mut out = Vec::new();
        loop {
            match reader.read_any_message::<MavMessage>() {
                Ok((h, m)) => out.extend(self.handle(&h, &m, now)),
                Err(mavlink::error::MessageReadError::Io(_)) => return out,
                Err(_) => self.counters.ignored += 1,
            }
        }
    }

    /// A request whose refusal is told by STATUSTEXT only (no command to ACK).
    fn request_quiet(&mut self, r: Request, now: &VehicleView) -> Vec<Effect> {
        match self.autopilot.request(r, now) {
            Ok(()) => Vec::new(),
            Err(Refusal::NotNow(t) | Refusal::Denied(t)) => {
                self.counters.refused += 1;
                vec![Effect::text(&t, true)]
            }
        }
    }

    fn command(
        &mut self,
        h: &MavHeader,
        cmd: MavCmd,
        p: [f32; 7],
        now: &VehicleView,
    ) -> Vec<Effect> {
        use MavCmd as C;
        let request = match cmd {
            C::MAV_CMD_COMPONENT_ARM_DISARM => match p[0] {
                1.0 => Ok(Request::Arm),
                0.0 => Ok(Request::Disarm {
                    force: p[1] == FORCE_DISARM,
                }),
                v => Err(Refusal::Denied(format!(
                    "arm/disarm refused: param1 {v} is not 0 or 1"
                ))),
            },
            C::MAV_CMD_NAV_TAKEOFF => {
                if p[6].is_nan() {
                    Ok(Request::Takeoff { alt_m: None })
                } else {
                    // PX4: param7 is the altitude AMSL.
                    let rel = f64::from(p[6]) - self.home.origin().alt_m;
                    if rel.is_finite() && rel > 0.0 {
                        Ok(Request::Takeoff { alt_m: Some(rel) })
                    } else {
                        Err(Refusal::Denied(format!(
                            "takeoff refused: {} m AMSL is not above home ({:.1} m)",
                            p[6],
                            self.home.origin().alt_m
                        )))
                    }
                }
            }
            C::MAV_CMD_NAV_LAND => Ok(Request::SetMode(FlightMode::Land)),
            C::MAV_CMD_NAV_RETURN_TO_LAUNCH => Ok(Request::SetMode(FlightMode::ReturnToLaunch)),
            C::MAV_CMD_DO_SET_MODE => do_set_mode(p),
            C::MAV_CMD_MISSION_START => Ok(Request::MissionStart),
            C::MAV_CMD_SET_MESSAGE_INTERVAL => {
                let ok = self.intervals.set(p[0], p[1]);
                let r = if ok {
                    MavResult::MAV_RESULT_ACCEPTED
                } else {
                    MavResult::MAV_RESULT_DENIED
                };
                return vec![self.ack(h, cmd, r)];
            }
            C::MAV_CMD_REQUEST_MESSAGE | C::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => {
                let id = if cmd == C::MAV_CMD_REQUEST_MESSAGE {
                    p[0]
                } else {
                    148.0
                };
                if !(id.is_finite() && id >= 0.0 && Intervals::can_send(id as u32)) {
                    return vec![self.ack(h, cmd, MavResult::MAV_RESULT_DENIED)];
                }
                return vec![
                    self.ack(h, cmd, MavResult::MAV_RESULT_ACCEPTED),
                    Effect::SendOnce(id as u32),
                ];
            }
            _ => {
                self.counters.refused += 1;
                return vec![self.ack(h, cmd, MavResult::MAV_RESULT_UNSUPPORTED)];
            }
        };
        match request.and_then(|r| self.autopilot.request(r, now)) {
            Ok(()) => vec![self.ack(h, cmd, MavResult::MAV_RESULT_ACCEPTED)],
            Err(r) => self.refuse(h, cmd, &r),
        }
    }
}

/// The mode of DO_SET_MODE's parameters (custom modes only, integral numbers).
fn do_set_mode(p: [f32; 7]) -> Result<Request, Refusal> {
    let base = p[0];
    if !(base.is_finite() && base.fract() == 0.0 && (base as u32) & 1 == 1) {
        return Err(Refusal::Denied(
            "mode refused: param1 must have MAV_MODE_FLAG_CUSTOM_MODE_ENABLED".into(),
        ));
    }
    let int = |v: f32| {
        (v.is_finite() && v.fract() == 0.0 && (0.0..=255.0).contains(&v)).then_some(v as u8)
    };
    match (int(p[1]), int(p[2])) {
        (Some(m), Some(s)) => FlightMode::from_px4(m, s)
            .map(Request::SetMode)
            .ok_or_else(|| Refusal::Denied(format!("mode refused: no PX4 mode {m}/{s}"))),
        _ => Err(Refusal::Denied(format!(
            "mode refused: main {} / sub {} are not mode numbers",
            p[1], p[2]
        ))),
    }
}

/// The sender's system and component ids (a system id beyond 255, possible in the
/// crate's header type, is kept as 255).
#[must_use]
pub fn sender(h: &MavHeader) -> (u8, u8) {
    (u8::try_from(h.system_id).unwrap_or(u8::MAX), h.component_id)
}

/// The target system of a message that has one.
fn target_system(msg: &MavMessage) -> Option<u32> {
    use mavlink::Message;
    msg.target_system_id().map(u32::from)
}

/// The setpoint of SET_POSITION_TARGET_LOCAL_NED, refused with a reason when a used
/// field is not finite or the frame is not a local NED one.
///
/// Frames: LOCAL_NED (1) as given; LOCAL_OFFSET_NED (7) position relative to the
/// vehicle; BODY_NED (8) velocity and acceleration in the heading frame;
/// BODY_OFFSET_NED (9) both, position relative to the vehicle in the heading frame.
///
/// # Errors
/// The one-line reason.
pub fn position_target(
    s: &mavlink::dialects::common::SET_POSITION_TARGET_LOCAL_NED_DATA,
    now: &VehicleView,
) -> Result<PositionTarget, String> {
    type M = PositionTargetTypemask;
    let m = s.type_mask;
    let use3 =
        |a: M, b: M, c: M, x: [f32; 3], what: &str| -> Result<Option<Vector3<f64>>, String> {
            let used = [!m.contains(a), !m.contains(b), !m.contains(c)];
            if used.iter().all(|u| !u) {
                return Ok(None);
            }
            if !used.iter().all(|u| *u) {
                return Err(format!(
                    "setpoint refused: {what} must be given on all three axes or none"
                ));
            }
            if x.iter().any(|v| !v.is_finite()) {
                return Err(format!("setpoint refused: {what} is not finite"));
            }
            Ok(Some(Vector3::new(
                f64::from(x[0]),
                f64::from(x[1]),
                f64::from(x[2]),
            )))
        };
    let mut p = use3(
        M::POSITION_TARGET_TYPEMASK_X_IGNORE,
        M::POSITION_TARGET_TYPEMASK_Y_IGNORE,
        M::POSITION_TARGET_TYPEMASK_Z_IGNORE,
        [s.x, s.y, s.z],
        "position",
    )?;
    let mut v = use3(
        M::POSITION_TARGET_TYPEMASK_VX_IGNORE,
        M::POSITION_TARGET_TYPEMASK_VY_IGNORE,
        M::POSITION_TARGET_TYPEMASK_VZ_IGNORE,
        [s.vx, s.vy, s.vz],
        "velocity",
    )?;
    let mut a = use3(
        M::POSITION_TARGET_TYPEMASK_AX_IGNORE,
        M::POSITION_TARGET_TYPEMASK_AY_IGNORE,
        M::POSITION_TARGET_TYPEMASK_AZ_IGNORE,
        [s.afx, s.afy, s.afz],
        "acceleration",
    )?;
    let scalar = |ignore: M, x: f32, what: &str| -> Result<Option<f64>, String> {
        if m.contains(ignore) {
            Ok(None)
        } else if x.is_finite() {
            Ok(Some(f64::from(x)))
        } else {
            Err(format!("setpoint refused: {what} is not finite"))
        }
    };
    let yaw = scalar(M::POSITION_TARGET_TYPEMASK_YAW_IGNORE, s.yaw, "yaw")?;
    let yaw_rate = scalar(
        M::POSITION_TARGET_TYPEMASK_YAW_RATE_IGNORE,
        s.yaw_rate,
        "yaw rate",
    )?;
    if p.is_none() && v.is_none() && a.is_none() && yaw.is_none() && yaw_rate.is_none() {
        return Err("setpoint refused: the type mask ignores every field".into());
    }
    if p.is_none() && v.is_none() && a.is_some() {
        return Err("setpoint refused: acceleration alone is not flown".into());
    }
    let (sn, cs) = now.yaw_rad.sin_cos();
    let heading = |x: Vector3<f64>| Vector3::new(cs * x.x - sn * x.y, sn * x.x + cs * x.y, x.z);
    match s.coordinate_frame {
        MavFrame::MAV_FRAME_LOCAL_NED => {}
        MavFrame::MAV_FRAME_LOCAL_OFFSET_NED => p = p.map(|x| now.p_ned + x),
        MavFrame::MAV_FRAME_BODY_NED => {
            v = v.map(heading);
            a = a.map(heading);
        }
        MavFrame::MAV_FRAME_BODY_OFFSET_NED => {
            p = p.map(|x| now.p_ned + heading(x));
            v = v.map(heading);
            a = a.map(heading);
        }
        f => {
            return Err(format!(
                "setpoint refused: frame {f:?} is not a local NED frame"
            ));
        }
    }
    if let Some(x) = p
        && x.norm() > 1.0e5
    {
        return Err(format!(
            "setpoint refused: position {:.0} m from home is too far",
            x.norm()
        ));
    }
    Ok(PositionTarget {
        p_ned: p,
        v_ned: v,
        a_ned: a,
        yaw_rad: yaw,
        yaw_rate_rad_s: yaw_rate,
    })
}
