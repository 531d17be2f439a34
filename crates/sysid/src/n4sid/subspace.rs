//! Block Hankel matrices, the oblique projection and the extended observability matrix
//! (Van Overschee & De Moor, *Subspace Identification for Linear Systems*, 1996, ch. 2
//! and ch. 4, the N4SID weighting `W₁ = I`, `W₂ = I`).

use nalgebra::DMatrix;

use crate::SysidError;

/// `[U_p; U_f]` or `[Y_p; Y_f]`: block Hankel matrix of `2i` block rows and `j` columns,
/// block row `r` holding `s(r), …, s(r + j − 1)` for every channel of `s`.
pub(crate) fn block_hankel(s: &[Vec<f64>], i2: usize, j: usize) -> DMatrix<f64> {
    let ch = s.len();
    DMatrix::from_fn(i2 * ch, j, |row, col| s[row % ch][row / ch + col])
}

/// Least-squares `X` of `X M ≈ T` (`M` q×j, `T` r×j, `j ≥ q`), by the SVD of `Mᵀ`.
pub(crate) fn right_solve(
    t: &DMatrix<f64>,
    m: &DMatrix<f64>,
    what: &str,
) -> Result<DMatrix<f64>, SysidError> {
    let svd = m.transpose().svd(true, true);
    let tol = svd.singular_values.max() * 1e-12 * m.ncols().max(m.nrows()) as f64;
    let xt = svd
        .solve(&t.transpose(), tol)
        .map_err(|e| SysidError::Fit {
            message: format!("{what}: least squares failed ({e})"),
        })?;
    Ok(xt.transpose())
}

/// The oblique projection `O_i = Y_f /_{U_f} W_p` with `W_p = [U_p; Y_p]`: the `W_p` part
/// `L_w W_p` of the least-squares regression `Y_f ≈ L_w W_p + L_u U_f` (ch. 1 and
/// ch. 4), and its left singular vectors and values (descending).
pub(crate) fn oblique_svd(
    u: &[Vec<f64>],
    y: &[Vec<f64>],
    i: usize,
) -> Result<(DMatrix<f64>, Vec<f64>), SysidError> {
    let (m, p) = (u.len(), y.len());
    let len = y.first().map_or(0, Vec::len);
    let j = len + 1 - 2 * i;
    let uh = block_hankel(u, 2 * i, j);
    let yh = block_hankel(y, 2 * i, j);
    let (mi, pi) = (m * i, p * i);
    let mut phi = DMatrix::zeros(2 * mi + pi, j);
    phi.rows_mut(0, mi).copy_from(&uh.rows(0, mi));
    phi.rows_mut(mi, pi).copy_from(&yh.rows(0, pi));
    phi.rows_mut(mi + pi, mi).copy_from(&uh.rows(mi, mi));
    let yf = yh.rows(pi, pi).into_owned();
    let l = right_solve(&yf, &phi, "oblique projection")?;
    let o = l.columns(0, mi + pi) * phi.rows(0, mi + pi);
    // O = Rᵀ Qᵀ from the QR of Oᵀ: the left singular vectors of O are those of Rᵀ.
    let r = o.transpose().qr().r();
    let svd = r.transpose().svd(true, false);
    let left = svd.u.ok_or_else(|| SysidError::Fit {
        message: "oblique projection: SVD gave no singular vectors".into(),
    })?;
    let mut idx: Vec<usize> = (0..svd.singular_values.len()).collect();
    idx.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let sv: Vec<f64> = idx.iter().map(|&k| svd.singular_values[k]).collect();
    let mut sorted = DMatrix::zeros(left.nrows(), idx.len());
    for (c, &k) in idx.iter().enumerate() {
        sorted.set_column(c, &left.column(k));
    }
    Ok((sorted, sv))
}

/// Relative size `σ_n/σ₁` below which a singular value is rounding noise.
pub(crate) const RANK_TOL: f64 = 1e-10;

/// The order with the largest fall `σ_n/σ_{n+1}` for `1 ≤ n ≤ max_order` among the
/// singular values above `RANK_TOL σ₁` (the numerical rank; the ratios inside the
/// rounding-noise floor are meaningless).
pub(crate) fn order_from_gap(sv: &[f64], max_order: usize) -> usize {
    let mut best = (1, 0.0);
    let floor = sv.first().map_or(0.0, |s| s * RANK_TOL);
    for n in 1..=max_order.min(sv.len().saturating_sub(1)) {
        if sv[n - 1] < floor {
            break;
        }
        let ratio = sv[n - 1] / sv[n].max(f64::MIN_POSITIVE);
        if ratio > best.1 {
            best = (n, ratio);
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hankel_layout_and_gap() {
        // Two channels, 2i = 2 block rows, 3 columns: rows (a0 a1 a2), (b0 b1 b2), (a1 a2 a3), …
        let s = vec![vec![0.0, 1.0, 2.0, 3.0], vec![10.0, 11.0, 12.0, 13.0]];
        let h = block_hankel(&s, 2, 3);
        assert_eq!(
            h.row(0).iter().copied().collect::<Vec<_>>(),
            [0.0, 1.0, 2.0]
        );
        assert_eq!(
            h.row(3).iter().copied().collect::<Vec<_>>(),
            [11.0, 12.0, 13.0]
        );
        // σ = (10, 5, 1e-9, 1e-10): the largest fall is after the second.
        assert_eq!(order_from_gap(&[10.0, 5.0, 1e-9, 1e-10], 3), 2);
        // Inside the rounding floor a larger ratio (1e-14/1e-30) does not count.
        assert_eq!(order_from_gap(&[10.0, 5.0, 1e-14, 1e-30], 3), 2);
    }
}
