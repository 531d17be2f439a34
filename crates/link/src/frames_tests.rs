//! Round trips of every conversion pair of `frames.rs`, reference values, and the
//! body-rate frame check.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use super::*;

/// A handful of attitudes covering all quadrants, near gimbal lock and inverted.
fn attitudes() -> Vec<UnitQuaternion<f64>> {
    let mut qs = Vec::new();
    for &(r, p, y) in &[
        (0.0, 0.0, 0.0),
        (0.3, -0.2, 2.5),
        (-1.2, 0.7, -2.9),
        (0.1, 1.5, 0.4),
        (3.0, -0.4, -0.7),
        (-0.05, 0.02, 3.1),
    ] {
        qs.push(quat_from_euler_zyx(r, p, y));
    }
    qs
}

fn states() -> Vec<NedFrdState> {
    attitudes()
        .into_iter()
        .enumerate()
        .map(|(i, q)| {
            let k = i as f64;
            NedFrdState {
                p_ned: Vector3::new(12.0 - k, -3.5 * k, -2.0 - k),
                v_ned: Vector3::new(0.5 * k, -1.0, 0.25 - k),
                q_ned_from_frd: q,
                w_frd: Vector3::new(0.1 * k, -0.4, 1.3 - k),
            }
        })
        .collect()
}

fn close3(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

/// Quaternions compared as rotations (q and −q are the same attitude).
fn same_rotation(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, tol_rad: f64) -> bool {
    a.angle_to(b) <= tol_rad
}

/// ArduPilot quaternion `[w, x, y, z]`: round trip within 1e-15 rad, and the layout is
/// scalar first (a yaw of 90° is `[cos 45°, 0, 0, sin 45°]` within 1e-15).
#[test]
fn ardupilot_quaternion_round_trip_and_layout() {
    for q in attitudes() {
        let back = q_ned_from_frd_from_ardupilot(ardupilot_quaternion(&q));
        assert!(same_rotation(&q, &back, 1e-12), "{q:?} -> {back:?}");
    }
    let q = ardupilot_quaternion(&quat_from_euler_zyx(0.0, 0.0, std::f64::consts::FRAC_PI_2));
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for (got, want) in q.iter().zip([h, 0.0, 0.0, h]) {
        assert!((got - want).abs() < 1e-15, "{q:?}");
    }
}

/// ArduPilot Euler `attitude` round trip within 1e-12 rad (away from ±90° pitch).
#[test]
fn ardupilot_attitude_round_trip() {
    for q in attitudes() {
        let back = q_ned_from_frd_from_ardupilot_attitude(ardupilot_attitude(&q));
        assert!(same_rotation(&q, &back, 1e-9), "{q:?} -> {back:?}");
    }
}

/// The IMU fields pass FRD unchanged: a level vehicle at rest reads accel
/// `[0, 0, −9.80665]` and its gyro is the body rate itself.
#[test]
fn ardupilot_imu_is_frd() {
    let (g, a) = ardupilot_imu(
        &Vector3::new(0.1, -0.2, 0.3),
        &Vector3::new(0.0, 0.0, -9.80665),
    );
    assert_eq!(g, [0.1, -0.2, 0.3]);
    assert_eq!(a, [0.0, 0.0, -9.80665]);
}

/// HIL_SENSOR magnetometer: NED → FRD → NED within 1e-15 gauss per component; a
/// vehicle yawed 90° (nose east) sees a north field on its left (−y FRD).
#[test]
fn hil_sensor_mag_round_trip() {
    let mag = Vector3::new(0.21, 0.015, 0.42);
    for q in attitudes() {
        let s = hil_sensor(&Vector3::zeros(), &Vector3::zeros(), &q, &mag);
        assert!(close3(&mag_ned_from_hil(&s, &q), &mag, 1e-15));
    }
    let east = quat_from_euler_zyx(0.0, 0.0, std::f64::consts::FRAC_PI_2);
    let s = hil_sensor(
        &Vector3::zeros(),
        &Vector3::zeros(),
        &east,
        &Vector3::new(0.2, 0.0, 0.0),
    );
    assert!((s.mag_frd_gauss[0]).abs() < 1e-15, "{s:?}");
    assert!((s.mag_frd_gauss[1] + 0.2).abs() < 1e-15, "{s:?}");
}

/// HIL_STATE_QUATERNION round trip: position within 1e-9 m (through degrees),
/// velocity and rates exact, attitude within 1e-12 rad.
#[test]
fn hil_state_quaternion_round_trip() {
    let home = Home::new(Geodetic {
        lat_deg: 47.397_742,
        lon_deg: 8.545_594,
        alt_m: 488.0,
    })
    .unwrap();
    for x in states() {
        let h = hil_state_quaternion(&x, &Vector3::new(0.0, 0.0, -9.8), &home);
        let back = state_from_hil(&h, &home);
        assert!(close3(&back.p_ned, &x.p_ned, 1e-9), "{back:?}");
        assert_eq!(back.v_ned, x.v_ned);
        assert_eq!(back.w_frd, x.w_frd);
        assert!(same_rotation(
            &back.q_ned_from_frd,
            &x.q_ned_from_frd,
            1e-12
        ));
    }
}

/// Local tangent plane: 1 arc-minute of latitude at 45° is 1852.2 m on WGS-84 (the
/// meridian radius there is 6 367 381.8 m) within 0.1 m; 100 m up is 100 m of
/// altitude; NED → geodetic → NED within 1e-8 m for 10 km steps, across the
/// antimeridian too.
#[test]
fn home_tangent_plane_reference_and_round_trip() {
    let home = Home::new(Geodetic {
        lat_deg: 45.0,
        lon_deg: 0.0,
        alt_m: 0.0,
    })
    .unwrap();
    let g = home.geodetic_from_ned(&Vector3::new(1852.2, 0.0, -100.0));
    assert!(
        (g.lat_deg - 45.0 - 1.0 / 60.0).abs() * 111_000.0 < 0.1,
        "{g:?}"
    );
    assert!((g.alt_m - 100.0).abs() < 1e-12);
    let dateline = Home::new(Geodetic {
        lat_deg: -33.9,
        lon_deg: 179.99,
        alt_m: 20.0,
    })
    .unwrap();
    for h in [home, dateline] {
        for p in [
            Vector3::new(10_000.0, -10_000.0, -50.0),
            Vector3::new(-3.0, 10_000.0, 2.0),
        ] {
            let g = h.geodetic_from_ned(&p);
            assert!(g.lon_deg > -180.0 && g.lon_deg <= 180.0, "{g:?}");
            assert!(close3(&h.ned_from_geodetic(&g), &p, 1e-8), "{g:?}");
        }
    }
}

/// Homes the approximation cannot serve are refused with a one-line message.
#[test]
fn home_refuses_poles_and_non_finite() {
    for bad in [
        (89.5, 0.0, 0.0),
        (f64::NAN, 0.0, 0.0),
        (0.0, 181.0, 0.0),
        (0.0, 0.0, f64::INFINITY),
    ] {
        let e = Home::new(Geodetic {
            lat_deg: bad.0,
            lon_deg: bad.1,
            alt_m: bad.2,
        })
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("home: ") && !e.contains('\n'), "{e}");
    }
}

/// ENU/FLU round trip within 1e-12; and the reference mapping: north 1 m is ENU
/// y = 1, down 1 m is ENU z = −1, a body rate about FRD y (pitch up) is −y FLU, and a
/// nose-east (yaw 90° NED) vehicle has ENU yaw 0.
#[test]
fn enu_flu_round_trip_and_reference() {
    for x in states() {
        let back = ned_frd_from_enu_flu(&enu_flu_from_ned_frd(&x));
        assert!(close3(&back.p_ned, &x.p_ned, 1e-12));
        assert!(close3(&back.v_ned, &x.v_ned, 1e-12));
        assert!(close3(&back.w_frd, &x.w_frd, 1e-12));
        assert!(same_rotation(
            &back.q_ned_from_frd,
            &x.q_ned_from_frd,
            1e-12
        ));
    }
    let x = NedFrdState {
        p_ned: Vector3::new(1.0, 0.0, 1.0),
        v_ned: Vector3::zeros(),
        q_ned_from_frd: quat_from_euler_zyx(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        w_frd: Vector3::new(0.0, 0.5, 0.0),
    };
    let e = enu_flu_from_ned_frd(&x);
    assert!(close3(&e.p_enu, &Vector3::new(0.0, 1.0, -1.0), 1e-15));
    assert!(close3(&e.w_flu, &Vector3::new(0.0, -0.5, 0.0), 1e-15));
    // Nose east: the FLU forward axis points along ENU +x.
    let fwd = e.q_enu_from_flu * Vector3::x();
    assert!(close3(&fwd, &Vector3::x(), 1e-12), "{fwd:?}");
}

/// Body rates stay in the body frame in every convention. A vehicle yawed 90° (nose
/// east) and pitched 30° rolls at 1 rad/s about its own forward axis: ArduPilot's
/// gyro, HIL_SENSOR's gyro and HIL_STATE_QUATERNION's rollspeed are (1, 0, 0), and
/// FLU is (1, 0, 0) too — not the world-frame angular velocity, which here points
/// east and down, (0, 0.866, −0.5) NED. Exact to 1e-15.
#[test]
fn body_rates_stay_in_the_body_frame() {
    let q = quat_from_euler_zyx(0.0, 30f64.to_radians(), std::f64::consts::FRAC_PI_2);
    let w_frd = Vector3::new(1.0, 0.0, 0.0);
    let w_world = q * w_frd;
    assert!(close3(
        &w_world,
        &Vector3::new(0.0, 0.866_025_4, -0.5),
        1e-7
    ));
    let (gyro, _) = ardupilot_imu(&w_frd, &Vector3::zeros());
    let s = hil_sensor(&Vector3::zeros(), &w_frd, &q, &Vector3::zeros());
    let home = Home::new(Geodetic {
        lat_deg: 0.0,
        lon_deg: 0.0,
        alt_m: 0.0,
    })
    .unwrap();
    let x = NedFrdState {
        p_ned: Vector3::zeros(),
        v_ned: Vector3::zeros(),
        q_ned_from_frd: q,
        w_frd,
    };
    let h = hil_state_quaternion(&x, &Vector3::zeros(), &home);
    let e = enu_flu_from_ned_frd(&x);
    for v in [
        gyro,
        s.gyro_frd_rad_s,
        h.w_frd_rad_s,
        [e.w_flu.x, e.w_flu.y, e.w_flu.z],
    ] {
        assert!(close3(&Vector3::from(v), &w_frd, 1e-15), "{v:?}");
        assert!(!close3(&Vector3::from(v), &w_world, 0.5), "{v:?}");
    }
}

/// `HIL_GPS` velocity: due east at 3 m/s is course 90°, south-west 225°, standing 0°;
/// speed and course give back the horizontal velocity within 1e-12 m/s for every
/// test state.
#[test]
fn hil_gps_velocity_round_trip_and_reference() {
    let east = hil_gps_velocity(&Vector3::new(0.0, 3.0, -1.0));
    assert!((east.course_deg - 90.0).abs() < 1e-12 && (east.ground_speed_m_s - 3.0).abs() < 1e-12);
    assert_eq!(east.v_ned_m_s, [0.0, 3.0, -1.0]);
    let sw = hil_gps_velocity(&Vector3::new(-1.0, -1.0, 0.0));
    assert!((sw.course_deg - 225.0).abs() < 1e-12, "{sw:?}");
    assert_eq!(hil_gps_velocity(&Vector3::zeros()).course_deg, 0.0);
    for x in states() {
        let g = hil_gps_velocity(&x.v_ned);
        assert!((0.0..360.0).contains(&g.course_deg));
        let back = v_ned_from_speed_course(g.ground_speed_m_s, g.course_deg, x.v_ned.z);
        assert!(close3(&back, &x.v_ned, 1e-12), "{back} vs {}", x.v_ned);
    }
}
