//! The flight-mode machine driven directly: preconditions, refusals, failsafes and
//! the references of each mode.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use rotorlab_control::{Reference, VerticalSetpoint};

use super::autopilot::{
    Autopilot, Event, LandedState, PositionTarget, Refusal, Request, Sticks, VehicleView,
};
use super::modes::FlightMode;
use super::params::{AutopilotParams, LinkLossAction};

/// IRIS+-like thrusts: hover 15 N, full 30 N.
fn ap() -> Autopilot {
    Autopilot::new(AutopilotParams::default(), 15.0, 30.0)
}

fn at(t_s: f64, p: [f64; 3]) -> VehicleView {
    VehicleView {
        t_s,
        p_ned: Vector3::from(p),
        v_ned: Vector3::zeros(),
        yaw_rad: 0.0,
    }
}

fn position_of(r: Option<Reference>) -> Vector3<f64> {
    match r {
        Some(Reference::Position(s)) => s.p_ned,
        other => panic!("expected a position reference, got {other:?}"),
    }
}

fn texts(a: &mut Autopilot) -> Vec<String> {
    a.take_events()
        .into_iter()
        .filter_map(|e| match e {
            Event::Status { text, .. } => Some(text),
            Event::ItemReached(_) => None,
        })
        .collect()
}

#[test]
fn takeoff_needs_arming_and_a_positive_altitude_then_holds() {
    let mut a = ap();
    let ground = at(0.0, [0.0, 0.0, 0.0]);
    assert!(matches!(
        a.request(Request::Takeoff { alt_m: None }, &ground),
        Err(Refusal::NotNow(_))
    ));
    assert_eq!(a.reference(&ground, None), None, "disarmed: rotors stopped");
    a.request(Request::Arm, &ground).unwrap();
    for bad in [-5.0, 0.0, f64::NAN, f64::INFINITY, 2000.0] {
        let r = a.request(Request::Takeoff { alt_m: Some(bad) }, &ground);
        assert!(matches!(r, Err(Refusal::Denied(_))), "{bad}: {r:?}");
    }
    a.request(Request::Takeoff { alt_m: Some(3.0) }, &ground)
        .unwrap();
    assert_eq!(a.mode(), FlightMode::Takeoff);
    assert_eq!(
        position_of(a.reference(&ground, None)),
        Vector3::new(0.0, 0.0, -3.0)
    );
    assert_eq!(a.landed_state(), LandedState::OnGround);
    let up = at(3.0, [0.0, 0.0, -2.9]);
    assert_eq!(
        position_of(a.reference(&up, None)),
        Vector3::new(0.0, 0.0, -3.0)
    );
    assert_eq!(a.mode(), FlightMode::Hold);
    assert_eq!(a.landed_state(), LandedState::InAir);
    // In the air: disarming needs force; arming again is harmless.
    assert!(matches!(
        a.request(Request::Disarm { force: false }, &up),
        Err(Refusal::NotNow(_))
    ));
    a.request(Request::Disarm { force: true }, &up).unwrap();
    assert!(!a.armed());
}

#[test]
fn offboard_needs_a_stream_and_holds_when_it_stops() {
    let mut a = ap();
    let g = at(0.0, [0.0, 0.0, 0.0]);
    a.request(Request::Arm, &g).unwrap();
    a.request(Request::Takeoff { alt_m: Some(2.0) }, &g)
        .unwrap();
    let air = at(5.0, [0.0, 0.0, -2.0]);
    assert!(matches!(
        a.request(Request::SetMode(FlightMode::Offboard), &air),
        Err(Refusal::NotNow(_))
    ));
    let target = PositionTarget {
        p_ned: Some(Vector3::new(4.0, 1.0, -2.0)),
        ..Default::default()
    };
    a.request(Request::Target(target), &air).unwrap();
    a.request(Request::SetMode(FlightMode::Offboard), &air)
        .unwrap();
    assert_eq!(
        position_of(a.reference(&air, None)),
        Vector3::new(4.0, 1.0, -2.0)
    );
    // COM_OF_LOSS_T = 1 s without setpoints: hold where it is.
    let later = at(6.5, [2.0, 0.5, -2.0]);
    assert_eq!(
        position_of(a.reference(&later, None)),
        Vector3::new(2.0, 0.5, -2.0)
    );
    assert_eq!(a.mode(), FlightMode::Hold);
    assert!(
        texts(&mut a)
            .iter()
            .any(|t| t.contains("offboard setpoints lost"))
    );
}

#[test]
fn a_lost_link_returns_climbs_flies_home_and_lands_then_disarms() {
    let mut a = ap();
    let g = at(0.0, [0.0, 0.0, 0.0]);
    a.request(Request::Arm, &g).unwrap();
    a.request(Request::Takeoff { alt_m: Some(3.0) }, &g)
        .unwrap();
    let far = at(10.0, [8.0, -6.0, -3.0]);
    a.reference(&far, Some(1.0));
    a.request(Request::SetMode(FlightMode::Hold), &far).unwrap();
    // Silence beyond COM_DL_LOSS_T = 10 s: NAV_DLL_ACT return.
    assert_eq!(a.params.link_loss_action, LinkLossAction::ReturnToLaunch);
    let r = a.reference(&far, Some(10.5));
    assert_eq!(a.mode(), FlightMode::ReturnToLaunch);
    // Climb first to RTL_RETURN_ALT = 10 m where it is.
    assert_eq!(position_of(r), Vector3::new(8.0, -6.0, -10.0));
    assert!(
        texts(&mut a)
            .iter()
            .any(|t| t == "ground station link lost")
    );
    let high = at(20.0, [8.0, -6.0, -9.9]);
    a.reference(&high, Some(20.0));
    assert_eq!(
        position_of(a.reference(&high, Some(20.0))),
        Vector3::new(0.0, 0.0, -10.0)
    );
    // Above home: land there.
    let above = at(30.0, [0.1, 0.1, -10.0]);
    match a.reference(&above, Some(30.0)) {
        Some(Reference::Land(l)) => {
            assert_eq!((l.x_ned, l.y_ned, l.descent_m_s), (0.0, 0.0, Some(0.7)))
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(a.landed_state(), LandedState::Landing);
    // On the ground and still for COM_DISARM_LAND = 2 s: disarmed.
    a.reference(&at(45.0, [0.1, 0.1, 0.0]), Some(45.0));
    assert!(a.armed());
    assert_eq!(a.reference(&at(47.1, [0.1, 0.1, 0.0]), Some(47.1)), None);
    assert!(!a.armed());
    assert_eq!(a.landed_state(), LandedState::OnGround);
}

#[test]
fn armed_on_the_ground_without_taking_off_disarms_after_com_disarm_prflt() {
    let mut a = ap();
    a.request(Request::Arm, &at(1.0, [0.0; 3])).unwrap();
    a.reference(&at(10.9, [0.0; 3]), None);
    assert!(a.armed());
    a.reference(&at(11.0, [0.0; 3]), None);
    assert!(!a.armed(), "PX4 COM_DISARM_PRFLT = 10 s");
}

#[test]
fn position_mode_sticks_are_velocities_in_the_heading_frame() {
    let mut a = ap();
    let mut v = at(0.0, [0.0, 0.0, -5.0]);
    v.yaw_rad = std::f64::consts::FRAC_PI_2; // facing east
    a.request(Request::Arm, &at(0.0, [0.0; 3])).unwrap();
    a.request(Request::SetMode(FlightMode::Position), &v)
        .unwrap();
    let forward = Sticks {
        pitch: 1.0,
        ..Sticks::CENTRED
    };
    a.request(Request::Sticks(forward), &v).unwrap();
    match a.reference(&v, None) {
        Some(Reference::Velocity(s)) => {
            // Full forward stick at MPC_VEL_MANUAL = 5 m/s, heading east.
            assert!(
                (s.v_ned - Vector3::new(0.0, 5.0, 0.0)).norm() < 1e-12,
                "{:?}",
                s.v_ned
            );
        }
        other => panic!("{other:?}"),
    }
    // Released: hold the position where the sticks were let go.
    a.request(Request::Sticks(Sticks::CENTRED), &v).unwrap();
    let moved = VehicleView {
        p_ned: Vector3::new(0.0, 3.0, -5.0),
        ..v
    };
    assert_eq!(
        position_of(a.reference(&moved, None)),
        Vector3::new(0.0, 3.0, -5.0)
    );
}

#[test]
fn stabilized_throttle_is_hover_at_centre() {
    let mut a = ap();
    assert_eq!(a.throttle_thrust_n(0.5), 15.0);
    assert_eq!(a.throttle_thrust_n(1.0), 30.0);
    assert_eq!(a.throttle_thrust_n(0.0), 0.0);
    let v = at(0.0, [0.0, 0.0, -2.0]);
    a.request(Request::Arm, &at(0.0, [0.0; 3])).unwrap();
    a.request(Request::SetMode(FlightMode::Stabilized), &v)
        .unwrap();
    a.request(
        Request::Sticks(Sticks {
            roll: 0.5,
            ..Sticks::CENTRED
        }),
        &v,
    )
    .unwrap();
    match a.reference(&v, None) {
        Some(Reference::Attitude(s)) => {
            // Half of MPC_MAN_TILT_MAX = 35°.
            assert!((s.roll - 17.5f64.to_radians()).abs() < 1e-12);
            assert_eq!(s.vertical, VerticalSetpoint::Thrust { thrust_n: 15.0 });
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn altitude_mode_holds_inside_the_ten_percent_band_and_climbs_beyond_it() {
    let mut a = ap();
    a.request(Request::Arm, &at(0.0, [0.0; 3])).unwrap();
    let v = at(1.0, [0.0, 0.0, -2.0]);
    a.request(Request::SetMode(FlightMode::Altitude), &v)
        .unwrap();
    let held = |r: Option<Reference>| match r {
        Some(Reference::Attitude(s)) => match s.vertical {
            VerticalSetpoint::Altitude { z_ned } => z_ned,
            other => panic!("{other:?}"),
        },
        other => panic!("{other:?}"),
    };
    // The change of the held altitude over 1 s at `throttle`.
    let climb = |a: &mut Autopilot, throttle: f64, t0: f64| {
        a.request(
            Request::Sticks(Sticks {
                throttle,
                ..Sticks::CENTRED
            }),
            &at(t0, [0.0, 0.0, -2.0]),
        )
        .unwrap();
        let z0 = held(a.reference(&at(t0, [0.0, 0.0, -2.0]), None));
        let z1 = held(a.reference(&at(t0 + 1.0, [0.0, 0.0, -2.0]), None));
        z0 - z1
    };
    // 0.59: inside ±10 % of centre (seed 001 §4.1): the held altitude does not move.
    assert_eq!(climb(&mut a, 0.59, 2.0), 0.0);
    // Full throttle for 1 s: MPC_Z_VEL_MAX_UP = 3 m/s higher.
    let dz = climb(&mut a, 1.0, 4.0);
    assert!((dz - 3.0).abs() < 1e-9, "{dz}");
}
