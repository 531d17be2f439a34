//! The one-step-ahead predictor of an innovation-form model (Ljung, *System
//! Identification*, 2nd ed., ch. 4; seed `004_d4713ef186febe84.txt` §3, eq. 8–9):
//!
//! ```text
//! ŷ(k|k−1) = C x̂(k) + D u(k),   ε(k) = y(k) − ŷ(k|k−1)
//! x̂(k+1) = A x̂(k) + B u(k) + K ε(k),   x̂(0) = x₀
//! ```

use crate::SysidError;

use super::structure::InnovationModel;

/// Check that `u` (m channels) and `y` (p channels) are finite and of one length ≥ 2;
/// returns that length.
///
/// # Errors
/// [`SysidError::Invalid`] naming `u[j]` or `y[i]`.
pub(crate) fn check_data(
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    m: usize,
    p: usize,
) -> Result<usize, SysidError> {
    if u.len() != m {
        return Err(SysidError::invalid(
            "u",
            format!("needs {m} input channels, found {}", u.len()),
        ));
    }
    if y.len() != p {
        return Err(SysidError::invalid(
            "y",
            format!("needs {p} output channels, found {}", y.len()),
        ));
    }
    let n = y.first().map_or(0, Vec::len);
    if n < 2 {
        return Err(SysidError::invalid("y[0]", "needs at least two samples"));
    }
    let named = u
        .iter()
        .enumerate()
        .map(|(j, c)| (format!("u[{j}]"), c))
        .chain(y.iter().enumerate().map(|(i, c)| (format!("y[{i}]"), c)));
    for (name, c) in named {
        if c.len() != n {
            return Err(SysidError::invalid(
                name,
                format!("has {} samples, y[0] has {n}", c.len()),
            ));
        }
        if let Some(k) = c.iter().position(|v| !v.is_finite()) {
            return Err(SysidError::invalid(
                name,
                format!("non-finite value at sample {k}"),
            ));
        }
    }
    Ok(n)
}

/// Write the prediction errors `ε_i(k)` into `out`, ordered `out[k p + i]`. With `K = 0`
/// they are the output errors of the simulated model.
pub(crate) fn prediction_errors(
    model: &InnovationModel,
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    out: &mut Vec<f64>,
) {
    let (n, m, p) = model.dims();
    let len = y.first().map_or(0, Vec::len);
    out.clear();
    out.reserve(len * p);
    let mut x: Vec<f64> = model.x0.iter().copied().collect();
    let mut next = vec![0.0; n];
    let mut e = vec![0.0; p];
    for k in 0..len {
        for i in 0..p {
            let mut yh = 0.0;
            for j in 0..n {
                yh += model.c[(i, j)] * x[j];
            }
            for j in 0..m {
                yh += model.d[(i, j)] * u[j][k];
            }
            e[i] = y[i][k] - yh;
            out.push(e[i]);
        }
        for (r, nr) in next.iter_mut().enumerate() {
            let mut v = 0.0;
            for j in 0..n {
                v += model.a[(r, j)] * x[j];
            }
            for j in 0..m {
                v += model.b[(r, j)] * u[j][k];
            }
            for i in 0..p {
                v += model.k[(r, i)] * e[i];
            }
            *nr = v;
        }
        std::mem::swap(&mut x, &mut next);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[test]
    fn a_kalman_predictor_of_a_random_walk() {
        // x(k+1) = x(k) + K e(k), y = x + e with K = 1: ŷ(k|k−1) = y(k−1), so
        // ε(k) = y(k) − y(k−1) exactly (the one-step predictor of a random walk).
        let model = InnovationModel {
            a: DMatrix::from_element(1, 1, 1.0),
            b: DMatrix::zeros(1, 0),
            c: DMatrix::from_element(1, 1, 1.0),
            d: DMatrix::zeros(1, 0),
            k: DMatrix::from_element(1, 1, 1.0),
            x0: DVector::from_element(1, 0.5),
        };
        let y = vec![vec![1.0, 3.0, 2.0, 2.5]];
        let mut e = Vec::new();
        prediction_errors(&model, &[], &y, &mut e);
        assert_eq!(e, vec![0.5, 2.0, -1.0, 0.5]);
        assert!(check_data(&[], &y, 0, 1).is_ok());
        let bad = vec![vec![1.0, f64::NAN]];
        assert_eq!(
            check_data(&[], &bad, 0, 1).unwrap_err().to_string(),
            "y[0]: non-finite value at sample 1"
        );
    }
}
