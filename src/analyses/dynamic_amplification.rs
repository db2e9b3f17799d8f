//! The dynamic amplification factors over the quasi-static reference
//! ([`crate::solvers::transient::quasi_static`]) (paper eq. 9; spec "Dynamic amplification
//! factors"):
//! Φ^X = max over the observation period |X_dyn(t)| / max over load positions |X_st|,
//! X the live part of a response and X_st its value with the same strip, without inertia,
//! at each position of its passage.

use crate::bridge::prestressed::PrestressedBridge;
use crate::bridge::responses::{self, Sample};
use serde::{Deserialize, Serialize};

/// The DAFs the paper reports, each on the largest value over the member where it is a
/// field: max_t max_e |X| / max_pos max_e |X_st|.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Dafs {
    /// Girder U3 at X1/L = 0.5.
    #[serde(rename = "girder_u3_0.50")]
    pub girder_u3_050: Option<f64>,
    /// Girder U3 at X1/L = 0.75.
    #[serde(rename = "girder_u3_0.75")]
    pub girder_u3_075: Option<f64>,
    /// Arch crown U3.
    pub arch_u3_crown: Option<f64>,
    /// Largest girder |M2|.
    pub girder_m2_max: Option<f64>,
    /// Largest girder |N| (live).
    pub girder_n_max: Option<f64>,
    /// Largest rib |M2|.
    pub arch_m2_max: Option<f64>,
    /// Largest rib |N| (live).
    pub arch_n_max: Option<f64>,
    /// Hanger force, total (dead + live), as the global ratio: the largest force over all
    /// hangers over the largest quasi-static one.
    pub hanger_n_max: Option<f64>,
    /// Hanger force increment (live), as the global ratio.
    pub hanger_dn_max: Option<f64>,
    /// The largest per-hanger DAF on the total force, max over i of
    /// max_t N_i / max_pos N_i,st: the paper's measure (Figs. 9 and 13 and the 1.49 of its
    /// text). It peaks where a hanger's dead force is small.
    pub hanger_n_per_hanger_max: Option<f64>,
    /// The largest per-hanger DAF on the force increment.
    pub hanger_dn_per_hanger_max: Option<f64>,
}

/// DAFs node by node (M2), element by element (N) and hanger by hanger (paper Figs. 7, 8,
/// 9, 12, 13, 14), None where the static value vanishes.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Distributions {
    /// X1 of every girder element's midpoint, m.
    pub girder_x: Vec<f64>,
    /// X1 of every girder node, m.
    pub girder_nodes_x: Vec<f64>,
    /// X1 of every rib element's midpoint (rib 0, then rib 1), m.
    pub rib_x: Vec<f64>,
    /// X1 of every rib node (rib 0, then rib 1), m.
    pub rib_nodes_x: Vec<f64>,
    /// Girder M2 DAF per node.
    pub girder_m2: Vec<Option<f64>>,
    /// Girder N DAF per element (live).
    pub girder_n: Vec<Option<f64>>,
    /// Arch M2 DAF per rib node.
    #[serde(rename = "rib_m2")]
    pub arch_m2: Vec<Option<f64>>,
    /// Arch N DAF per rib element (live).
    #[serde(rename = "rib_n")]
    pub arch_n: Vec<Option<f64>>,
    /// Hanger DAF on the total force, per hanger.
    pub hanger_n: Vec<Option<f64>>,
    /// Hanger DAF on the force increment, per hanger.
    pub hanger_dn: Vec<Option<f64>>,
    /// The largest quasi-static total force of every hanger, N: the denominator of its
    /// DAF [`Self::hanger_n`], so that the DAF's dependence on the hanger's dead force can
    /// be told (a dead force larger by δ gives (Φ N_st + δ) / (N_st + δ)).
    pub hanger_n_static: Vec<f64>,
}

/// dynamic / reference, None where the static reference vanishes (below 1e-12 of the
/// dynamic value, or exactly zero): a DAF there would be noise over nothing.
fn ratio(dynamic: f64, reference: f64) -> Option<f64> {
    (reference > 0.0 && reference > 1e-12 * dynamic).then(|| dynamic / reference)
}

fn field_max(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).fold(0.0, f64::max)
}

/// The DAF of every station of a recorded field `f` (less `offset` at station i): its own
/// max_t |X_i − offset_i| over max_pos |X_i,st − offset_i|.
fn per_station(
    dynamic: &[Sample],
    reference: &[Sample],
    f: impl Fn(&Sample) -> &Vec<f64>,
    offset: impl Fn(usize) -> f64,
) -> Vec<Option<f64>> {
    let count = dynamic.first().map_or(0, |s| f(s).len());
    let (d, r) = (
        station_max(dynamic, count, &f, &offset),
        station_max(reference, count, &f, &offset),
    );
    ratios(&d, &r)
}

/// The DAF of every station: its dynamic peak `d_i` over its reference's `r_i`.
fn ratios(d: &[f64], r: &[f64]) -> Vec<Option<f64>> {
    d.iter().zip(r).map(|(d, r)| ratio(*d, *r)).collect()
}

/// max over `samples` of |X_i − offset_i| for each of the `count` stations of field `f`:
/// one pass over the samples, each station's maximum taken over them in order.
fn station_max(
    samples: &[Sample],
    count: usize,
    f: impl Fn(&Sample) -> &Vec<f64>,
    offset: impl Fn(usize) -> f64,
) -> Vec<f64> {
    let offsets: Vec<f64> = (0..count).map(offset).collect();
    let mut max = vec![0.0; count];
    for s in samples {
        let values = &f(s)[..count];
        for ((m, x), o) in max.iter_mut().zip(values).zip(&offsets) {
            *m = f64::max(*m, (x - o).abs());
        }
    }
    max
}

/// The largest of some DAFs, None where there is none.
fn largest(dafs: &[Option<f64>]) -> Option<f64> {
    dafs.iter().flatten().copied().reduce(f64::max)
}

/// The largest absolute values, over the samples of a passage or over the load positions
/// of its quasi-static reference, of every response a DAF of [`Dafs`] compares: each DAF
/// is the ratio of a passage's peak to its reference's (paper eq. 9), so a reference's
/// peaks serve every speed of its load.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Peaks {
    /// Girder |U3| at X1/L = 0.5, m.
    pub girder_u3_050: f64,
    /// Girder |U3| at X1/L = 0.75, m.
    pub girder_u3_075: f64,
    /// Arch crown |U3|, m.
    pub arch_u3_crown: f64,
    /// Girder |M2| anywhere, N m.
    pub girder_m2: f64,
    /// Girder |N| (live) anywhere, N.
    pub girder_n: f64,
    /// Rib |M2| anywhere, N m.
    pub arch_m2: f64,
    /// Rib |N| (live) anywhere, N.
    pub arch_n: f64,
    /// Hanger |N| (total) anywhere, N.
    pub hanger_n: f64,
    /// Hanger |ΔN| (live) anywhere, N.
    pub hanger_dn: f64,
    /// Every hanger's own |N|, N.
    pub hanger_n_each: Vec<f64>,
    /// Every hanger's own |ΔN|, N.
    pub hanger_dn_each: Vec<f64>,
}

impl Peaks {
    /// The peaks of `samples` (one pass over them), `dead_hanger` the dead-load force of
    /// every hanger.
    pub fn of(samples: &[Sample], dead_hanger: &[f64]) -> Self {
        let hangers = samples.first().map_or(0, |s| s.hanger_n.len());
        let mut p = Self {
            hanger_n_each: vec![0.0; hangers],
            hanger_dn_each: vec![0.0; hangers],
            ..Self::default()
        };
        for s in samples {
            p.girder_u3_050 = p.girder_u3_050.max(s.girder_u3_050.abs());
            p.girder_u3_075 = p.girder_u3_075.max(s.girder_u3_075.abs());
            p.arch_u3_crown = p.arch_u3_crown.max(s.arch_u3_crown.abs());
            p.girder_m2 = p.girder_m2.max(field_max(&s.girder_m2));
            p.girder_n = p.girder_n.max(field_max(&s.girder_n));
            p.arch_m2 = p.arch_m2.max(field_max(&s.arch_m2));
            p.arch_n = p.arch_n.max(field_max(&s.arch_n));
            let each = p.hanger_n_each.iter_mut().zip(&mut p.hanger_dn_each);
            for (((n, dn), force), dead) in each.zip(&s.hanger_n).zip(dead_hanger) {
                let live = (force - dead).abs();
                *n = n.max(force.abs());
                *dn = dn.max(live);
                p.hanger_n = p.hanger_n.max(force.abs());
                p.hanger_dn = p.hanger_dn.max(live);
            }
        }
        p
    }

    /// The DAFs of these peaks (a passage's) against its quasi-static reference's.
    pub fn dafs(&self, reference: &Self) -> Dafs {
        let each = |d: &[f64], r: &[f64]| largest(&ratios(d, r));
        let r = reference;
        Dafs {
            girder_u3_050: ratio(self.girder_u3_050, r.girder_u3_050),
            girder_u3_075: ratio(self.girder_u3_075, r.girder_u3_075),
            arch_u3_crown: ratio(self.arch_u3_crown, r.arch_u3_crown),
            girder_m2_max: ratio(self.girder_m2, r.girder_m2),
            girder_n_max: ratio(self.girder_n, r.girder_n),
            arch_m2_max: ratio(self.arch_m2, r.arch_m2),
            arch_n_max: ratio(self.arch_n, r.arch_n),
            hanger_n_max: ratio(self.hanger_n, r.hanger_n),
            hanger_dn_max: ratio(self.hanger_dn, r.hanger_dn),
            hanger_n_per_hanger_max: each(&self.hanger_n_each, &r.hanger_n_each),
            hanger_dn_per_hanger_max: each(&self.hanger_dn_each, &r.hanger_dn_each),
        }
    }
}

/// The DAFs of a run against its quasi-static reference ([`Peaks::dafs`]). `dead_hanger`
/// holds the dead-load force of every hanger.
pub fn dafs(dynamic: &[Sample], reference: &[Sample], dead_hanger: &[f64]) -> Dafs {
    Peaks::of(dynamic, dead_hanger).dafs(&Peaks::of(reference, dead_hanger))
}

/// The DAF of every node, element and hanger.
pub fn distributions(
    bridge: &PrestressedBridge,
    dynamic: &[Sample],
    reference: &[Sample],
    dead_hanger: &[f64],
) -> Distributions {
    let per = |f: &dyn Fn(&Sample) -> &Vec<f64>| per_station(dynamic, reference, f, |_| 0.0);
    let at = responses::stations(&bridge.model);
    Distributions {
        girder_x: at.girder_elements,
        girder_nodes_x: at.girder_nodes,
        rib_x: at.rib_elements,
        rib_nodes_x: at.rib_nodes,
        girder_m2: per(&|s| &s.girder_m2),
        girder_n: per(&|s| &s.girder_n),
        arch_m2: per(&|s| &s.arch_m2),
        arch_n: per(&|s| &s.arch_n),
        hanger_n: per(&|s| &s.hanger_n),
        hanger_dn: per_station(dynamic, reference, |s| &s.hanger_n, |i| dead_hanger[i]),
        hanger_n_static: station_max(reference, dead_hanger.len(), |s| &s.hanger_n, |_| 0.0),
    }
}
