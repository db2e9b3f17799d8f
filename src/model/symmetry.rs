//! The mirror symmetry of a bridge about its vertical plane X2 = 0: the girder spine on
//! the plane, the two arch ribs and their hangers each other's image.
//!
//! The reflection X2 → −X2 takes a displacement (u1, u2, u3) to (u1, −u2, u3) and, the
//! rotations being axial vectors, (θ1, θ2, θ3) to (−θ1, θ2, −θ3) at the image node. As a
//! map S of the equations it is a signed permutation, S² = I. Where the stiffness and the
//! mass commute with it, every mode is either symmetric (Sφ = φ: the in-plane modes,
//! which move the girder spine in X1 and X3) or antisymmetric (Sφ = −φ: lateral and
//! torsional, which do not), and P = (I + S)/2 projects onto the symmetric ones.

use super::{Model, NodeKind};
use std::collections::HashMap;

/// How the reflection changes each of a node's six dofs.
const SIGNS: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

/// A point and its image agree to this fraction of the span.
const POSITION_TOLERANCE: f64 = 1e-9;

/// The reflection as a signed permutation of the equations (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Mirror {
    /// The image of each equation.
    image: Vec<usize>,
    /// Its sign.
    sign: Vec<f64>,
}

impl Mirror {
    /// The reflection of `model`'s equations, where every node has an image node of its
    /// kind with the same dofs free; None otherwise (an asymmetric mesh or support).
    pub fn of(model: &Model) -> Option<Self> {
        let scale = POSITION_TOLERANCE * model.span.max(1.0);
        let key = |x: f64, y: f64, z: f64| [x, y, z].map(|c| (c / scale).round() as i64);
        let at: HashMap<[i64; 3], usize> = model
            .nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (key(n.position.x, n.position.y, n.position.z), i))
            .collect();
        let n = model.n_equations;
        let (mut image, mut sign) = (vec![usize::MAX; n], vec![0.0; n]);
        for (i, node) in model.nodes.iter().enumerate() {
            let p = node.position;
            let j = *at.get(&key(p.x, -p.y, p.z))?;
            let same_kind = matches!(
                (node.kind, model.nodes[j].kind),
                (NodeKind::Beam, NodeKind::Beam)
                    | (NodeKind::Cable, NodeKind::Cable)
                    | (NodeKind::Rigid { .. }, NodeKind::Rigid { .. })
            );
            if !same_kind {
                return None;
            }
            for ((own, theirs), s) in model.equations[i]
                .iter()
                .zip(&model.equations[j])
                .zip(SIGNS)
            {
                match (*own, *theirs) {
                    (Some(e), Some(f)) => {
                        image[e] = f;
                        sign[e] = s;
                    }
                    (None, None) => {}
                    _ => return None,
                }
            }
        }
        Some(Self { image, sign })
    }

    /// S x.
    pub fn reflect(&self, x: &[f64]) -> Vec<f64> {
        self.image
            .iter()
            .zip(&self.sign)
            .map(|(&j, &s)| s * x[j])
            .collect()
    }

    /// The image of equation `e` and its sign: (S x)[e] = sign · x[image].
    pub fn image(&self, e: usize) -> (usize, f64) {
        (self.image[e], self.sign[e])
    }

    /// Whether S x = x, to round-off `tolerance` relative to x's largest magnitude.
    pub fn fixes(&self, x: &[f64], tolerance: f64) -> bool {
        let size = x.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        self.reflect(x)
            .iter()
            .zip(x)
            .all(|(sx, x)| (sx - x).abs() <= tolerance * size)
    }

    /// x ← (x + S x)/2: the symmetric part.
    pub fn symmetric_part(&self, x: &mut [f64]) {
        let reflected = self.reflect(x);
        x.iter_mut()
            .zip(reflected)
            .for_each(|(a, b)| *a = 0.5 * (*a + b));
    }

    /// Whether the linear map `apply` commutes with S, to round-off `tolerance` relative
    /// to its size, on a few pseudo-random vectors.
    pub fn commutes_with(&self, apply: impl Fn(&[f64]) -> Vec<f64>, tolerance: f64) -> bool {
        let n = self.image.len();
        (1..=3u64).all(|seed| {
            let x: Vec<f64> = (0..n as u64)
                .map(|i| ((i + 1).wrapping_mul(2_654_435_761 * seed) % 1999) as f64 / 999.5 - 1.0)
                .collect();
            let sax = self.reflect(&apply(&x));
            let asx = apply(&self.reflect(&x));
            let size = sax.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
            sax.iter()
                .zip(&asx)
                .all(|(a, b)| (a - b).abs() <= tolerance * size)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn paper_300() -> Model {
        Model::build(&Scenario::load("paper-300", &[]).unwrap())
    }

    #[test]
    fn the_paper_bridge_is_its_own_mirror_image() {
        let model = paper_300();
        let mirror = Mirror::of(&model).expect("paper-300 is symmetric about X2 = 0");
        let n = model.n_equations;
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        assert_eq!(mirror.reflect(&mirror.reflect(&x)), x, "S² = I");
        // A rib node's u2 goes to the other rib's with the sign changed; the girder spine,
        // on the plane, keeps its u3 and reverses its u2.
        let rib = model.rib_nodes[0][3];
        let image = model.rib_nodes[1][3];
        let (u2, u2_image) = (
            model.equations[rib][1].unwrap(),
            model.equations[image][1].unwrap(),
        );
        let mut e = vec![0.0; n];
        e[u2_image] = 1.0;
        assert_eq!(mirror.reflect(&e)[u2], -1.0);
        let girder = model.girder_nodes[5];
        let (u2, u3) = (
            model.equations[girder][1].unwrap(),
            model.equations[girder][2].unwrap(),
        );
        let mut v = vec![0.0; n];
        (v[u2], v[u3]) = (1.0, 1.0);
        mirror.symmetric_part(&mut v);
        assert_eq!((v[u2], v[u3]), (0.0, 1.0));
    }

    #[test]
    fn a_node_off_its_image_breaks_the_symmetry() {
        let mut model = paper_300();
        let rib = model.rib_nodes[0][3];
        model.nodes[rib].position.x += 0.01;
        assert_eq!(Mirror::of(&model), None);
    }

    #[test]
    fn a_map_that_mixes_the_two_sides_does_not_commute() {
        let model = paper_300();
        let mirror = Mirror::of(&model).unwrap();
        assert!(mirror.commutes_with(|x| x.to_vec(), 1e-12));
        let rib = model.equations[model.rib_nodes[0][3]][2].unwrap();
        let only_one_rib = |x: &[f64]| {
            let mut y = x.to_vec();
            y[rib] *= 2.0;
            y
        };
        assert!(!mirror.commutes_with(only_one_rib, 1e-9));
    }
}
