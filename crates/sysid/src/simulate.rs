//! Time response of an identified transfer function to a recorded input, for validation
//! in the time domain (seed `000_0c5d9b5842edcee3.txt` §VI: the fitted transfer function
//! driven by the same step as the vehicle, its response compared with the record).
//!
//! The model is realised with [`rotorlab_lti::tf2ss`] and simulated with
//! [`rotorlab_lti::lsim()`] with a first-order hold (exact for piecewise-linear inputs);
//! the transfer function's delay is an input delay.

use rotorlab_lti::{InputHold, LsimOptions, TransferFunction, lsim, tf2ss};

use crate::SysidError;

/// `y` of the continuous transfer function `tf` (with its delay) from rest, for the
/// input `u` sampled every `dt_s`.
///
/// # Errors
/// [`SysidError::Lti`] for an improper or discrete transfer function, fewer than two
/// samples or non-finite values.
pub fn simulate_tf(tf: &TransferFunction, dt_s: f64, u: &[f64]) -> Result<Vec<f64>, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    let ss = tf2ss(tf)?;
    let t: Vec<f64> = (0..u.len()).map(|k| k as f64 * dt_s).collect();
    let opts = LsimOptions {
        x0: None,
        hold: InputHold::Foh,
    };
    let r = lsim(&ss, &t, &[u.to_vec()], &opts)?;
    r.y.into_iter()
        .next()
        .ok_or_else(|| SysidError::invalid("tf", "has no output"))
}

/// Variance-accounted-for `VAF = 1 − var(y − ŷ)/var(y)` (1 for a perfect model), the
/// time-domain score of a validation record.
#[must_use]
pub fn variance_accounted_for(measured: &[f64], simulated: &[f64]) -> f64 {
    let n = measured.len().min(simulated.len());
    if n == 0 {
        return f64::NAN;
    }
    let var = |v: &mut dyn Iterator<Item = f64>| {
        let x: Vec<f64> = v.collect();
        let m = x.iter().sum::<f64>() / x.len() as f64;
        x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / x.len() as f64
    };
    let e = var(&mut (0..n).map(|k| measured[k] - simulated[k]));
    let y = var(&mut measured[..n].iter().copied());
    1.0 - e / y
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotorlab_lti::Domain;

    #[test]
    fn first_order_step_and_delay() {
        // 1/(s + 1) with a 0.2 s delay, unit step: y(t) = 1 − e^{−(t − 0.2)} after 0.2 s
        // (exact solution; FOH of a step sampled at 0.01 s ramps over the first step, so
        // the tolerance is 0.01).
        let tf = TransferFunction::new(vec![1.0], vec![1.0, 1.0], Domain::Continuous)
            .unwrap()
            .with_delay(0.2)
            .unwrap();
        let u = vec![1.0; 301];
        let y = simulate_tf(&tf, 0.01, &u).unwrap();
        for k in [50, 100, 300] {
            let t = k as f64 * 0.01;
            assert!(
                (y[k] - (1.0 - (-(t - 0.2)).exp())).abs() < 0.01,
                "t = {t}: {}",
                y[k]
            );
        }
        assert!(y[10].abs() < 1e-12);
        assert!((variance_accounted_for(&y, &y) - 1.0).abs() < 1e-15);
    }
}
