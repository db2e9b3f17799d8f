//! Static Newton-Raphson with the members' geometric nonlinearity:
//! K_T(q) Δq = F − f_int(q), repeated until the out-of-balance force is negligible: below
//! [`TOLERANCE`] of the load, or within the rounding of the internal forces themselves
//! ([`ROUNDING`]).
//!
//! The elements work in fixed local frames, so each element's internal force sums terms
//! as large as its stiffness times its whole displacement, rigid-body part included, that
//! cancel: f_int carries a rounding error of the order of ε ‖ |K_T| |q| ‖. That grows as
//! the elements shorten (EI/ℓ³) and multiply while ‖F‖ does not, so on fine meshes it
//! passes TOLERANCE ‖F‖ (paper-300 with 64 rib elements per panel: the iteration stalled
//! at 6e-9 ‖F‖ against 1e-9).

use super::linear::{Factorization, LinearSolver};
use crate::assembly::{Assembler, SparseMatrix, StructuralState};
use crate::error::SolverError;
use crate::model::Model;

/// Relative out-of-balance tolerance ‖F − f_int‖ / ‖F‖.
pub const TOLERANCE: f64 = 1e-9;
/// An increment below this fraction of the displacements ends the iteration too (the
/// residual has reached round-off).
pub const INCREMENT_TOLERANCE: f64 = 1e-13;
/// The out-of-balance force within this many units of rounding of the terms summed into
/// f_int, ‖F − f_int‖ ≤ ROUNDING ‖ |K_T| |q| ‖, ends the iteration too: no further Newton
/// step can lower it. paper-300's last iterate sits at 0.3-0.5 ε ‖ |K_T| |q| ‖ for 8 to 64
/// rib elements per panel (about 1e-11 ‖F‖ at 8, 6e-9 ‖F‖ at 64), so this is about ten
/// times that floor; on the default mesh it is below [`TOLERANCE`] ‖F‖, which decides.
pub const ROUNDING: f64 = 4.0 * f64::EPSILON;
/// Iteration limit.
pub const MAX_ITERATIONS: usize = 40;

/// A converged static state.
#[derive(Debug)]
pub struct StaticSolution {
    /// Equation vector (displacements and rotations).
    pub q: Vec<f64>,
    /// Internal forces and tangent there.
    pub state: StructuralState,
    /// The factorised tangent at `q`.
    pub factorization: Factorization,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// Euclidean norm.
pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// ‖ |A| |x| ‖: the size of the terms summed into A x, the scale of its rounding error.
fn absolute_product_norm(a: &SparseMatrix, x: &[f64]) -> f64 {
    let mut y = vec![0.0; a.nrows()];
    let (col_ptr, row_idx) = (a.symbolic().col_ptr(), a.symbolic().row_idx());
    let val = a.val();
    for (j, &xj) in x.iter().enumerate() {
        for k in col_ptr[j]..col_ptr[j + 1] {
            y[row_idx[k]] += (val[k] * xj).abs();
        }
    }
    norm(&y)
}

/// Solves f_int(q) = `load` from the start `q0`, with the hangers' initial stresses.
pub fn solve(
    model: &Model,
    assembler: &Assembler,
    solver: &mut LinearSolver,
    load: &[f64],
    prestress: &[f64],
    q0: Vec<f64>,
) -> Result<StaticSolution, SolverError> {
    let mut q = q0;
    let scale = norm(load).max(1.0);
    let mut residual_norm = f64::INFINITY;
    let mut small_increment = false;
    for iteration in 0..=MAX_ITERATIONS {
        let state = assembler.state(model, &q, prestress);
        let mut r: Vec<f64> = load.iter().zip(&state.force).map(|(f, g)| f - g).collect();
        residual_norm = norm(&r);
        if !residual_norm.is_finite() {
            return Err(SolverError::NonFinite {
                what: "static Newton".into(),
                detail: format!("residual at iteration {iteration}"),
            });
        }
        let factorization = solver.factor_symmetric(&state.tangent, "static tangent stiffness")?;
        let rounded = residual_norm <= ROUNDING * absolute_product_norm(&state.tangent, &q);
        if residual_norm <= TOLERANCE * scale || rounded || small_increment {
            return Ok(StaticSolution {
                q,
                state,
                factorization,
                iterations: iteration,
            });
        }
        factorization.solve_in_place(&mut r);
        let size = q.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        small_increment =
            r.iter().fold(0.0_f64, |m, x| m.max(x.abs())) <= INCREMENT_TOLERANCE * size;
        for (qi, dq) in q.iter_mut().zip(&r) {
            *qi += dq;
        }
    }
    Err(SolverError::NoConvergence {
        what: "static Newton".into(),
        iterations: MAX_ITERATIONS,
        residual: residual_norm / scale,
        tolerance: TOLERANCE,
    })
}
