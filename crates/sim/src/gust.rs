//! `[estimator.gust]`: the seed 001 §5.4 wind estimate ([`rotorlab_control::gust_kf`])
//! run beside the controller on the sensor stage's measurement, logged as
//! `wind_est_x, wind_est_y` next to the true wind (the simulated anemometer).
//!
//! ```toml
//! [estimator.gust]
//! # damping_per_s = [-0.1081, -0.1180]   # X_u, Y_v; default: the vehicle's own (an
//! #                                      # identified vehicle's velocity damping, or a
//! #                                      # rotor vehicle's linear drag over its mass)
//! q_velocity = 1e-4                      # (m/s)²/s
//! q_wind = 0.05                          # (m/s)²/s, the gust's random walk
//! r_velocity = 1e-4                      # (m/s)², the velocity measurement
//! ```

use rotorlab_control::gust_kf::GustKfParams;
use serde::Deserialize;

use crate::scenario::PlantKind;

/// The `[estimator]` table.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct EstimatorFile {
    /// The gust estimate, if wanted.
    pub gust: Option<GustFile>,
}

/// `[estimator.gust]`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct GustFile {
    /// `[X_u, Y_v]` \[1/s\]; default: the vehicle's.
    pub damping_per_s: Option<[f64; 2]>,
    /// Velocity process noise density.
    #[serde(default = "q_v")]
    pub q_velocity: f64,
    /// Wind random-walk density.
    #[serde(default = "q_w")]
    pub q_wind: f64,
    /// Velocity measurement variance.
    #[serde(default = "r_v")]
    pub r_velocity: f64,
}

fn q_v() -> f64 {
    1e-4
}
fn q_w() -> f64 {
    0.05
}
fn r_v() -> f64 {
    1e-4
}

/// The filter's parameters, or the problems (`key: message`).
pub(crate) fn params(
    f: &GustFile,
    plant: &PlantKind,
    vehicle: &rotorlab_vehicle::VehicleParams,
    g_m_s2: f64,
) -> Result<GustKfParams, Vec<String>> {
    let own = match plant {
        PlantKind::Identified(v) => {
            use rotorlab_vehicle::identified::{PITCH, ROLL};
            match (
                v.channel(PITCH).velocity_damping_per_s(),
                v.channel(ROLL).velocity_damping_per_s(),
            ) {
                (Some(x), Some(y)) => Some([x, y]),
                _ => None,
            }
        }
        PlantKind::Rotor => {
            let d = vehicle.drag_linear_n_per_m_s();
            let m = vehicle.mass_kg();
            Some([-d.x / m, -d.y / m])
        }
        PlantKind::Testbed(_) | PlantKind::LinearAttitude(_) => {
            return Err(vec![
                "estimator.gust: needs a vehicle that translates (a rotor or identified vehicle)"
                    .into(),
            ]);
        }
    };
    let Some([x, y]) = f.damping_per_s.or(own) else {
        return Err(vec![
            "estimator.gust.damping_per_s: the vehicle has no velocity damping to read; give it"
                .into(),
        ]);
    };
    let mut problems = Vec::new();
    for (k, v) in [("damping_per_s[0]", x), ("damping_per_s[1]", y)] {
        if !(v.is_finite() && v < 0.0) {
            problems.push(format!(
                "estimator.gust.{k}: must be negative (a damping) for the wind to be observable, got {v} 1/s"
            ));
        }
    }
    for (k, v) in [
        ("q_velocity", f.q_velocity),
        ("q_wind", f.q_wind),
        ("r_velocity", f.r_velocity),
    ] {
        if !(v.is_finite() && v > 0.0) {
            problems.push(format!("estimator.gust.{k}: must be > 0, got {v}"));
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    Ok(GustKfParams {
        x_u_per_s: x,
        y_v_per_s: y,
        g_m_s2,
        q_velocity: f.q_velocity,
        q_wind: f.q_wind,
        r_velocity: f.r_velocity,
    })
}
