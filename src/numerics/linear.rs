//! Sparse linear solves with faer: the symbolic factorisation is computed once per pattern
//! and reused for every numeric factorisation.

use crate::assembly::SparseMatrix;
use crate::error::SolverError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::cholesky::{
    self, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::linalg::lu::{self as sparse_lu, LuRef, LuSymbolicParams, NumericLu, SymbolicLu};
use faer::{ColMut, Conj, MatMut, Par, Side};
use std::sync::Arc;

/// A sparse LU with partial pivoting, always in faer's supernodal form: on this program's
/// matrices (a few thousand equations from beams and cables) it factorises several times
/// faster than the simplicial form that faer's heuristic picks by default.
#[derive(Debug)]
pub struct SupernodalLu {
    symbolic: Arc<SymbolicLu<usize>>,
    numeric: NumericLu<usize, f64>,
}

impl SupernodalLu {
    fn solve(&self, rhs: MatMut<'_, f64>) {
        let lu = LuRef::new_unchecked(&self.symbolic, &self.numeric);
        let mut buffer = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq),
        );
        lu.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut buffer));
    }
}

/// A sparse Cholesky LLᵀ, always in faer's supernodal form, for the same reason as
/// [`SupernodalLu`]; its solves with many right-hand sides (the modal static correction's
/// blocks) go through dense kernels.
#[derive(Debug)]
pub struct SupernodalLlt {
    symbolic: Arc<SymbolicCholesky<usize>>,
    values: Vec<f64>,
}

impl SupernodalLlt {
    fn solve(&self, rhs: MatMut<'_, f64>) {
        let llt = LltRef::new(&self.symbolic, &self.values);
        let mut buffer = MemBuffer::new(
            self.symbolic
                .solve_in_place_scratch::<f64>(rhs.ncols(), Par::Seq),
        );
        llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut buffer));
    }
}

/// A numeric factorisation ready to solve.
#[derive(Debug)]
pub enum Factorization {
    /// Sparse Cholesky of a symmetric positive definite matrix.
    Cholesky(Box<SupernodalLlt>),
    /// Sparse LU with partial pivoting (non-symmetric or indefinite matrices).
    Lu(Box<SupernodalLu>),
}

impl Factorization {
    /// Solves A x = b in place.
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let col = ColMut::from_slice_mut(rhs);
        match self {
            Self::Cholesky(f) => f.solve(col.as_mat_mut()),
            Self::Lu(f) => f.solve(col.as_mat_mut()),
        }
    }

    /// Solves A X = B in place for several right-hand sides.
    pub fn solve_mat_in_place(&self, rhs: MatMut<'_, f64>) {
        match self {
            Self::Cholesky(f) => f.solve(rhs),
            Self::Lu(f) => f.solve(rhs),
        }
    }
}

/// Factorises matrices of one sparsity pattern, keeping the symbolic analyses.
#[derive(Debug, Default)]
pub struct LinearSolver {
    cholesky: Option<Arc<SymbolicCholesky<usize>>>,
    lu: Option<Arc<SymbolicLu<usize>>>,
}

impl LinearSolver {
    /// A solver with no symbolic analysis yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cholesky of a symmetric matrix (only its lower triangle is read).
    pub fn cholesky(&mut self, a: &SparseMatrix, what: &str) -> Result<Factorization, SolverError> {
        let singular = |detail: String| SolverError::Singular {
            what: what.to_string(),
            detail,
        };
        if self.cholesky.is_none() {
            let params = CholeskySymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            };
            let symbolic = cholesky::factorize_symbolic_cholesky(
                a.symbolic(),
                Side::Lower,
                SymmetricOrdering::Amd,
                params,
            )
            .map_err(|e| singular(format!("{e:?}")))?;
            self.cholesky = Some(Arc::new(symbolic));
        }
        let symbolic = self
            .cholesky
            .clone()
            .ok_or_else(|| singular("no symbolic analysis".into()))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let mut buffer = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a.as_ref(),
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|e| singular(format!("not positive definite: {e:?}")))?;
        Ok(Factorization::Cholesky(Box::new(SupernodalLlt {
            symbolic,
            values,
        })))
    }

    /// LU of a general matrix.
    pub fn lu(&mut self, a: &SparseMatrix, what: &str) -> Result<Factorization, SolverError> {
        let singular = |detail: String| SolverError::Singular {
            what: what.to_string(),
            detail,
        };
        if self.lu.is_none() {
            let params = LuSymbolicParams {
                supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
                ..Default::default()
            };
            let symbolic = sparse_lu::factorize_symbolic_lu(a.symbolic(), params)
                .map_err(|e| singular(format!("{e:?}")))?;
            self.lu = Some(Arc::new(symbolic));
        }
        let symbolic = self
            .lu
            .clone()
            .ok_or_else(|| singular("no symbolic analysis".into()))?;
        let mut numeric = NumericLu::new();
        let mut buffer = MemBuffer::new(
            symbolic.factorize_numeric_lu_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_lu(
                &mut numeric,
                a.as_ref(),
                Par::Seq,
                MemStack::new(&mut buffer),
                Default::default(),
            )
            .map_err(|e| singular(format!("{e:?}")))?;
        Ok(Factorization::Lu(Box::new(SupernodalLu {
            symbolic,
            numeric,
        })))
    }

    /// Cholesky where the matrix is positive definite, LU otherwise.
    pub fn factor_symmetric(
        &mut self,
        a: &SparseMatrix,
        what: &str,
    ) -> Result<Factorization, SolverError> {
        self.cholesky(a, what).or_else(|_| self.lu(a, what))
    }
}

/// y = A x for a sparse matrix.
pub fn multiply(a: &SparseMatrix, x: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; a.nrows()];
    let col_ptr = a.symbolic().col_ptr();
    let row_idx = a.symbolic().row_idx();
    let val = a.val();
    for (j, &xj) in x.iter().enumerate() {
        if xj != 0.0 {
            for k in col_ptr[j]..col_ptr[j + 1] {
                y[row_idx[k]] += val[k] * xj;
            }
        }
    }
    y
}

/// A sparse matrix by rows (compressed sparse rows) without its explicit zeros, for many
/// products y = A x with one matrix: each y_i gathered along its row, its entries in
/// column order, is the sum [`multiply`] scatters into it in the same order, to the bit
/// (an explicit zero, or a zero of x that `multiply` passes over, adds nothing but,
/// perhaps, the sign of a zero sum). On paper-300's mass matrix, half of whose pattern
/// (the stiffness's) is explicit zeros, a product takes about half the time.
#[derive(Debug, Clone)]
pub struct SparseRows {
    row_ptr: Vec<usize>,
    col_idx: Vec<usize>,
    val: Vec<f64>,
}

impl SparseRows {
    /// The rows of `a`.
    pub fn of(a: &SparseMatrix) -> Self {
        let col_ptr = a.symbolic().col_ptr();
        let row_idx = a.symbolic().row_idx();
        let entries = || {
            (0..a.ncols()).flat_map(move |j| {
                (col_ptr[j]..col_ptr[j + 1])
                    .filter(|&k| a.val()[k] != 0.0)
                    .map(move |k| (row_idx[k], j, a.val()[k]))
            })
        };
        let mut row_ptr = vec![0; a.nrows() + 1];
        for (i, _, _) in entries() {
            row_ptr[i + 1] += 1;
        }
        for i in 0..a.nrows() {
            row_ptr[i + 1] += row_ptr[i];
        }
        let mut next = row_ptr.clone();
        let (mut col_idx, mut val) = (vec![0; row_ptr[a.nrows()]], vec![0.0; row_ptr[a.nrows()]]);
        // Columns in ascending order: each row's entries come in column order.
        for (i, j, v) in entries() {
            (col_idx[next[i]], val[next[i]]) = (j, v);
            next[i] += 1;
        }
        Self {
            row_ptr,
            col_idx,
            val,
        }
    }

    /// y = A x.
    pub fn multiply(&self, x: &[f64]) -> Vec<f64> {
        self.row_ptr
            .windows(2)
            .map(|row| {
                let mut y = 0.0;
                for k in row[0]..row[1] {
                    y += self.val[k] * x[self.col_idx[k]];
                }
                y
            })
            .collect()
    }
}

/// A + s B for two matrices of the same pattern.
pub fn add_scaled(a: &SparseMatrix, s: f64, b: &SparseMatrix) -> SparseMatrix {
    let mut out = a.clone();
    for (o, bv) in out.val_mut().iter_mut().zip(b.val()) {
        *o += s * bv;
    }
    out
}

/// The dot product of two vectors.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The diagonal of a sparse matrix.
pub fn diagonal(a: &SparseMatrix) -> Vec<f64> {
    let col_ptr = a.symbolic().col_ptr();
    let row_idx = a.symbolic().row_idx();
    (0..a.ncols())
        .map(|j| {
            (col_ptr[j]..col_ptr[j + 1])
                .find(|&k| row_idx[k] == j)
                .map_or(0.0, |k| a.val()[k])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    #[test]
    fn products_by_rows_are_those_by_columns_to_the_bit() {
        // 300 equations, a band of entries with explicit zeros among them, and a vector
        // with zeros, in no particular order of magnitude.
        let n: usize = 300;
        let value = |i: usize| (i as f64 * 0.618_033_988_749).fract() - 0.5;
        let mut triplets = Vec::new();
        for i in 0..n {
            for j in i.saturating_sub(7)..(i + 8).min(n) {
                let v = if (i + 2 * j) % 3 == 0 {
                    0.0
                } else {
                    value(31 * i + j) * 1e3_f64.powf(value(i * j))
                };
                triplets.push(Triplet::new(i, j, v));
            }
        }
        let a = SparseMatrix::try_new_from_triplets(n, n, &triplets).unwrap();
        let x: Vec<f64> = (0..n)
            .map(|i| if i % 5 == 0 { 0.0 } else { value(7 * i + 3) })
            .collect();
        let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
        assert_eq!(
            bits(SparseRows::of(&a).multiply(&x)),
            bits(multiply(&a, &x))
        );
        assert!(SparseRows::of(&a).val.len() < a.val().len());
    }
}
