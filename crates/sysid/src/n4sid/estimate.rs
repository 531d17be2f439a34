//! N4SID estimation of `(A, B, C, D)`: `A`, `C` from the extended observability matrix
//! (Van Overschee & De Moor 1996, ch. 4: `Γ_i = U₁ S₁^{1/2}`, `C` its
//! first block row, `A = Γ̲^† Γ̄` from its shift invariance), then `B`, `D` and `x₀` by linear
//! least squares on the output `y(k) = C Aᵏ x₀ + Σ_{l<k} C A^{k−1−l} B u(l) + D u(k)`
//! (Verhaegen & Verdult, *Filtering and System Identification*, 2007, ch. 9).

use nalgebra::{DMatrix, DVector};
use rotorlab_lti::{Domain, StateSpace, linalg};

use crate::SysidError;
use crate::pem::check_data;

use super::subspace::{oblique_svd, order_from_gap, right_solve};

/// Options of [`n4sid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct N4sidOptions {
    /// Model order `n`; `None` chooses the largest fall `σ_n/σ_{n+1}` of the singular values.
    pub order: Option<usize>,
    /// Block rows `i` of the Hankel matrices (`i > n`; default 10).
    pub block_rows: usize,
    /// Estimate a feedthrough `D` (default `false`: `D = 0`).
    pub feedthrough: bool,
    /// When the shift-invariance `A` has a pole on or outside the unit circle, use the
    /// stabilised estimate `A = Γ_i^† [Γ̄; 0]` (Maciejowski, "Guaranteed stability with
    /// subspace methods", Systems & Control Letters 26, 1995) instead (default `true`).
    pub force_stable: bool,
}

impl Default for N4sidOptions {
    /// Order from the singular values, 10 block rows, no feedthrough, stability enforced.
    fn default() -> Self {
        Self {
            order: None,
            block_rows: 10,
            feedthrough: false,
            force_stable: true,
        }
    }
}

/// What [`n4sid`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct N4sidResult {
    /// The identified discrete model (sample time `dt_s`).
    pub model: StateSpace,
    /// The least-squares initial state of the estimation record.
    pub x0: Vec<f64>,
    /// Singular values of the oblique projection, descending (for choosing the order).
    pub singular_values: Vec<f64>,
    /// Spectral radius `max |λ(A)|` of the returned `A`.
    pub spectral_radius: f64,
    /// Whether every pole of the returned `A` is inside the unit circle.
    pub stable: bool,
    /// Whether the stabilised estimate replaced the shift-invariance one.
    pub stabilized: bool,
}

/// Subspace identification (N4SID, `W₁ = W₂ = I`) of a discrete model from inputs
/// `u[j][k]` and outputs `y[i][k]` sampled every `dt_s`.
///
/// # Errors
/// [`SysidError::Invalid`] for bad data (naming the channel), block rows or order;
/// [`SysidError::Fit`] when a least-squares step fails; [`SysidError::Lti`] for a
/// non-finite model.
pub fn n4sid(
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    dt_s: f64,
    opts: &N4sidOptions,
) -> Result<N4sidResult, SysidError> {
    crate::error::positive("dt_s", dt_s)?;
    let (m, p) = (u.len(), y.len());
    let len = check_data(u, y, m, p)?;
    let i = opts.block_rows;
    if i < 2 || len + 1 < 2 * i || len + 1 - 2 * i < (2 * m + p) * i {
        return Err(SysidError::invalid(
            "block_rows",
            format!(
                "{i} block rows need i ≥ 2 and at least {} samples, found {len}",
                (2 * m + p + 2) * i - 1
            ),
        ));
    }
    let (left, sv) = oblique_svd(u, y, i)?;
    let max_order = (p * i).saturating_sub(p).max(1);
    let n = match opts.order {
        Some(n) if n >= 1 && n <= max_order => n,
        Some(n) => {
            return Err(SysidError::invalid(
                "order",
                format!("must be within 1 … {max_order} for {i} block rows, found {n}"),
            ));
        }
        None => order_from_gap(&sv, max_order),
    };
    let mut gamma = left.columns(0, n).into_owned();
    for c in 0..n {
        gamma.column_mut(c).scale_mut(sv[c].sqrt());
    }
    let c_mat = gamma.rows(0, p).into_owned();
    let upper = gamma.rows(0, p * (i - 1)).into_owned();
    let lower = gamma.rows(p, p * (i - 1)).into_owned();
    let mut a = left_solve(&upper, &lower)?;
    let mut rho = spectral_radius(&a)?;
    let mut stabilized = false;
    if rho >= 1.0 && opts.force_stable {
        let mut padded = DMatrix::zeros(p * i, n);
        padded.rows_mut(0, p * (i - 1)).copy_from(&lower);
        a = left_solve(&gamma, &padded)?;
        rho = spectral_radius(&a)?;
        stabilized = true;
    }
    let (b, d, x0) = input_matrices(&a, &c_mat, u, y, opts.feedthrough)?;
    let model = StateSpace::new(a, b, c_mat, d, Domain::discrete(dt_s)?)?;
    Ok(N4sidResult {
        model,
        x0,
        singular_values: sv,
        spectral_radius: rho,
        stable: rho < 1.0,
        stabilized,
    })
}

/// Least-squares `X` of `G X ≈ T`.
fn left_solve(g: &DMatrix<f64>, t: &DMatrix<f64>) -> Result<DMatrix<f64>, SysidError> {
    Ok(right_solve(&t.transpose(), &g.transpose(), "A from Γ")?.transpose())
}

fn spectral_radius(a: &DMatrix<f64>) -> Result<f64, SysidError> {
    Ok(linalg::eigenvalues(a)?
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max))
}

/// `(B, D, x₀)`.
type InputMatrices = (DMatrix<f64>, DMatrix<f64>, Vec<f64>);

/// `B`, `D` (zero unless `feedthrough`) and `x₀` minimising `Σ‖y − ŷ‖²` for fixed `A`, `C`.
fn input_matrices(
    a: &DMatrix<f64>,
    c: &DMatrix<f64>,
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    feedthrough: bool,
) -> Result<InputMatrices, SysidError> {
    let (n, m, p) = (a.nrows(), u.len(), y.len());
    let len = y.first().map_or(0, Vec::len);
    let nd = if feedthrough { p * m } else { 0 };
    let cols = n * m + nd + n;
    let mut reg = DMatrix::<f64>::zeros(len * p, cols);
    // Column of B[r, c]: the output of x(k+1) = A x + e_r u_c(k), x(0) = 0.
    // Column of x0[r]: the free output from x(0) = e_r.
    for col in 0..n * m + n {
        let mut x = DVector::<f64>::zeros(n);
        let (r, input) = if col < n * m {
            (col % n, Some(col / n))
        } else {
            x[col - n * m] = 1.0;
            (col - n * m, None)
        };
        let target = if input.is_some() { col } else { n * m + nd + r };
        for k in 0..len {
            let yk = c * &x;
            for i in 0..p {
                reg[(k * p + i, target)] = yk[i];
            }
            x = a * &x;
            if let Some(j) = input {
                x[r] += u[j][k];
            }
        }
    }
    if feedthrough {
        for k in 0..len {
            for i in 0..p {
                for j in 0..m {
                    reg[(k * p + i, n * m + i * m + j)] = u[j][k];
                }
            }
        }
    }
    let rhs = DMatrix::from_fn(1, len * p, |_, row| y[row % p][row / p]);
    let theta = right_solve(&rhs, &reg.transpose(), "B, D, x0")?;
    let b = DMatrix::from_fn(n, m, |r, j| theta[(0, j * n + r)]);
    let d = DMatrix::from_fn(p, m, |i, j| {
        if feedthrough {
            theta[(0, n * m + i * m + j)]
        } else {
            0.0
        }
    });
    let x0 = (0..n).map(|r| theta[(0, n * m + nd + r)]).collect();
    Ok((b, d, x0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_first_order_system_exactly() {
        // y(k+1) = 0.9 y(k) + 0.5 u(k) from rest, u a 9-bit PRBS: the pole 0.9 and the DC
        // gain 0.5/(1 − 0.9) = 5 are recovered to 1e-8 (noise-free data).
        let u: Vec<f64> = crate::signal::prbs_period_bits(9).unwrap()[..400]
            .iter()
            .map(|&b| if b { 1.0 } else { -1.0 })
            .collect();
        let mut y = vec![0.0; 400];
        for k in 1..400 {
            y[k] = 0.9 * y[k - 1] + 0.5 * u[k - 1];
        }
        let res = n4sid(
            std::slice::from_ref(&u),
            &[y],
            0.1,
            &N4sidOptions::default(),
        )
        .unwrap();
        let (a, b, c, _) = res.model.clone().into_matrices();
        assert_eq!(a.nrows(), 1);
        assert!((a[(0, 0)] - 0.9).abs() < 1e-8, "{a}");
        assert!((c[(0, 0)] * b[(0, 0)] / (1.0 - a[(0, 0)]) - 5.0).abs() < 1e-6);
        assert!(res.stable && !res.stabilized);
        // An unstable system, y(k+1) = 1.05 y(k) + u(k): the shift-invariance A (1.05) is
        // replaced by the stabilised estimate, whose pole is inside the unit circle; without
        // `force_stable` the unstable pole is kept (1.05 to 1e-6) and reported.
        let mut yu = vec![0.0; 200];
        for k in 1..200 {
            yu[k] = 1.05 * yu[k - 1] + u[k - 1];
        }
        let uu = vec![u[..200].to_vec()];
        let forced = n4sid(&uu, &[yu.clone()], 0.1, &N4sidOptions::default()).unwrap();
        assert!(
            forced.stabilized && forced.stable,
            "{}",
            forced.spectral_radius
        );
        let kept = N4sidOptions {
            force_stable: false,
            ..N4sidOptions::default()
        };
        let free = n4sid(&uu, &[yu], 0.1, &kept).unwrap();
        assert!(!free.stable && (free.spectral_radius - 1.05).abs() < 1e-6);
        let short = n4sid(
            &[vec![0.0; 20]],
            &[vec![0.0; 20]],
            0.1,
            &N4sidOptions::default(),
        );
        assert!(short.unwrap_err().to_string().starts_with("block_rows"));
    }
}
