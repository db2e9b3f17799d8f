//! Static Newton-Raphson with the members' geometric nonlinearity:
//! K_T(q) Δq = F − f_int(q), repeated until the out-of-balance force is negligible.

use super::linear::{Factorization, LinearSolver};
use crate::assembly::{Assembler, StructuralState};
use crate::error::SolverError;
use crate::model::Model;

/// Relative out-of-balance tolerance ‖F − f_int‖ / ‖F‖.
pub const TOLERANCE: f64 = 1e-9;
/// An increment below this fraction of the displacements ends the iteration too (the
/// residual has reached round-off).
pub const INCREMENT_TOLERANCE: f64 = 1e-13;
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
        if residual_norm <= TOLERANCE * scale || small_increment {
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
