//! Lift and drag factors of seed `003_b9555e79c69d0d6d.txt`: `T = b Ω²`, `M = d Ω²` (eq. 2).
//!
//! §3.1 and §4.1: the lift factor `b` is "the angular coefficient" (slope) of the thrust
//! against the rotor speed (Fig. 9a; by eq. 2 the abscissa is `Ω²`), here the
//! least-squares line `T = b Ω² + c`; the drag factor is "calculated punctually",
//! `d = mean(M/Ω²)` over the points (Fig. 9b). The moment is the mass read on the scale
//! times gravity times the lever arm, `M = m g L` (§3.1). The seed reports
//! `b = 1.04457·10⁻⁵ N s²/rad²` and `d = 1.602491·10⁻⁷ N m s²/rad²` (§4.1 table) but not the
//! measurements behind them, so the tests check these estimators on data generated from
//! those values.

use crate::SysidError;

/// The lift factor fit ([`lift_factor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftFactor {
    /// Slope `b` of `T` against `Ω²` \[N s²/rad²\].
    pub b_n_s2_per_rad2: f64,
    /// Intercept `c` \[N\] (0 for an ideal rotor).
    pub intercept_n: f64,
    /// Coefficient of determination `R²` of the line.
    pub r_squared: f64,
    /// The slope of the line through the origin, `Σ T Ω² / Σ Ω⁴` \[N s²/rad²\].
    pub b_through_origin_n_s2_per_rad2: f64,
}

/// The drag factor estimate ([`drag_factor`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragFactor {
    /// `d = mean(M/Ω²)` \[N m s²/rad²\].
    pub d_n_m_s2_per_rad2: f64,
    /// Sample standard deviation of the ratios (0 for one point).
    pub std_n_m_s2_per_rad2: f64,
    /// Number of points.
    pub n: usize,
}

fn check_pairs(omega: &[f64], y: &[f64], what: &str, min: usize) -> Result<(), SysidError> {
    if omega.len() != y.len() {
        return Err(SysidError::invalid(
            what,
            format!("has {} values for {} speeds", y.len(), omega.len()),
        ));
    }
    if omega.len() < min {
        return Err(SysidError::invalid(
            what,
            format!("needs at least {min} points"),
        ));
    }
    for (i, (w, v)) in omega.iter().zip(y).enumerate() {
        if !(w.is_finite() && *w > 0.0) {
            return Err(SysidError::invalid(
                "omega_rad_s",
                format!("point {i}: speed must be finite and > 0, found {w}"),
            ));
        }
        if !v.is_finite() {
            return Err(SysidError::invalid(
                what,
                format!("point {i}: non-finite value {v}"),
            ));
        }
    }
    Ok(())
}

/// Lift factor `b` from rotor speeds `omega_rad_s` \[rad/s\] and thrusts `thrust_n` \[N\]
/// (seed 003 §3.1, §4.1; module documentation).
///
/// # Errors
/// [`SysidError::Invalid`] for fewer than two points, mismatched lengths, a speed not > 0,
/// a non-finite thrust or all speeds equal.
pub fn lift_factor(omega_rad_s: &[f64], thrust_n: &[f64]) -> Result<LiftFactor, SysidError> {
    check_pairs(omega_rad_s, thrust_n, "thrust_n", 2)?;
    let x: Vec<f64> = omega_rad_s.iter().map(|w| w * w).collect();
    let n = x.len() as f64;
    let xm = x.iter().sum::<f64>() / n;
    let ym = thrust_n.iter().sum::<f64>() / n;
    let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
    if sxx <= 0.0 {
        return Err(SysidError::invalid(
            "omega_rad_s",
            "needs at least two different speeds",
        ));
    }
    let sxy: f64 = x
        .iter()
        .zip(thrust_n)
        .map(|(a, b)| (a - xm) * (b - ym))
        .sum();
    let syy: f64 = thrust_n.iter().map(|v| (v - ym).powi(2)).sum();
    let b = sxy / sxx;
    let r_squared = if syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    let b0 = x.iter().zip(thrust_n).map(|(a, t)| a * t).sum::<f64>()
        / x.iter().map(|a| a * a).sum::<f64>();
    Ok(LiftFactor {
        b_n_s2_per_rad2: b,
        intercept_n: ym - b * xm,
        r_squared,
        b_through_origin_n_s2_per_rad2: b0,
    })
}

/// Drag factor `d = mean(M/Ω²)` from speeds `omega_rad_s` \[rad/s\] and yaw moments
/// `moment_n_m` \[N m\] (seed 003 §3.1, §4.1).
///
/// # Errors
/// [`SysidError::Invalid`] for no point, mismatched lengths, a speed not > 0 or a
/// non-finite moment.
pub fn drag_factor(omega_rad_s: &[f64], moment_n_m: &[f64]) -> Result<DragFactor, SysidError> {
    check_pairs(omega_rad_s, moment_n_m, "moment_n_m", 1)?;
    let r: Vec<f64> = omega_rad_s
        .iter()
        .zip(moment_n_m)
        .map(|(w, m)| m / (w * w))
        .collect();
    let n = r.len();
    let mean = r.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        (r.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    Ok(DragFactor {
        d_n_m_s2_per_rad2: mean,
        std_n_m_s2_per_rad2: std,
        n,
    })
}

/// Moment from a scale reading, `M = m g L` \[N m\] (seed 003 §3.1): mass read `mass_kg`,
/// gravity `g_m_s2`, lever arm `lever_arm_m`.
#[must_use]
pub fn moment_from_scale(mass_kg: f64, g_m_s2: f64, lever_arm_m: f64) -> f64 {
    mass_kg * g_m_s2 * lever_arm_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::SplitMix;

    // Seed 003 §4.1 table.
    const B: f64 = 1.04457e-5;
    const D: f64 = 1.602491e-7;

    #[test]
    fn lift_factor_is_the_slope_against_speed_squared() {
        // Speeds 400–900 rad/s (as the seed's PWM 1230–1500 µs sweep would give), thrust
        // T = bΩ² with 1 % Gaussian scatter, 3 readings per speed as in §4.1: b within 1 %,
        // intercept within 0.05 N, R² > 0.99.
        let mut rng = SplitMix(3);
        let (mut w, mut t) = (Vec::new(), Vec::new());
        for k in 0..10 {
            let omega = 400.0 + 50.0 * f64::from(k);
            for _ in 0..3 {
                w.push(omega);
                t.push(B * omega * omega * (1.0 + 0.01 * rng.gaussian()));
            }
        }
        let f = lift_factor(&w, &t).unwrap();
        assert!((f.b_n_s2_per_rad2 / B - 1.0).abs() < 0.01, "{f:?}");
        assert!(f.intercept_n.abs() < 0.05 && f.r_squared > 0.99);
        assert!((f.b_through_origin_n_s2_per_rad2 / B - 1.0).abs() < 0.01);
        // Exact data: exact slope (to 1e-9 relative) and zero intercept.
        let exact: Vec<f64> = w.iter().map(|o| B * o * o).collect();
        let e = lift_factor(&w, &exact).unwrap();
        assert!((e.b_n_s2_per_rad2 / B - 1.0).abs() < 1e-9);
        assert!(lift_factor(&[500.0, 500.0], &[1.0, 1.0]).is_err());
    }

    #[test]
    fn drag_factor_is_the_mean_ratio() {
        // M = m g L from a scale (§3.1): 0.01 kg at 0.1 m under 9.80665 m/s² = 9.80665e-3 N m.
        assert!((moment_from_scale(0.01, 9.80665, 0.1) - 9.80665e-3).abs() < 1e-15);
        // M = dΩ² exactly at 5 speeds: d to 1e-12 relative, zero spread.
        let w = [500.0, 600.0, 700.0, 800.0, 900.0];
        let m: Vec<f64> = w.iter().map(|o| D * o * o).collect();
        let f = drag_factor(&w, &m).unwrap();
        assert!((f.d_n_m_s2_per_rad2 / D - 1.0).abs() < 1e-12 && f.std_n_m_s2_per_rad2 < 1e-18);
        let e = drag_factor(&[0.0], &[1.0]).unwrap_err();
        assert!(e.to_string().contains("point 0"), "{e}");
    }
}
