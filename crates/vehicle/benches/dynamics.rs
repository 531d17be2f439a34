//! Raw dynamics step of a 4-rotor vehicle with motor lag
//! (target ≥ 5 million RK4 steps per second on one core).
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use divan::{Bencher, black_box};
use rotorlab_vehicle::dynamics::Environment;
use rotorlab_vehicle::{Integrator, MAX_ROTORS, State, VehicleParams, builtin, step};

fn main() {
    divan::main();
}

fn setup() -> (VehicleParams, State, [f64; MAX_ROTORS], Environment) {
    let v = builtin::load("iris-plus").unwrap();
    let trim = rotorlab_vehicle::hover::hover_omega_standard(&v).unwrap();
    let s = State {
        p_ned: nalgebra::Vector3::new(0.0, 0.0, -10.0),
        v_ned: nalgebra::Vector3::new(0.5, -0.2, 0.1),
        q_ned_from_frd: nalgebra::UnitQuaternion::from_euler_angles(0.05, -0.03, 0.3),
        w_frd: nalgebra::Vector3::new(0.1, -0.2, 0.05),
        omega_rad_s: trim,
    };
    let mut cmd = trim;
    cmd[0] += 5.0;
    let env = Environment {
        wind_ned: nalgebra::Vector3::new(1.0, 0.5, 0.0),
        ..Environment::default()
    };
    (v, s, cmd, env)
}

/// One RK4 step from a fixed state (independent calls).
#[divan::bench]
fn rk4_step(b: Bencher) {
    let (v, s, cmd, env) = setup();
    b.bench_local(|| {
        step(
            black_box(&v),
            black_box(&s),
            &cmd,
            &env,
            1e-3,
            Integrator::Rk4,
        )
    });
}

/// 1000 chained RK4 steps, each from the previous state as in a simulation: divide by 1000
/// for the per-step time. This is what `rotorlab bench` reports.
#[divan::bench(sample_count = 50)]
fn rk4_step_chained_x1000(b: Bencher) {
    let (v, s0, cmd, env) = setup();
    b.bench_local(|| {
        let mut s = s0;
        for _ in 0..1000 {
            s = step(&v, black_box(&s), &cmd, &env, 1e-4, Integrator::Rk4);
        }
        s
    });
}

/// One RK4 step of a vehicle with every `[aero]` term on (RotorPy's Hummingbird with
/// a thrust cap and ground effect added), 2 m above the ground: the cost of the terms.
#[divan::bench]
fn rk4_step_aero(b: Bencher) {
    let text = include_str!("../tests/fixtures/hummingbird.toml")
        .replace("[aero]\n", "[aero]\nmax_thrust_per_rotor_n = 20.0\n")
        + "\n[aero.ground_effect]\nrotor_radius_m = 0.1\n";
    let v = VehicleParams::from_toml_str("hummingbird.toml", &text).unwrap();
    let trim = rotorlab_vehicle::hover::hover_omega_standard(&v).unwrap();
    let (_, mut s, _, env) = setup();
    s.p_ned.z = -2.0;
    s.omega_rad_s = trim;
    let mut cmd = trim;
    cmd[0] += 5.0;
    b.bench_local(|| {
        step(
            black_box(&v),
            black_box(&s),
            &cmd,
            &env,
            1e-3,
            Integrator::Rk4,
        )
    });
}

/// One semi-implicit Euler step from a fixed state.
#[divan::bench]
fn semi_implicit_euler_step(b: Bencher) {
    let (v, s, cmd, env) = setup();
    b.bench_local(|| {
        step(
            black_box(&v),
            black_box(&s),
            &cmd,
            &env,
            1e-3,
            Integrator::SemiImplicitEuler,
        )
    });
}

/// One RK4 step of the IRIS+ on the seed 002 gimbal testbed (`vehicles/iris-plus-testbed.toml`)
/// from a tilted, turning state.
#[divan::bench]
fn testbed_rk4_step(b: Bencher) {
    use rotorlab_vehicle::{GimbalTestbed, Plant, TestbedState};
    let t = GimbalTestbed::builtin("iris-plus-testbed").unwrap();
    let (_, s, cmd, env) = setup();
    let x = TestbedState {
        phi_c: 0.05,
        theta_b: -0.03,
        psi_a: 0.3,
        phi_c_dot: 0.1,
        theta_b_dot: -0.2,
        psi_a_dot: 0.05,
        omega_rad_s: s.omega_rad_s,
    };
    b.bench_local(|| t.step(black_box(&x), &cmd, &env, 1e-3, Integrator::Rk4));
}
