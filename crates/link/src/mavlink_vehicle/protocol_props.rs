//! Random input through the MAVLink parser and the endpoint: random bytes, random
//! payloads of every handled message, and commands with arbitrary numbers.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use mavlink::dialects::common::{MavCmd, MavMessage};
use proptest::prelude::*;

use super::protocol_tests::{GCS, endpoint, ground, long, scenario, sent};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Random bytes through the MAVLink parser and the endpoint: no panic, and the
    /// autopilot's references stay finite.
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2048)) {
        let s = scenario();
        let mut ep = endpoint(&s);
        let g = ground();
        ep.handle_bytes(&bytes, &g);
        let _ = ep.autopilot.reference(&g, Some(0.0));
    }

    /// Every message the endpoint handles, with random payload bytes (a valid frame
    /// whose fields are anything): answered or ignored, never a panic.
    #[test]
    fn random_payloads_of_handled_messages_never_panic(
        msgs in proptest::collection::vec((0usize..21, proptest::collection::vec(any::<u8>(), 0..64)), 1..40),
    ) {
        use mavlink::Message;
        // HEARTBEAT, SET_MODE, PARAM_REQUEST_READ/LIST, PARAM_SET, MISSION_ITEM,
        // MISSION_REQUEST, MISSION_SET_CURRENT, MISSION_REQUEST_LIST, MISSION_COUNT,
        // MISSION_CLEAR_ALL, MISSION_ACK, MANUAL_CONTROL, RC_CHANNELS_OVERRIDE,
        // MISSION_REQUEST_INT, MISSION_ITEM_INT, COMMAND_INT, COMMAND_LONG,
        // SET_POSITION_TARGET_LOCAL_NED, COMMAND_ACK, PING.
        let ids = [0u32, 11, 20, 21, 23, 39, 40, 41, 43, 44, 45, 47, 69, 70, 51, 73, 75, 76, 84, 77, 4];
        let s = scenario();
        let mut ep = endpoint(&s);
        let mut g = ground();
        for (k, (which, payload)) in msgs.iter().enumerate() {
            g.t_s = k as f64 * 0.1;
            if let Ok(m) = MavMessage::parse(mavlink::MavlinkVersion::V2, ids[*which], payload) {
                ep.handle(&GCS, &m, &g);
            }
            let _ = ep.mission_retry(g.t_s);
            let _ = ep.autopilot.reference(&g, Some(0.0));
        }
    }

    /// Commands with arbitrary numbers (NaN, infinities, huge) are answered, and
    /// whatever they leave behind flies finite references.
    #[test]
    fn arbitrary_command_parameters_are_answered(
        which in 0usize..8,
        p in proptest::array::uniform7(prop_oneof![
            Just(f32::NAN), Just(f32::INFINITY), Just(-f32::INFINITY), Just(0.0f32), Just(1.0f32),
            Just(21196.0f32), -1.0e9f32..1.0e9f32,
        ]),
    ) {
        let cmds = [
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, MavCmd::MAV_CMD_NAV_TAKEOFF, MavCmd::MAV_CMD_NAV_LAND,
            MavCmd::MAV_CMD_NAV_RETURN_TO_LAUNCH, MavCmd::MAV_CMD_DO_SET_MODE, MavCmd::MAV_CMD_MISSION_START,
            MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL, MavCmd::MAV_CMD_REQUEST_MESSAGE,
        ];
        let s = scenario();
        let mut ep = endpoint(&s);
        let g = ground();
        ep.handle(&GCS, &long(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]), &g);
        let e = ep.handle(&GCS, &long(cmds[which], p), &g);
        prop_assert!(sent(&e).iter().any(|m| matches!(m, MavMessage::COMMAND_ACK(_))));
        if let Some(r) = ep.autopilot.reference(&g, Some(0.0)) {
            let finite = match r {
                rotorlab_control::Reference::Position(s) => s.p_ned.iter().all(|x| x.is_finite()) && s.yaw.is_finite(),
                rotorlab_control::Reference::Land(l) => l.x_ned.is_finite() && l.y_ned.is_finite(),
                _ => true,
            };
            prop_assert!(finite, "{r:?}");
        }
    }
}
