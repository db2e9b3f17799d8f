//! Builds the model of a scenario: the tied-arch bridge of the spec ("Topology and
//! supports") or the simply supported girder alone.

use super::{BeamElement, CableElement, DeadLoad, Hanger, Member, Model, Node, NodeKind};
use crate::elements::cable::CableSection;
use crate::elements::element_frame;
use crate::scenario::derived::{BeamSection, TiedArchProperties};
use crate::scenario::{Scenario, StructureKind};
use nalgebra::Vector3;

/// The spine's supports: at X1 = 0, U1 = U2 = U3 = Ψ1 = 0; at X1 = L, U2 = U3 = Ψ1 = 0.
fn supports(first: usize, last: usize) -> Vec<(usize, usize)> {
    vec![
        (first, 0),
        (first, 1),
        (first, 2),
        (first, 3),
        (last, 1),
        (last, 2),
        (last, 3),
    ]
}

impl Model {
    /// Builds the model a scenario describes.
    pub fn build(scenario: &Scenario) -> Self {
        match scenario.kind {
            StructureKind::TiedArch => Self::tied_arch(scenario),
            StructureKind::Beam => Self::simply_supported_beam(scenario),
        }
    }

    /// An empty model of the given span, to be filled with [`Model::add_node`],
    /// [`Model::add_beam`], [`Model::add_cable`] and closed with [`Model::finish`]
    /// (verification problems build their own models this way).
    pub fn empty(span: f64) -> Self {
        Self {
            nodes: Vec::new(),
            beams: Vec::new(),
            cables: Vec::new(),
            hangers: Vec::new(),
            girder_nodes: Vec::new(),
            girder_elements: Vec::new(),
            rib_nodes: [Vec::new(), Vec::new()],
            rib_elements: [Vec::new(), Vec::new()],
            dead_loads: Vec::new(),
            equations: Vec::new(),
            n_equations: 0,
            beam_scatter: Vec::new(),
            cable_scatter: Vec::new(),
            span,
        }
    }

    /// Adds a node and returns its index.
    pub fn add_node(&mut self, position: Vector3<f64>, kind: NodeKind) -> usize {
        self.nodes.push(Node { position, kind });
        self.nodes.len() - 1
    }

    /// Adds a beam element between two nodes and returns its index.
    pub fn add_beam(&mut self, a: usize, b: usize, section: BeamSection, member: Member) -> usize {
        let (length, rotation) = element_frame(&self.nodes[a].position, &self.nodes[b].position);
        self.beams.push(BeamElement {
            nodes: [a, b],
            section,
            member,
            length,
            rotation,
        });
        self.beams.len() - 1
    }

    /// Adds a cable element of hanger (prestress group) `hanger` and returns its index.
    pub fn add_cable(&mut self, a: usize, b: usize, section: CableSection, hanger: usize) -> usize {
        let chord = self.nodes[b].position - self.nodes[a].position;
        self.cables.push(CableElement {
            nodes: [a, b],
            section,
            hanger,
            chord,
        });
        self.cables.len() - 1
    }

    /// The girder spine from X1 = 0 to `span` in `elements` equal elements.
    fn add_girder(&mut self, span: f64, elements: usize, section: BeamSection, dead_load: f64) {
        for i in 0..=elements {
            let x = span * i as f64 / elements as f64;
            let n = self.add_node(Vector3::new(x, 0.0, 0.0), NodeKind::Beam);
            self.girder_nodes.push(n);
        }
        for i in 0..elements {
            let (a, b) = (self.girder_nodes[i], self.girder_nodes[i + 1]);
            let e = self.add_beam(a, b, section, Member::Girder);
            self.girder_elements.push(e);
            if dead_load > 0.0 {
                self.dead_loads.push(DeadLoad {
                    element: e,
                    per_metre: Vector3::new(0.0, 0.0, -dead_load),
                });
            }
        }
    }

    /// The simply supported girder alone (scenario kind `beam`): EI for vertical bending;
    /// lateral bending 10 EI, axial EA = EI / (L/100)² and torsion GJ = 100 EI with a
    /// torsional mass μ (L/20)², so that the lowest modes are the vertical bending ones
    /// with lateral modes between them and no axial or torsional mode below the fifth
    /// vertical one.
    fn simply_supported_beam(s: &Scenario) -> Self {
        let b = &s.beam;
        let e = s.steel.e;
        let i = b.ei / e;
        let section = BeamSection {
            e,
            g: e,
            area: i / (b.span / 100.0).powi(2),
            i_y: i,
            i_z: 10.0 * i,
            j: 100.0 * i,
            mass: b.mass,
            torsional_mass: b.mass * (b.span / 20.0).powi(2),
        };
        let mut m = Self::empty(b.span);
        m.add_girder(b.span, b.elements, section, 0.0);
        let (first, last) = (m.girder_nodes[0], *m.girder_nodes.last().unwrap_or(&0));
        m.finish(&supports(first, last));
        m
    }

    /// The paper's tied-arch bridge.
    fn tied_arch(s: &Scenario) -> Self {
        let p = TiedArchProperties::from_scenario(s);
        let mesh = &s.mesh;
        let panels = p.hangers + 1;
        let mut m = Self::empty(p.span);
        let gpp = mesh.girder_per_panel;
        m.add_girder(p.span, panels * gpp, p.girder, p.girder_dead_load);
        let (first, last) = (m.girder_nodes[0], *m.girder_nodes.last().unwrap_or(&0));
        let half = p.width / 2.0;
        let sides = [-half, half];

        // Arch ribs: straight elements between points of the parabola at equal X1 steps;
        // the feet are rigidly linked to the girder's end nodes.
        let app = mesh.arch_per_panel;
        let n_arch = panels * app;
        for (rib, &y) in sides.iter().enumerate() {
            let mut nodes = Vec::with_capacity(n_arch + 1);
            for i in 0..=n_arch {
                let x = p.span * i as f64 / n_arch as f64;
                let pos = Vector3::new(x, y, p.arch_height(x));
                let kind = if i == 0 || i == n_arch {
                    let master = if i == 0 { first } else { last };
                    NodeKind::Rigid {
                        master,
                        offset: [0.0, y, 0.0],
                    }
                } else {
                    NodeKind::Beam
                };
                nodes.push(m.add_node(pos, kind));
            }
            for i in 0..n_arch {
                let e = m.add_beam(nodes[i], nodes[i + 1], p.rib, Member::Rib(rib));
                m.rib_elements[rib].push(e);
                // g^A is for both ribs, per metre of arch axis.
                m.dead_loads.push(DeadLoad {
                    element: e,
                    per_metre: Vector3::new(0.0, 0.0, -p.arch_dead_load / 2.0),
                });
            }
            m.rib_nodes[rib] = nodes;
        }

        // Hangers: cable chains from the anchor (a rigid arm of the spine node) to the rib
        // node above, in both planes; one strut between the ribs at every station.
        let cable = CableSection {
            e: p.hanger_e,
            area: p.hanger_area,
            mass: p.hanger_mass,
        };
        let nh = mesh.hanger_elements;
        for (plane, &y) in sides.iter().enumerate() {
            for station in 1..=p.hangers {
                let spine = m.girder_nodes[station * gpp];
                let top = m.rib_nodes[plane][station * app];
                let x = m.nodes[spine].position.x;
                let anchor = m.add_node(
                    Vector3::new(x, y, 0.0),
                    NodeKind::Rigid {
                        master: spine,
                        offset: [0.0, y, 0.0],
                    },
                );
                let top_pos = m.nodes[top].position;
                let mut chain = vec![anchor];
                for k in 1..nh {
                    let pos = Vector3::new(x, y, top_pos.z * k as f64 / nh as f64);
                    chain.push(m.add_node(pos, NodeKind::Cable));
                }
                chain.push(top);
                let hanger = m.hangers.len();
                let mut elements = Vec::with_capacity(nh);
                for k in 0..nh {
                    elements.push(m.add_cable(chain[k], chain[k + 1], cable, hanger));
                }
                m.hangers.push(Hanger {
                    plane,
                    x1: x,
                    anchor,
                    top,
                    elements,
                });
            }
        }
        let ns = mesh.strut_elements;
        for station in 1..=p.hangers {
            let (a, b) = (m.rib_nodes[0][station * app], m.rib_nodes[1][station * app]);
            let (pa, pb) = (m.nodes[a].position, m.nodes[b].position);
            let mut prev = a;
            for k in 1..=ns {
                let next = if k == ns {
                    b
                } else {
                    m.add_node(pa + (pb - pa) * (k as f64 / ns as f64), NodeKind::Beam)
                };
                m.add_beam(prev, next, p.strut, Member::Strut);
                prev = next;
            }
        }
        m.finish(&supports(first, last));
        m
    }
}
