//! The responses recorded at every instant of a run and at every load position of its
//! quasi-static reference: the same measurement serves both, so their ratio (the DAF)
//! compares like with like.

use super::prestressed::PrestressedBridge;
use crate::elements::shape::{BeamShape, Row12, gauss_01};
use crate::elements::{beam, cable};
use crate::model::Model;
use serde::Serialize;

/// One instant's responses. Displacements, accelerations, moments and beam axial forces are
/// live parts (total minus the dead-load state); hanger forces are given both ways.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Sample {
    /// Time, s (for the quasi-static reference: the time of that load position).
    pub time: f64,
    /// X1 of the strip's front, m.
    pub front: f64,
    /// Girder U3 at X1/L = 0.5, m.
    pub girder_u3_050: f64,
    /// Girder U3 at X1/L = 0.75, m.
    pub girder_u3_075: f64,
    /// Girder vertical acceleration at X1/L = 0.5, m/s².
    pub girder_a3_050: f64,
    /// Girder vertical acceleration at X1/L = 0.75, m/s².
    pub girder_a3_075: f64,
    /// Vertical acceleration of every girder node (ascending X1), m/s²: the deck
    /// acceleration check's record.
    pub girder_a3: Vec<f64>,
    /// Arch crown U3, mean of the ribs, m.
    pub arch_u3_crown: f64,
    /// M2 at the midpoint of every girder element, N m.
    pub girder_m2: Vec<f64>,
    /// Axial force of every girder element, N.
    pub girder_n: Vec<f64>,
    /// M2 at the midpoint of every rib element, rib 0 then rib 1, N m.
    pub rib_m2: Vec<f64>,
    /// Axial force of every rib element, rib 0 then rib 1, N.
    pub rib_n: Vec<f64>,
    /// Total (dead + live) axial force of every hanger, N.
    pub hanger_n: Vec<f64>,
}

/// A linear functional of the equation vector, Σ c · q[equation].
#[derive(Debug, Clone, Default)]
struct Probe(Vec<(usize, f64)>);

impl Probe {
    /// The local-displacement combination `row` of a beam element, Σ_i row_i · q_local,i,
    /// written over the element's equations (its transformation and rigid arms folded in).
    fn of_beam(model: &Model, element: usize, row: &Row12) -> Self {
        let s = &model.beam_scatter[element];
        let t = beam::transformation(&model.beams[element].rotation);
        let global = t.transpose() * row;
        Self(
            s.equations
                .iter()
                .enumerate()
                .map(|(j, &e)| (e, (0..12).map(|i| global[i] * s.map[(i, j)]).sum()))
                .filter(|&(_, c)| c != 0.0)
                .collect(),
        )
    }

    /// A node's displacement `dof` (0-5: U1, U2, U3, Ψ1, Ψ2, Ψ3).
    fn of_node(model: &Model, node: usize, dof: usize) -> Self {
        let mut rows = model.node_rows(node, 6);
        Self(rows.swap_remove(dof))
    }

    fn read(&self, q: &[f64]) -> f64 {
        self.0.iter().map(|&(e, c)| c * q[e]).sum()
    }
}

/// What [`measure`] reads of a beam element: M2 at its midpoint, and the local slopes u′,
/// v′, w′ at the Gauss points of its mean axial strain with their dead-load values.
#[derive(Debug, Clone)]
struct BeamProbe {
    element: usize,
    m2: Probe,
    slopes: Vec<(f64, [Probe; 3], [f64; 3])>,
}

impl BeamProbe {
    fn new(model: &Model, element: usize, dead: &[f64]) -> Self {
        let b = &model.beams[element];
        let mid = BeamShape::at(0.5, b.length);
        let slopes = gauss_01(3)
            .iter()
            .map(|&(xi, w)| {
                let s = BeamShape::at(xi, b.length);
                let p = [&s.u_x, &s.v_x, &s.w_x].map(|r| Probe::of_beam(model, element, r));
                let d = [0, 1, 2].map(|k| p[k].read(dead));
                (w, p, d)
            })
            .collect();
        Self {
            element,
            m2: Probe::of_beam(model, element, &(b.section.e * b.section.i_y * mid.w_xx)),
            slopes,
        }
    }

    /// The live axial force: EA ε̄ of the total slopes (eq. of [`beam::axial_force`]) less
    /// the dead-load state's.
    fn live_axial_force(&self, model: &Model, u: &[f64], dead_axial: f64) -> f64 {
        let section = &model.beams[self.element].section;
        let eps: f64 = self
            .slopes
            .iter()
            .map(|(w, p, d)| {
                let [ux, vx, wx] = [0, 1, 2].map(|k| d[k] + p[k].read(u));
                w * beam::green_strain(ux, vx, wx)
            })
            .sum();
        section.e * section.area * eps - dead_axial
    }
}

/// Everything [`measure`] reads, as linear functionals of the equation vector built once
/// per bridge: a step's record then costs a few dot products per element instead of
/// gathering and transforming every element's displacements.
#[derive(Debug, Clone)]
pub struct Probes {
    girder_u3: [Probe; 2],
    girder_a3: Vec<Probe>,
    crown: Vec<Probe>,
    girder: Vec<BeamProbe>,
    ribs: Vec<BeamProbe>,
    /// Per hanger: its bottom element and that element's dead-load end displacements.
    hangers: Vec<(usize, cable::Vec6)>,
}

impl Probes {
    /// The probes of `model` about the dead-load displacements `dead`.
    pub fn new(model: &Model, dead: &[f64]) -> Self {
        let span = model.span;
        let u3_at = |x1: f64| {
            let (e, xi) = model.girder_element_at(x1);
            Probe::of_beam(model, e, &BeamShape::at(xi, model.beams[e].length).w)
        };
        let beams = |elements: &mut dyn Iterator<Item = &usize>| {
            elements.map(|&e| BeamProbe::new(model, e, dead)).collect()
        };
        Self {
            // The girder's local z is X3.
            girder_u3: [u3_at(0.5 * span), u3_at(0.75 * span)],
            girder_a3: model
                .girder_nodes
                .iter()
                .map(|&n| Probe::of_node(model, n, 2))
                .collect(),
            crown: model
                .crown_nodes()
                .iter()
                .map(|&n| Probe::of_node(model, n, 2))
                .collect(),
            girder: beams(&mut model.girder_elements.iter()),
            ribs: beams(&mut model.rib_elements.iter().flatten()),
            hangers: model
                .hangers
                .iter()
                .map(|h| {
                    (
                        h.elements[0],
                        model.cable_displacements(h.elements[0], dead),
                    )
                })
                .collect(),
        }
    }
}

/// Measures the responses at the live displacement `u` and acceleration `a` (relative to
/// the dead-load state).
pub fn measure(bridge: &PrestressedBridge, u: &[f64], a: &[f64], time: f64, front: f64) -> Sample {
    let model = &bridge.model;
    let probes = &bridge.probes;
    let beam_axial = &bridge.dead.solution.state.beam_axial;
    let live_n = |p: &BeamProbe| p.live_axial_force(model, u, beam_axial[p.element]);
    let hanger_n = |&(e, dead): &(usize, cable::Vec6)| {
        let el = &model.cables[e];
        let total = dead + model.cable_displacements(e, u);
        cable::response(
            &el.section,
            &el.chord,
            bridge.dead.prestress[el.hanger],
            &total,
        )
        .axial_force
    };
    let crown = &probes.crown;
    let arch_u3_crown = if crown.is_empty() {
        0.0
    } else {
        crown.iter().map(|p| p.read(u)).sum::<f64>() / crown.len() as f64
    };
    let [u3_050, u3_075] = &probes.girder_u3;
    Sample {
        time,
        front,
        girder_u3_050: u3_050.read(u),
        girder_u3_075: u3_075.read(u),
        girder_a3_050: u3_050.read(a),
        girder_a3_075: u3_075.read(a),
        girder_a3: probes.girder_a3.iter().map(|p| p.read(a)).collect(),
        arch_u3_crown,
        girder_m2: probes.girder.iter().map(|p| p.m2.read(u)).collect(),
        girder_n: probes.girder.iter().map(live_n).collect(),
        rib_m2: probes.ribs.iter().map(|p| p.m2.read(u)).collect(),
        rib_n: probes.ribs.iter().map(live_n).collect(),
        hanger_n: probes.hangers.iter().map(hanger_n).collect(),
    }
}

/// X1 of the midpoint of every girder element, then every rib element (rib 0, rib 1), for
/// plotting the distributions.
pub fn element_stations(bridge: &PrestressedBridge) -> (Vec<f64>, Vec<f64>) {
    let model = &bridge.model;
    let mid = |e: &usize| {
        let n = model.beams[*e].nodes;
        0.5 * (model.nodes[n[0]].position.x + model.nodes[n[1]].position.x)
    };
    (
        model.girder_elements.iter().map(mid).collect(),
        model.rib_elements.iter().flatten().map(mid).collect(),
    )
}

/// The header of [`history_csv`].
pub const HISTORY_CSV_HEADER: &str = "t_s,front_m,girder_u3_0.50_m,girder_u3_0.75_m,girder_a3_0.50_ms2,girder_a3_0.75_ms2,arch_u3_crown_m,static_girder_u3_0.50_m,static_girder_u3_0.75_m,static_arch_u3_crown_m";

/// The time histories of a passage as CSV, with the quasi-static reference beside each row
/// (empty where it has none): `tiedarch run --history` and the browser's CSV download.
pub fn history_csv(history: &[Sample], reference: &[Sample]) -> String {
    let mut text = format!("{HISTORY_CSV_HEADER}\n");
    for (i, s) in history.iter().enumerate() {
        let r = reference.get(i);
        let st = |f: &dyn Fn(&Sample) -> f64| r.map_or(String::new(), |r| format!("{:.9e}", f(r)));
        text.push_str(&format!(
            "{:.6},{:.4},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{},{}\n",
            s.time,
            s.front,
            s.girder_u3_050,
            s.girder_u3_075,
            s.girder_a3_050,
            s.girder_a3_075,
            s.arch_u3_crown,
            st(&|x| x.girder_u3_050),
            st(&|x| x.girder_u3_075),
            st(&|x| x.arch_u3_crown)
        ));
    }
    text
}
