//! The lowest modes of K φ = ω² M φ for sparse K and M: the spectral-transformation Lanczos
//! method (T. Ericsson, A. Ruhe, "The spectral transformation Lanczos method for the
//! numerical solution of large sparse generalized symmetric eigenvalue problems",
//! Math. Comp. 35 (1980) 1251-1268).
//!
//! The operator (K − σM)⁻¹M is self-adjoint in the M inner product and its largest
//! eigenvalues θ = 1/(λ − σ) belong to the eigenvalues λ nearest the shift σ. Lanczos runs
//! on it in the M inner product with full reorthogonalisation, using the one sparse
//! factorisation of K − σM; the Ritz pairs of the tridiagonal matrix are accepted when
//! their residual bound |β_j s_ji| is below the tolerance.

use super::linear::{LinearSolver, add_scaled, diagonal, multiply};
use crate::assembly::SparseMatrix;
use crate::error::SolverError;
use nalgebra::{DMatrix, SymmetricEigen};

/// Relative residual bound of an accepted Ritz value θ: |β_j s_ji| ≤ TOLERANCE · θ.
pub const TOLERANCE: f64 = 1e-10;

/// The lowest eigenpairs, mass-normalised (φᵀ M φ = 1), ascending.
#[derive(Debug, Clone)]
pub struct Eigenpairs {
    /// Eigenvalues ω², (rad/s)².
    pub values: Vec<f64>,
    /// Eigenvectors over the equations.
    pub vectors: Vec<Vec<f64>>,
    /// Lanczos steps (solves) taken.
    pub iterations: usize,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// A deterministic start vector weighted by the mass diagonal.
fn start_vector(m: &SparseMatrix, seed: u64) -> Vec<f64> {
    diagonal(m)
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let h = (i as u64 + 1)
                .wrapping_mul(2_654_435_761)
                .wrapping_add(seed.wrapping_mul(97_531))
                % 2000;
            d * (1.0 + h as f64 / 1000.0)
        })
        .collect()
}

/// Computes the `count` lowest modes above the shift σ, (rad/s)².
pub fn lowest_modes(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
    shift: f64,
) -> Result<Eigenpairs, SolverError> {
    let n = k.nrows();
    let count = count.min(n);
    let mut solver = LinearSolver::new();
    let factorization =
        solver.factor_symmetric(&add_scaled(k, -shift, m), "shifted stiffness K − σM")?;
    let op = |x: &[f64]| {
        let mut y = multiply(m, x);
        factorization.solve_in_place(&mut y);
        y
    };
    // Lanczos basis Q (M-orthonormal), M Q, and the tridiagonal coefficients.
    let mut basis: Vec<Vec<f64>> = Vec::new();
    let mut m_basis: Vec<Vec<f64>> = Vec::new();
    let mut alpha: Vec<f64> = Vec::new();
    let mut beta: Vec<f64> = Vec::new();
    let mut w = op(&start_vector(m, 0));
    let mut seed = 1;
    let mut next_check = (2 * count + 20).min(n);
    loop {
        // Orthogonalise w against the basis twice (full reorthogonalisation), then normalise.
        for _ in 0..2 {
            for (qi, mqi) in basis.iter().zip(&m_basis) {
                let c = dot(&w, mqi);
                w.iter_mut().zip(qi).for_each(|(wi, q)| *wi -= c * q);
            }
        }
        let mw = multiply(m, &w);
        let norm = dot(&w, &mw).max(0.0).sqrt();
        let scale = alpha.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        if !basis.is_empty() && norm <= 1e-12 * scale {
            // An invariant subspace: restart with a fresh vector (the block decouples).
            if let Some(b) = beta.last_mut() {
                *b = 0.0;
            }
            w = op(&start_vector(m, seed));
            seed += 1;
            if seed > 50 {
                return Err(SolverError::Singular {
                    what: "Lanczos".into(),
                    detail: "no new direction".into(),
                });
            }
            continue;
        }
        if !basis.is_empty() {
            beta.push(norm);
        }
        let q: Vec<f64> = w.iter().map(|x| x / norm).collect();
        let mq: Vec<f64> = mw.iter().map(|x| x / norm).collect();
        w = op(&q);
        let a = dot(&w, &mq);
        alpha.push(a);
        basis.push(q);
        m_basis.push(mq);
        let j = basis.len();
        if j >= next_check || j == n {
            let last_beta = {
                let mut r = w.clone();
                for (qi, mqi) in basis.iter().zip(&m_basis) {
                    let c = dot(&r, mqi);
                    r.iter_mut().zip(qi).for_each(|(ri, q)| *ri -= c * q);
                }
                dot(&r, &multiply(m, &r)).max(0.0).sqrt()
            };
            let t = DMatrix::from_fn(j, j, |r, c| {
                if r == c {
                    alpha[r]
                } else if r + 1 == c || c + 1 == r {
                    beta[r.min(c)]
                } else {
                    0.0
                }
            });
            let eig = SymmetricEigen::new(t);
            let mut order: Vec<usize> = (0..j).collect();
            order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
            let wanted = &order[..count.min(j)];
            let converged = wanted.iter().all(|&i| {
                let theta = eig.eigenvalues[i];
                theta > 0.0 && (last_beta * eig.eigenvectors[(j - 1, i)]).abs() <= TOLERANCE * theta
            });
            if converged || j == n {
                let values = wanted
                    .iter()
                    .map(|&i| shift + 1.0 / eig.eigenvalues[i])
                    .collect();
                let vectors = wanted
                    .iter()
                    .map(|&i| {
                        let mut v = vec![0.0; n];
                        for (r, qr) in basis.iter().enumerate() {
                            let s = eig.eigenvectors[(r, i)];
                            v.iter_mut().zip(qr).for_each(|(vi, q)| *vi += s * q);
                        }
                        v
                    })
                    .collect();
                return Ok(Eigenpairs {
                    values,
                    vectors,
                    iterations: j,
                });
            }
            next_check = (j + count.max(10)).min(n);
        }
    }
}
