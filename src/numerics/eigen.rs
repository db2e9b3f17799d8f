//! The lowest modes of K φ = ω² M φ for sparse K and M: the spectral-transformation Lanczos
//! method (T. Ericsson, A. Ruhe, "The spectral transformation Lanczos method for the
//! numerical solution of large sparse generalized symmetric eigenvalue problems",
//! Math. Comp. 35 (1980) 1251-1268).
//!
//! The operator (K − σM)⁻¹M is self-adjoint in the M inner product and its largest
//! eigenvalues θ = 1/(λ − σ) belong to the eigenvalues λ nearest the shift σ. Lanczos runs
//! on it in the M inner product with partial reorthogonalisation, using the one sparse
//! factorisation of K − σM; the Ritz pairs of the tridiagonal matrix are accepted when
//! their residual bound |β_j s_ji| is below the tolerance.

use super::linear::{LinearSolver, SparseRows, add_scaled, diagonal, dot};
use crate::assembly::SparseMatrix;
use crate::error::{Instability, SolverError};
use faer::diag::{DiagMut, DiagRef};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{
    ComputeEigenvectors, SelfAdjointEvdParams, self_adjoint_evd_scratch,
    tridiagonal_self_adjoint_evd,
};
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, MatRef, Par, Spec};
use std::ops::Range;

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
    /// Of those, the steps whose new vector was orthogonalised against the whole basis.
    pub reorthogonalised: usize,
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

/// Which modes [`lanczos`] looks for.
#[derive(Clone, Copy)]
pub enum Subspace<'a> {
    /// Every mode.
    Whole,
    /// Those in the range of this projector P (applied in place), which must be
    /// M-orthogonal and commute with M⁻¹K: the symmetric part of a symmetry of the
    /// structure. Lanczos applied to Px stays in P's range in exact arithmetic; in
    /// floating point the modes outside it grow back from round-off unless every new
    /// direction is projected, as here. Where the range is exhausted the run ends with
    /// every one of its modes.
    Invariant(&'a dyn Fn(&mut [f64])),
}

/// Which eigenpairs [`lanczos`] is asked for.
#[derive(Clone, Copy)]
pub enum Wanted<'a> {
    /// The lowest this many.
    Count(usize),
    /// Every one below the eigenvalue, (rad/s)², that this function gives, and the first
    /// one above it (which shows that none below was left out). It is asked when the run
    /// first checks for convergence, and only then: the steps before do not depend on the
    /// limit, so a run can start before it is known (beside the run that finds it). None
    /// stops the run ([`SolverError::Cancelled`]).
    Below(&'a dyn Fn() -> Option<f64>),
}

impl Wanted<'_> {
    /// The basis size of the first convergence check.
    fn first_check(&self) -> usize {
        match self {
            Wanted::Count(count) => 2 * count + 20,
            Wanted::Below(_) => 48,
        }
    }

    /// The basis vectors from a check at `j` to the next one.
    fn check_step(&self, j: usize) -> usize {
        match self {
            Wanted::Count(count) => (*count).max(10),
            // How many modes lie below the limit is not known: checks a quarter apart.
            Wanted::Below(_) => (j / 4).max(24),
        }
    }

    /// With its limit asked for (at the check with a basis of `j` vectors).
    fn asked(&self, j: usize) -> Result<Asked, SolverError> {
        Ok(match self {
            Wanted::Count(count) => Asked::Count(*count),
            Wanted::Below(limit) => {
                Asked::Below(limit().ok_or(SolverError::Cancelled { time: 0.0, step: j })?)
            }
        })
    }
}

/// [`Wanted`] with its limit known.
#[derive(Clone, Copy)]
enum Asked {
    Count(usize),
    Below(f64),
}

/// The shift-invert Lanczos's shift σ, (rad/s)²: slightly below zero, so that K_T − σM
/// stays positive definite.
pub const SHIFT: f64 = -1e-2;

/// Computes the `count` lowest modes above the shift σ, (rad/s)².
pub fn lowest_modes(
    k: &SparseMatrix,
    m: &SparseMatrix,
    count: usize,
    shift: f64,
) -> Result<Eigenpairs, SolverError> {
    lanczos(k, m, Wanted::Count(count), shift, Subspace::Whole)
}

/// The eigenpairs of K φ = ω² M φ above the shift σ that `wanted` names, ascending, of
/// those in `subspace`.
///
/// The Lanczos basis Q and M Q are kept as column-major matrices, so that the
/// reorthogonalisation (classical Gram-Schmidt, twice) and the Ritz vectors are dense
/// matrix products. The basis is reorthogonalised where Simon's estimates say it has lost
/// semi-orthogonality ([`Orthogonality`]), not at every step.
pub fn lanczos(
    k: &SparseMatrix,
    m: &SparseMatrix,
    wanted: Wanted<'_>,
    shift: f64,
    subspace: Subspace<'_>,
) -> Result<Eigenpairs, SolverError> {
    let n = k.nrows();
    let mut solver = LinearSolver::new();
    let factorization =
        solver.factor_symmetric(&add_scaled(k, -shift, m), "shifted stiffness K − σM")?;
    // The operator applied to x given M x (the basis keeps M q beside q).
    let op = |mut y: Vec<f64>| {
        factorization.solve_in_place(&mut y);
        if let Subspace::Invariant(project) = subspace {
            project(&mut y);
        }
        y
    };
    // M by rows: its many products gathered, without its explicit zeros.
    let m_rows = SparseRows::of(m);
    let multiply = |x: &[f64]| m_rows.multiply(x);
    // Lanczos basis Q (M-orthonormal), M Q, column-major, and the tridiagonal coefficients.
    let mut basis: Vec<f64> = Vec::new();
    let mut m_basis: Vec<f64> = Vec::new();
    let mut alpha: Vec<f64> = Vec::new();
    let mut beta: Vec<f64> = Vec::new();
    let fresh = |seed: u64| op(multiply(&start_vector(m, seed)));
    let mut w = fresh(0);
    let mut seed = 1;
    let mut asked = None;
    let mut next_check = wanted.first_check().min(n);
    // Whether the basis's last vector is a fresh start (it is not coupled to the one before),
    // and the fresh starts tried since the last new direction.
    let (mut restarted, mut attempts) = (false, 0);
    let mass_scale = diagonal(m).iter().fold(0.0_f64, |a, &d| a.max(d.abs()));
    // Simon's estimates of the basis's loss of orthogonality (partial reorthogonalisation).
    let mut orthogonality = Orthogonality::default();
    let mut reorthogonalised = 0;
    loop {
        // A fresh start, and the second vector of a pair, are orthogonalised in full; any
        // other where the estimates say its orthogonality to the basis is lost.
        let forced = basis.is_empty() || restarted || orthogonality.second;
        // A fresh start's M-norm before it is orthogonalised.
        let fresh_norm = restarted.then(|| dot(&w, &multiply(&w)).max(0.0).sqrt());
        if forced {
            orthogonalise(&mut w, &basis, &m_basis, n);
            reorthogonalised += 1;
        }
        let mut mw = multiply(&w);
        let mut squared = dot(&w, &mw);
        let scale = alpha.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
        let mut estimates = None;
        if !forced {
            // ‖A‖ estimated by the tridiagonal's largest entry.
            let operator = beta.iter().fold(scale, |a, x| a.max(x.abs()));
            let next = orthogonality.next((&alpha, &beta), squared.max(0.0).sqrt(), operator, n);
            if next[..next.len() - 1]
                .iter()
                .all(|x| x.abs() <= SEMI_ORTHOGONAL)
            {
                estimates = Some(next);
            } else {
                orthogonalise(&mut w, &basis, &m_basis, n);
                reorthogonalised += 1;
                mw = multiply(&w);
                squared = dot(&w, &mw);
            }
        }
        positive_mass(squared, mass_scale, dot(&w, &w))?;
        let norm = squared.max(0.0).sqrt();
        let exhausted = !basis.is_empty() && no_new_direction(norm, scale, fresh_norm);
        if exhausted && attempts < 8 {
            w = fresh(seed);
            seed += 1;
            attempts += 1;
            restarted = true;
            continue;
        }
        if basis.is_empty() && norm == 0.0 {
            return Err(SolverError::Singular {
                what: "Lanczos".into(),
                detail: "the mass matrix gives no direction (M x = 0 for the start vector)".into(),
            });
        }
        if !exhausted {
            if !basis.is_empty() {
                beta.push(if restarted { 0.0 } else { norm });
            }
            orthogonality.push(estimates, forced, n);
            (restarted, attempts) = (false, 0);
            basis.extend(w.iter().map(|x| x / norm));
            m_basis.extend(mw.iter().map(|x| x / norm));
            w = op(m_basis[m_basis.len() - n..].to_vec());
            three_term(&mut w, (&basis, &m_basis), &beta, n, &mut alpha);
        }
        let j = basis.len() / n;
        if exhausted || j >= next_check || j == n {
            let last_beta = if exhausted {
                0.0
            } else {
                residual_norm(&w, (&basis, &m_basis), &m_rows, n)
            };
            let known = match asked {
                Some(known) => known,
                None => wanted.asked(j)?,
            };
            asked = Some(known);
            if let Some(mut pairs) = ritz_pairs(
                (&alpha, &beta),
                &basis,
                n,
                last_beta,
                shift,
                known,
                exhausted,
            )? {
                pairs.reorthogonalised = reorthogonalised;
                return Ok(pairs);
            }
            next_check = (j + wanted.check_step(j)).min(n);
        }
    }
}

/// Whether the new vector of M-norm `norm` adds no direction (`scale` the tridiagonal's
/// largest α; `fresh_norm` a fresh start's norm before it was orthogonalised): an invariant
/// subspace. Lanczos then restarts with a fresh vector (the block decouples); where no fresh
/// vector adds one either, the basis spans every direction the operator reaches (K⁻¹M has
/// the rank of M, fewer than n where some equations carry no mass; the subspace's dimension
/// where one is asked for), and its Ritz pairs are every eigenpair there is. A small norm
/// makes the estimates large, so the vector was orthogonalised in full before this test;
/// of a fresh start, what the semi-orthogonal basis leaves is round-off of its own size.
fn no_new_direction(norm: f64, scale: f64, fresh_norm: Option<f64>) -> bool {
    norm <= 1e-12 * scale || fresh_norm.is_some_and(|f| norm <= FRESH_DIRECTION * f)
}

/// The three-term recurrence on w = Op M q_j, q_j the basis's last vector (column-major,
/// `n` rows; M Q beside it): w −= β q_{j−1} (where j > 1), then α = wᵀ M q_j, pushed, and
/// w −= α q_j (Paige's order); a full reorthogonalisation then removes round-off alone.
fn three_term(
    w: &mut [f64],
    (basis, m_basis): (&[f64], &[f64]),
    beta: &[f64],
    n: usize,
    alpha: &mut Vec<f64>,
) {
    let j = basis.len() / n;
    if let (Some(b), true) = (beta.last(), j > 1) {
        let previous = &basis[(j - 2) * n..(j - 1) * n];
        w.iter_mut()
            .zip(previous)
            .for_each(|(wi, qi)| *wi -= b * qi);
    }
    let a = dot(w, &m_basis[(j - 1) * n..]);
    alpha.push(a);
    let q = &basis[(j - 1) * n..];
    w.iter_mut().zip(q).for_each(|(wi, qi)| *wi -= a * qi);
}

/// The M-norm of what of `w` the basis (and M Q beside it) does not span: the β after the
/// tridiagonal's last row, for the Ritz pairs' error bounds.
fn residual_norm(w: &[f64], (basis, m_basis): (&[f64], &[f64]), m: &SparseRows, n: usize) -> f64 {
    let mut r = w.to_vec();
    orthogonalise(&mut r, basis, m_basis, n);
    dot(&r, &m.multiply(&r)).max(0.0).sqrt()
}

/// The loss of orthogonality the basis may have before a new vector is orthogonalised
/// against all of it: √ε (semi-orthogonality, under which the Ritz values are as accurate
/// as with a fully orthogonal basis; H. D. Simon, "The Lanczos algorithm with partial
/// reorthogonalization", Math. Comp. 42 (1984) 115-142).
const SEMI_ORTHOGONAL: f64 = 1.5e-8;

/// The part of a fresh start vector that a new direction keeps, at least, after it is
/// orthogonalised against the basis: less is round-off of the basis's semi-orthogonality
/// (a vector in the basis's span keeps about ε_orth² of itself).
const FRESH_DIRECTION: f64 = 1e-8;

/// Simon's recurrence for the estimates ω_k ≈ q_kᵀ M q_j of the basis's last vector q_j
/// (`current`) and of the one before (`previous`), which the three-term recurrence carries
/// from step to step without touching the basis.
#[derive(Default)]
struct Orthogonality {
    previous: Vec<f64>,
    current: Vec<f64>,
    /// Whether the next vector is orthogonalised in full as the second of a pair.
    second: bool,
}

impl Orthogonality {
    /// The estimates of the next vector q_{j+1} = w / β_j (β_j = `norm`), from the
    /// tridiagonal's α and β and the operator's norm (`scale`):
    /// β_j ω_{j+1,k} = β_k ω_{j,k+1} + (α_k − α_j) ω_{j,k} + β_{k−1} ω_{j,k−1} − β_{j−1} ω_{j−1,k},
    /// each with a round-off term 2ε‖A‖ of its own sign, and ω_{j+1,j} = √n ε ‖A‖ / β_j.
    fn next(&self, (alpha, beta): (&[f64], &[f64]), norm: f64, scale: f64, n: usize) -> Vec<f64> {
        let j = self.current.len();
        let round_off = 2.0 * f64::EPSILON * scale;
        let mut next = vec![0.0; j + 1];
        for k in 0..j - 1 {
            let mut t = beta[k] * self.current[k + 1] + (alpha[k] - alpha[j - 1]) * self.current[k];
            if k > 0 {
                t += beta[k - 1] * self.current[k - 1];
            }
            if j > 1 {
                t -= beta[j - 2] * self.previous[k];
            }
            next[k] = (t + round_off.copysign(t)) / norm;
        }
        next[j - 1] = (n as f64).sqrt() * f64::EPSILON * scale / norm;
        next[j] = 1.0;
        next
    }

    /// A new vector joined the basis: with its `estimates`, or orthogonalised in full
    /// (`None`), because `forced` or because the estimates crossed [`SEMI_ORTHOGONAL`]; in
    /// the latter case the next vector is orthogonalised in full too (Simon's rule: the
    /// loss returns at once otherwise).
    fn push(&mut self, estimates: Option<Vec<f64>>, forced: bool, n: usize) {
        let j = self.current.len();
        self.second = estimates.is_none() && !forced;
        let next = estimates.unwrap_or_else(|| {
            let mut reset = vec![(n as f64).sqrt() * f64::EPSILON; j + 1];
            reset[j] = 1.0;
            reset
        });
        self.previous = std::mem::replace(&mut self.current, next);
    }
}

/// Refuses `squared` = wᵀMw < 0 beyond round-off (of `mass_scale` = max |M_ii| times
/// `w2` = wᵀw): M has a negative mass (no eigenproblem of a structure).
fn positive_mass(squared: f64, mass_scale: f64, w2: f64) -> Result<(), SolverError> {
    if squared < -1e-9 * mass_scale * w2 {
        return Err(SolverError::Unstable {
            what: "the mass matrix M".into(),
            detail: Instability::Other {
                detail: format!(
                    "it is not positive semidefinite (wᵀMw = {squared:.3e} for a vector of the Lanczos basis): a member of negative mass"
                ),
            },
        });
    }
    Ok(())
}

/// Removes from x its components along the basis Q (n rows, column-major, M Q beside it),
/// c = (MQ)ᵀ x, x −= Q c; again where the first pass removed most of x (Daniel, Gragg,
/// Kaufman and Stewart's criterion: the norm fell below 1/√2 of what it was).
fn orthogonalise(x: &mut [f64], basis: &[f64], m_basis: &[f64], n: usize) {
    let j = basis.len() / n;
    if j == 0 {
        return;
    }
    let (q, mq) = (
        MatRef::from_column_major_slice(basis, n, j),
        MatRef::from_column_major_slice(m_basis, n, j),
    );
    let mut c = vec![0.0; j];
    for pass in 0..2 {
        let before = dot(x, x);
        in_halves(&mut c, basis.len(), |c, range| components(c, mq, x, range));
        in_halves(x, basis.len(), |x, range| subtract(x, q, &c, range));
        if pass == 0 && dot(x, x) > 0.5 * before {
            return;
        }
    }
}

/// c = (MQ)ᵀ x on the basis vectors `range` of MQ.
fn components(c: &mut [f64], m_basis: MatRef<'_, f64>, x: &[f64], range: Range<usize>) {
    matmul(
        MatMut::from_column_major_slice_mut(c, range.len(), 1),
        Accum::Replace,
        m_basis.subcols(range.start, range.len()).transpose(),
        MatRef::from_column_major_slice(x, x.len(), 1),
        1.0,
        Par::Seq,
    );
}

/// x −= Q c on the rows `range` of Q (x those rows).
fn subtract(x: &mut [f64], basis: MatRef<'_, f64>, c: &[f64], range: Range<usize>) {
    matmul(
        MatMut::from_column_major_slice_mut(x, range.len(), 1),
        Accum::Add,
        basis.subrows(range.start, range.len()),
        MatRef::from_column_major_slice(c, c.len(), 1),
        -1.0,
        Par::Seq,
    );
}

/// Entries of a basis (n × j) above which [`orthogonalise`]'s products run in two halves
/// side by side (rayon): about 2 MB, where a product takes longer than a thread's start.
const PARALLEL_ENTRIES: usize = 1 << 18;

/// `product(out, range)` on `out` whole, or, where the matrix it reads has more than
/// [`PARALLEL_ENTRIES`] `entries`, on its two halves side by side, split at a multiple of
/// 64 entries. Each entry of `out` is one row of the product, summed in the same order
/// whichever range it falls in, so the result is the same to the bit (test
/// `orthogonalising_in_halves_changes_no_bit`).
fn in_halves(out: &mut [f64], entries: usize, product: impl Fn(&mut [f64], Range<usize>) + Sync) {
    let len = out.len();
    let half = (len / 2) & !63;
    if entries <= PARALLEL_ENTRIES || half == 0 {
        product(out, 0..len);
        return;
    }
    let (a, b) = out.split_at_mut(half);
    rayon::join(|| product(a, 0..half), || product(b, half..len));
}

/// The Ritz pairs of the Lanczos basis (its tridiagonal α, β and the residual's norm
/// `last_beta`) where they are what `wanted` asks and converged, or where no more basis
/// can come (`exhausted`, or the basis as large as the problem); otherwise `None`.
fn ritz_pairs(
    (alpha, beta): (&[f64], &[f64]),
    basis: &[f64],
    n: usize,
    last_beta: f64,
    shift: f64,
    wanted: Asked,
    exhausted: bool,
) -> Result<Option<Eigenpairs>, SolverError> {
    let j = basis.len() / n;
    let (theta, s) = tridiagonal_eigen(alpha, beta)?;
    // Largest θ = 1/(λ − σ) first: the lowest λ.
    let order: Vec<usize> = (0..j).rev().filter(|&i| theta[i] > 0.0).collect();
    let lambda = |i: usize| shift + 1.0 / theta[i];
    let take = match wanted {
        Asked::Count(count) => count.min(order.len()),
        Asked::Below(limit) => {
            (order.iter().take_while(|&&i| lambda(i) < limit).count() + 1).min(order.len())
        }
    };
    let chosen = &order[..take];
    let enough = match wanted {
        Asked::Count(count) => take == count.min(n),
        Asked::Below(limit) => chosen.last().is_some_and(|&i| lambda(i) >= limit),
    };
    let converged = enough
        && chosen
            .iter()
            .all(|&i| (last_beta * s[(j - 1, i)]).abs() <= TOLERANCE * theta[i]);
    if converged || exhausted || j == n {
        let selected = Mat::from_fn(j, take, |r, c| s[(r, chosen[c])]);
        let mut vectors = Mat::<f64>::zeros(n, take);
        matmul(
            vectors.as_mut(),
            Accum::Replace,
            MatRef::from_column_major_slice(basis, n, j),
            selected.as_ref(),
            1.0,
            Par::Seq,
        );
        return Ok(Some(Eigenpairs {
            values: chosen.iter().map(|&i| lambda(i)).collect(),
            vectors: (0..take)
                .map(|c| vectors.col(c).iter().copied().collect())
                .collect(),
            iterations: j,
            reorthogonalised: 0,
        }));
    }
    Ok(None)
}

/// The eigenvalues (ascending) and eigenvectors of the symmetric tridiagonal matrix of
/// diagonal `alpha` and off-diagonal `beta`, by faer's tridiagonal divide and conquer
/// (the matrix is tridiagonal already: no reduction to it, no back-transformation).
fn tridiagonal_eigen(alpha: &[f64], beta: &[f64]) -> Result<(Vec<f64>, Mat<f64>), SolverError> {
    let j = alpha.len();
    let mut values = vec![0.0; j];
    let mut vectors = Mat::<f64>::zeros(j, j);
    let params: Spec<SelfAdjointEvdParams, f64> = Default::default();
    let mut scratch = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
        j,
        ComputeEigenvectors::Yes,
        Par::Seq,
        params,
    ));
    let mut off_diagonal = beta[..j - 1].to_vec();
    off_diagonal.push(0.0);
    tridiagonal_self_adjoint_evd(
        DiagRef::from_slice(alpha),
        DiagRef::from_slice(&off_diagonal),
        DiagMut::from_slice_mut(&mut values),
        Some(vectors.as_mut()),
        Par::Seq,
        MemStack::new(&mut scratch),
        params,
    )
    .map_err(|e| SolverError::Singular {
        what: "Lanczos tridiagonal eigenproblem".into(),
        detail: format!("{e:?}"),
    })?;
    Ok((values, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::Triplet;

    fn diagonal_matrix(values: &[f64]) -> SparseMatrix {
        let n = values.len();
        let triplets: Vec<_> = values
            .iter()
            .enumerate()
            .map(|(i, &v)| Triplet::new(i, i, v))
            .collect();
        SparseMatrix::try_new_from_triplets(n, n, &triplets).unwrap()
    }

    /// A fixed-fixed chain of 600 unit masses and unit springs has ω²_i = 2 (1 − cos(iπ/601)):
    /// its lowest 80 from a partially reorthogonalised run are those, M-orthonormal to
    /// semi-orthogonality, without a ghost copy, and most steps skip the full pass.
    #[test]
    fn orthogonalising_in_halves_changes_no_bit() {
        // A basis of paper-300's mirrored size (4 073 equations), odd sizes, past the
        // threshold: both products in halves side by side against whole.
        let (n, j) = (4073, 301);
        assert!(n * j > PARALLEL_ENTRIES);
        let value = |i: usize| (i as f64 * 0.618_033_988_749).fract() - 0.5;
        let basis: Vec<f64> = (0..n * j).map(value).collect();
        let x: Vec<f64> = (0..n).map(|i| value(7 * i + 3)).collect();
        let q = MatRef::from_column_major_slice(&basis, n, j);
        let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        let mut c = [vec![0.0; j], vec![0.0; j]];
        for (c, entries) in c.iter_mut().zip([0, usize::MAX]) {
            in_halves(c, entries, |c, range| components(c, q, &x, range));
        }
        assert_eq!(bits(&c[0]), bits(&c[1]));
        assert!(c[0].iter().all(|v| v.abs() > 0.0));
        let mut y = [x.clone(), x.clone()];
        for (y, entries) in y.iter_mut().zip([0, usize::MAX]) {
            in_halves(y, entries, |y, range| subtract(y, q, &c[0], range));
        }
        assert_eq!(bits(&y[0]), bits(&y[1]));
        assert_ne!(bits(&y[0]), bits(&x));
    }

    #[test]
    fn partial_reorthogonalisation_keeps_the_chain_modes_exact_and_orthonormal() {
        let n = 600;
        // K and M of one pattern (as assembled), M's off-diagonal entries zero.
        let chain = |diagonal: f64, coupling: f64| {
            let mut triplets = Vec::new();
            for i in 0..n {
                triplets.push(Triplet::new(i, i, diagonal));
                if i + 1 < n {
                    triplets.push(Triplet::new(i, i + 1, coupling));
                    triplets.push(Triplet::new(i + 1, i, coupling));
                }
            }
            SparseMatrix::try_new_from_triplets(n, n, &triplets).unwrap()
        };
        let (k, m) = (chain(2.0, -1.0), chain(1.0, 0.0));
        let count = 80;
        let pairs = lowest_modes(&k, &m, count, -1e-2).unwrap();
        assert_eq!(pairs.values.len(), count);
        for (i, value) in pairs.values.iter().enumerate() {
            let exact =
                2.0 * (1.0 - ((i + 1) as f64 * std::f64::consts::PI / (n + 1) as f64).cos());
            assert!(
                (value / exact - 1.0).abs() < 1e-9,
                "ω²_{} = {value} against {exact}",
                i + 1
            );
        }
        let mut worst = 0.0_f64;
        for (i, a) in pairs.vectors.iter().enumerate() {
            for (j, b) in pairs.vectors.iter().enumerate().take(i + 1) {
                let d = dot(a, b) - if i == j { 1.0 } else { 0.0 };
                worst = worst.max(d.abs());
            }
        }
        assert!(worst < 1e-7, "φᵀMφ − I reaches {worst:.2e}");
        assert!(
            2 * pairs.reorthogonalised < pairs.iterations,
            "{} of {} steps reorthogonalised in full",
            pairs.reorthogonalised,
            pairs.iterations
        );
    }

    /// Issue 14 (found while reading the solver fuzz's Lanczos failures, `tests/solver_fuzz.rs`):
    /// with fewer equations carrying mass than modes asked for, the Krylov space of K⁻¹M
    /// ran out, every restart found no new direction and Lanczos failed; it now returns
    /// every mode there is. K = diag(1 … 6), M = diag(1, 1, 1, 0, 0, 0): ω² = 1, 2, 3.
    #[test]
    fn issue14_lanczos_failed_when_fewer_equations_carry_mass_than_modes_asked() {
        let k = diagonal_matrix(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let m = diagonal_matrix(&[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
        let pairs = lowest_modes(&k, &m, 12, -1e-2).unwrap();
        assert_eq!(pairs.values.len(), 3);
        for (value, exact) in pairs.values.iter().zip([1.0, 2.0, 3.0]) {
            assert!((value - exact).abs() < 1e-9 * exact, "{:?}", pairs.values);
        }
    }

    /// Issue 14 (the same failures): a negative mass made wᵀMw negative, read as "no new
    /// direction" and reported as a singular matrix; it is now named as a mass matrix that
    /// is not positive semidefinite.
    #[test]
    fn issue14_a_negative_mass_was_reported_as_a_singular_stiffness() {
        let k = diagonal_matrix(&[1.0, 2.0, 3.0, 4.0]);
        let m = diagonal_matrix(&[1.0, -1.0, 1.0, 1.0]);
        let e = lowest_modes(&k, &m, 2, -1e-2).unwrap_err();
        assert!(e.to_string().contains("not positive semidefinite"), "{e}");
    }
}
