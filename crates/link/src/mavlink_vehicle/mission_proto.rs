//! MAVLink's mission protocol on the endpoint (upload, download, clear, set current).
//!
//! Upload: MISSION_COUNT → the vehicle asks MISSION_REQUEST_INT for each `seq` in
//! turn → MISSION_ITEM_INT (or the older MISSION_ITEM) → MISSION_ACK(ACCEPTED) after
//! the last, when the new mission replaces the old one. An item out of sequence is
//! asked for again; an item the vehicle cannot fly ends the upload with
//! MISSION_ACK(UNSUPPORTED / INVALID) and a STATUSTEXT; a new MISSION_COUNT restarts.
//! A stalled upload is asked again by [`Endpoint::mission_retry`].
//! Only the plain mission type is kept (fence and rally plans are refused).
//!
//! Items: NAV_WAYPOINT, NAV_TAKEOFF, NAV_LAND, NAV_RETURN_TO_LAUNCH in the frames
//! GLOBAL(_INT), GLOBAL_RELATIVE_ALT(_INT) (degrees·1e7 in the _INT message) and
//! LOCAL_NED (metres; ·1e4 in MISSION_ITEM_INT), converted to local NED about home.

// Older ground stations (pymavlink scripts, QGroundControl's fallbacks) still send the
// superseded messages and frame names; they are accepted beside their replacements.
#![allow(deprecated)]

use mavlink::MavHeader;
use mavlink::dialects::common::{
    MISSION_ACK_DATA, MISSION_COUNT_DATA, MISSION_ITEM_INT_DATA, MISSION_REQUEST_INT_DATA, MavCmd,
    MavFrame, MavMessage, MavMissionResult, MavMissionType,
};
use nalgebra::Vector3;

use super::mission::{MAX_ITEMS, MissionItem};
use super::protocol::{Effect, Endpoint};
use crate::frames::Geodetic;

/// Seconds (wall clock) after which a stalled upload's request is sent again, and
/// how many times.
pub const RETRY_S: f64 = 1.0;
/// Requests sent for one item before the upload is abandoned.
pub const MAX_TRIES: u32 = 5;

/// An upload under way.
#[derive(Debug, Clone, Default)]
pub struct MissionTransfer {
    upload: Option<Upload>,
}

#[derive(Debug, Clone)]
struct Upload {
    count: u16,
    items: Vec<MissionItem>,
    from: (u8, u8),
    asked_at_s: f64,
    tries: u32,
}

fn ack(to: (u8, u8), result: MavMissionResult) -> Effect {
    Effect::send(MavMessage::MISSION_ACK(MISSION_ACK_DATA {
        target_system: to.0,
        target_component: to.1,
        mavtype: result,
        ..Default::default()
    }))
}

fn request(to: (u8, u8), seq: u16) -> Effect {
    Effect::send(MavMessage::MISSION_REQUEST_INT(MISSION_REQUEST_INT_DATA {
        seq,
        target_system: to.0,
        target_component: to.1,
        mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
    }))
}

/// A received item's fields, from MISSION_ITEM_INT or MISSION_ITEM.
struct ItemFields {
    seq: u16,
    command: MavCmd,
    frame: MavFrame,
    params: [f32; 4],
    /// Latitude and longitude \[deg\] or north and east \[m\].
    xy: [f64; 2],
    z: f32,
    mission_type: MavMissionType,
}

impl Endpoint {
    pub(super) fn mission_message(&mut self, h: &MavHeader, msg: &MavMessage) -> Vec<Effect> {
        let from = super::protocol::sender(h);
        match msg {
            MavMessage::MISSION_COUNT(c) => {
                if c.mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
                    return vec![ack(from, MavMissionResult::MAV_MISSION_UNSUPPORTED)];
                }
                if usize::from(c.count) > MAX_ITEMS {
                    self.counters.refused += 1;
                    return vec![
                        ack(from, MavMissionResult::MAV_MISSION_NO_SPACE),
                        Effect::text(
                            format!("mission refused: {} items, at most {MAX_ITEMS}", c.count),
                            true,
                        ),
                    ];
                }
                if c.count == 0 {
                    self.autopilot.set_mission(Vec::new());
                    return vec![ack(from, MavMissionResult::MAV_MISSION_ACCEPTED)];
                }
                self.transfer.upload = Some(Upload {
                    count: c.count,
                    items: Vec::with_capacity(usize::from(c.count)),
                    from,
                    asked_at_s: f64::NAN,
                    tries: 1,
                });
                vec![request(from, 0)]
            }
            MavMessage::MISSION_ITEM_INT(i) => {
                let local = i.frame == MavFrame::MAV_FRAME_LOCAL_NED;
                let scale = if local { 1e-4 } else { 1e-7 };
                self.mission_item(ItemFields {
                    seq: i.seq,
                    command: i.command,
                    frame: i.frame,
                    params: [i.param1, i.param2, i.param3, i.param4],
                    xy: [f64::from(i.x) * scale, f64::from(i.y) * scale],
                    z: i.z,
                    mission_type: i.mission_type,
                })
            }
            MavMessage::MISSION_ITEM(i) => self.mission_item(ItemFields {
                seq: i.seq,
                command: i.command,
                frame: i.frame,
                params: [i.param1, i.param2, i.param3, i.param4],
                xy: [f64::from(i.x), f64::from(i.y)],
                z: i.z,
                mission_type: i.mission_type,
            }),
            MavMessage::MISSION_REQUEST_LIST(r) => {
                let n = if r.mission_type == MavMissionType::MAV_MISSION_TYPE_MISSION {
                    self.autopilot.mission().items().len()
                } else {
                    0
                };
                vec![Effect::send(MavMessage::MISSION_COUNT(
                    MISSION_COUNT_DATA {
                        count: u16::try_from(n).unwrap_or(u16::MAX),
                        target_system: from.0,
                        target_component: from.1,
                        mission_type: r.mission_type,
                        ..Default::default()
                    },
                ))]
            }
            MavMessage::MISSION_REQUEST_INT(r) => self.send_item(from, r.seq),
            MavMessage::MISSION_REQUEST(r) => self.send_item(from, r.seq),
            MavMessage::MISSION_CLEAR_ALL(_) => {
                self.autopilot.set_mission(Vec::new());
                self.transfer.upload = None;
                vec![ack(from, MavMissionResult::MAV_MISSION_ACCEPTED)]
            }
            MavMessage::MISSION_SET_CURRENT(s) => match self.autopilot.set_current_item(s.seq) {
                Ok(()) => Vec::new(),
                Err(_) => {
                    self.counters.refused += 1;
                    vec![Effect::text(format!("no mission item {}", s.seq), true)]
                }
            },
            // The end of a download: nothing to do.
            _ => Vec::new(),
        }
    }

    fn mission_item(&mut self, f: ItemFields) -> Vec<Effect> {
        let Some(up) = self.transfer.upload.as_mut() else {
            self.counters.ignored += 1;
            return Vec::new();
        };
        if f.mission_type != MavMissionType::MAV_MISSION_TYPE_MISSION {
            return Vec::new();
        }
        let expected = u16::try_from(up.items.len()).unwrap_or(u16::MAX);
        if f.seq != expected {
            return vec![request(up.from, expected)];
        }
        let from = up.from;
        let item = match item_from(&f, self) {
            Ok(item) => item,
            Err((result, reason)) => {
                self.transfer.upload = None;
                self.counters.refused += 1;
                return vec![ack(from, result), Effect::text(&reason, true)];
            }
        };
        let Some(up) = self.transfer.upload.as_mut() else {
            return Vec::new();
        };
        up.items.push(item);
        up.tries = 1;
        up.asked_at_s = f64::NAN;
        if up.items.len() < usize::from(up.count) {
            let next = u16::try_from(up.items.len()).unwrap_or(u16::MAX);
            return vec![request(from, next)];
        }
        let items = std::mem::take(&mut up.items);
        self.transfer.upload = None;
        let n = items.len();
        self.autopilot.set_mission(items);
        vec![
            ack(from, MavMissionResult::MAV_MISSION_ACCEPTED),
            Effect::text(format!("mission of {n} items accepted"), false),
        ]
    }

    /// Ask again for the item a stalled upload waits for (call every step with the
    /// wall-clock time \[s\]); abandon it after [`MAX_TRIES`].
    pub fn mission_retry(&mut self, wall_s: f64) -> Vec<Effect> {
        let Some(up) = self.transfer.upload.as_mut() else {
            return Vec::new();
        };
        if up.asked_at_s.is_nan() {
            up.asked_at_s = wall_s;
            return Vec::new();
        }
        if wall_s - up.asked_at_s < RETRY_S {
            return Vec::new();
        }
        let from = up.from;
        if up.tries >= MAX_TRIES {
            self.transfer.upload = None;
            return vec![
                ack(from, MavMissionResult::MAV_MISSION_OPERATION_CANCELLED),
                Effect::text("mission upload timed out", true),
            ];
        }
        up.tries += 1;
        up.asked_at_s = wall_s;
        let seq = u16::try_from(up.items.len()).unwrap_or(u16::MAX);
        vec![request(from, seq)]
    }

    fn send_item(&mut self, to: (u8, u8), seq: u16) -> Vec<Effect> {
        let Some(item) = self
            .autopilot
            .mission()
            .items()
            .get(usize::from(seq))
            .copied()
        else {
            return vec![ack(to, MavMissionResult::MAV_MISSION_INVALID_SEQUENCE)];
        };
        let frame = MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT;
        let (command, p, alt, p4) = match item {
            MissionItem::Waypoint { p_ned, yaw_rad } => (
                MavCmd::MAV_CMD_NAV_WAYPOINT,
                p_ned,
                -p_ned.z,
                yaw_rad.map_or(f32::NAN, |y| y.to_degrees() as f32),
            ),
            MissionItem::Takeoff { alt_m } => (
                MavCmd::MAV_CMD_NAV_TAKEOFF,
                Vector3::zeros(),
                alt_m,
                f32::NAN,
            ),
            MissionItem::Land { ne_m } => {
                let [n, e] = ne_m.unwrap_or([0.0, 0.0]);
                (
                    MavCmd::MAV_CMD_NAV_LAND,
                    Vector3::new(n, e, 0.0),
                    0.0,
                    f32::NAN,
                )
            }
            MissionItem::ReturnToLaunch => (
                MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH,
                Vector3::zeros(),
                0.0,
                f32::NAN,
            ),
        };
        let g = self.home.geodetic_from_ned(&p);
        vec![Effect::send(MavMessage::MISSION_ITEM_INT(
            MISSION_ITEM_INT_DATA {
                param4: p4,
                x: (g.lat_deg * 1e7).round() as i32,
                y: (g.lon_deg * 1e7).round() as i32,
                z: alt as f32,
                seq,
                command,
                target_system: to.0,
                target_component: to.1,
                frame,
                current: u8::from(usize::from(seq) == self.autopilot.mission().current()),
                autocontinue: 1,
                mission_type: MavMissionType::MAV_MISSION_TYPE_MISSION,
                ..Default::default()
            },
        ))]
    }
}

/// The mission item of received fields, or the ACK result and the reason.
fn item_from(f: &ItemFields, ep: &Endpoint) -> Result<MissionItem, (MavMissionResult, String)> {
    use MavFrame as F;
    let seq = f.seq;
    let err = move |r: MavMissionResult, why: String| (r, format!("mission item {seq}: {why}"));
    let home = ep.home.origin();
    let z = f64::from(f.z);
    let point = || -> Result<Vector3<f64>, String> {
        if !(f.xy[0].is_finite() && f.xy[1].is_finite() && z.is_finite()) {
            return Err("coordinates are not finite".into());
        }
        match f.frame {
            F::MAV_FRAME_LOCAL_NED => Ok(Vector3::new(f.xy[0], f.xy[1], z)),
            F::MAV_FRAME_GLOBAL_RELATIVE_ALT | F::MAV_FRAME_GLOBAL_RELATIVE_ALT_INT => {
                Ok(ep.home.ned_from_geodetic(&Geodetic {
                    lat_deg: f.xy[0],
                    lon_deg: f.xy[1],
                    alt_m: home.alt_m + z,
                }))
            }
            F::MAV_FRAME_GLOBAL | F::MAV_FRAME_GLOBAL_INT => {
                Ok(ep.home.ned_from_geodetic(&Geodetic {
                    lat_deg: f.xy[0],
                    lon_deg: f.xy[1],
                    alt_m: z,
                }))
            }
            other => Err(format!("frame {other:?} is not supported")),
        }
    };
    let far = |p: &Vector3<f64>| p.norm() > 1.0e5;
    match f.command {
        MavCmd::MAV_CMD_NAV_WAYPOINT => {
            let p = point().map_err(|w| err(MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME, w))?;
            if far(&p) || p.z > 0.0 {
                return Err(err(
                    MavMissionResult::MAV_MISSION_INVALID,
                    format!("waypoint {:.1} m from home or below it", p.norm()),
                ));
            }
            let yaw = f.params[3];
            Ok(MissionItem::Waypoint {
                p_ned: p,
                yaw_rad: yaw.is_finite().then(|| f64::from(yaw).to_radians()),
            })
        }
        MavCmd::MAV_CMD_NAV_TAKEOFF => {
            let alt = match f.frame {
                F::MAV_FRAME_GLOBAL | F::MAV_FRAME_GLOBAL_INT => z - home.alt_m,
                F::MAV_FRAME_LOCAL_NED => -z,
                _ => z,
            };
            if !(alt.is_finite() && alt > 0.0 && alt <= 1000.0) {
                return Err(err(
                    MavMissionResult::MAV_MISSION_INVALID_PARAM7,
                    format!("take-off altitude {alt} m above home is not in (0, 1000]"),
                ));
            }
            Ok(MissionItem::Takeoff { alt_m: alt })
        }
        MavCmd::MAV_CMD_NAV_LAND => {
            let here = f.xy == [0.0, 0.0] || f.xy.iter().any(|v| v.is_nan());
            if here {
                return Ok(MissionItem::Land { ne_m: None });
            }
            let p = point().map_err(|w| err(MavMissionResult::MAV_MISSION_UNSUPPORTED_FRAME, w))?;
            if far(&p) {
                return Err(err(
                    MavMissionResult::MAV_MISSION_INVALID,
                    "landing point too far from home".into(),
                ));
            }
            Ok(MissionItem::Land {
                ne_m: Some([p.x, p.y]),
            })
        }
        MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH => Ok(MissionItem::ReturnToLaunch),
        other => Err(err(
            MavMissionResult::MAV_MISSION_UNSUPPORTED,
            format!("{other:?} is not flown"),
        )),
    }
}
