//! The responses recorded at every instant of a run and at every load position of its
//! quasi-static reference: the same measurement serves both, so their ratio (the DAF)
//! compares like with like.

use super::zero_configuration::ZeroConfiguration;
use crate::elements::shape::{BeamShape, Row12, gauss_01};
use crate::elements::{beam, cable};
use crate::model::Model;
use crate::model::symmetry::Mirror;
use serde::Serialize;
use std::collections::HashMap;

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
    /// M2 at every girder node (ascending X1, [`Probes::nodal_m2`]), N m.
    pub girder_m2: Vec<f64>,
    /// Axial force of every girder element, N.
    pub girder_n: Vec<f64>,
    /// The arch's M2 at every rib node, rib 0 then rib 1 ([`Probes::nodal_m2`]), N m.
    #[serde(rename = "rib_m2")]
    pub arch_m2: Vec<f64>,
    /// The arch's axial force in every rib element, rib 0 then rib 1, N.
    #[serde(rename = "rib_n")]
    pub arch_n: Vec<f64>,
    /// Total (dead + live) axial force of every hanger, N.
    pub hanger_n: Vec<f64>,
}

impl Sample {
    /// Drops the per-node, per-element and per-hanger fields, keeping what
    /// [`Probes::scalars`] gives.
    pub fn keep_scalars(&mut self) {
        *self = Self {
            girder_a3: Vec::new(),
            girder_m2: Vec::new(),
            girder_n: Vec::new(),
            arch_m2: Vec::new(),
            arch_n: Vec::new(),
            hanger_n: Vec::new(),
            ..std::mem::take(self)
        };
    }
}

/// A linear functional of the equation vector, Σ c · q[equation].
#[derive(Debug, Clone, Default)]
pub struct Probe(Vec<(usize, f64)>);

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

    /// Global translation `i` (0-5) of a cable element's two ends.
    fn of_cable(model: &Model, element: usize, i: usize) -> Self {
        let s = &model.cable_scatter[element];
        Self(
            s.equations
                .iter()
                .enumerate()
                .map(|(j, &e)| (e, s.map[(i, j)]))
                .filter(|&(_, c)| c != 0.0)
                .collect(),
        )
    }

    /// The mean of `probes` (at least one), its terms merged by equation.
    fn mean(probes: &[Self]) -> Self {
        let mut terms: Vec<(usize, f64)> = probes.iter().flat_map(|p| p.0.clone()).collect();
        terms.sort_by_key(|&(e, _)| e);
        let mut merged: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
        for (e, c) in terms {
            match merged.last_mut() {
                Some((last, sum)) if *last == e => *sum += c,
                _ => merged.push((e, c)),
            }
        }
        let share = 1.0 / probes.len() as f64;
        Self(merged.into_iter().map(|(e, c)| (e, share * c)).collect())
    }

    /// P∘S, the functional of the reflected field x ↦ P(S x), its terms by equation.
    fn reflected(&self, mirror: &Mirror) -> Self {
        let mut terms: Vec<(usize, f64)> = self
            .0
            .iter()
            .map(|&(e, c)| {
                let (image, sign) = mirror.image(e);
                (image, sign * c)
            })
            .collect();
        terms.sort_by_key(|&(e, _)| e);
        Self(terms)
    }

    /// The equations it reads, in order.
    fn equations(&self) -> Vec<usize> {
        self.0.iter().map(|&(e, _)| e).collect()
    }

    /// The sign s = ±1 with `self` = s · `other` term by term, to `tolerance` relative to
    /// the largest coefficient; None where there is none.
    fn sign_against(&self, other: &Self, tolerance: f64) -> Option<f64> {
        let (&(_, a), &(_, b)) = (self.0.first()?, other.0.first()?);
        let sign = if a * b < 0.0 { -1.0 } else { 1.0 };
        let size = other.0.iter().fold(0.0_f64, |m, &(_, c)| m.max(c.abs()));
        let same = self.0.len() == other.0.len()
            && self
                .0
                .iter()
                .zip(&other.0)
                .all(|(&(e, a), &(f, b))| e == f && (a - sign * b).abs() <= tolerance * size);
        same.then_some(sign)
    }

    /// The functional's value at the equation vector `q`.
    pub fn read(&self, q: &[f64]) -> f64 {
        self.0.iter().map(|&(e, c)| c * q[e]).sum()
    }

    /// The (equation, coefficient) pairs.
    pub fn terms(&self) -> &[(usize, f64)] {
        &self.0
    }
}

/// How a functional's value on the states a bridge's mirror S fixes (S u = u) follows from
/// a list of functionals' own values ([`mirror_readings`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reading {
    /// The value of own functional k.
    Own(usize),
    /// `sign` times own functional k's: a functional P with P∘S = sign · P_k (the other
    /// rib's or hanger's image of it), whose value is then P(u) = P(S u) = sign · P_k(u),
    /// or with P = sign · P_k (a repeated one).
    Image {
        /// The own functional.
        of: usize,
        /// ±1.
        sign: f64,
    },
    /// Zero: P∘S = −P (an out-of-plane quantity of the spine on the plane).
    Zero,
}

/// The relative round-off to which two functionals are each other's mirror images.
const IMAGE_TOLERANCE: f64 = 1e-10;

/// For each of `probes`, how its value on the states `mirror` fixes is read
/// ([`Reading`]), and the probes (their indices, ascending) that must be evaluated: the
/// first of every set of mirror images. On a symmetric bridge under a centred load this
/// is one rib and one plane of hangers of the two.
pub fn mirror_readings(probes: &[&Probe], mirror: &Mirror) -> (Vec<Reading>, Vec<usize>) {
    let mut own: Vec<usize> = Vec::new();
    let mut by_equations: HashMap<Vec<usize>, Vec<usize>> = HashMap::new();
    let readings = probes
        .iter()
        .enumerate()
        .map(|(i, probe)| {
            let image = probe.reflected(mirror);
            if image.sign_against(probe, IMAGE_TOLERANCE) == Some(-1.0) {
                return Reading::Zero;
            }
            // P = s P_k (a repeated functional, such as a linear u's slope at each Gauss
            // point) or P∘S = s P_k: either way P(u) = s P_k(u).
            let found = [probe, &image].into_iter().find_map(|p| {
                by_equations.get(&p.equations())?.iter().find_map(|&k| {
                    p.sign_against(probes[own[k]], IMAGE_TOLERANCE)
                        .map(|sign| Reading::Image { of: k, sign })
                })
            });
            found.unwrap_or_else(|| {
                by_equations
                    .entry(probe.equations())
                    .or_default()
                    .push(own.len());
                own.push(i);
                Reading::Own(own.len() - 1)
            })
        })
        .collect();
    (readings, own)
}

/// The Gauss points of a beam element's mean axial strain: weight, and the dead-load local
/// slopes u′, v′, w′ there.
#[derive(Debug, Clone)]
struct AxialStrain {
    element: usize,
    /// EA of the section, N.
    ea: f64,
    points: [(f64, [f64; 3]); 3],
}

impl AxialStrain {
    /// The live axial force from the live slopes `slopes` (u′, v′, w′ at each Gauss point,
    /// in order): EA ε̄ of the total slopes (eq. of [`beam::axial_force`]) less the
    /// dead-load state's.
    fn live_axial_force(&self, slopes: &[f64], dead_axial: f64) -> f64 {
        let mut eps = 0.0;
        for ((w, d), live) in self.points.iter().zip(slopes.chunks_exact(3)) {
            eps += w * beam::green_strain(d[0] + live[0], d[1] + live[1], d[2] + live[2]);
        }
        self.ea * eps - dead_axial
    }
}

/// Rows per beam element in [`Probes::displacement`]: u′, v′, w′ at each of the three
/// Gauss points of its mean axial strain.
const AXIAL_ROWS: usize = 9;

/// A chain of beam elements along a member (the girder, one rib), ordered along it: its
/// rows in [`Probes::displacement`] are M2 at each of its nodes, then [`AXIAL_ROWS`] per
/// element.
#[derive(Debug, Clone)]
struct Chain {
    nodes: usize,
    elements: Vec<AxialStrain>,
}

impl Chain {
    fn rows(&self) -> usize {
        self.nodes + AXIAL_ROWS * self.elements.len()
    }

    /// Appends M2 at the nodes and the live axial force of every element, from the chain's
    /// rows, to `m2` and `n`.
    fn add_forces(&self, rows: &[f64], beam_axial: &[f64], m2: &mut Vec<f64>, n: &mut Vec<f64>) {
        let (nodal, axial) = rows.split_at(self.nodes);
        m2.extend_from_slice(nodal);
        n.extend(
            self.elements
                .iter()
                .zip(axial.chunks_exact(AXIAL_ROWS))
                .map(|(f, r)| f.live_axial_force(r, beam_axial[f.element])),
        );
    }

    /// [`Self::add_forces`] of `chains` one after the other (`rows` theirs in order), into
    /// vectors of their size.
    fn forces(chains: &[Self], rows: &[f64], beam_axial: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let mut m2 = Vec::with_capacity(chains.iter().map(|c| c.nodes).sum());
        let mut n = Vec::with_capacity(chains.iter().map(|c| c.elements.len()).sum());
        let mut rest = rows;
        for chain in chains {
            let (own, after) = rest.split_at(chain.rows());
            chain.add_forces(own, beam_axial, &mut m2, &mut n);
            rest = after;
        }
        (m2, n)
    }
}

/// Per node of a chain of elements (ordered along the member), the mean of the values its
/// elements give at it: `ends[k]` are element k's values at its first and second node.
pub fn at_nodes<T>(ends: Vec<[T; 2]>, mean: impl Fn(&[T]) -> T) -> Vec<T> {
    let mut out = Vec::with_capacity(ends.len() + 1);
    let mut carried: Option<T> = None;
    for [first, second] in ends {
        out.push(match carried.take() {
            Some(c) => mean(&[c, first]),
            None => first,
        });
        carried = Some(second);
    }
    out.extend(carried);
    out
}
/// Rows per hanger: the global translations of its bottom element's two ends.
const HANGER_ROWS: usize = 6;

/// Everything a bridge's measurement reads
/// ([`super::prestressed::PrestressedBridge::measure`]), as linear functionals of the
/// equation vector built once per bridge: a step's record then costs a few dot products per element instead of
/// gathering and transforming every element's displacements. The functionals are also
/// what a reduced model projects on its modes ([`crate::solvers::reduced`]): a record is
/// [`Probes::sample`] of their values, however they were obtained.
#[derive(Debug, Clone)]
pub struct Probes {
    /// Of the displacement, in this order: girder U3 at 0.5 L and 0.75 L, the crown nodes'
    /// U3, the girder's [`Chain`] rows, each rib's (rib 0, then rib 1), [`HANGER_ROWS`]
    /// per hanger.
    pub displacement: Vec<Probe>,
    /// Of the acceleration: girder U3 at 0.5 L and 0.75 L, then every girder node's U3.
    pub acceleration: Vec<Probe>,
    crown: usize,
    girder: Chain,
    ribs: Vec<Chain>,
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
        // The girder's local z is X3.
        let girder_u3 = [u3_at(0.5 * span), u3_at(0.75 * span)];
        let crown: Vec<Probe> = model
            .crown_nodes()
            .iter()
            .map(|&n| Probe::of_node(model, n, 2))
            .collect();
        let mut displacement: Vec<Probe> = girder_u3
            .iter()
            .cloned()
            .chain(crown.iter().cloned())
            .collect();
        let mut chain = |elements: &[usize]| -> Chain {
            let m2 = Self::nodal_m2(model, elements);
            let nodes = m2.len();
            displacement.extend(m2);
            let elements = elements
                .iter()
                .map(|&element| {
                    let b = &model.beams[element];
                    let points = std::array::from_fn(|g| {
                        let (xi, w) = gauss_01(3)[g];
                        let s = BeamShape::at(xi, b.length);
                        let p = [&s.u_x, &s.v_x, &s.w_x].map(|r| Probe::of_beam(model, element, r));
                        let d = [0, 1, 2].map(|k| p[k].read(dead));
                        displacement.extend(p);
                        (w, d)
                    });
                    AxialStrain {
                        element,
                        ea: b.section.e * b.section.area,
                        points,
                    }
                })
                .collect();
            Chain { nodes, elements }
        };
        let girder = chain(&model.girder_elements);
        let ribs = model.rib_elements.iter().map(|r| chain(r)).collect();
        let hangers = model
            .hangers
            .iter()
            .map(|h| {
                let e = h.elements[0];
                displacement.extend((0..HANGER_ROWS).map(|i| Probe::of_cable(model, e, i)));
                (e, model.cable_displacements(e, dead))
            })
            .collect();
        let acceleration = girder_u3
            .into_iter()
            .chain(
                model
                    .girder_nodes
                    .iter()
                    .map(|&n| Probe::of_node(model, n, 2)),
            )
            .collect();
        Self {
            displacement,
            acceleration,
            crown: crown.len(),
            girder,
            ribs,
            hangers,
        }
    }

    /// M2 at the nodes of a chain of elements (ordered along the member): at each node the
    /// mean of its elements' EI w″ there, w the element's cubic in its local axes (an end
    /// node: its one element's). The moment has a kink at every node where a hanger pulls
    /// (and there it peaks), which a value inside the elements would cut short by the shear
    /// times the distance; at a node the cubic's curvature misses only the fixed-end moment
    /// of the loads on its elements (of order p ℓ²/12, ℓ the element length).
    fn nodal_m2(model: &Model, elements: &[usize]) -> Vec<Probe> {
        let ends = elements
            .iter()
            .map(|&e| {
                let b = &model.beams[e];
                [0.0, 1.0].map(|xi| {
                    let w_xx = BeamShape::at(xi, b.length).w_xx;
                    Probe::of_beam(model, e, &(b.section.e * b.section.i_y * w_xx))
                })
            })
            .collect();
        at_nodes(ends, Probe::mean)
    }

    /// The values of `probes` at the equation vector `q`.
    pub fn read(probes: &[Probe], q: &[f64]) -> Vec<f64> {
        probes.iter().map(|p| p.read(q)).collect()
    }

    /// How many of [`Self::displacement`] (the first ones) the scalar responses read: girder
    /// U3 at 0.5 L and 0.75 L and the crown nodes' U3.
    pub fn scalar_rows(&self) -> usize {
        2 + self.crown
    }

    /// The scalar responses from the first [`Self::scalar_rows`] values of
    /// [`Self::displacement`] (`d`, live) and the first two of [`Self::acceleration`] (`a`),
    /// the fields empty.
    pub fn scalars(&self, d: &[f64], a: &[f64], time: f64, front: f64) -> Sample {
        let crown = &d[2..2 + self.crown];
        let arch_u3_crown = if crown.is_empty() {
            0.0
        } else {
            crown.iter().sum::<f64>() / crown.len() as f64
        };
        Sample {
            time,
            front,
            girder_u3_050: d[0],
            girder_u3_075: d[1],
            girder_a3_050: a[0],
            girder_a3_075: a[1],
            arch_u3_crown,
            ..Sample::default()
        }
    }

    /// The responses from the values of [`Self::displacement`] (`d`, live) and of
    /// [`Self::acceleration`] (`a`): the scalars of [`Self::scalars`], the axial forces
    /// through Green's strain of the total slopes, the hanger forces through the cable's
    /// large-deformation response.
    pub fn sample(
        &self,
        model: &Model,
        dead_state: &ZeroConfiguration,
        d: &[f64],
        a: &[f64],
        time: f64,
        front: f64,
    ) -> Sample {
        let beam_axial = &dead_state.solution.state.beam_axial;
        let (girder_rows, rest) = d[self.scalar_rows()..].split_at(self.girder.rows());
        let girder = std::slice::from_ref(&self.girder);
        let (girder_m2, girder_n) = Chain::forces(girder, girder_rows, beam_axial);
        let (rib_rows, hanger_rows) = rest.split_at(self.ribs.iter().map(Chain::rows).sum());
        let (arch_m2, arch_n) = Chain::forces(&self.ribs, rib_rows, beam_axial);
        let hanger_n = self
            .hangers
            .iter()
            .zip(hanger_rows.chunks_exact(HANGER_ROWS))
            .map(|(&(e, dead), live)| {
                let el = &model.cables[e];
                let total = dead + cable::Vec6::from_column_slice(live);
                cable::axial_force(
                    &el.section,
                    &el.chord,
                    dead_state.prestress[el.hanger],
                    &total,
                )
            })
            .collect();
        Sample {
            girder_a3: a[2..].to_vec(),
            girder_m2,
            girder_n,
            arch_m2,
            arch_n,
            hanger_n,
            ..self.scalars(d, a, time, front)
        }
    }
}

/// The X1 stations of the recorded fields, for plotting the distributions.
#[derive(Debug, Clone, Default)]
pub struct Stations {
    /// Every girder element's midpoint (its axial force).
    pub girder_elements: Vec<f64>,
    /// Every girder node (its M2).
    pub girder_nodes: Vec<f64>,
    /// Every rib element's midpoint, rib 0 then rib 1.
    pub rib_elements: Vec<f64>,
    /// Every rib node, rib 0 then rib 1.
    pub rib_nodes: Vec<f64>,
}

/// Where [`Sample`]'s fields are recorded on `model`.
pub fn stations(model: &Model) -> Stations {
    let x = |n: usize| model.nodes[n].position.x;
    let mid = |e: &usize| {
        let n = model.beams[*e].nodes;
        0.5 * (x(n[0]) + x(n[1]))
    };
    let nodes = |elements: &[usize]| {
        let ends = elements
            .iter()
            .map(|&e| model.beams[e].nodes.map(x))
            .collect();
        at_nodes(ends, |v: &[f64]| v[0])
    };
    Stations {
        girder_elements: model.girder_elements.iter().map(mid).collect(),
        girder_nodes: nodes(&model.girder_elements),
        rib_elements: model.rib_elements.iter().flatten().map(mid).collect(),
        rib_nodes: model.rib_elements.iter().flat_map(|r| nodes(r)).collect(),
    }
}

/// The header of [`history_csv`].
pub const HISTORY_CSV_HEADER: &str = "t_s,front_m,girder_u3_0.50_m,girder_u3_0.75_m,girder_a3_0.50_ms2,girder_a3_0.75_ms2,arch_u3_crown_m,static_girder_u3_0.50_m,static_girder_u3_0.75_m,static_arch_u3_crown_m";

/// The time histories of a passage as CSV, with the quasi-static reference beside each row
/// (empty where it has none): `tiedarch run --history` and the browser's CSV download.
pub fn history_csv(history: &[Sample], reference: &[Sample]) -> String {
    let rows = history.iter().enumerate().map(|(i, s)| {
        let r = reference.get(i);
        let st = |f: &dyn Fn(&Sample) -> f64| r.map_or(String::new(), |r| format!("{:.9e}", f(r)));
        [
            format!("{:.6}", s.time),
            format!("{:.4}", s.front),
            format!("{:.9e}", s.girder_u3_050),
            format!("{:.9e}", s.girder_u3_075),
            format!("{:.9e}", s.girder_a3_050),
            format!("{:.9e}", s.girder_a3_075),
            format!("{:.9e}", s.arch_u3_crown),
            st(&|x| x.girder_u3_050),
            st(&|x| x.girder_u3_075),
            st(&|x| x.arch_u3_crown),
        ]
    });
    crate::csv_text::text(HISTORY_CSV_HEADER, rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use std::ops::Range;

    /// On a symmetric state, every functional read through [`mirror_readings`] equals its
    /// own value, and only one rib's and one plane of hangers' are evaluated.
    #[test]
    fn the_mirror_reads_both_ribs_and_planes_of_hangers_from_one() {
        let model = Model::build(&Scenario::load("paper-300", &[]).unwrap());
        let n = model.n_equations;
        let probes = Probes::new(&model, &vec![0.0; n]);
        let mirror = Mirror::of(&model).expect("paper-300 is its own mirror image");
        let all: Vec<&Probe> = probes.displacement.iter().collect();
        let (readings, own) = mirror_readings(&all, &mirror);
        let mut u: Vec<f64> = (0..n).map(|i| (i as f64 * 0.731).sin()).collect();
        mirror.symmetric_part(&mut u);
        let values: Vec<f64> = own.iter().map(|&i| all[i].read(&u)).collect();
        let direct: Vec<f64> = all.iter().map(|p| p.read(&u)).collect();
        let size = direct.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (i, (reading, expected)) in readings.iter().zip(&direct).enumerate() {
            let read = match *reading {
                Reading::Own(k) => values[k],
                Reading::Image { of, sign } => sign * values[of],
                Reading::Zero => 0.0,
            };
            assert!(
                (read - expected).abs() <= 1e-12 * size,
                "functional {i} ({reading:?}): {read} against {expected}"
            );
        }
        // Rib 1's rows and the second plane's hangers are images; the girder spine's
        // lateral slopes are zero.
        let (s, g, r) = (
            probes.scalar_rows(),
            probes.girder.rows(),
            probes.ribs[0].rows(),
        );
        let count = |range: Range<usize>, kind: fn(&Reading) -> bool| {
            readings[range].iter().filter(|r| kind(r)).count()
        };
        let image = |r: &Reading| matches!(r, Reading::Image { .. });
        let zero = |r: &Reading| *r == Reading::Zero;
        let own_reading = |r: &Reading| matches!(r, Reading::Own(_));
        let (rib0, rib1, hangers) = (
            s + g..s + g + r,
            s + g + r..s + g + 2 * r,
            s + g + 2 * r..all.len(),
        );
        assert_eq!(count(rib1.clone(), image), r);
        assert_eq!(count(hangers.clone(), own_reading), count(hangers, image));
        assert_eq!(count(s..s + g, zero), 3 * probes.girder.elements.len());
        // A linear u's slope is the same at the three Gauss points.
        assert_eq!(count(rib0, image), 2 * probes.ribs[0].elements.len());
        assert_eq!(count(0..all.len(), own_reading), own.len());
    }
}
