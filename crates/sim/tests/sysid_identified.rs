//! Closed-loop identification of a flown record: a Tischler sweep (seed
//! `001_4e85cbc9babbdfaf.txt` §3.3) injected after the dynamic-inversion controller into
//! the pitch stick of `iris-plus-identified` while it holds position, then the pitch
//! response identified by `rotorlab-sysid` and compared with the vehicle's own channel
//! model (seed 001 Table 3.1 longitudinal model with τ_long = 0.175 s).
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

mod common;

use nalgebra::Complex;
use rand::{RngExt, SeedableRng};
use rotorlab_sim::Scenario;
use rotorlab_sysid::freq::{FrfOptions, Segment, estimate_frf};
use rotorlab_sysid::signal::{SweepParams, TischlerSweep};
use rotorlab_vehicle::identified::{PITCH, builtin_model_text};

/// θ/δ of models/iris-plus-long.toml at `w` rad/s: `[0 1 0 0] (jωI − A)⁻¹ B e^{−jωτ}`.
fn true_response(w: f64) -> Complex<f64> {
    let f = rotorlab_lti::parse_model_file(builtin_model_text("iris-plus-long").unwrap()).unwrap();
    let rotorlab_lti::Model::Ss(ss) = f.model else {
        panic!("state space")
    };
    common::frf::state_response(ss.a(), ss.b(), 1, 0, w) * Complex::from_polar(1.0, -w * 0.175)
}

/// With 20 dB output noise (σ = rms(θ)/10 added to the logged pitch), the estimate over
/// 0.5–12 rad/s is within 1 dB and 5° of the true θ/δ wherever the coherence is at least
/// 0.8, and that band spans more than two octaves. The sweep runs to 25 rad/s, about twice
/// the highest frequency analysed (docs/sysid.md: the end of a sweep biases the phase).
#[test]
fn sweep_in_closed_loop_identifies_the_pitch_channel() {
    let dir = tempfile::tempdir().unwrap();
    let sweep = TischlerSweep::new(SweepParams {
        omega_min_rad_s: 0.5,
        omega_max_rad_s: 25.0,
        t_rec_s: 90.0,
        t_fade_s: 5.0,
        amplitude: 150.0,
        ..SweepParams::default()
    })
    .unwrap()
    .generate(0.01)
    .unwrap();
    let csv = sweep.to_table("sweep", "us").unwrap().to_csv_string();
    std::fs::write(dir.path().join("sweep.csv"), csv).unwrap();
    let scenario = r#"
format = "rotorlab-scenario-1"
name = "pitch-sweep"
vehicle = "iris-plus-identified"
duration_s = 100.0
[log]
rate_hz = 100.0
[initial]
position_m = [0.0, 0.0, -1.5]
[controller]
kind = "dynamic_inversion"
[[setpoint]]
t_s = 0.0
level = "velocity"
velocity_ned_m_s = [0.0, 0.0, 0.0]
[[injection]]
signal_csv = "sweep.csv"
at = "rc_pitch_us"
start_s = 5.0
"#;
    let s = Scenario::from_toml_str("sweep.toml", scenario, dir.path()).unwrap();
    let stick = *s.plant.identified().unwrap().channel(PITCH).stick();
    let log = rotorlab_sim::run(&s).unwrap().log;
    let t = log.column("t").unwrap();
    let range: Vec<usize> = (0..t.len())
        .filter(|&k| t[k] >= 5.0 && t[k] < 95.0)
        .collect();
    let rc = log.column("rc_pitch_us").unwrap();
    let pitch = log.column("pitch").unwrap();
    // The model input is what the autopilot makes of the stick (deadband removed).
    let delta: Vec<f64> = range.iter().map(|&k| stick.model_input(rc[k])).collect();
    let mut theta: Vec<f64> = range.iter().map(|&k| pitch[k]).collect();
    let rms = (theta.iter().map(|v| v * v).sum::<f64>() / theta.len() as f64).sqrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for v in &mut theta {
        let n: f64 = rng.sample(rand_distr::StandardNormal);
        *v += 0.1 * rms * n;
    }
    let mut opts = FrfOptions::for_record(90.0).unwrap();
    opts.omega_min_rad_s = 0.5;
    opts.omega_max_rad_s = 12.0;
    let est = estimate_frf(
        &[Segment {
            input: &delta,
            output: &theta,
        }],
        0.01,
        &opts,
    )
    .unwrap();
    let (lo, hi) = common::frf::assert_close(&est, 0.8, true_response, 1.0, 5.0);
    assert!(hi / lo > 4.0, "coherent band {lo}..{hi} rad/s");
}
