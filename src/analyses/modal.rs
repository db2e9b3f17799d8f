//! Prestressed modal analysis (paper Section 3, Fig. 4): the lowest modes of
//! K_T φ = ω² M φ about the dead-load state, each classified from its shape.

use crate::bridge::prestressed::PrestressedBridge;
use crate::error::Result;
use crate::model::{Model, NodeKind};
use crate::numerics::eigen;
use crate::numerics::linear::multiply;
use serde::Serialize;

/// The class of a mode, read from its shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ModeClass {
    /// Vertical, symmetric about midspan.
    #[serde(rename = "vertical symmetric")]
    VerticalSymmetric,
    /// Vertical, antisymmetric about midspan.
    #[serde(rename = "vertical antisymmetric")]
    VerticalAntisymmetric,
    /// Lateral (X2) sway of the arch or the deck.
    #[serde(rename = "lateral")]
    Lateral,
    /// Torsion of the deck, the two planes moving vertically in opposition.
    #[serde(rename = "torsional")]
    Torsional,
    /// Along the span.
    #[serde(rename = "longitudinal")]
    Longitudinal,
    /// Concentrated in the hangers.
    #[serde(rename = "hanger-local")]
    HangerLocal,
}

impl ModeClass {
    /// The class's name as printed.
    pub fn name(self) -> &'static str {
        match self {
            Self::VerticalSymmetric => "vertical symmetric",
            Self::VerticalAntisymmetric => "vertical antisymmetric",
            Self::Lateral => "lateral",
            Self::Torsional => "torsional",
            Self::Longitudinal => "longitudinal",
            Self::HangerLocal => "hanger-local",
        }
    }

    /// Whether the mode is a vertical bending mode.
    pub fn is_vertical(self) -> bool {
        matches!(self, Self::VerticalSymmetric | Self::VerticalAntisymmetric)
    }
}

/// One mode.
#[derive(Debug, Clone, Serialize)]
pub struct Mode {
    /// 1-based index, ascending frequency.
    pub index: usize,
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Period, s.
    pub period_s: f64,
    /// Class.
    pub class: ModeClass,
    /// Mass-normalised shape over the equations.
    #[serde(skip)]
    pub shape: Vec<f64>,
}

/// The lowest `count` modes of the prestressed bridge.
pub fn modes(bridge: &PrestressedBridge, count: usize) -> Result<Vec<Mode>> {
    let pairs = eigen::lowest_modes(bridge.tangent(), &bridge.mass, count, eigen::SHIFT)?;
    Ok(pairs
        .values
        .iter()
        .zip(pairs.vectors)
        .enumerate()
        .map(|(i, (&w2, shape))| {
            let f = w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
            Mode {
                index: i + 1,
                frequency_hz: f,
                period_s: 1.0 / f,
                class: classify(bridge, &shape),
                shape,
            }
        })
        .collect())
}

/// Classifies a mode by where its kinetic energy φᵢ(Mφ)ᵢ sits.
pub fn classify(bridge: &PrestressedBridge, shape: &[f64]) -> ModeClass {
    let model = &bridge.model;
    let m_phi = multiply(&bridge.mass, shape);
    // Energy per (node, dof) from the equation numbering.
    let (mut hanger, mut lateral, mut vertical, mut longitudinal, mut torsion) =
        (0.0, 0.0, 0.0, 0.0, 0.0);
    for (node, eqs) in model.equations.iter().enumerate() {
        let cable = model.nodes[node].kind == NodeKind::Cable;
        for (dof, eq) in eqs.iter().enumerate() {
            let Some(eq) = *eq else { continue };
            let e = shape[eq] * m_phi[eq];
            match (cable, dof) {
                (true, _) => hanger += e,
                (false, 0) => longitudinal += e,
                (false, 1) | (false, 5) => lateral += e,
                (false, 2) | (false, 4) => vertical += e,
                _ => torsion += e,
            }
        }
    }
    let total = hanger + lateral + vertical + longitudinal + torsion;
    if hanger > 0.5 * total {
        return ModeClass::HangerLocal;
    }
    if lateral >= vertical.max(longitudinal).max(torsion) {
        return ModeClass::Lateral;
    }
    if longitudinal > vertical.max(torsion) {
        return ModeClass::Longitudinal;
    }
    // Vertical or torsional: do the two planes move together?
    let (together, opposed) = plane_motion(model, shape);
    if torsion > vertical || opposed > together {
        return ModeClass::Torsional;
    }
    if mirror_correlation(model, shape) >= 0.0 {
        ModeClass::VerticalSymmetric
    } else {
        ModeClass::VerticalAntisymmetric
    }
}

/// Sums of squares of the in-phase and opposed vertical motion of the two deck edges and
/// of the two ribs.
fn plane_motion(model: &Model, shape: &[f64]) -> (f64, f64) {
    let mut together = 0.0;
    let mut opposed = 0.0;
    let half = model
        .nodes
        .iter()
        .map(|n| n.position.y.abs())
        .fold(0.0, f64::max);
    for &n in &model.girder_nodes {
        let d = model.node_displacement(shape, n);
        together += d[2] * d[2];
        opposed += (d[3] * half).powi(2);
    }
    for (a, b) in model.rib_nodes[0].iter().zip(&model.rib_nodes[1]) {
        let (da, db) = (
            model.node_displacement(shape, *a),
            model.node_displacement(shape, *b),
        );
        together += (0.5 * (da[2] + db[2])).powi(2);
        opposed += (0.5 * (da[2] - db[2])).powi(2);
    }
    (together, opposed)
}

/// Σ U3(x) U3(L − x) / Σ U3² over the girder and the ribs' mean: +1 for a symmetric shape,
/// −1 for an antisymmetric one.
fn mirror_correlation(model: &Model, shape: &[f64]) -> f64 {
    let mut lines: Vec<Vec<f64>> = vec![
        model
            .girder_nodes
            .iter()
            .map(|&n| model.node_displacement(shape, n)[2])
            .collect(),
    ];
    if !model.rib_nodes[0].is_empty() {
        lines.push(
            model.rib_nodes[0]
                .iter()
                .zip(&model.rib_nodes[1])
                .map(|(&a, &b)| {
                    0.5 * (model.node_displacement(shape, a)[2]
                        + model.node_displacement(shape, b)[2])
                })
                .collect(),
        );
    }
    let (mut num, mut den) = (0.0, 0.0);
    for line in &lines {
        for (u, v) in line.iter().zip(line.iter().rev()) {
            num += u * v;
            den += u * u;
        }
    }
    if den > 0.0 { num / den } else { 0.0 }
}
