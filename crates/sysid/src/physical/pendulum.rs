//! Moments of inertia from bifilar and trifilar pendulum periods (seed
//! `002_a62f4c029c233bfd.txt` §3.2.2.2).
//!
//! Period from a count: `T = t/N` (N oscillations in t seconds). Bifilar pendulum, two
//! ropes of length `L` a distance `D` apart, eq. 3.3:
//! `I = m g D² T² / (16 π² L)`. Trifilar pendulum, three ropes on a circle of radius `R`:
//! `I = m g R² T² / (4 π² L)`, the same as eq. 3.3 with `D = 2R` (seed 002 uses eq. 3.3
//! with `D = 0.42 m` for `I_zz` on three ropes, eq. 3.6). A support hung with the body is
//! subtracted: `I = I_with_support − I_support` (§3.2.2.2).
//!
//! Reproduction of the seed's numbers (tests below): eq. 3.6 (`I_zz,ws = 0.03074`) and the
//! support subtraction (`I_zz = 0.030145`) reproduce. Eq. 3.4 (`I_xx = 0.021838`) reproduces
//! only with the `T = 1.4929 s` printed inside the formula (0.021853, 0.07 % off); the text's
//! `T = t/N = 64.52/50 = 1.2904 s` gives 0.016327. Eq. 3.5 (`I_yy = 0.011100`) does not
//! reproduce with its stated inputs (0.011009, 0.8 % low); `L = 1.16 m` instead of 1.17 m
//! would give 0.011104. The support of eq. 3.6, printed `m_cb (D_out² − D_in²) = 5.95·10⁻⁴`,
//! evaluates to 2.38·10⁻³ with the diameters; 5.95·10⁻⁴ is `m_cb (r_out² − r_in²)` with the
//! radii ([`support_inertia_seed002`]). A thin annulus about its axis is
//! `m (r_out² + r_in²)/2` ([`annulus_inertia`]).

use crate::SysidError;
use crate::error::positive;

/// `T = t/N` \[s\]: `n_oscillations` counted in `t_total_s` seconds (seed 002 §3.2.2.2).
///
/// # Errors
/// [`SysidError::Invalid`] unless both are finite and > 0.
pub fn period_from_count(t_total_s: f64, n_oscillations: f64) -> Result<f64, SysidError> {
    positive("t_total_s", t_total_s)?;
    positive("n_oscillations", n_oscillations)?;
    Ok(t_total_s / n_oscillations)
}

/// Bifilar pendulum `I = m g D² T²/(16 π² L)` \[kg m²\] (seed 002 eq. 3.3): mass `mass_kg`,
/// gravity `g_m_s2`, rope distance `rope_distance_m`, period `period_s`, rope length
/// `rope_length_m`.
///
/// # Errors
/// [`SysidError::Invalid`] unless every argument is finite and > 0.
pub fn bifilar_inertia(
    mass_kg: f64,
    g_m_s2: f64,
    rope_distance_m: f64,
    period_s: f64,
    rope_length_m: f64,
) -> Result<f64, SysidError> {
    positive("mass_kg", mass_kg)?;
    positive("g_m_s2", g_m_s2)?;
    positive("rope_distance_m", rope_distance_m)?;
    positive("period_s", period_s)?;
    positive("rope_length_m", rope_length_m)?;
    let pi2 = std::f64::consts::PI.powi(2);
    Ok(
        mass_kg * g_m_s2 * rope_distance_m.powi(2) * period_s.powi(2)
            / (16.0 * pi2 * rope_length_m),
    )
}

/// Trifilar pendulum `I = m g R² T²/(4 π² L)` \[kg m²\], ropes on a circle of radius
/// `radius_m` (eq. 3.3 with `D = 2R`, seed 002 §3.2.2.2).
///
/// # Errors
/// [`SysidError::Invalid`] unless every argument is finite and > 0.
pub fn trifilar_inertia(
    mass_kg: f64,
    g_m_s2: f64,
    radius_m: f64,
    period_s: f64,
    rope_length_m: f64,
) -> Result<f64, SysidError> {
    positive("radius_m", radius_m)?;
    bifilar_inertia(mass_kg, g_m_s2, 2.0 * radius_m, period_s, rope_length_m)
}

/// The support correction of seed 002 eq. 3.6 in the form that reproduces its printed
/// value: `m (r_out² − r_in²)` with `r = D/2` \[kg m²\] (module documentation).
///
/// # Errors
/// [`SysidError::Invalid`] unless `mass_kg > 0` and `0 ≤ d_in_m < d_out_m`, finite.
pub fn support_inertia_seed002(mass_kg: f64, d_out_m: f64, d_in_m: f64) -> Result<f64, SysidError> {
    check_ring(mass_kg, d_out_m, d_in_m)?;
    Ok(mass_kg * ((d_out_m / 2.0).powi(2) - (d_in_m / 2.0).powi(2)))
}

/// A thin flat annulus about its axis, `m (r_out² + r_in²)/2` \[kg m²\].
///
/// # Errors
/// [`SysidError::Invalid`] unless `mass_kg > 0` and `0 ≤ d_in_m < d_out_m`, finite.
pub fn annulus_inertia(mass_kg: f64, d_out_m: f64, d_in_m: f64) -> Result<f64, SysidError> {
    check_ring(mass_kg, d_out_m, d_in_m)?;
    Ok(mass_kg * ((d_out_m / 2.0).powi(2) + (d_in_m / 2.0).powi(2)) / 2.0)
}

fn check_ring(mass_kg: f64, d_out_m: f64, d_in_m: f64) -> Result<(), SysidError> {
    positive("mass_kg", mass_kg)?;
    positive("d_out_m", d_out_m)?;
    if !(d_in_m.is_finite() && d_in_m >= 0.0 && d_in_m < d_out_m) {
        return Err(SysidError::invalid(
            "d_in_m",
            format!("must be within [0, d_out_m = {d_out_m}), found {d_in_m}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const M: f64 = 1.384; // seed 002 Table 3.2, mass ready to fly [kg]
    const G: f64 = 9.8065; // seed 002 eqs. 3.4–3.6

    #[test]
    fn i_zz_with_support_reproduces_eq_3_6() {
        // Seed 002 eq. 3.6: T = 78 s/50 = 1.56 s, D = 0.42 m, L = 1.2 m → 0.03074 kg m²
        // (printed to 4 significant figures: tolerance 1e-5).
        let t = period_from_count(78.0, 50.0).unwrap();
        assert!((t - 1.56).abs() < 1e-12);
        let ws = bifilar_inertia(M, G, 0.42, t, 1.2).unwrap();
        assert!((ws - 0.03074).abs() < 1e-5, "{ws}");
        // Trifilar form with R = D/2 is the same number (to 1e-15).
        assert!((trifilar_inertia(M, G, 0.21, t, 1.2).unwrap() - ws).abs() < 1e-15);
        // Support: printed 5.95e-4 (m_cb = 0.04 kg, D_out = 0.46, D_in = 0.39 m) reproduces
        // with the radii (5.950e-4, to 1e-7); I_zz = 0.030145 printed (to 1e-5).
        let sup = support_inertia_seed002(0.04, 0.46, 0.39).unwrap();
        assert!((sup - 5.95e-4).abs() < 1e-7, "{sup}");
        assert!((0.04 * (0.46f64.powi(2) - 0.39f64.powi(2)) - 2.38e-3).abs() < 1e-5);
        assert!((ws - sup - 0.030145).abs() < 1e-5);
        // A thin annulus of the same ring: 0.04 (0.23² + 0.195²)/2 = 1.818e-3 (to 1e-6).
        assert!((annulus_inertia(0.04, 0.46, 0.39).unwrap() - 1.818e-3).abs() < 1e-6);
    }

    #[test]
    fn i_xx_reproduces_only_with_the_period_in_the_formula() {
        // Seed 002 eq. 3.4 prints I_xx = 0.021838 with T = 1.4929 s in the formula; that
        // reproduces to 0.1 %. The text's T = 64.52/50 = 1.2904 s gives 0.016327 (to 1e-6).
        let with_formula_t = bifilar_inertia(M, G, 0.37, 1.4929, 1.2).unwrap();
        assert!(
            (with_formula_t / 0.021838 - 1.0).abs() < 1e-3,
            "{with_formula_t}"
        );
        let t = period_from_count(64.52, 50.0).unwrap();
        let with_text_t = bifilar_inertia(M, G, 0.37, t, 1.2).unwrap();
        assert!((with_text_t - 0.016327).abs() < 1e-6, "{with_text_t}");
    }

    #[test]
    fn i_yy_does_not_reproduce_with_its_inputs() {
        // Seed 002 eq. 3.5: D = 0.3 m, T = 1.2904 s, L = 1.17 m gives 0.011009 (to 1e-6),
        // 0.8 % below the printed 0.011100; L = 1.16 m would give 0.011104 (to 1e-6).
        let stated = bifilar_inertia(M, G, 0.3, 1.2904, 1.17).unwrap();
        assert!((stated - 0.011009).abs() < 1e-6, "{stated}");
        assert!((stated / 0.0111 - 1.0).abs() > 0.005);
        let l_116 = bifilar_inertia(M, G, 0.3, 1.2904, 1.16).unwrap();
        assert!((l_116 - 0.011104).abs() < 1e-6, "{l_116}");
        assert!(bifilar_inertia(M, G, 0.3, 1.2904, 0.0).is_err());
        assert!(support_inertia_seed002(0.04, 0.39, 0.46).is_err());
    }
}
