//! Monte Carlo dispersions: the values drawn for one run and how they change the
//! plant and the scenario.
//!
//! Each quantity draws from a random stream of its own, keyed by the run's seed
//! ([`crate::streams`]: `dispersion.mass`, `dispersion.inertia`,
//! `dispersion.thrust_coeff`, `dispersion.sensor_delay`, `dispersion.wind`), so
//! turning one dispersion on or off leaves the draws of the others unchanged, and two
//! cells that share a seed fly the same dispersed vehicle (common random numbers:
//! differences between controllers are not masked by different draws).
//!
//! The controller is built for the nominal vehicle and flies the dispersed one, as a
//! controller designed once flies every airframe of a batch.

use nalgebra::Vector3;
use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};
use rotorlab_vehicle::VehicleParams;
use rotorlab_vehicle::file::VehicleFile;
use rotorlab_vehicle::wind::WindComponent;

use super::file::DispersionFile;
use crate::Scenario;
use crate::error::SimError;
use crate::streams::stream;

/// Largest standard deviation accepted for a percentage dispersion: at ±3σ the
/// parameter stays positive.
pub const MAX_PCT: f64 = 30.0;

/// The validated `[dispersion]` table.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dispersion {
    /// σ of the mass, fraction of nominal.
    pub mass_sigma: f64,
    /// σ of the inertia factor, fraction.
    pub inertia_sigma: f64,
    /// σ of each rotor's thrust coefficient, fraction.
    pub thrust_coeff_sigma: f64,
    /// Sensor delay range \[s\].
    pub sensor_delay_s: Option<[f64; 2]>,
    /// Largest horizontal wind speed \[m/s\].
    pub wind_m_s: f64,
}

/// Largest wind a campaign may draw \[m/s\] (the scenario's plausible-wind bound).
pub const MAX_WIND_M_S: f64 = 30.0;

impl Dispersion {
    /// Check a `[dispersion]` table; problems are `dispersion.key: what` lines.
    pub fn check(f: &DispersionFile, problems: &mut Vec<String>) -> Self {
        let mut pct = |key: &str, v: f64| {
            if !(0.0..=MAX_PCT).contains(&v) {
                problems.push(format!(
                    "dispersion.{key}: {v} is outside [0, {MAX_PCT}] (a standard deviation in percent)"
                ));
            }
            v / 100.0
        };
        let mass_sigma = pct("mass_pct", f.mass_pct);
        let inertia_sigma = pct("inertia_pct", f.inertia_pct);
        let thrust_coeff_sigma = pct("thrust_coeff_pct", f.thrust_coeff_pct);
        if let Some([lo, hi]) = f.sensor_delay_s
            && !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi && hi <= 1.0)
        {
            problems.push(format!(
                "dispersion.sensor_delay_s: [{lo}, {hi}] is not a range 0 ≤ min ≤ max ≤ 1 s"
            ));
        }
        if !(0.0..=MAX_WIND_M_S).contains(&f.wind_m_s) {
            problems.push(format!(
                "dispersion.wind_m_s: {} is outside [0, {MAX_WIND_M_S}] m/s",
                f.wind_m_s
            ));
        }
        Self {
            mass_sigma,
            inertia_sigma,
            thrust_coeff_sigma,
            sensor_delay_s: f.sensor_delay_s,
            wind_m_s: f.wind_m_s,
        }
    }

    /// Whether the vehicle's own parameters (mass, inertia, thrust coefficients) are dispersed.
    #[must_use]
    pub fn disperses_vehicle(&self) -> bool {
        self.mass_sigma > 0.0 || self.inertia_sigma > 0.0 || self.thrust_coeff_sigma > 0.0
    }

    /// Whether anything is drawn.
    #[must_use]
    pub fn is_active(&self) -> bool {
        self.mass_sigma > 0.0
            || self.inertia_sigma > 0.0
            || self.thrust_coeff_sigma > 0.0
            || self.sensor_delay_s.is_some()
            || self.wind_m_s > 0.0
    }

    /// The values of run seed `seed`.
    #[must_use]
    pub fn draw(&self, seed: u64, n_rotors: usize) -> Draw {
        let mut thrust = stream(seed, "dispersion.thrust_coeff");
        let thrust_coeff_factor = (0..n_rotors)
            .map(|_| factor(&mut thrust, self.thrust_coeff_sigma))
            .collect();
        let (wind_speed, wind_dir) = if self.wind_m_s > 0.0 {
            let mut w = stream(seed, "dispersion.wind");
            let speed = self.wind_m_s * w.random::<f64>();
            (speed, std::f64::consts::TAU * w.random::<f64>())
        } else {
            (0.0, 0.0)
        };
        Draw {
            mass_factor: factor(&mut stream(seed, "dispersion.mass"), self.mass_sigma),
            inertia_factor: factor(&mut stream(seed, "dispersion.inertia"), self.inertia_sigma),
            thrust_coeff_factor,
            sensor_delay_s: self.sensor_delay_s.map(|[lo, hi]| {
                lo + (hi - lo) * stream(seed, "dispersion.sensor_delay").random::<f64>()
            }),
            wind_ne_m_s: [wind_speed * wind_dir.cos(), wind_speed * wind_dir.sin()],
        }
    }
}

/// `1 + σ ε` with ε standard normal clipped to ±3; exactly 1 when σ = 0.
fn factor<R: rand::Rng>(rng: &mut R, sigma: f64) -> f64 {
    if sigma == 0.0 {
        return 1.0;
    }
    let e: f64 = StandardNormal.sample(rng);
    1.0 + sigma * e.clamp(-3.0, 3.0)
}

/// What one run drew.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Mass / nominal mass.
    pub mass_factor: f64,
    /// Inertia matrix / nominal inertia matrix.
    pub inertia_factor: f64,
    /// Thrust coefficient / nominal, per rotor.
    pub thrust_coeff_factor: Vec<f64>,
    /// Sensor transport delay \[s\], when drawn.
    pub sensor_delay_s: Option<f64>,
    /// Constant wind added, north and east \[m/s\].
    pub wind_ne_m_s: [f64; 2],
}

impl Draw {
    /// The dispersed vehicle: `nominal` (the vehicle file the scenario flies) with
    /// its mass, inertia matrix and rotor thrust coefficients scaled.
    ///
    /// # Errors
    /// The dispersed vehicle fails validation.
    pub fn vehicle(
        &self,
        nominal: &VehicleFile,
        source_name: &str,
    ) -> Result<VehicleParams, SimError> {
        let mut f = nominal.clone();
        f.mass_kg *= self.mass_factor;
        for row in &mut f.inertia_kg_m2 {
            for v in row {
                *v *= self.inertia_factor;
            }
        }
        let default_k = f.rotor_defaults.thrust_coeff_n_per_rad2_s2;
        for (r, k) in f.rotors.iter_mut().zip(&self.thrust_coeff_factor) {
            r.thrust_coeff_n_per_rad2_s2 =
                r.thrust_coeff_n_per_rad2_s2.or(default_k).map(|c| c * k);
        }
        Ok(VehicleParams::from_file(
            f,
            &format!("{source_name} (dispersed)"),
        )?)
    }

    /// Apply the scenario-side draws (sensor delay, wind) to a copy of `s`.
    pub fn apply_to(&self, s: &mut Scenario) {
        if let Some(d) = self.sensor_delay_s
            && s.dt_s > 0.0
        {
            // Rounded to whole physics steps, as the scenario's own `sensor.delay_s`.
            s.sensor.delay_steps = (d / s.dt_s).round() as usize;
        }
        let [n, e] = self.wind_ne_m_s;
        if n != 0.0 || e != 0.0 {
            s.wind.components.push(WindComponent::Constant {
                v_ned: Vector3::new(n, e, 0.0),
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spread() -> Dispersion {
        let mut p = Vec::new();
        let d = Dispersion::check(
            &DispersionFile {
                mass_pct: 5.0,
                inertia_pct: 10.0,
                thrust_coeff_pct: 3.0,
                sensor_delay_s: Some([0.0, 0.02]),
                wind_m_s: 4.0,
            },
            &mut p,
        );
        assert!(p.is_empty(), "{p:?}");
        d
    }

    /// Sample moments of 20 000 draws match the specification: mean 1 and σ within
    /// 3 % of the requested (standard error of σ̂ is σ/√(2n) = 0.5 %, the ±3σ clip
    /// removes 0.27 % of the mass and shrinks σ by 1.5 %); delays and winds
    /// uniform within their bounds, mean wind speed half the maximum (±2 %).
    #[test]
    fn draws_have_the_requested_spread() {
        let d = spread();
        let n = 20_000;
        let draws: Vec<Draw> = (0..n).map(|s| d.draw(s, 4)).collect();
        let stats = |v: Vec<f64>| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
            (m, s)
        };
        let (m, s) = stats(draws.iter().map(|d| d.mass_factor).collect());
        assert!(
            (m - 1.0).abs() < 0.002 && (s / 0.05 - 1.0).abs() < 0.03,
            "{m} {s}"
        );
        let (m, s) = stats(draws.iter().map(|d| d.inertia_factor).collect());
        assert!(
            (m - 1.0).abs() < 0.004 && (s / 0.10 - 1.0).abs() < 0.03,
            "{m} {s}"
        );
        let (m, s) = stats(draws.iter().map(|d| d.thrust_coeff_factor[3]).collect());
        assert!(
            (m - 1.0).abs() < 0.002 && (s / 0.03 - 1.0).abs() < 0.03,
            "{m} {s}"
        );
        assert!(draws.iter().all(|d| {
            let t = d.sensor_delay_s.unwrap_or(-1.0);
            (0.0..=0.02).contains(&t)
        }));
        let speeds: Vec<f64> = draws
            .iter()
            .map(|d| d.wind_ne_m_s[0].hypot(d.wind_ne_m_s[1]))
            .collect();
        assert!(speeds.iter().all(|&v| v <= 4.0 + 1e-12));
        let (m, _) = stats(speeds);
        assert!((m / 2.0 - 1.0).abs() < 0.02, "{m}");
        // The rotors draw independently.
        assert_ne!(
            draws[0].thrust_coeff_factor[0],
            draws[0].thrust_coeff_factor[1]
        );
    }

    /// One quantity's draws do not depend on whether the others are dispersed.
    #[test]
    fn streams_are_independent_of_each_other() {
        let full = spread();
        let mass_only = Dispersion {
            mass_sigma: full.mass_sigma,
            ..Dispersion::default()
        };
        for seed in 0..50 {
            let a = full.draw(seed, 4);
            let b = mass_only.draw(seed, 4);
            assert_eq!(a.mass_factor.to_bits(), b.mass_factor.to_bits());
            assert_eq!(b.inertia_factor, 1.0);
            assert_eq!(b.wind_ne_m_s, [0.0, 0.0]);
        }
    }

    /// The dispersed vehicle carries the drawn factors exactly.
    #[test]
    fn dispersed_vehicle_scales_mass_inertia_and_thrust() {
        let text = rotorlab_vehicle::builtin::text("iris-plus").unwrap_or_default();
        let file: VehicleFile = rotorlab_vehicle::toml_de::from_str("iris-plus", text).unwrap();
        let nominal = VehicleParams::from_file(file.clone(), "iris-plus").unwrap();
        let draw = spread().draw(11, nominal.n_rotors());
        let v = draw.vehicle(&file, "iris-plus").unwrap();
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        assert!(rel(v.mass_kg(), nominal.mass_kg() * draw.mass_factor) < 1e-15);
        assert!(
            rel(
                v.inertia_kg_m2()[(2, 2)],
                nominal.inertia_kg_m2()[(2, 2)] * draw.inertia_factor
            ) < 1e-15
        );
        for (i, (r, r0)) in v.rotors().iter().zip(nominal.rotors()).enumerate() {
            assert!(
                rel(
                    r.thrust_coeff_n_per_rad2_s2,
                    r0.thrust_coeff_n_per_rad2_s2 * draw.thrust_coeff_factor[i]
                ) < 1e-15
            );
        }
    }

    #[test]
    fn out_of_range_values_are_named() {
        let mut p = Vec::new();
        Dispersion::check(
            &DispersionFile {
                mass_pct: 40.0,
                sensor_delay_s: Some([0.02, 0.01]),
                wind_m_s: -1.0,
                ..DispersionFile::default()
            },
            &mut p,
        );
        assert_eq!(p.len(), 3, "{p:?}");
        assert!(p[0].starts_with("dispersion.mass_pct: 40"));
        assert!(p[1].starts_with("dispersion.sensor_delay_s"));
        assert!(p[2].starts_with("dispersion.wind_m_s: -1"));
    }
}
