//! The dead-load "zero" configuration (paper Section 2.1, eq. 1-2; spec "Dead-load
//! configuration"): the hangers' post-tensioning stresses s^H are the unknowns, found by
//! Newton iteration so that the girder's vertical displacement at every hanger anchorage
//! vanishes under the dead loads.
//!
//! Each outer iteration solves the nonlinear static equilibrium u(s) for the current
//! stresses, then the sensitivity K_T ∂u/∂s = −∂f_int/∂s gives the Jacobian of the anchor
//! displacements, and s ← s − J⁻¹ U3_anchor.
//!
//! The whole dead load is tried first. Where that Newton fails, the dead load is applied
//! in increments λ F_dead (load stepping, a continuation in λ), each solved by the same
//! Newton from the last converged state scaled by the load ratio, the increment halved on
//! a failure and doubled after a success. The problem is elastic, so the state reached at
//! λ = 1 does not depend on the path (it satisfies the same equations to the same
//! tolerances). Where the ribs are slender (small εF) the Jacobian J is nearly singular at
//! the trial post-tensioning: a pattern of post-tensioning that the ribs absorb by bending
//! hardly moves the anchors, so the first full-load step asks for terapascals of
//! post-tensioning and the static Newton cannot recover from it.
//!
//! [`check_stable`] then refuses a zero configuration that is not a stable equilibrium: a
//! hanger in compression (a cable cannot carry it; its chain of cable elements has a
//! negative initial-stress stiffness) or a tangent K_T0 that is not positive definite.

use crate::assembly::Assembler;
use crate::error::{CompressedHanger, Instability, SolverError};
use crate::model::Model;
use crate::numerics::linear::{Factorization, LinearSolver};
use crate::numerics::static_newton::{self, StaticSolution};
use nalgebra::{DMatrix, DVector};

/// Largest vertical anchor displacement accepted, m (spec: 0.01 mm).
pub const ANCHOR_TOLERANCE: f64 = 1e-5;
/// Outer iteration limit (per load increment).
pub const MAX_ITERATIONS: usize = 30;
/// Smallest load increment of the load stepping, as a fraction of the dead load.
pub const MIN_LOAD_INCREMENT: f64 = 1.0 / 1024.0;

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
    /// Outer Newton iterations on the post-tensioning (of the last load increment).
    pub iterations: usize,
    /// Load increments taken: 1 where the whole dead load converged at once.
    pub load_steps: usize,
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
/// hanger (spec: g^G Δ / 2 per hanger, divided by A^H): the whole dead load at once, and
/// where that fails, in load increments ([`solve_in_steps`], see the module's
/// documentation).
pub fn solve(
    model: &Model,
    assembler: &Assembler,
    solver: &mut LinearSolver,
    dead_load: &[f64],
    trial: f64,
) -> Result<ZeroConfiguration, SolverError> {
    let (nh, n) = (model.hangers.len(), model.n_equations);
    let prestress = vec![trial; nh];
    let whole = match at_load(model, assembler, solver, dead_load, prestress, vec![0.0; n]) {
        Ok(zero) => return Ok(zero),
        Err(e) => e,
    };
    solve_in_steps(model, assembler, solver, dead_load, trial, 0.5).map_err(|e| match e {
        SolverError::Continuation {
            what,
            reached,
            increment,
            cause,
        } => SolverError::Continuation {
            what: format!("{what}, after the whole dead load at once failed ({whole})"),
            reached,
            increment,
            cause,
        },
        other => other,
    })
}

/// The zero configuration by load stepping: the dead load λ F_dead for λ from 0 to 1, the
/// first increment `first_increment`, each solved by Newton on the post-tensioning from
/// the last converged state scaled by the load ratio (from `trial` λ and no displacement at
/// the first), the increment halved on a failure (down to [`MIN_LOAD_INCREMENT`]) and
/// doubled after a success.
pub fn solve_in_steps(
    model: &Model,
    assembler: &Assembler,
    solver: &mut LinearSolver,
    dead_load: &[f64],
    trial: f64,
    first_increment: f64,
) -> Result<ZeroConfiguration, SolverError> {
    let (nh, n) = (model.hangers.len(), model.n_equations);
    let mut reached = 0.0_f64;
    let mut last: Option<ZeroConfiguration> = None;
    let mut increment = first_increment.clamp(MIN_LOAD_INCREMENT, 1.0);
    let mut steps = 0;
    loop {
        let target = (reached + increment).min(1.0);
        let (prestress, q) = match &last {
            None => (vec![trial * target; nh], vec![0.0; n]),
            Some(z) => {
                let ratio = target / reached;
                (
                    z.prestress.iter().map(|s| s * ratio).collect(),
                    z.solution.q.iter().map(|x| x * ratio).collect(),
                )
            }
        };
        let load: Vec<f64> = dead_load.iter().map(|f| f * target).collect();
        match at_load(model, assembler, solver, &load, prestress, q) {
            Ok(mut zero) => {
                steps += 1;
                if target >= 1.0 {
                    zero.load_steps = steps;
                    return Ok(zero);
                }
                reached = target;
                last = Some(zero);
                increment = (2.0 * increment).min(1.0 - reached);
            }
            Err(e) => {
                if increment / 2.0 < MIN_LOAD_INCREMENT {
                    return Err(SolverError::Continuation {
                        what: "zero configuration (hanger post-tensioning)".into(),
                        reached,
                        increment,
                        cause: e.to_string(),
                    });
                }
                increment /= 2.0;
            }
        }
    }
}

/// Hanger `h` in compression `force_n` (in `planes` planes): its number in its plane counted
/// from X1 = 0 and its station.
fn compressed_hanger(model: &Model, h: usize, force_n: f64, planes: usize) -> CompressedHanger {
    let hanger = &model.hangers[h];
    let number = model.hangers[..h]
        .iter()
        .filter(|g| g.plane == hanger.plane)
        .count()
        + 1;
    CompressedHanger {
        number,
        x1_m: hanger.x1,
        force_n,
        both_planes: planes > 1,
    }
}

/// Refuses a zero configuration that is not a stable equilibrium, naming the state as
/// `what`: a hanger in compression (a cable cannot carry it, and the chain of cable elements
/// of a compressed hanger has a negative initial-stress stiffness A S/ℓ0 < 0 across it, so
/// K_T0 has negative eigenvalues there and any load, even a moving force, makes the
/// response grow exponentially), or else a tangent K_T0 of the dead-load state that is not
/// positive definite (its Cholesky factorisation fails: a member buckles under the dead
/// load).
pub fn check_stable(
    model: &Model,
    zero: &ZeroConfiguration,
    what: &str,
) -> Result<(), SolverError> {
    let state = &zero.solution.state;
    // The most compressed plane of every station, by ascending X1.
    let per_plane = model.hangers.len() / 2;
    let mut compressed: Vec<(usize, f64, usize)> = Vec::new();
    for (h, hanger) in model.hangers.iter().enumerate() {
        let n = hanger
            .elements
            .iter()
            .map(|&e| state.cable_axial[e])
            .fold(f64::INFINITY, f64::min);
        if n > 0.0 {
            continue;
        }
        let station = if per_plane > 0 { h % per_plane } else { h };
        match compressed.iter_mut().find(|c| c.0 == station) {
            Some(c) => {
                c.1 = c.1.min(n);
                c.2 += 1;
            }
            None => compressed.push((station, n, 1)),
        }
    }
    if !compressed.is_empty() {
        compressed.sort_by_key(|c| c.0);
        return Err(SolverError::Unstable {
            what: what.to_string(),
            detail: Instability::CompressedHangers {
                count: compressed.iter().map(|c| c.2).sum(),
                hangers: compressed
                    .iter()
                    .map(|&(station, n, planes)| compressed_hanger(model, station, n, planes))
                    .collect(),
            },
        });
    }
    if !matches!(zero.solution.factorization, Factorization::Cholesky(_)) {
        return Err(SolverError::Unstable {
            what: what.to_string(),
            detail: Instability::Other {
                detail: "its tangent stiffness K_T0 is not positive definite (its Cholesky factorisation fails) although every hanger is in tension: a member buckles under the dead load".into(),
            },
        });
    }
    Ok(())
}

/// The Newton iteration on the post-tensioning under the load `load`, from the
/// post-tensioning `prestress` and the displacements `q`.
fn at_load(
    model: &Model,
    assembler: &Assembler,
    solver: &mut LinearSolver,
    load: &[f64],
    mut prestress: Vec<f64>,
    mut q: Vec<f64>,
) -> Result<ZeroConfiguration, SolverError> {
    let nh = model.hangers.len();
    let mut iteration = 0;
    loop {
        let solution = static_newton::solve(model, assembler, solver, load, &prestress, q)?;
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
                load_steps: 1,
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
