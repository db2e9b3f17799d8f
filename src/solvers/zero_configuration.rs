//! The dead-load "zero" configuration (paper Section 2.1, eq. 1-2; spec "Dead-load
//! configuration"): the hangers' post-tensioning stresses s^H are the unknowns, found by
//! Newton iteration so that the girder's vertical displacement at every hanger anchorage
//! vanishes under the dead loads.
//!
//! Each outer iteration solves the nonlinear static equilibrium u(s) for the current
//! stresses, then the sensitivity K_T ∂u/∂s = −∂f_int/∂s gives the Jacobian of the anchor
//! displacements, and s ← s − J⁻¹ U3_anchor.

use super::linear::LinearSolver;
use super::static_newton::{self, StaticSolution};
use crate::assembly::Assembler;
use crate::error::SolverError;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// Largest vertical anchor displacement accepted, m (spec: 0.01 mm).
pub const ANCHOR_TOLERANCE: f64 = 1e-5;
/// Outer iteration limit.
pub const MAX_ITERATIONS: usize = 30;

/// The prestressed dead-load state.
#[derive(Debug)]
pub struct ZeroConfiguration {
    /// The static solution under dead load with the found post-tensioning.
    pub solution: StaticSolution,
    /// Post-tensioning (initial) stress of each hanger, Pa.
    pub prestress: Vec<f64>,
    /// Axial force of each hanger in the dead state, N (its bottom element).
    pub hanger_forces: Vec<f64>,
    /// The largest |U3| at an anchorage, m.
    pub max_anchor_residual: f64,
    /// Outer Newton iterations on the post-tensioning.
    pub iterations: usize,
}

/// The vertical displacement of every hanger anchor as rows over the equations.
fn anchor_u3(model: &Model, q: &[f64]) -> Vec<f64> {
    model
        .hangers
        .iter()
        .map(|h| model.node_displacement(q, h.anchor)[2])
        .collect()
}

/// Finds the zero configuration, starting from the trial initial stress `trial` in every
/// hanger (spec: g^G Δ / 2 per hanger, divided by A^H).
pub fn solve(
    model: &Model,
    assembler: &Assembler,
    solver: &mut LinearSolver,
    dead_load: &[f64],
    trial: f64,
) -> Result<ZeroConfiguration, SolverError> {
    let nh = model.hangers.len();
    let mut prestress = vec![trial; nh];
    let mut q = vec![0.0; model.n_equations];
    let mut iteration = 0;
    loop {
        let solution = static_newton::solve(model, assembler, solver, dead_load, &prestress, q)?;
        let r = anchor_u3(model, &solution.q);
        let max_anchor_residual = r.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if max_anchor_residual < ANCHOR_TOLERANCE || nh == 0 {
            let hanger_forces = model
                .hangers
                .iter()
                .map(|h| solution.state.cable_axial[h.elements[0]])
                .collect();
            return Ok(ZeroConfiguration {
                solution,
                prestress,
                hanger_forces,
                max_anchor_residual,
                iterations: iteration,
            });
        }
        if iteration == MAX_ITERATIONS {
            return Err(SolverError::NoConvergence {
                what: "zero configuration (hanger post-tensioning)".into(),
                iterations: MAX_ITERATIONS,
                residual: max_anchor_residual,
                tolerance: ANCHOR_TOLERANCE,
            });
        }
        // ∂u/∂s_k = −K_T⁻¹ ∂f_int/∂s_k, then J_ik = ∂U3_i/∂s_k.
        let sensitivity = assembler.prestress_sensitivity(model, &solution.q, &prestress);
        let mut du = Vec::with_capacity(nh);
        let mut jacobian = DMatrix::zeros(nh, nh);
        for (k, mut col) in sensitivity.into_iter().enumerate() {
            solution.factorization.solve_in_place(&mut col);
            col.iter_mut().for_each(|x| *x = -*x);
            for (i, u3) in anchor_u3(model, &col).into_iter().enumerate() {
                jacobian[(i, k)] = u3;
            }
            du.push(col);
        }
        let step = jacobian
            .lu()
            .solve(&(-DVector::from_vec(r)))
            .ok_or_else(|| SolverError::Singular {
                what: "zero-configuration Jacobian".into(),
                detail: "anchor displacements do not depend on the post-tensioning".into(),
            })?;
        q = solution.q;
        for (k, ds) in step.iter().enumerate() {
            prestress[k] += ds;
            for (qi, d) in q.iter_mut().zip(&du[k]) {
                *qi += d * ds;
            }
        }
        iteration += 1;
    }
}
