//! The gimbal testbed through the `Plant` seam: truth, accelerometer, rest and
//! trim, per-axis inertias at rest, integrator order, tangent model and rotor
//! faults. Each test states its reference and tolerance.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{UnitQuaternion, Vector3};
use rotorlab_vehicle::dynamics::{Environment, wrench};
use rotorlab_vehicle::frames::euler_zyx_from_quat;
use rotorlab_vehicle::plant::MAX_INPUTS;
use rotorlab_vehicle::testbed::dynamics::jacobians;
use rotorlab_vehicle::{GimbalTestbed, Integrator, MAX_ROTORS, Plant, RotorHealth, TestbedState};

const G: f64 = 9.80665;

fn tb() -> GimbalTestbed {
    GimbalTestbed::builtin("iris-plus-testbed").unwrap()
}

fn no_ground() -> Environment {
    Environment {
        ground_z_ned: None,
        ..Environment::default()
    }
}

fn state(q: [f64; 3], qd: [f64; 3], omega: &[f64]) -> TestbedState {
    let mut x = TestbedState {
        phi_c: q[0],
        theta_b: q[1],
        psi_a: q[2],
        phi_c_dot: qd[0],
        theta_b_dot: qd[1],
        psi_a_dot: qd[2],
        ..TestbedState::default()
    };
    x.omega_rad_s[..omega.len()].copy_from_slice(omega);
    x
}

fn input(u: &[f64]) -> [f64; MAX_INPUTS] {
    let mut out = [0.0; MAX_INPUTS];
    out[..u.len()].copy_from_slice(u);
    out
}

/// Truth: the attitude is ring A's yaw, then B's pitch, then C's roll,
/// `Rz(ψ) Ry(θ) Rx(φ)` composed here from axis-angle rotations, and its ZYX
/// Euler angles are (φ, θ, ψ) again; `w_frd = W_C q̇`; the position is the fixed
/// pivot, the velocity zero. Tolerance 1e-12 (rounding).
#[test]
fn truth_is_zyx_attitude_of_the_vehicle_at_the_pivot() {
    let t = tb().with_pivot_ned(Vector3::new(0.0, 0.0, -1.2));
    let x = state([0.4, -0.6, 2.5], [0.3, -0.2, 0.7], &[400.0; 4]);
    let tr = t.truth(&x);
    let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.5)
        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -0.6)
        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.4);
    assert!(tr.q_ned_from_frd.angle_to(&q) < 1e-12);
    let (r, p, y) = euler_zyx_from_quat(&tr.q_ned_from_frd);
    assert!((r - 0.4).abs() < 1e-12 && (p + 0.6).abs() < 1e-12 && (y - 2.5).abs() < 1e-12);
    let w = jacobians(0.4, -0.6).w[2] * Vector3::new(0.3, -0.2, 0.7);
    assert!((tr.w_frd - w).norm() < 1e-12);
    assert_eq!(tr.p_ned, Vector3::new(0.0, 0.0, -1.2));
    assert_eq!(tr.v_ned, Vector3::zeros());
    assert_eq!(tr.n_rotors, 4);
    assert_eq!(tr.omega_rad_s[3], 400.0);
}

/// The accelerometer on C with the centre fixed reads `Rᵀ(0, 0, −g)`: level
/// (0, 0, −g); rolled by φ (0, −g sin φ, −g cos φ); pitched by θ
/// (g sin θ, 0, −g cos θ); any yaw changes nothing. Tolerance 1e-12 m/s².
#[test]
fn specific_force_is_minus_gravity_in_frd() {
    let t = tb();
    let env = no_ground();
    let u = input(&[500.0; 4]);
    let f = |q: [f64; 3]| t.specific_force_frd(&state(q, [1.0, 2.0, 3.0], &[0.0; 4]), &u, &env);
    let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() < 1e-12;
    assert!(close(f([0.0, 0.0, 1.0]), Vector3::new(0.0, 0.0, -G)));
    let r: f64 = 0.5;
    assert!(close(
        f([r, 0.0, -2.0]),
        Vector3::new(0.0, -G * r.sin(), -G * r.cos())
    ));
    assert!(close(
        f([0.0, r, 0.7]),
        Vector3::new(G * r.sin(), 0.0, -G * r.cos())
    ));
}

/// At rest and level with the vehicle's hover command (zero torque; the hover
/// solve's residual is ~1e-12 N·m), nothing moves: |q̈| < 1e-9 rad/s², rotor
/// accelerations 0 (they start at the command). `rest_state` puts ring A at the
/// yaw asked for and ignores the position (the pivot is fixed).
#[test]
fn hover_command_at_rest_is_a_trim() {
    let t = tb();
    let u = t.trim_guess(G);
    let x = t.rest_state(Vector3::new(5.0, 5.0, -5.0), 0.8, &u);
    assert_eq!(x.psi_a, 0.8);
    assert_eq!(t.truth(&x).p_ned, Vector3::zeros());
    let mut cmd = [0.0; MAX_ROTORS];
    cmd[..4].copy_from_slice(&u);
    let d = t.derivative(&x, &cmd, &no_ground());
    assert!(d.ddq.norm() < 1e-9, "{}", d.ddq);
    assert!(d.domega.iter().all(|w| w.abs() < 1e-9));
}

/// Level and at rest, each axis accelerates with the inertia about it (seed 002
/// eq. 3.8 with the shipped numbers, I_C from Table 3.3): roll I_Cxx = 0.0218;
/// pitch I_Byy + I_Cyy = (½·2.464·0.45² + ½·0.784·0.9²) + 0.0110; yaw
/// I_Azz + I_Bzz + I_Czz = 2.737·0.5² + (2.464·0.45² + ½·0.784·0.9²) + 0.0301
/// kg·m². The torque is the rotor vehicle's own wrench at those speeds. Relative
/// tolerance 1e-12.
#[test]
fn level_axes_see_the_summed_inertias() {
    let t = tb();
    let omega = [450.0, 380.0, 420.0, 360.0];
    let x = state([0.0; 3], [0.0; 3], &omega);
    let mut w = [0.0; MAX_ROTORS];
    w[..4].copy_from_slice(&omega);
    let tau = wrench(
        t.vehicle(),
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
        &w,
        &Vector3::zeros(),
    )
    .m_rotors_frd;
    let i_pitch = 0.5 * 2.464 * 0.45f64.powi(2) + 0.5 * 0.784 * 0.9f64.powi(2) + 0.0110;
    let i_yaw = 2.737 * 0.25 + 2.464 * 0.45f64.powi(2) + 0.5 * 0.784 * 0.81 + 0.0301;
    let want = Vector3::new(tau.x / 0.0218, tau.y / i_pitch, tau.z / i_yaw);
    let d = t.derivative(&x, &w, &no_ground());
    for k in 0..3 {
        assert!(
            (d.ddq[k] - want[k]).abs() < 1e-12 * want[k].abs(),
            "axis {k}: {} vs {}",
            d.ddq[k],
            want[k]
        );
    }
    assert!(
        tau.iter().all(|v| v.abs() > 1e-3),
        "all three torques non-zero: {tau}"
    );
}

/// RK4's error falls with the 4th power of the step: 1 s of tumbling with
/// unequal rotors, against dt = 1e-4 s; halving dt from 20 ms to 10 ms divides the
/// error by 16 (accepted 11–22). Semi-implicit Euler is first order (ratio 2,
/// accepted 1.6–2.6).
#[test]
fn integrators_converge_at_their_order() {
    let t = tb();
    let env = no_ground();
    let u = input(&[520.0, 300.0, 450.0, 380.0]);
    let x0 = state([0.2, -0.3, 0.1], [1.0, -0.5, 0.8], &[400.0; 4]);
    let run = |dt: f64, integ: Integrator| {
        let n = (1.0 / dt).round() as usize;
        let mut x = x0;
        for _ in 0..n {
            x = t.step(&x, &u, &env, dt, integ);
        }
        Vector3::new(x.phi_c, x.theta_b, x.psi_a)
    };
    for (integ, lo, hi) in [
        (Integrator::Rk4, 11.0, 22.0),
        (Integrator::SemiImplicitEuler, 1.6, 2.6),
    ] {
        let reference = run(1e-4, Integrator::Rk4);
        let e1 = (run(0.02, integ) - reference).norm();
        let e2 = (run(0.01, integ) - reference).norm();
        let ratio = e1 / e2;
        assert!(
            (lo..hi).contains(&ratio),
            "{integ:?}: {e1:e} / {e2:e} = {ratio}"
        );
    }
}

/// The tangent model is the flat layout: at `dx = 0` the rates are the state
/// derivative itself (q̇, q̈, ω̇), and at a `dx` they are the derivative at the
/// state plus `dx` (bit-identical, same arithmetic). Labels: 6 gimbal + 4 rotors.
#[test]
fn tangent_rates_are_the_derivative_at_the_shifted_state() {
    let t = tb();
    let env = no_ground();
    let u = [430.0, 410.0, 400.0, 390.0];
    let base = state([0.1, 0.2, 0.3], [0.4, -0.5, 0.6], &[420.0; 4]);
    assert_eq!(t.tangent_labels().len(), 10);
    assert_eq!(t.tangent_labels()[5], "psi_dot");
    assert_eq!(
        t.input_labels(),
        vec!["omega_cmd_1", "omega_cmd_2", "omega_cmd_3", "omega_cmd_4"]
    );
    let mut cmd = [0.0; MAX_ROTORS];
    cmd[..4].copy_from_slice(&u);
    let dx = [0.01, -0.02, 0.03, 0.1, 0.2, -0.3, 5.0, -5.0, 1.0, 0.0];
    let shifted = state(
        [0.11, 0.18, 0.33],
        [0.5, -0.3, 0.3],
        &[425.0, 415.0, 421.0, 420.0],
    );
    for (at, x) in [(vec![0.0; 10], base), (dx.to_vec(), shifted)] {
        let r = t.tangent_rates(&base, &at, &u, &env);
        let d = t.derivative(&x, &cmd, &env);
        let mut want = Vec::new();
        want.extend_from_slice(d.dq.as_slice());
        want.extend_from_slice(d.ddq.as_slice());
        want.extend_from_slice(&d.domega[..4]);
        for (a, b) in r.iter().zip(&want) {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "{r:?} vs {want:?}"
            );
        }
    }
}

/// A failed rotor (efficiency 0 on rotor 1) changes the torque exactly as on the
/// free vehicle: the degraded testbed's level, at-rest roll acceleration is the
/// degraded vehicle's roll torque over I_Cxx (tolerance 1e-12 relative); commands
/// are clamped to the vehicle's limits (ω_max 690.73 rad/s, iris-plus.toml).
#[test]
fn rotor_health_and_limits_come_from_the_vehicle() {
    let t = tb();
    let mut h = RotorHealth::default();
    h.efficiency[0] = 0.0;
    let degraded = t.with_rotor_health(&h).unwrap();
    let w = [450.0, 450.0, 450.0, 450.0, 0.0, 0.0, 0.0, 0.0];
    let x = state([0.0; 3], [0.0; 3], &w[..4]);
    let d = degraded.derivative(&x, &w, &no_ground());
    let v = t.vehicle().with_rotor_health(&h);
    let tau = wrench(
        &v,
        &UnitQuaternion::identity(),
        &Vector3::zeros(),
        &w,
        &Vector3::zeros(),
    )
    .m_rotors_frd;
    assert!((d.ddq.x - tau.x / 0.0218).abs() < 1e-12 * (tau.x / 0.0218).abs());
    assert!(
        tau.x.abs() > 0.1,
        "a lost front-right rotor rolls the vehicle: {tau}"
    );
    let c = t.clamp_input(&input(&[1e4, 300.0, f64::NAN, 0.0]));
    assert_eq!(c[0], 690.73);
    assert_eq!(c[1], 300.0);
    assert_eq!(c[2], 141.79, "NaN is idle");
    assert_eq!(c[3], 0.0, "an exact 0 stops the rotor");
}

/// `state_from_attitude` inverts `truth` for the attitude and body rates: from the
/// truth of a state (|θ| < 90°, ψ in (−π, π]) it returns that state (tolerance
/// 1e-9); at θ = 90° it declines (W_C singular).
#[test]
fn state_from_attitude_inverts_truth() {
    let t = tb();
    let x = state(
        [-0.7, 1.2, -2.9],
        [0.4, -1.1, 0.6],
        &[300.0, 310.0, 320.0, 330.0],
    );
    let tr = t.truth(&x);
    let back = t
        .state_from_attitude(&tr.q_ned_from_frd, &tr.w_frd, &tr.omega_rad_s[..4])
        .unwrap();
    let (a, b) = (x.to_vec(4), back.to_vec(4));
    for (u, v) in a.iter().zip(&b) {
        assert!((u - v).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    let locked =
        rotorlab_vehicle::frames::quat_from_euler_zyx(0.0, std::f64::consts::FRAC_PI_2, 0.0);
    assert!(
        t.state_from_attitude(&locked, &Vector3::zeros(), &[])
            .is_none()
    );
}
