//! Static responses: member forces of the dead-load state and the quasi-static increment of
//! a live strip load.

use crate::assembly::{Assembler, StructuralState};
use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses;
use crate::elements::beam;
use crate::error::Result;
use crate::model::Model;
use crate::numerics::static_newton;
use serde::Serialize;

/// The local load vectors of a vertical strip of weight `p` (N/m) over X1 ∈ [a, b] at
/// eccentricity `e` (m) on the girder elements it covers: a force −p and a torque −p e per
/// metre, integrated exactly over the loaded part of every element.
pub fn strip_element_loads(
    model: &Model,
    p: f64,
    a: f64,
    b: f64,
    e: f64,
) -> Vec<(usize, beam::Vec12)> {
    model
        .girder_elements
        .iter()
        .filter_map(|&el| {
            let element = &model.beams[el];
            let x0 = model.nodes[element.nodes[0]].position.x;
            let l = element.length;
            let (xa, xb) = (
                ((a - x0) / l).clamp(0.0, 1.0),
                ((b - x0) / l).clamp(0.0, 1.0),
            );
            (xb > xa).then(|| {
                (
                    el,
                    beam::distributed_load(l, [0.0, 0.0, -p, -p * e], xa, xb),
                )
            })
        })
        .collect()
}

/// Assembles local element loads into a global load vector.
pub fn assemble_element_loads(model: &Model, loads: &[(usize, beam::Vec12)]) -> Vec<f64> {
    let mut f = vec![0.0; model.n_equations];
    for (el, local) in loads {
        let global = beam::transformation(&model.beams[*el].rotation).transpose() * local;
        Assembler::add_beam_load(model, *el, global.as_slice(), &mut f);
    }
    f
}

/// The element of a member whose midpoint is nearest X1 = x.
pub fn element_near(model: &Model, elements: &[usize], x: f64) -> Option<usize> {
    elements.iter().copied().min_by(|&a, &b| {
        let mid = |e: usize| {
            let n = model.beams[e].nodes;
            0.5 * (model.nodes[n[0]].position.x + model.nodes[n[1]].position.x)
        };
        (mid(a) - x).abs().total_cmp(&(mid(b) - x).abs())
    })
}

/// The vertical bending moment M2 at the nodes of a chain of elements (ordered along the
/// member), as `(X1, M2)` pairs, from the elements' local end forces `forces` (internal
/// force minus the element's own loads, so that they are in equilibrium): M2 = F[θy1] at the
/// first node and −F[θy2] at the second (θy = −w', sagging positive). At an inner node the
/// two elements' values are averaged. End forces in equilibrium give the nodal moments
/// exactly for the computed nodal displacements, unlike the cubic's curvature EI w''.
pub fn member_m2(model: &Model, forces: &[beam::Vec12], elements: &[usize]) -> Vec<(f64, f64)> {
    let x = |n: usize| model.nodes[n].position.x;
    let ends = elements
        .iter()
        .map(|&e| {
            let (f, n) = (&forces[e], model.beams[e].nodes);
            [(x(n[0]), f[4]), (x(n[1]), -f[10])]
        })
        .collect();
    responses::at_nodes(ends, |v: &[(f64, f64)]| (v[0].0, 0.5 * (v[0].1 + v[1].1)))
}

/// Largest |M2| along a chain of elements.
pub fn max_m2(model: &Model, forces: &[beam::Vec12], elements: &[usize]) -> f64 {
    member_m2(model, forces, elements)
        .iter()
        .fold(0.0, |m, (_, v)| m.max(v.abs()))
}

/// The quasi-static live-load increment (total minus dead state).
#[derive(Debug, Clone, Serialize)]
pub struct LiveIncrement {
    /// Girder U3 at X1/L = 0.5, m.
    #[serde(rename = "girder_u3_0.50_m")]
    pub girder_u3_050: f64,
    /// Girder U3 at X1/L = 0.75, m.
    #[serde(rename = "girder_u3_0.75_m")]
    pub girder_u3_075: f64,
    /// Arch crown U3 (mean of the ribs), m.
    pub arch_u3_crown_m: f64,
    /// Largest hanger force increment, N.
    pub hanger_dn_max_n: f64,
    /// Largest girder |M2| increment, N m.
    pub girder_m2_max_nm: f64,
}

/// The dead-load state's report.
#[derive(Debug, Clone, Serialize)]
pub struct StaticReport {
    /// Scenario name.
    pub scenario: String,
    /// Number of equations.
    pub dofs: usize,
    /// Hanger axial forces, plane X2 = −B/2 by ascending X1, then plane +B/2, N.
    pub hanger_forces_n: Vec<f64>,
    /// Largest |U3| at an anchorage, m.
    pub max_anchor_residual_m: f64,
    /// Newton iterations on the post-tensioning.
    pub newton_iterations: usize,
    /// Girder axial force at midspan (the tie force), N.
    pub girder_axial_midspan_n: f64,
    /// Rib axial force at the crown (mean of the ribs), N.
    pub arch_axial_crown_n: f64,
    /// The live increment of the strip p over the whole span.
    pub live: LiveIncrement,
}

/// Mean axial force of the rib elements nearest the crown.
fn crown_axial(model: &Model, state: &StructuralState) -> f64 {
    let forces: Vec<f64> = model
        .rib_elements
        .iter()
        .filter_map(|els| element_near(model, els, model.span / 2.0))
        .map(|e| state.beam_axial[e])
        .collect();
    if forces.is_empty() {
        0.0
    } else {
        forces.iter().sum::<f64>() / forces.len() as f64
    }
}

/// Mean U3 of the crown nodes.
fn crown_u3(model: &Model, q: &[f64]) -> f64 {
    let nodes = model.crown_nodes();
    if nodes.is_empty() {
        return 0.0;
    }
    nodes
        .iter()
        .map(|&n| model.node_displacement(q, n)[2])
        .sum::<f64>()
        / nodes.len() as f64
}

/// The dead-load report with the live increment of the strip `p` over the whole span.
pub fn report(bridge: &mut PrestressedBridge) -> Result<StaticReport> {
    let model = &bridge.model;
    let dead = &bridge.dead;
    let p = bridge.scenario.load.p;
    let strip = strip_element_loads(model, p, 0.0, model.span, bridge.scenario.load.eccentricity);
    let live_load = assemble_element_loads(model, &strip);
    let total: Vec<f64> = bridge
        .dead_load
        .iter()
        .zip(&live_load)
        .map(|(a, b)| a + b)
        .collect();
    let loaded = static_newton::solve(
        model,
        &bridge.assembler,
        &mut bridge.solver,
        &total,
        &dead.prestress,
        dead.solution.q.clone(),
    )?;
    let dq: Vec<f64> = loaded
        .q
        .iter()
        .zip(&dead.solution.q)
        .map(|(a, b)| a - b)
        .collect();
    // Live end forces: the change of the internal forces less the strip's element loads.
    let mut live_forces: Vec<beam::Vec12> = loaded
        .state
        .beam_local_force
        .iter()
        .zip(&dead.solution.state.beam_local_force)
        .map(|(a, b)| a - b)
        .collect();
    for (el, f) in &strip {
        live_forces[*el] -= f;
    }
    let hanger_dn_max_n = model
        .hangers
        .iter()
        .map(|h| {
            loaded.state.cable_axial[h.elements[0]] - dead.solution.state.cable_axial[h.elements[0]]
        })
        .fold(0.0, |m: f64, x| if x.abs() > m.abs() { x } else { m });
    let live = LiveIncrement {
        girder_u3_050: model.girder_u3_at(&dq, 0.5 * model.span),
        girder_u3_075: model.girder_u3_at(&dq, 0.75 * model.span),
        arch_u3_crown_m: crown_u3(model, &dq),
        hanger_dn_max_n,
        girder_m2_max_nm: max_m2(model, &live_forces, &model.girder_elements),
    };
    let mid = element_near(model, &model.girder_elements, model.span / 2.0).unwrap_or(0);
    Ok(StaticReport {
        scenario: bridge.scenario.name.clone(),
        dofs: model.n_equations,
        hanger_forces_n: dead.hanger_forces.clone(),
        max_anchor_residual_m: dead.max_anchor_residual,
        newton_iterations: dead.iterations,
        girder_axial_midspan_n: dead.solution.state.beam_axial[mid],
        arch_axial_crown_n: crown_axial(model, &dead.solution.state),
        live,
    })
}
