//! The protocol layer with messages built here: commands and their ACKs, refusals of
//! out-of-range input, parameters, missions, and random input that must never panic.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mavlink::MavHeader;
use mavlink::dialects::common::{
    COMMAND_LONG_DATA, MISSION_COUNT_DATA, MISSION_ITEM_INT_DATA, MISSION_REQUEST_LIST_DATA,
    MavCmd, MavFrame, MavMessage, MavMissionResult, MavResult, PARAM_REQUEST_LIST_DATA,
    PARAM_SET_DATA, PositionTargetTypemask, SET_POSITION_TARGET_LOCAL_NED_DATA,
};
use nalgebra::Vector3;

use super::autopilot::{Autopilot, VehicleView};
use super::mission::MissionItem;
use super::modes::FlightMode;
use super::params::AutopilotParams;
use super::protocol::{Effect, Endpoint};
use crate::frames::{Geodetic, Home};

pub(super) const GCS: MavHeader = MavHeader {
    system_id: 255,
    component_id: 190,
    sequence: 0,
};

pub(super) fn scenario() -> rotorlab_sim::Scenario {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/mavlink-iris.toml");
    rotorlab_sim::Scenario::load(&path).expect("scenario")
}

pub(super) fn endpoint(s: &rotorlab_sim::Scenario) -> Endpoint {
    let home = Home::new(Geodetic {
        lat_deg: 47.397742,
        lon_deg: 8.545594,
        alt_m: 488.0,
    })
    .unwrap();
    Endpoint::new(
        Autopilot::new(AutopilotParams::default(), 15.0, 30.0),
        home,
        s.controller.clone(),
    )
}

pub(super) fn ground() -> VehicleView {
    VehicleView {
        t_s: 0.0,
        p_ned: Vector3::zeros(),
        v_ned: Vector3::zeros(),
        yaw_rad: 0.0,
    }
}

pub(super) fn long(command: MavCmd, p: [f32; 7]) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1: p[0],
        param2: p[1],
        param3: p[2],
        param4: p[3],
        param5: p[4],
        param6: p[5],
        param7: p[6],
        command,
        target_system: 1,
        target_component: 1,
        confirmation: 0,
    })
}

pub(super) fn sent(effects: &[Effect]) -> Vec<MavMessage> {
    effects
        .iter()
        .filter_map(|e| match e {
            Effect::Send(m) => Some((**m).clone()),
            _ => None,
        })
        .collect()
}

fn ack_of(effects: &[Effect]) -> MavResult {
    sent(effects)
        .into_iter()
        .find_map(|m| match m {
            MavMessage::COMMAND_ACK(a) => Some(a.result),
            _ => None,
        })
        .expect("a COMMAND_ACK")
}

fn has_text(effects: &[Effect], part: &str) -> bool {
    effects
        .iter()
        .any(|e| matches!(e, Effect::Text { text, .. } if text.contains(part)))
}

#[test]
fn long_status_texts_are_sent_in_chunks() {
    let short = Endpoint::status_texts("armed", false, 9);
    assert_eq!(short.len(), 1);
    let text = "x".repeat(120);
    let chunks = Endpoint::status_texts(&text, true, 9);
    // 120 bytes: 50 + 50 + 20, all with id 9, chunk_seq 0, 1, 2.
    let parts: Vec<(u16, u8, usize)> = chunks
        .iter()
        .map(|m| match m {
            MavMessage::STATUSTEXT(s) => (s.id, s.chunk_seq, s.text.to_str().unwrap().len()),
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(parts, vec![(9, 0, 50), (9, 1, 50), (9, 2, 20)]);
    // Exactly 100 bytes: an empty chunk marks the end.
    assert_eq!(Endpoint::status_texts(&"y".repeat(100), true, 3).len(), 3);
}

#[test]
fn commands_are_acked_and_bad_ones_refused_with_a_reason() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let g = ground();
    let nan = f32::NAN;
    // Take-off before arming: temporarily rejected.
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [0.0, 0.0, 0.0, nan, nan, nan, 490.0],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_TEMPORARILY_REJECTED);
    assert!(has_text(&e, "arm first"));
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_ACCEPTED);
    assert!(ep.autopilot.armed());
    // Take-off to −5 m (483 m AMSL, below the 488 m home): denied.
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [0.0, 0.0, 0.0, nan, nan, nan, 483.0],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_DENIED);
    assert!(has_text(&e, "not above home"));
    // A mode PX4 does not have, and a non-integral one: denied.
    for p in [
        [1.0, 9.0, 0.0],
        [1.0, 4.0, 42.0],
        [1.0, 2.5, 0.0],
        [0.0, 4.0, 3.0],
        [nan, 4.0, 3.0],
    ] {
        let e = ep.handle(
            &GCS,
            &long(
                MavCmd::MAV_CMD_DO_SET_MODE,
                [p[0], p[1], p[2], 0.0, 0.0, 0.0, 0.0],
            ),
            &g,
        );
        assert_eq!(ack_of(&e), MavResult::MAV_RESULT_DENIED, "{p:?}");
    }
    // A command the vehicle does not implement: unsupported.
    let e = ep.handle(&GCS, &long(MavCmd::MAV_CMD_DO_CHANGE_SPEED, [0.0; 7]), &g);
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_UNSUPPORTED);
    // Take-off with NaN altitude uses MIS_TAKEOFF_ALT; then hold by DO_SET_MODE 4/3.
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_NAV_TAKEOFF,
            [0.0, 0.0, 0.0, nan, nan, nan, nan],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_ACCEPTED);
    assert_eq!(ep.autopilot.mode(), FlightMode::Takeoff);
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [129.0, 4.0, 3.0, 0.0, 0.0, 0.0, 0.0],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_ACCEPTED);
    assert_eq!(ep.autopilot.mode(), FlightMode::Hold);
    assert_eq!(ep.counters.refused, 8);
}

#[test]
fn a_datagram_of_frames_is_handled_in_order_and_bad_frames_are_skipped() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let mut bytes = Vec::new();
    let arm = long(
        MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    mavlink::write_v2_msg(&mut bytes, GCS, &arm).unwrap();
    // A copy with one payload byte flipped: its CRC fails.
    let mut bad = Vec::new();
    mavlink::write_v2_msg(&mut bad, GCS, &arm).unwrap();
    bad[12] ^= 0xff;
    bytes.extend(&bad);
    let nan = f32::NAN;
    let takeoff = long(
        MavCmd::MAV_CMD_NAV_TAKEOFF,
        [0.0, 0.0, 0.0, nan, nan, nan, nan],
    );
    mavlink::write_v2_msg(&mut bytes, GCS, &takeoff).unwrap();
    let e = ep.handle_bytes(&bytes, &ground());
    let acks: Vec<MavResult> = sent(&e)
        .into_iter()
        .filter_map(|m| match m {
            MavMessage::COMMAND_ACK(a) => Some(a.result),
            _ => None,
        })
        .collect();
    assert_eq!(acks, vec![MavResult::MAV_RESULT_ACCEPTED; 2]);
    assert_eq!(ep.autopilot.mode(), FlightMode::Takeoff);
    // The corrupted frame never reaches the endpoint (the reader resynchronises past it).
    assert_eq!(ep.counters.received, 2);
}

#[test]
fn messages_for_another_system_are_ignored() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let mut m = long(
        MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    );
    if let MavMessage::COMMAND_LONG(c) = &mut m {
        c.target_system = 7;
    }
    assert!(ep.handle(&GCS, &m, &ground()).is_empty());
    assert!(!ep.autopilot.armed());
    assert_eq!(ep.counters.ignored, 1);
}

fn target(mask: u16, p: [f32; 3], frame: MavFrame) -> MavMessage {
    MavMessage::SET_POSITION_TARGET_LOCAL_NED(SET_POSITION_TARGET_LOCAL_NED_DATA {
        x: p[0],
        y: p[1],
        z: p[2],
        type_mask: PositionTargetTypemask::from_bits_truncate(mask),
        coordinate_frame: frame,
        target_system: 1,
        target_component: 1,
        ..Default::default()
    })
}

#[test]
fn setpoints_with_nan_partial_axes_or_a_global_frame_are_refused() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let g = ground();
    let pos_only = 0b1101_1111_1000;
    for (m, why) in [
        (
            target(
                pos_only,
                [1.0, f32::NAN, -2.0],
                MavFrame::MAV_FRAME_LOCAL_NED,
            ),
            "not finite",
        ),
        (
            target(
                pos_only | 0b100,
                [1.0, 2.0, -2.0],
                MavFrame::MAV_FRAME_LOCAL_NED,
            ),
            "all three axes",
        ),
        (
            target(pos_only, [1.0, 2.0, -2.0], MavFrame::MAV_FRAME_GLOBAL),
            "not a local NED frame",
        ),
        (
            target(0xFFFF, [1.0, 2.0, -2.0], MavFrame::MAV_FRAME_LOCAL_NED),
            "ignores every field",
        ),
        (
            target(pos_only, [1e9, 0.0, -2.0], MavFrame::MAV_FRAME_LOCAL_NED),
            "too far",
        ),
    ] {
        let e = ep.handle(&GCS, &m, &g);
        assert!(has_text(&e, why), "{why}: {:?}", sent(&e));
    }
    assert_eq!(ep.counters.refused, 5);
    // A good one is taken (then OFFBOARD is allowed).
    ep.handle(
        &GCS,
        &target(pos_only, [1.0, 2.0, -2.0], MavFrame::MAV_FRAME_LOCAL_NED),
        &g,
    );
    ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        &g,
    );
    let e = ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_DO_SET_MODE,
            [1.0, 6.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        &g,
    );
    assert_eq!(ack_of(&e), MavResult::MAV_RESULT_ACCEPTED);
}

fn param_set(id: &str, v: f32) -> MavMessage {
    MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: v,
        target_system: 1,
        target_component: 1,
        param_id: id.into(),
        ..Default::default()
    })
}

fn values(effects: &[Effect]) -> Vec<(String, f32, u16, u16)> {
    sent(effects)
        .into_iter()
        .filter_map(|m| match m {
            MavMessage::PARAM_VALUE(v) => Some((
                v.param_id.to_str().unwrap().to_string(),
                v.param_value,
                v.param_index,
                v.param_count,
            )),
            _ => None,
        })
        .collect()
}

#[test]
fn parameters_list_set_and_refuse_and_gains_rebuild_the_controller_only_on_the_ground() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let g = ground();
    let list = values(&ep.handle(
        &GCS,
        &MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA::default()),
        &g,
    ));
    let n = list.len();
    assert!(n > 30, "{n} parameters");
    assert!(
        list.iter()
            .enumerate()
            .all(|(i, v)| usize::from(v.2) == i && usize::from(v.3) == n)
    );
    assert!(list.iter().any(|v| v.0 == "MIS_TAKEOFF_ALT" && v.1 == 2.5));
    let kp = list
        .iter()
        .find(|v| v.0 == "RATE_KP_ROLL")
        .expect("a rate gain")
        .1;
    // A flight-mode setting.
    let v = values(&ep.handle(&GCS, &param_set("MIS_TAKEOFF_ALT", 4.0), &g));
    assert_eq!(v[0].1, 4.0);
    assert_eq!(ep.autopilot.params.takeoff_alt_m, 4.0);
    // The RC override throttle trim moves the centre stick (seed 001's 1380 µs hover).
    ep.handle(&GCS, &param_set("RC3_TRIM", 1380.0), &g);
    let rc =
        MavMessage::RC_CHANNELS_OVERRIDE(mavlink::dialects::common::RC_CHANNELS_OVERRIDE_DATA {
            chan3_raw: 1380,
            target_system: 1,
            ..Default::default()
        });
    ep.handle(&GCS, &rc, &g);
    assert_eq!(ep.autopilot.sticks_now().map(|s| s.throttle), Some(0.5));
    // Refused: the old value comes back with a reason.
    let e = ep.handle(&GCS, &param_set("MIS_TAKEOFF_ALT", -5.0), &g);
    assert_eq!(values(&e)[0].1, 4.0);
    assert!(has_text(&e, "MIS_TAKEOFF_ALT"));
    assert!(has_text(
        &ep.handle(&GCS, &param_set("NO_SUCH_PARAM", 1.0), &g),
        "no parameter"
    ));
    // A gain on the ground: a new controller configuration with it.
    let e = ep.handle(&GCS, &param_set("RATE_KP_ROLL", kp * 1.5), &g);
    assert!(e.iter().any(|x| matches!(x, Effect::Controller(_))));
    let now = ep
        .controller
        .tunables()
        .into_iter()
        .find(|(k, _)| k == "rate.kp_roll")
        .unwrap()
        .1;
    assert!((now - f64::from(kp * 1.5)).abs() < 1e-12);
    // ... but not while armed.
    ep.handle(
        &GCS,
        &long(
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ),
        &g,
    );
    let e = ep.handle(&GCS, &param_set("RATE_KP_ROLL", kp), &g);
    assert!(!e.iter().any(|x| matches!(x, Effect::Controller(_))));
    assert!(has_text(&e, "only while disarmed"));
}

fn item(seq: u16, command: MavCmd, lat: f64, lon: f64, alt: f32) -> MavMessage {
    MavMessage::MISSION_ITEM_INT(MISSION_ITEM_INT_DATA {
        x: (lat * 1e7) as i32,
        y: (lon * 1e7) as i32,
        z: alt,
        seq,
        command,
        target_system: 1,
        target_component: 1,
        frame: MavFrame::MAV_FRAME_GLOBAL_RELATIVE_ALT,
        ..Default::default()
    })
}

fn requested(effects: &[Effect]) -> Option<u16> {
    sent(effects).into_iter().find_map(|m| match m {
        MavMessage::MISSION_REQUEST_INT(r) => Some(r.seq),
        _ => None,
    })
}

fn mission_ack(effects: &[Effect]) -> Option<MavMissionResult> {
    sent(effects).into_iter().find_map(|m| match m {
        MavMessage::MISSION_ACK(a) => Some(a.mavtype),
        _ => None,
    })
}

#[test]
fn a_mission_uploads_item_by_item_and_downloads_back() {
    let s = scenario();
    let mut ep = endpoint(&s);
    let g = ground();
    let count = MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
        count: 3,
        target_system: 1,
        target_component: 1,
        ..Default::default()
    });
    assert_eq!(requested(&ep.handle(&GCS, &count, &g)), Some(0));
    let (lat, lon) = (47.397742, 8.545594);
    assert_eq!(
        requested(&ep.handle(
            &GCS,
            &item(0, MavCmd::MAV_CMD_NAV_TAKEOFF, 0.0, 0.0, 3.0),
            &g
        )),
        Some(1)
    );
    // Out of order: item 1 is asked for again.
    assert_eq!(
        requested(&ep.handle(&GCS, &item(2, MavCmd::MAV_CMD_NAV_LAND, 0.0, 0.0, 0.0), &g)),
        Some(1)
    );
    // 1e-4 deg of latitude north is 11.1 m.
    assert_eq!(
        requested(&ep.handle(
            &GCS,
            &item(1, MavCmd::MAV_CMD_NAV_WAYPOINT, lat + 1e-4, lon, 3.0),
            &g
        )),
        Some(2)
    );
    let e = ep.handle(&GCS, &item(2, MavCmd::MAV_CMD_NAV_LAND, 0.0, 0.0, 0.0), &g);
    assert_eq!(
        mission_ack(&e),
        Some(MavMissionResult::MAV_MISSION_ACCEPTED)
    );
    let items = ep.autopilot.mission().items().to_vec();
    assert_eq!(items.len(), 3);
    assert_eq!(items[0], MissionItem::Takeoff { alt_m: 3.0 });
    match items[1] {
        MissionItem::Waypoint { p_ned, .. } => {
            assert!(
                (p_ned.x - 11.13).abs() < 0.05
                    && p_ned.y.abs() < 1e-3
                    && (p_ned.z + 3.0).abs() < 1e-6,
                "{p_ned:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    // Download: the count, then each item back.
    let e = ep.handle(
        &GCS,
        &MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
            target_system: 1,
            ..Default::default()
        }),
        &g,
    );
    assert!(
        sent(&e)
            .iter()
            .any(|m| matches!(m, MavMessage::MISSION_COUNT(c) if c.count == 3))
    );
    // An item the vehicle cannot fly ends the upload with a reason; the old mission stays.
    ep.handle(&GCS, &count, &g);
    let e = ep.handle(
        &GCS,
        &item(0, MavCmd::MAV_CMD_DO_CHANGE_SPEED, 0.0, 0.0, 0.0),
        &g,
    );
    assert_eq!(
        mission_ack(&e),
        Some(MavMissionResult::MAV_MISSION_UNSUPPORTED)
    );
    assert_eq!(ep.autopilot.mission().items().len(), 3);
    // A stalled upload is asked again each second, then abandoned.
    ep.handle(&GCS, &count, &g);
    assert!(ep.mission_retry(0.0).is_empty());
    assert_eq!(requested(&ep.mission_retry(1.1)), Some(0));
    let mut last = Vec::new();
    for k in 2..10 {
        last = ep.mission_retry(1.1 * f64::from(k));
        if mission_ack(&last).is_some() {
            break;
        }
    }
    assert_eq!(
        mission_ack(&last),
        Some(MavMissionResult::MAV_MISSION_OPERATION_CANCELLED)
    );
}
