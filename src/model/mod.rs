//! The finite-element model: nodes, elements, the rigid arms and supports, and the map
//! from every element's degrees of freedom to the independent equations.

pub mod builder;
pub mod symmetry;

use crate::elements::beam::Mat12;
use crate::elements::cable::CableSection;
use crate::scenario::derived::BeamSection;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// What a node is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NodeKind {
    /// A beam node: three translations and three rotations.
    Beam,
    /// A cable-only node (inside a hanger): three translations.
    Cable,
    /// A point rigidly attached to a master beam node by the arm `offset` (paper eq. 7):
    /// u = u_m + θ_m × offset, θ = θ_m. Its degrees of freedom are eliminated.
    Rigid {
        /// The master node.
        master: usize,
        /// Position minus the master's position, m.
        offset: [f64; 3],
    },
}

/// A node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Initial position (X1, X2, X3), m.
    pub position: Vector3<f64>,
    /// Kind.
    pub kind: NodeKind,
}

/// Which member an element belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Member {
    /// The girder spine on X2 = 0.
    Girder,
    /// Arch rib 0 (X2 = −B/2) or 1 (X2 = +B/2).
    Rib(usize),
    /// A bracing strut.
    Strut,
    /// A hanger, by its index in [`Model::hangers`].
    Hanger(usize),
}

/// A beam element.
#[derive(Debug, Clone)]
pub struct BeamElement {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Section.
    pub section: BeamSection,
    /// Member.
    pub member: Member,
    /// Length, m.
    pub length: f64,
    /// Rows: local axes in global coordinates.
    pub rotation: Matrix3<f64>,
}

/// A cable element.
#[derive(Debug, Clone)]
pub struct CableElement {
    /// End nodes.
    pub nodes: [usize; 2],
    /// Section.
    pub section: CableSection,
    /// The hanger it belongs to.
    pub hanger: usize,
    /// Initial chord X2 − X1, m.
    pub chord: Vector3<f64>,
}

/// A hanger: a chain of cable elements from the girder anchor up to the rib.
#[derive(Debug, Clone)]
pub struct Hanger {
    /// Arch plane: 0 for X2 = −B/2, 1 for +B/2.
    pub plane: usize,
    /// Station X1, m.
    pub x1: f64,
    /// The anchor point on the girder (a rigid node).
    pub anchor: usize,
    /// The rib node at the top.
    pub top: usize,
    /// Its cable elements, bottom to top.
    pub elements: Vec<usize>,
}

/// A distributed dead load on a beam element, per metre of element, global components, N/m.
#[derive(Debug, Clone, Copy)]
pub struct DeadLoad {
    /// The element.
    pub element: usize,
    /// Load per metre (global X1, X2, X3).
    pub per_metre: Vector3<f64>,
}

/// How an element's global degrees of freedom depend on the independent equations:
/// element dof `i` = Σ_j `map[(i, j)]` · q[`equations[j]`].
#[derive(Debug, Clone)]
pub struct Scatter {
    /// The equation numbers involved.
    pub equations: Vec<usize>,
    /// `n_element_dofs × equations.len()`.
    pub map: DMatrix<f64>,
    /// Where every row of `map` is a single 1 or empty (no rigid arm): the column of each
    /// element dof, for direct scattering.
    pub selection: Option<Vec<Option<usize>>>,
}

/// The model: geometry, elements, loads and equation numbering.
#[derive(Debug, Clone)]
pub struct Model {
    /// Nodes.
    pub nodes: Vec<Node>,
    /// Beam elements.
    pub beams: Vec<BeamElement>,
    /// Cable elements.
    pub cables: Vec<CableElement>,
    /// Hangers, plane 0 by ascending X1, then plane 1.
    pub hangers: Vec<Hanger>,
    /// The girder spine's nodes by ascending X1.
    pub girder_nodes: Vec<usize>,
    /// The girder's elements by ascending X1.
    pub girder_elements: Vec<usize>,
    /// Each rib's nodes by ascending X1 (empty for the beam scenario).
    pub rib_nodes: [Vec<usize>; 2],
    /// Each rib's elements by ascending X1.
    pub rib_elements: [Vec<usize>; 2],
    /// Dead loads.
    pub dead_loads: Vec<DeadLoad>,
    /// Equation number of each node's dofs (None: fixed, absent or eliminated).
    pub equations: Vec<[Option<usize>; 6]>,
    /// Number of independent equations.
    pub n_equations: usize,
    /// Scatter of each beam element (12 global dofs).
    pub beam_scatter: Vec<Scatter>,
    /// Scatter of each cable element (6 global translations).
    pub cable_scatter: Vec<Scatter>,
    /// Span, m.
    pub span: f64,
}

impl Model {
    /// Numbers the equations and builds every element's scatter. `fixed` lists
    /// `(node, dof)` pairs held at zero.
    pub fn finish(&mut self, fixed: &[(usize, usize)]) {
        let mut n = 0;
        self.equations = self
            .nodes
            .iter()
            .enumerate()
            .map(|(i, node)| {
                let count = match node.kind {
                    NodeKind::Beam => 6,
                    NodeKind::Cable => 3,
                    NodeKind::Rigid { .. } => 0,
                };
                let mut eq = [None; 6];
                for (d, slot) in eq.iter_mut().enumerate().take(count) {
                    if !fixed.contains(&(i, d)) {
                        *slot = Some(n);
                        n += 1;
                    }
                }
                eq
            })
            .collect();
        self.n_equations = n;
        self.beam_scatter = self
            .beams
            .iter()
            .map(|e| self.scatter(&e.nodes, 6))
            .collect();
        self.cable_scatter = self
            .cables
            .iter()
            .map(|e| self.scatter(&e.nodes, 3))
            .collect();
    }

    /// The rows of a node's `dofs` global dofs as combinations of `(equation, coefficient)`.
    pub(crate) fn node_rows(&self, node: usize, dofs: usize) -> Vec<Vec<(usize, f64)>> {
        match self.nodes[node].kind {
            NodeKind::Rigid { master, offset: r } => {
                let m = &self.equations[master];
                let term = |d: usize, c: f64| m[d].map(|e| (e, c));
                // u = u_m + θ_m × r: (θ×r)_0 = θ1 r2 − θ2 r1, (θ×r)_1 = θ2 r0 − θ0 r2,
                // (θ×r)_2 = θ0 r1 − θ1 r0.
                let mut rows = vec![
                    vec![term(0, 1.0), term(4, r[2]), term(5, -r[1])],
                    vec![term(1, 1.0), term(5, r[0]), term(3, -r[2])],
                    vec![term(2, 1.0), term(3, r[1]), term(4, -r[0])],
                    vec![term(3, 1.0)],
                    vec![term(4, 1.0)],
                    vec![term(5, 1.0)],
                ];
                rows.truncate(dofs);
                rows.into_iter()
                    .map(|r| r.into_iter().flatten().filter(|(_, c)| *c != 0.0).collect())
                    .collect()
            }
            _ => (0..dofs)
                .map(|d| {
                    self.equations[node][d]
                        .map(|e| vec![(e, 1.0)])
                        .unwrap_or_default()
                })
                .collect(),
        }
    }

    fn scatter(&self, nodes: &[usize; 2], dofs: usize) -> Scatter {
        let rows: Vec<Vec<(usize, f64)>> = nodes
            .iter()
            .flat_map(|&n| self.node_rows(n, dofs))
            .collect();
        let mut equations: Vec<usize> = rows.iter().flatten().map(|(e, _)| *e).collect();
        equations.sort_unstable();
        equations.dedup();
        let mut map = DMatrix::zeros(rows.len(), equations.len());
        for (i, row) in rows.iter().enumerate() {
            for &(e, c) in row {
                if let Ok(j) = equations.binary_search(&e) {
                    map[(i, j)] += c;
                }
            }
        }
        let selection = rows
            .iter()
            .map(|row| match row.as_slice() {
                [] => Some(None),
                [(e, c)] if *c == 1.0 => equations.binary_search(e).ok().map(Some),
                _ => None,
            })
            .collect();
        Scatter {
            equations,
            map,
            selection,
        }
    }

    /// The six displacements (U1, U2, U3, Ψ1, Ψ2, Ψ3) of a node from the equation vector
    /// (rigid nodes through their arm; a cable node has no rotations).
    pub fn node_displacement(&self, q: &[f64], node: usize) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (d, row) in self.node_rows(node, 6).iter().enumerate() {
            out[d] = row.iter().map(|&(e, c)| c * q[e]).sum();
        }
        out
    }

    /// The global displacements of a beam element's 12 dofs.
    pub fn beam_global_displacements(
        &self,
        element: usize,
        q: &[f64],
    ) -> crate::elements::beam::Vec12 {
        let s = &self.beam_scatter[element];
        let mut out = crate::elements::beam::Vec12::zeros();
        if let Some(select) = &s.selection {
            for (i, col) in select.iter().enumerate() {
                if let Some(c) = col {
                    out[i] = q[s.equations[*c]];
                }
            }
            return out;
        }
        for i in 0..12 {
            out[i] = (0..s.equations.len())
                .map(|j| s.map[(i, j)] * q[s.equations[j]])
                .sum();
        }
        out
    }

    /// The local displacements of a beam element.
    pub fn beam_local_displacements(
        &self,
        element: usize,
        q: &[f64],
    ) -> crate::elements::beam::Vec12 {
        let t: Mat12 = crate::elements::beam::transformation(&self.beams[element].rotation);
        t * self.beam_global_displacements(element, q)
    }

    /// The global displacements of a cable element's 6 translations.
    pub fn cable_displacements(&self, element: usize, q: &[f64]) -> crate::elements::cable::Vec6 {
        let s = &self.cable_scatter[element];
        crate::elements::cable::Vec6::from_fn(|i, _| {
            (0..s.equations.len())
                .map(|j| s.map[(i, j)] * q[s.equations[j]])
                .sum()
        })
    }

    /// The girder element containing X1 and the local coordinate ξ there.
    pub fn girder_element_at(&self, x1: f64) -> (usize, f64) {
        let els = &self.girder_elements;
        for (k, &e) in els.iter().enumerate() {
            let a = self.nodes[self.beams[e].nodes[0]].position.x;
            let l = self.beams[e].length;
            if x1 <= a + l || k + 1 == els.len() {
                return (e, ((x1 - a) / l).clamp(0.0, 1.0));
            }
        }
        (els[0], 0.0)
    }

    /// The girder's vertical displacement U3 at X1, interpolated with the Hermite shape
    /// functions of the element there.
    pub fn girder_u3_at(&self, q: &[f64], x1: f64) -> f64 {
        let (e, xi) = self.girder_element_at(x1);
        let local = self.beam_local_displacements(e, q);
        let s = crate::elements::shape::BeamShape::at(xi, self.beams[e].length);
        // The girder's local z is X3.
        s.w.dot(&local)
    }

    /// The rib node nearest the crown (X1 = L/2) of each rib.
    pub fn crown_nodes(&self) -> Vec<usize> {
        self.rib_nodes
            .iter()
            .filter_map(|nodes| {
                nodes.iter().copied().min_by(|&a, &b| {
                    let da = (self.nodes[a].position.x - self.span / 2.0).abs();
                    let db = (self.nodes[b].position.x - self.span / 2.0).abs();
                    da.total_cmp(&db)
                })
            })
            .collect()
    }
}
