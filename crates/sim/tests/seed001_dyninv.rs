//! Seed 001 (`001_4e85cbc9babbdfaf.txt`) §4.3: dynamic inversion with position hold and
//! Go to Position on the identified IRIS+ (`scenarios/seed001-dyninv-go-home.toml`).
#![allow(clippy::panic, clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use rotorlab_sim::Scenario;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn col_at(log: &rotorlab_sim::log::LogTable, name: &str, t: f64) -> f64 {
    let ts = log.column("t").unwrap();
    let k = ts.iter().position(|x| (x - t).abs() < 1e-9).unwrap();
    log.column(name).unwrap()[k]
}

fn fly(text: &str) -> rotorlab_sim::log::LogTable {
    let s = Scenario::from_toml_str("di.toml", text, &root()).unwrap();
    rotorlab_sim::run(&s).unwrap().log
}

/// The stick flies 0.5 m/s east for 6 s: the commanded position integrates the filtered
/// command, 0.5 · 6 = 3.0 m (the filter keeps the area). Released, the vehicle holds
/// it: within 5 cm at 14 s (3.3 cm short measured, the position integrator still
/// converging). Go Home then returns it with at most 25 % overshoot (16 % measured: the
/// lightly damped response the thesis reports before raising ζ) and within 10 cm of home
/// at 40 s (5.7 cm measured); the altitude never moves (decoupled heave, Z_w inverted).
#[test]
fn holds_the_released_position_and_goes_home() {
    let text = std::fs::read_to_string(root().join("seed001-dyninv-go-home.toml")).unwrap();
    let log = fly(&text);
    assert!(
        (col_at(&log, "y", 14.0) - 3.0).abs() < 0.05,
        "{}",
        col_at(&log, "y", 14.0)
    );
    let after: Vec<f64> = log
        .column("t")
        .unwrap()
        .iter()
        .zip(log.column("y").unwrap())
        .filter(|(t, _)| **t > 14.0)
        .map(|(_, y)| y)
        .collect();
    let undershoot = after.iter().fold(0.0_f64, |m, y| m.min(*y));
    assert!(undershoot > -0.25 * 3.0, "{undershoot}");
    assert!(
        col_at(&log, "y", 40.0).abs() < 0.1,
        "{}",
        col_at(&log, "y", 40.0)
    );
    assert!(
        log.column("z")
            .unwrap()
            .iter()
            .all(|z| (z + 1.5).abs() < 1e-9)
    );
}

/// Starting at heading 90°, the same east flight is flown by the pitch channel; Go Home
/// (yaw 0°) turns the heading back while the position error, formed in the inertial
/// frame and rotated into the turning heading frame, still brings the vehicle home:
/// heading within 1° of 0 and position within 15 cm at 40 s.
#[test]
fn goes_home_while_turning_the_heading() {
    let text = std::fs::read_to_string(root().join("seed001-dyninv-go-home.toml")).unwrap();
    let turned = text.replace(
        "position_m = [0.0, 0.0, -1.5]\n\n[controller]",
        "position_m = [0.0, 0.0, -1.5]\neuler_deg = [0.0, 0.0, 90.0]\n\n[controller]",
    );
    assert_ne!(turned, text);
    let log = fly(&turned);
    assert!(
        (col_at(&log, "y", 14.0) - 3.0).abs() < 0.1,
        "{}",
        col_at(&log, "y", 14.0)
    );
    assert!(col_at(&log, "yaw", 40.0).to_degrees().abs() < 1.0);
    let (x, y) = (col_at(&log, "x", 40.0), col_at(&log, "y", 40.0));
    assert!(x.hypot(y) < 0.15, "{x} {y}");
}

/// Seed 001 §5.4 (`scenarios/seed001-dyninv-gust.toml`): a 7 m/s fan gust from the
/// north. "The proportional control stopped the IRIS+ from being blown away" — the
/// vehicle is carried 0.5–2 m downwind (1.14 m measured) and stopped within 6 s of the
/// fan starting — "the gain on the integral control of the position loop is too small to
/// recover the vehicle to its origin in a short time": still more than 0.2 m downwind when
/// the fan stops (0.38 m measured), back within 0.3 m of the origin 24 s later.
#[test]
fn the_fan_gust_is_stopped_but_not_recovered_quickly() {
    let text = std::fs::read_to_string(root().join("seed001-dyninv-gust.toml")).unwrap();
    let log = fly(&text);
    let t = log.column("t").unwrap();
    let x = log.column("x").unwrap();
    let (k_min, x_min) = x.iter().enumerate().filter(|(k, _)| t[*k] < 16.0).fold(
        (0, f64::INFINITY),
        |(kb, b), (k, v)| if *v < b { (k, *v) } else { (kb, b) },
    );
    assert!((-2.0..-0.5).contains(&x_min), "{x_min}");
    assert!(t[k_min] < 11.0, "furthest downwind at {} s", t[k_min]);
    assert!(
        col_at(&log, "x", 16.0) < -0.2,
        "{}",
        col_at(&log, "x", 16.0)
    );
    assert!(
        col_at(&log, "x", 40.0).abs() < 0.3,
        "{}",
        col_at(&log, "x", 40.0)
    );
}

/// Seed 001 §5.4's wind estimate from the tilt and the identified model
/// (`[estimator.gust]` in `seed001-dyninv-gust.toml`), against the true wind (the
/// simulated anemometer): while the fan blows (9–15 s) the mean estimate is within
/// 0.3 m/s of the mean wind (−6.43 against −6.53 m/s measured) and the RMS error on each
/// axis below 0.5 m/s (0.22 and 0.28 measured, with the Dryden turbulence on top).
#[test]
fn the_gust_estimate_follows_the_anemometer() {
    let text = std::fs::read_to_string(root().join("seed001-dyninv-gust.toml")).unwrap();
    let log = fly(&text);
    let t = log.column("t").unwrap();
    let pick = |name: &str| -> Vec<f64> {
        let c = log.column(name).unwrap();
        t.iter()
            .zip(&c)
            .filter(|(t, _)| (9.0..15.0).contains(*t))
            .map(|(_, v)| *v)
            .collect()
    };
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (wx, ex) = (pick("wind_x"), pick("wind_est_x"));
    assert!(
        (mean(&wx) - mean(&ex)).abs() < 0.3,
        "{} vs {}",
        mean(&ex),
        mean(&wx)
    );
    for (a, b) in [("wind_x", "wind_est_x"), ("wind_y", "wind_est_y")] {
        let (w, e) = (pick(a), pick(b));
        let rms =
            (w.iter().zip(&e).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / w.len() as f64).sqrt();
        assert!(rms < 0.5, "{a}: rms error {rms} m/s");
    }
}
