//! The model structure of the prediction-error method: an innovation-form model
//! (seed `004_d4713ef186febe84.txt` §3, eq. 8–9; Ljung, *System Identification*, 2nd ed.,
//! ch. 4)
//!
//! ```text
//! x(k+1) = A x(k) + B u(k) + K e(k),   y(k) = C x(k) + D u(k) + e(k)
//! ```
//!
//! with chosen entries of `A`, `B`, `K` and `x(0)` free and every other entry fixed at its
//! nominal value.

use nalgebra::{DMatrix, DVector};

use crate::SysidError;

/// An innovation-form model `(A, B, C, D, K, x₀)`: `n` states, `m` inputs, `p` outputs;
/// `A` n×n, `B` n×m, `C` p×n, `D` p×m, `K` n×p, `x₀` n.
#[derive(Debug, Clone, PartialEq)]
pub struct InnovationModel {
    /// State matrix `A`.
    pub a: DMatrix<f64>,
    /// Input matrix `B`.
    pub b: DMatrix<f64>,
    /// Output matrix `C`.
    pub c: DMatrix<f64>,
    /// Feedthrough `D`.
    pub d: DMatrix<f64>,
    /// Innovation (Kalman) gain `K`; zero gives the output-error model.
    pub k: DMatrix<f64>,
    /// Initial state `x(0)`.
    pub x0: DVector<f64>,
}

impl InnovationModel {
    /// An output-error model (`K = 0`, `x₀ = 0`) from `(A, B, C, D)`.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] naming the matrix whose shape disagrees.
    pub fn output_error(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        c: DMatrix<f64>,
        d: DMatrix<f64>,
    ) -> Result<Self, SysidError> {
        let (n, p) = (a.nrows(), c.nrows());
        let model = Self {
            a,
            b,
            c,
            d,
            k: DMatrix::zeros(n, p),
            x0: DVector::zeros(n),
        };
        model.check()?;
        Ok(model)
    }

    /// States, inputs, outputs `(n, m, p)`.
    #[must_use]
    pub fn dims(&self) -> (usize, usize, usize) {
        (self.a.nrows(), self.b.ncols(), self.c.nrows())
    }

    /// Check that the shapes agree and every entry is finite.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] naming the matrix (`A`, `B`, `C`, `D`, `K`, `x0`).
    pub fn check(&self) -> Result<(), SysidError> {
        let (n, m, p) = self.dims();
        let want = [
            ("A", &self.a, n, n),
            ("B", &self.b, n, m),
            ("C", &self.c, p, n),
            ("D", &self.d, p, m),
            ("K", &self.k, n, p),
        ];
        for (name, mat, r, c) in want {
            if mat.nrows() != r || mat.ncols() != c {
                return Err(SysidError::invalid(
                    name,
                    format!(
                        "must be {r}×{c} for {n} states, {m} inputs, {p} outputs, found {}×{}",
                        mat.nrows(),
                        mat.ncols()
                    ),
                ));
            }
            if mat.iter().any(|v| !v.is_finite()) {
                return Err(SysidError::invalid(name, "has a non-finite entry"));
            }
        }
        if self.x0.len() != n || self.x0.iter().any(|v| !v.is_finite()) {
            return Err(SysidError::invalid(
                "x0",
                format!("must hold {n} finite values, found {}", self.x0.len()),
            ));
        }
        Ok(())
    }
}

/// Which matrix a free parameter lives in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    /// The state matrix `A` (continuous `A` for a continuous structure).
    A,
    /// The input matrix `B` (continuous `B` for a continuous structure).
    B,
    /// The innovation gain `K` (always discrete).
    K,
    /// The initial state `x₀` (column 0).
    X0,
}

/// One free entry: `matrix[row, col]`, from 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FreeEntry {
    /// The matrix holding it.
    pub matrix: Matrix,
    /// Row, from 0.
    pub row: usize,
    /// Column, from 0 (0 for `x₀`).
    pub col: usize,
}

impl FreeEntry {
    /// `A[row, col]`.
    #[must_use]
    pub fn a(row: usize, col: usize) -> Self {
        Self {
            matrix: Matrix::A,
            row,
            col,
        }
    }

    /// `B[row, col]`.
    #[must_use]
    pub fn b(row: usize, col: usize) -> Self {
        Self {
            matrix: Matrix::B,
            row,
            col,
        }
    }

    /// `K[row, col]`.
    #[must_use]
    pub fn k(row: usize, col: usize) -> Self {
        Self {
            matrix: Matrix::K,
            row,
            col,
        }
    }

    /// `x₀[row]`.
    #[must_use]
    pub fn x0(row: usize) -> Self {
        Self {
            matrix: Matrix::X0,
            row,
            col: 0,
        }
    }

    /// The name used in results and errors, e.g. `A[1,0]` or `x0[2]`.
    #[must_use]
    pub fn name(&self) -> String {
        match self.matrix {
            Matrix::A => format!("A[{},{}]", self.row, self.col),
            Matrix::B => format!("B[{},{}]", self.row, self.col),
            Matrix::K => format!("K[{},{}]", self.row, self.col),
            Matrix::X0 => format!("x0[{}]", self.row),
        }
    }
}

/// A structure: the nominal model (its fixed entries, and the starting values of the free
/// ones) and the list of free entries, in the order of the parameter vector `θ`.
#[derive(Debug, Clone, PartialEq)]
pub struct PemStructure {
    /// Nominal model.
    pub nominal: InnovationModel,
    /// Free entries, in the order of `θ`.
    pub free: Vec<FreeEntry>,
}

impl PemStructure {
    /// Check shapes, that every free entry is inside its matrix, and no entry is listed twice.
    ///
    /// # Errors
    /// [`SysidError::Invalid`] naming the matrix or the entry.
    pub fn check(&self) -> Result<(), SysidError> {
        self.nominal.check()?;
        if self.free.is_empty() {
            return Err(SysidError::invalid("free", "lists no free entry"));
        }
        let (n, m, p) = self.nominal.dims();
        for (i, e) in self.free.iter().enumerate() {
            let (rows, cols) = match e.matrix {
                Matrix::A => (n, n),
                Matrix::B => (n, m),
                Matrix::K => (n, p),
                Matrix::X0 => (n, 1),
            };
            if e.row >= rows || e.col >= cols {
                return Err(SysidError::invalid(
                    e.name(),
                    format!("is outside the {rows}×{cols} matrix"),
                ));
            }
            if self.free[..i].contains(e) {
                return Err(SysidError::invalid(e.name(), "is listed twice"));
            }
        }
        Ok(())
    }

    /// The starting parameter vector: the nominal values of the free entries.
    #[must_use]
    pub fn initial(&self) -> Vec<f64> {
        let mut model = self.nominal.clone();
        self.free
            .iter()
            .map(|e| *entry_mut(&mut model, e))
            .collect()
    }

    /// The nominal model with the free entries set to `theta`.
    #[must_use]
    pub fn model(&self, theta: &[f64]) -> InnovationModel {
        let mut model = self.nominal.clone();
        for (e, v) in self.free.iter().zip(theta) {
            *entry_mut(&mut model, e) = *v;
        }
        model
    }
}

fn entry_mut<'a>(model: &'a mut InnovationModel, e: &FreeEntry) -> &'a mut f64 {
    match e.matrix {
        Matrix::A => &mut model.a[(e.row, e.col)],
        Matrix::B => &mut model.b[(e.row, e.col)],
        Matrix::K => &mut model.k[(e.row, e.col)],
        Matrix::X0 => &mut model.x0[e.row],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_checked_and_set() {
        let m = InnovationModel::output_error(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1.0, -2.0]),
            DMatrix::from_row_slice(2, 1, &[0.0, 1.0]),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 1),
        )
        .unwrap();
        let s = PemStructure {
            nominal: m.clone(),
            free: vec![FreeEntry::a(1, 0), FreeEntry::b(1, 0)],
        };
        s.check().unwrap();
        assert_eq!(s.initial(), vec![-1.0, 1.0]);
        let set = s.model(&[-4.0, 3.0]);
        assert_eq!(set.a[(1, 0)], -4.0);
        assert_eq!(set.b[(1, 0)], 3.0);
        let outside = PemStructure {
            nominal: m.clone(),
            free: vec![FreeEntry::b(0, 1)],
        };
        assert_eq!(
            outside.check().unwrap_err().to_string(),
            "B[0,1]: is outside the 2×1 matrix"
        );
        let twice = PemStructure {
            nominal: m,
            free: vec![FreeEntry::x0(1), FreeEntry::x0(1)],
        };
        assert!(twice.check().unwrap_err().to_string().contains("x0[1]"));
    }
}
