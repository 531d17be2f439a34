//! The identified IRIS+ (seed 001 Table 3.1 channel models with heading kinematics):
//! trim, the channels' DC gains, delays, heading rotation of the velocity, wind through
//! the identified damping, and file errors.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::Vector3;
use rotorlab_vehicle::dynamics::Environment;
use rotorlab_vehicle::identified::{
    IdentifiedState, IdentifiedVehicle, PITCH, ROLL, THROTTLE, YAW, builtin_identified_text,
};
use rotorlab_vehicle::plant::{Input, MAX_INPUTS};
use rotorlab_vehicle::{Integrator, Plant};

fn iris() -> IdentifiedVehicle {
    let text = builtin_identified_text("iris-plus-identified").unwrap();
    IdentifiedVehicle::from_toml_str("iris-plus-identified.toml", text, &|r| {
        Err(format!("no model `{r}`"))
    })
    .unwrap()
}

fn trim(v: &IdentifiedVehicle) -> Input {
    let mut u: Input = [0.0; MAX_INPUTS];
    u[..4].copy_from_slice(&v.trim_command_us());
    u
}

fn fly(v: &IdentifiedVehicle, u: &Input, env: &Environment, t_s: f64) -> IdentifiedState {
    let dt = 1e-3;
    let mut x = v.rest_state(Vector3::new(0.0, 0.0, -5.0), 0.0, &v.trim_command_us());
    for _ in 0..(t_s / dt).round() as usize {
        x = v.step(&x, u, env, dt, Integrator::Rk4);
    }
    x
}

#[test]
fn trim_holds_position_and_level_hover() {
    let v = iris();
    let env = Environment::default();
    let x = fly(&v, &trim(&v), &env, 10.0);
    let t = v.truth(&x);
    // Zero model input, zero initial state: nothing moves (exact up to rounding).
    assert!((t.p_ned - Vector3::new(0.0, 0.0, -5.0)).norm() < 1e-12);
    assert!(t.v_ned.norm() < 1e-12 && t.w_frd.norm() < 1e-12);
    // An ideal accelerometer in level hover reads −g along body z.
    let f = v.specific_force_frd(&x, &trim(&v), &env);
    assert!((f - Vector3::new(0.0, 0.0, -env.g_m_s2)).norm() < 1e-12);
}

#[test]
fn pitch_attitude_dc_gain_is_the_identified_one() {
    // 100 µs beyond the deadband: model input 100 (full_scale = upper-range width).
    // Steady state of x3' = −K_I θ + K_I,in δ: θ = 0.001443/1.235 · 100 rad
    // (seed 001 Table 3.1).
    let v = iris();
    let mut u = trim(&v);
    u[PITCH] = 1508.0 + 30.0 + 100.0;
    // The attitude loop's slowest pole is near −0.114 1/s (s³ + 6.88 s² + 10.931 s
    // + 1.235): 150 s leaves e^{−17} of the transient.
    let x = fly(&v, &u, &Environment::default(), 150.0);
    let (_, pitch, _) = rotorlab_vehicle::frames::euler_zyx_from_quat(&v.truth(&x).q_ned_from_frd);
    let expect = 0.001443 / 1.235 * 100.0;
    assert!((pitch - expect).abs() < 1e-6, "{pitch} vs {expect}");
    // Nose up tilts the thrust back: u' = X_u u − g θ < 0, so the vehicle moves south.
    assert!(v.truth(&x).v_ned.x < -1.0);
}

#[test]
fn delays_are_the_identified_ones() {
    let d = iris().input_delays_s();
    assert_eq!(d[ROLL], 0.156);
    assert_eq!(d[PITCH], 0.175);
    assert_eq!(d[THROTTLE], 0.0);
    assert_eq!(d[YAW], 0.0);
}

#[test]
fn yaw_rate_has_unit_dc_gain_and_turns_the_velocity() {
    let v = iris();
    let env = Environment::default();
    let mut u = trim(&v);
    // Full right yaw stick: ψ̇_max = 180 deg/s (Table 4.2) with the assumed unit DC gain.
    u[YAW] = 2016.0;
    let x = fly(&v, &u, &env, 5.0);
    let r = v.truth(&x).w_frd.z;
    assert!((r - std::f64::consts::PI).abs() < 1e-6, "{r}");
    // Heading 90 deg east: the same pitch command that moves south at ψ = 0 moves west.
    let mut s = v.rest_state(
        Vector3::zeros(),
        std::f64::consts::FRAC_PI_2,
        &v.trim_command_us(),
    );
    let mut u = trim(&v);
    u[PITCH] = 1700.0;
    for _ in 0..5000 {
        s = v.step(&s, &u, &env, 1e-3, Integrator::Rk4);
    }
    let vel = v.truth(&s).v_ned;
    assert!(
        vel.y < -0.5 && vel.x.abs() < 1e-9 * vel.y.abs().max(1.0),
        "{vel}"
    );
}

#[test]
fn throttle_above_hover_climbs_at_the_identified_rate() {
    // w' = Z_w w + Z_δ δ with Z_w = −0.46, Z_δ = −0.021 ft/s² per µs: 100 µs gives a
    // steady climb of 0.021·100/0.46 ft/s = 1.3915 m/s (seed 001 Table 3.1).
    let v = iris();
    let mut u = trim(&v);
    u[THROTTLE] = 1480.0;
    let x = fly(&v, &u, &Environment::default(), 30.0);
    let vz = v.truth(&x).v_ned.z;
    let expect = -0.021 * 100.0 / 0.46 * 0.3048;
    assert!((vz - expect).abs() < 1e-5, "{vz} vs {expect}");
}

#[test]
fn wind_carries_the_level_vehicle_through_the_damping() {
    // At zero tilt u' = X_u (u − u_wind): u → u_wind with time constant 1/0.1081 s.
    let v = iris();
    let env = Environment {
        wind_ned: Vector3::new(2.0, 0.0, 0.0),
        ..Environment::default()
    };
    let x = fly(&v, &trim(&v), &env, 20.0);
    let expect = 2.0 * (1.0 - (-0.1081 * 20.0_f64).exp());
    let vx = v.truth(&x).v_ned.x;
    assert!((vx - expect).abs() < 1e-6, "{vx} vs {expect}");
}

#[test]
fn file_errors_name_the_channel_and_key() {
    let text = builtin_identified_text("iris-plus-identified").unwrap();
    let none = |r: &str| Err(format!("no model `{r}`"));
    let bad = text.replace("attitude_state = \"theta\"", "attitude_state = \"pitch\"");
    let e = IdentifiedVehicle::from_toml_str("v.toml", &bad, &none)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("channel.pitch.attitude_state") && e.contains("`pitch`"),
        "{e}"
    );
    let bad = text.replace("model = \"iris-plus-yaw\"", "model = \"nowhere.toml\"");
    let e = IdentifiedVehicle::from_toml_str("v.toml", &bad, &none)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("channel.yaw.model") && e.contains("nowhere.toml"),
        "{e}"
    );
    let bad = text.replace("[channel.yaw]", "[channel.yawn]");
    let e = IdentifiedVehicle::from_toml_str("v.toml", &bad, &none)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("channel.yawn") && e.contains("channel.yaw: missing"),
        "{e}"
    );
}
