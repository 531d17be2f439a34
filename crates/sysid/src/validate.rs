//! Validation of identified models on held-out data: the NRMSE fit of MATLAB's `compare`
//! (Ljung, *System Identification Toolbox* documentation, `compare`/`goodnessOfFit`),
//! Theil's inequality coefficient (Theil, *Applied Economic Forecasting*, 1966; Tischler
//! & Remple, *Aircraft and Rotorcraft System Identification*, 2nd ed., ch. 14, time-domain
//! verification), and the simulation of a discrete state-space model on a recorded input
//! ([`rotorlab_lti::lsim()`]).

use rotorlab_lti::{LsimOptions, StateSpace, lsim};

use crate::SysidError;

/// NRMSE fit \[%\] `100 (1 − ‖y − ŷ‖/‖y − ȳ‖)`: 100 for a perfect model, 0 for the mean,
/// negative for worse. NaN for empty or constant `y`. Uses the common length.
#[must_use]
pub fn nrmse_fit_percent(measured: &[f64], predicted: &[f64]) -> f64 {
    let n = measured.len().min(predicted.len());
    if n == 0 {
        return f64::NAN;
    }
    let mean = measured[..n].iter().sum::<f64>() / n as f64;
    let err: f64 = (0..n).map(|k| (measured[k] - predicted[k]).powi(2)).sum();
    let dev: f64 = measured[..n].iter().map(|v| (v - mean).powi(2)).sum();
    if dev == 0.0 {
        return f64::NAN;
    }
    100.0 * (1.0 - (err / dev).sqrt())
}

/// Theil's inequality coefficient
/// `U = √(Σ(y − ŷ)²/n) / (√(Σy²/n) + √(Σŷ²/n))`, in \[0, 1\]: 0 for a perfect match
/// (Tischler & Remple ch. 14 quote `U < 0.25–0.3` as acceptable). NaN when both are zero.
#[must_use]
pub fn theil_inequality(measured: &[f64], predicted: &[f64]) -> f64 {
    let n = measured.len().min(predicted.len());
    if n == 0 {
        return f64::NAN;
    }
    let rms =
        |f: &dyn Fn(usize) -> f64| ((0..n).map(|k| f(k).powi(2)).sum::<f64>() / n as f64).sqrt();
    let e = rms(&|k| measured[k] - predicted[k]);
    let den = rms(&|k| measured[k]) + rms(&|k| predicted[k]);
    if den == 0.0 { f64::NAN } else { e / den }
}

/// Outputs `y[i][k]` of the discrete model `sys` from `x₀` (zero for `None`) for the
/// inputs `u[j][k]`, `x(k+1) = A x + B u`, `y = C x + D u`.
///
/// # Errors
/// [`SysidError::Invalid`] for a continuous model; [`SysidError::Lti`] for a wrong
/// number of channels, fewer than two samples or non-finite values.
pub fn simulate_ss(
    sys: &StateSpace,
    u: &[Vec<f64>],
    x0: Option<&[f64]>,
) -> Result<Vec<Vec<f64>>, SysidError> {
    let dt = sys
        .domain()
        .sample_time()
        .ok_or_else(|| SysidError::invalid("sys", "must be discrete"))?;
    let len = u.first().map_or(0, Vec::len);
    let t: Vec<f64> = (0..len).map(|k| k as f64 * dt).collect();
    let opts = LsimOptions {
        x0: x0.map(<[f64]>::to_vec),
        ..LsimOptions::default()
    };
    Ok(lsim(sys, &t, u, &opts)?.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use rotorlab_lti::Domain;

    #[test]
    fn scores_of_known_signals() {
        // y = (1, 2, 3, 4), ŷ = y + 0.5: ‖e‖ = 1, ‖y − ȳ‖ = √5, fit = 100 (1 − 1/√5) = 55.28 %.
        let y = [1.0, 2.0, 3.0, 4.0];
        let yh: Vec<f64> = y.iter().map(|v| v + 0.5).collect();
        assert!((nrmse_fit_percent(&y, &yh) - 55.278_64).abs() < 1e-4);
        assert_eq!(nrmse_fit_percent(&y, &y), 100.0);
        // Theil: rms e = 0.5, rms y = √7.5, rms ŷ = √10.25: U = 0.5/(2.7386 + 3.2016) = 0.08417.
        assert!((theil_inequality(&y, &yh) - 0.084_17).abs() < 1e-5);
        assert_eq!(theil_inequality(&y, &y), 0.0);
        // ŷ = −y: U = 1 (the bound).
        let neg: Vec<f64> = y.iter().map(|v| -v).collect();
        assert!((theil_inequality(&y, &neg) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn discrete_simulation() {
        // x(k+1) = 0.5 x + u, y = x, unit step from 0: y = 0, 1, 1.5, 1.75.
        let sys = StateSpace::new(
            DMatrix::from_element(1, 1, 0.5),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::from_element(1, 1, 1.0),
            DMatrix::zeros(1, 1),
            Domain::discrete(0.1).unwrap(),
        )
        .unwrap();
        let y = simulate_ss(&sys, &[vec![1.0; 4]], None).unwrap();
        assert_eq!(y[0], vec![0.0, 1.0, 1.5, 1.75]);
    }
}
