//! The gimbal testbed's equations of motion (seed 002 §3.3.2, re-derived) against
//! references that do not share their derivation: the Lagrangian differenced
//! numerically, conservation laws, the free rigid body and the closed forms of
//! docs/testbed.md. Each test states its reference and tolerance.
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use nalgebra::{Matrix3, Vector3};
use rotorlab_vehicle::dynamics::{Environment, derivative};
use rotorlab_vehicle::testbed::dynamics::{PartInertias, jacobians};
use rotorlab_vehicle::testbed::{GimbalTestbed, TestbedState};
use rotorlab_vehicle::{Integrator, MAX_ROTORS, Plant, State};

/// splitmix64: a deterministic uniform stream in [lo, hi).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
    fn vec(&mut self, a: f64) -> Vector3<f64> {
        Vector3::new(
            self.uniform(-a, a),
            self.uniform(-a, a),
            self.uniform(-a, a),
        )
    }
    /// A random symmetric positive definite inertia with moments in [0.01, 0.1].
    fn inertia(&mut self) -> Matrix3<f64> {
        let axis = self.vec(1.0).normalize();
        let r = nalgebra::Rotation3::from_axis_angle(
            &nalgebra::Unit::new_normalize(axis),
            self.uniform(-3.0, 3.0),
        );
        let d = Matrix3::from_diagonal(&Vector3::new(
            self.uniform(0.01, 0.1),
            self.uniform(0.01, 0.1),
            self.uniform(0.01, 0.1),
        ));
        r.matrix() * d * r.matrix().transpose()
    }
}

fn shipped() -> GimbalTestbed {
    GimbalTestbed::builtin("iris-plus-testbed").unwrap()
}

fn no_ground() -> Environment {
    Environment {
        ground_z_ned: None,
        ..Environment::default()
    }
}

/// `d/dt ∂L/∂q̇ − ∂L/∂q` from the kinetic energy alone, along the trajectory
/// through `(q, q̇, q̈)`: ∂L/∂q̇ by central differences with step 0.5 rad/s (exact up
/// to rounding, L being quadratic in q̇), its time derivative and ∂L/∂q by central
/// differences with steps 1e-4 s and 1e-6 rad.
fn lagrange_residual_fd(
    p: &PartInertias,
    q: &Vector3<f64>,
    qd: &Vector3<f64>,
    qdd: &Vector3<f64>,
) -> Vector3<f64> {
    let l = |q: &Vector3<f64>, qd: &Vector3<f64>| p.kinetic_energy(q, qd);
    let momentum = |q: &Vector3<f64>, qd: &Vector3<f64>| {
        let h = 0.5;
        Vector3::from_fn(|k, _| {
            let e = Vector3::ith(k, h);
            (l(q, &(qd + e)) - l(q, &(qd - e))) / (2.0 * h)
        })
    };
    let dt = 1e-4;
    let fwd = momentum(&(q + qd * dt + qdd * (0.5 * dt * dt)), &(qd + qdd * dt));
    let back = momentum(&(q - qd * dt + qdd * (0.5 * dt * dt)), &(qd - qdd * dt));
    let dp_dt = (fwd - back) / (2.0 * dt);
    let hq = 1e-6;
    let dl_dq = Vector3::from_fn(|k, _| {
        let e = Vector3::ith(k, hq);
        (l(&(q + e), qd) - l(&(q - e), qd)) / (2.0 * hq)
    });
    dp_dt - dl_dq
}

/// The implemented `M(q) q̈ + c(q, q̇)` equals the numerically differenced
/// Lagrangian at 200 random states (angles in ±1.4 rad, rates ±3 rad/s,
/// accelerations ±10 rad/s²), for the shipped testbed and for random full
/// (non-diagonal) inertias of all three parts: |difference| ≤ 1e-6 (1 + |M q̈ + c|)
/// (the differencing error is ~1e-7 at these steps: worst measured 8e-8).
#[test]
fn equations_match_numerically_differenced_lagrangian() {
    let mut rng = Rng(2);
    let tb = *shipped().inertias();
    let mut worst: f64 = 0.0;
    for trial in 0..200 {
        let p = if trial % 2 == 0 {
            tb
        } else {
            PartInertias {
                a: rng.inertia(),
                b: rng.inertia(),
                c: rng.inertia(),
            }
        };
        let q = rng.vec(1.4);
        let qd = rng.vec(3.0);
        let qdd = rng.vec(10.0);
        let lhs = p.mass_matrix(&q) * qdd + p.coriolis(&q, &qd);
        let fd = lagrange_residual_fd(&p, &q, &qd, &qdd);
        let err = (lhs - fd).norm() / (1.0 + lhs.norm());
        worst = worst.max(err);
        assert!(err < 1e-6, "trial {trial}: {lhs} vs {fd}");
    }
    assert!(worst < 1e-6, "worst relative error {worst:e}");
}

/// `M(q)` is symmetric positive definite for the shipped testbed, even at θ = ±90°
/// (ring A's I_Azz > 0 removes the gimbal lock of C alone); tolerance 1e-15 on the
/// asymmetry, the smallest eigenvalue ≥ I_Cxx·1e-3.
#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let p = *shipped().inertias();
    let mut rng = Rng(5);
    for _ in 0..100 {
        let mut q = rng.vec(3.0);
        let half_pi = std::f64::consts::FRAC_PI_2;
        q.y = rng.uniform(-half_pi, half_pi);
        let m = p.mass_matrix(&q);
        assert!((m - m.transpose()).amax() < 1e-15);
        let min = m.symmetric_eigenvalues().min();
        assert!(min > 0.0218e-3, "{min}");
    }
}

/// Rotors off, no friction: the kinetic energy (the whole Lagrangian) and the
/// momentum conjugate to the cyclic yaw, p_ψ = ∂T/∂ψ̇, are conserved. RK4 at
/// dt = 1 ms over 10 s of tumbling (rates up to 3 rad/s): relative drift of each
/// ≤ 1e-11 (measured 3e-14 for the energy; the RK4 error is O(dt⁴)).
#[test]
fn free_motion_conserves_energy_and_yaw_momentum() {
    let tb = shipped();
    let p = *tb.inertias();
    let mut x = TestbedState {
        phi_c: 0.3,
        theta_b: -0.4,
        psi_a: 0.1,
        phi_c_dot: 3.0,
        theta_b_dot: -1.5,
        psi_a_dot: 1.0,
        ..TestbedState::default()
    };
    let energy = |x: &TestbedState| p.kinetic_energy(&x.q(), &x.q_dot());
    let p_psi = |x: &TestbedState| (p.mass_matrix(&x.q()) * x.q_dot()).z;
    let (e0, h0) = (energy(&x), p_psi(&x));
    let u = [0.0; MAX_ROTORS];
    let env = no_ground();
    let mut worst_e: f64 = 0.0;
    let mut worst_h: f64 = 0.0;
    for _ in 0..10_000 {
        x = tb.step(&x, &u, &env, 1e-3, Integrator::Rk4);
        worst_e = worst_e.max((energy(&x) / e0 - 1.0).abs());
        worst_h = worst_h.max((p_psi(&x) / h0 - 1.0).abs());
    }
    assert!(x.omega_rad_s.iter().all(|w| *w == 0.0));
    assert!(
        (x.phi_c - 0.3).abs() > 1.0,
        "the vehicle should have rolled through large angles"
    );
    assert!(worst_e < 1e-11, "energy drift {worst_e:e}");
    assert!(worst_h < 1e-11, "yaw momentum drift {worst_h:e}");
}

/// Work–energy with the rotors on and bearing friction: over 2 s from rest with a
/// constant unequal rotor command (rotors already at it, so no motor transient),
/// `T(t) − T(0) = ∫ (τ_frd · ω_C − Σ b_i q̇_i²) dt`; the power is sampled every
/// RK4 step (1 ms) and integrated by the trapezoid rule (error O(dt²) ≈ 1e-7
/// relative); tolerance 1e-5 of the work done.
#[test]
fn rotor_torque_and_friction_do_the_work() {
    let base = shipped();
    let tb = GimbalTestbed::new(
        "with friction",
        base.vehicle().clone(),
        base.inertias().a,
        base.inertias().b,
        Vector3::new(0.002, 0.01, 0.02),
    )
    .unwrap();
    let mut u = [0.0; MAX_ROTORS];
    u[..4].copy_from_slice(&[420.0, 380.0, 400.0, 395.0]);
    let mut x = TestbedState {
        omega_rad_s: u,
        ..TestbedState::default()
    };
    let env = no_ground();
    let energy = |x: &TestbedState| tb.inertias().kinetic_energy(&x.q(), &x.q_dot());
    let power = |x: &TestbedState| {
        let (tau, _) = tb.body_torque_frd(x, &u, &env);
        let w = jacobians(x.phi_c, x.theta_b).w[2] * x.q_dot();
        let qd = x.q_dot();
        tau.dot(&w) - tb.friction_nm_s_per_rad().dot(&qd.component_mul(&qd))
    };
    let dt = 1e-3;
    let e0 = energy(&x);
    let mut work = 0.0;
    let mut p_prev = power(&x);
    for _ in 0..2000 {
        x = tb.step(&x, &u, &env, dt, Integrator::Rk4);
        let p = power(&x);
        work += 0.5 * dt * (p + p_prev);
        p_prev = p;
    }
    let gained = energy(&x) - e0;
    assert!(
        gained > 1e-3,
        "the rotors should have spun the gimbal up: {gained}"
    );
    assert!(
        (gained - work).abs() < 1e-5 * work.abs(),
        "ΔT = {gained}, work = {work}"
    );
}

/// Rings of zero inertia: the vehicle C moves as the free rigid body. At any state
/// off gimbal lock `W_C` is invertible and `Σ W_iᵀ(I_i ω̇_i + ω_i × I_i ω_i) = W_Cᵀ τ`
/// reduces to Euler's equations, so C's body acceleration `ω̇_C = W_C q̈ + Ẇ_C q̇`
/// equals the rotor vehicle's `ω̇` ([`derivative`], the free IRIS+ with the same
/// rotors, gyroscopic terms included). 50 random near-hover states (angles ±0.1 rad,
/// rates ±1 rad/s, rotor speeds hover ± 50 rad/s): tolerance 1e-9 (1 + |ω̇|).
#[test]
fn zero_inertia_rings_give_the_free_rigid_body() {
    let base = shipped();
    let v = base.vehicle().clone();
    let tb = GimbalTestbed::new(
        "no rings",
        v.clone(),
        Matrix3::zeros(),
        Matrix3::zeros(),
        Vector3::zeros(),
    )
    .unwrap();
    let hover = v.trim_guess(9.80665);
    let env = no_ground();
    let mut rng = Rng(9);
    for _ in 0..50 {
        let q = rng.vec(0.1);
        let qd = rng.vec(1.0);
        let mut omega = [0.0; MAX_ROTORS];
        let mut cmd = [0.0; MAX_ROTORS];
        for i in 0..4 {
            omega[i] = hover[i] + rng.uniform(-50.0, 50.0);
            cmd[i] = hover[i] + rng.uniform(-50.0, 50.0);
        }
        let x = TestbedState {
            phi_c: q.x,
            theta_b: q.y,
            psi_a: q.z,
            phi_c_dot: qd.x,
            theta_b_dot: qd.y,
            psi_a_dot: qd.z,
            omega_rad_s: omega,
        };
        let d = tb.derivative(&x, &cmd, &env);
        let j = jacobians(q.x, q.y);
        let w_dot_c = j.d_phi[2] * qd.x + j.d_theta[2] * qd.y;
        let dw_testbed = j.w[2] * d.ddq + w_dot_c * qd;
        let free = State {
            q_ned_from_frd: rotorlab_vehicle::frames::quat_from_euler_zyx(q.x, q.y, q.z),
            w_frd: j.w[2] * qd,
            omega_rad_s: omega,
            ..State::default()
        };
        let df = derivative(&v, &free, &cmd, &env);
        let err = (dw_testbed - df.dw_frd).norm();
        assert!(
            err < 1e-9 * (1.0 + df.dw_frd.norm()),
            "{dw_testbed} vs {}",
            df.dw_frd
        );
        assert_eq!(d.domega, df.domega, "same motor model");
    }
}

/// Zero-inertia rings, about hover with small angles and at rest: the roll,
/// pitch and yaw accelerations are Euler's `J⁻¹ τ` to first order in the angles
/// (`W_C = I + O(angle)`): at 0.01 rad the difference is ≤ 2 % of |J⁻¹ τ|, at
/// exactly level ≤ 1e-12 (1 + |J⁻¹τ|).
#[test]
fn zero_inertia_rings_small_angles_match_euler_equations() {
    let base = shipped();
    let v = base.vehicle().clone();
    let tb = GimbalTestbed::new(
        "no rings",
        v.clone(),
        Matrix3::zeros(),
        Matrix3::zeros(),
        Vector3::zeros(),
    )
    .unwrap();
    let hover = v.trim_guess(9.80665);
    let mut cmd = [0.0; MAX_ROTORS];
    for i in 0..4 {
        cmd[i] = hover[i] + [30.0, -20.0, 10.0, -5.0][i];
    }
    let env = no_ground();
    for (angle, tol) in [(0.0, 1e-12), (0.01, 0.02)] {
        let x = TestbedState {
            phi_c: angle,
            theta_b: -angle,
            psi_a: 0.5,
            omega_rad_s: cmd,
            ..TestbedState::default()
        };
        let (tau, _) = tb.body_torque_frd(&x, &cmd, &env);
        let euler = v.inertia_inv() * tau;
        let d = tb.derivative(&x, &cmd, &env);
        let scale = if angle == 0.0 {
            1.0 + euler.norm()
        } else {
            euler.norm()
        };
        assert!(
            (d.ddq - euler).norm() <= tol * scale,
            "angle {angle}: {} vs {euler}",
            d.ddq
        );
    }
}
