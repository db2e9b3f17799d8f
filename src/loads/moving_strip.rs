//! The moving strip (paper Appendix eq. A.1-A.5; spec "Moving system"): length L_p, weight
//! p per metre, mass λ = p/g, speed c, eccentricity e, its front at X1 = c t.
//!
//! The force per metre it exerts on the girder, per direction i, is
//! f_i = −λ (g δ_i3 + D²Ū_i/Dt²) − (∂λ/∂t) DŪ_i/Dt with D/Dt = ∂/∂t + c ∂/∂X1,
//! D²Ū/Dt² = ∂²Ū/∂t² + 2c ∂²Ū/∂t∂X1 + c² ∂²Ū/∂X1² and ∂λ/∂t = λc[δ(X1 − ct) − δ(X1 − ct + L_p)],
//! on the track line Ū1 = U1 − Ψ3 e, Ū2 = U2, Ū3 = U3 + Ψ1 e. Moved to the left-hand side
//! with Galerkin test functions N_h and trial functions N_k of Ū (the spec's consistent
//! form of the paper's misprinted eq. A.6; the derivative sits on the trial function):
//!
//! - [M_ns]_hk = ∫ λ N_h N_k dX1 (standard inertia)
//! - [C_ns]_hk = ∫ (∂λ/∂t) N_h N_k dX1 (mass flux) + 2c ∫ λ N_h N_k' dX1 (Coriolis)
//! - [K_ns]_hk = c ∫ (∂λ/∂t) N_h N_k' dX1 (convective flux) + c² ∫ λ N_h N_k'' dX1 (centripetal)
//! - [F_ns]_h = −g ∫ λ N_h^(3) dX1 (gravity)
//!
//! integrated exactly over the loaded part of every girder element (Gauss points on the
//! loaded sub-interval), with the ∂λ/∂t terms as point terms at the front and the tail.

use crate::elements::beam::{Mat12, Vec12};
use crate::elements::shape::{BeamShape, Row12, gauss_01};
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// Which terms of the moving mass are kept; each is its own switch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Terms {
    /// Weight −λ g.
    pub gravity: bool,
    /// Standard inertia −λ ∂²Ū/∂t².
    pub inertia: bool,
    /// Mass flux −(∂λ/∂t) ∂Ū/∂t at the front and the tail.
    pub mass_flux: bool,
    /// Coriolis −2λc ∂²Ū/∂t∂X1.
    pub coriolis: bool,
    /// Centripetal −λc² ∂²Ū/∂X1².
    pub centripetal: bool,
    /// Convective flux −(∂λ/∂t) c ∂Ū/∂X1 at the front and the tail.
    pub convective_flux: bool,
}

impl Terms {
    /// Whether any term beyond the weight is kept: the load then carries a moving mass
    /// (its matrices M_ns, C_ns, K_ns enter the balance).
    pub fn moves_mass(&self) -> bool {
        self.inertia || self.mass_flux || self.coriolis || self.centripetal || self.convective_flux
    }

    /// Whether the moving mass's matrices are symmetric: its inertia n_iᵀ n_i and the
    /// mass flux's point damping n_iᵀ n_i are; the Coriolis n_iᵀ n_i′, centripetal
    /// n_iᵀ n_i″ and convective n_iᵀ n_i′ terms are not (paper Appendix eq. A.6).
    pub fn symmetric(&self) -> bool {
        !(self.coriolis || self.centripetal || self.convective_flux)
    }
}

/// The moving-load models: the paper's three and the consistent moving mass. The serde
/// and command-line names are [`MassModel::name`]'s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
pub enum MassModel {
    /// Moving force: weight only.
    #[serde(rename = "mfm")]
    #[value(name = "mfm")]
    Mfm,
    /// Standard analysis: weight, standard inertia, mass flux.
    #[serde(rename = "sa")]
    #[value(name = "sa")]
    Sa,
    /// The paper's non-standard analysis: all six terms.
    #[serde(rename = "nsa")]
    #[value(name = "nsa")]
    Nsa,
    /// The consistent moving mass (spec "A fourth model"): weight, standard inertia,
    /// Coriolis and centripetal, no ∂λ/∂t terms.
    #[serde(rename = "nsa-c")]
    #[value(name = "nsa-c")]
    NsaC,
}

impl MassModel {
    /// Every model, in the order of the paper (then NSA-C).
    pub const ALL: [MassModel; 4] = [
        MassModel::Mfm,
        MassModel::Sa,
        MassModel::Nsa,
        MassModel::NsaC,
    ];

    /// The terms this model keeps.
    pub fn terms(self) -> Terms {
        let all = Terms {
            gravity: true,
            inertia: true,
            mass_flux: true,
            coriolis: true,
            centripetal: true,
            convective_flux: true,
        };
        match self {
            Self::Mfm => Terms {
                inertia: false,
                mass_flux: false,
                coriolis: false,
                centripetal: false,
                convective_flux: false,
                ..all
            },
            Self::Sa => Terms {
                coriolis: false,
                centripetal: false,
                convective_flux: false,
                ..all
            },
            Self::Nsa => all,
            Self::NsaC => Terms {
                mass_flux: false,
                convective_flux: false,
                ..all
            },
        }
    }

    /// The name used on the command line and in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mfm => "mfm",
            Self::Sa => "sa",
            Self::Nsa => "nsa",
            Self::NsaC => "nsa-c",
        }
    }
}

/// A strip moving along the girder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingStrip {
    /// Weight per metre p, N/m.
    pub weight: f64,
    /// Mass per metre λ_ML = p/g, kg/m.
    pub mass: f64,
    /// Length L_p, m.
    pub length: f64,
    /// Speed c, m/s.
    pub speed: f64,
    /// Eccentricity e, m.
    pub eccentricity: f64,
    /// Which terms act.
    pub terms: Terms,
}

/// One girder element's share of the moving load, in its local axes.
#[derive(Debug, Clone)]
pub struct ElementLoad {
    /// The beam element.
    pub element: usize,
    /// M_ns.
    pub mass: Mat12,
    /// C_ns.
    pub damping: Mat12,
    /// K_ns.
    pub stiffness: Mat12,
    /// F_ns (gravity).
    pub force: Vec12,
}

/// A point mass moving with the load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMass {
    /// X1 of the point, m.
    pub x: f64,
    /// Weight, N.
    pub weight: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Speed, m/s.
    pub speed: f64,
    /// Eccentricity, m.
    pub eccentricity: f64,
}

/// Adds the terms of a point mass on the element (its start at X1 = `x0`, length `l`) to
/// `load`: −m(g + D²Ū/Dt²) with the Hermite interpolation's value, slope and curvature at
/// the point (the consistent moving point mass; Frýba 1999, ch. 6).
pub fn add_point_mass(load: &mut ElementLoad, terms: &Terms, p: PointMass, x0: f64, l: f64) {
    let s = BeamShape::at(((p.x - x0) / l).clamp(0.0, 1.0), l);
    let (n, nx, nxx) = track_rows(&s, p.eccentricity);
    if terms.gravity {
        load.force -= p.weight * n[2];
    }
    for i in 0..3 {
        if terms.inertia {
            load.mass += p.mass * n[i] * n[i].transpose();
        }
        if terms.coriolis {
            load.damping += 2.0 * p.speed * p.mass * n[i] * nx[i].transpose();
        }
        if terms.centripetal {
            load.stiffness += p.speed * p.speed * p.mass * n[i] * nxx[i].transpose();
        }
    }
}

impl ElementLoad {
    /// No load on `element` yet.
    pub fn empty(element: usize) -> Self {
        Self {
            element,
            mass: Mat12::zeros(),
            damping: Mat12::zeros(),
            stiffness: Mat12::zeros(),
            force: Vec12::zeros(),
        }
    }
}

/// The vertical track-line row Ū3 = w + e φ of the deflection `w` and twist `phi` rows
/// ([`BeamShape::deflection_at`]): all a vertical force on the track line loads.
pub fn vertical_track_row(w: &Row12, phi: &Row12, e: f64) -> Row12 {
    w + e * phi
}

/// The three track-line rows Ū1 = u − e v', Ū2 = v, Ū3 = w + e φ and their first and
/// second X1-derivatives, at one point of a girder element.
pub fn track_rows(s: &BeamShape, e: f64) -> ([Row12; 3], [Row12; 3], [Row12; 3]) {
    (
        [s.u - e * s.v_x, s.v, vertical_track_row(&s.w, &s.phi, e)],
        [s.u_x - e * s.v_xx, s.v_x, s.w_x + e * s.phi_x],
        [-e * s.v_xxx, s.v_xx, s.w_xx],
    )
}

/// The strip's vertical inertial force per metre at one point of the deck, split into the
/// parts of D²Ū3/Dt² (module docs): what each term of the moving mass pushes on the girder.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InertialForce {
    /// X1 of the point, m.
    pub x1: f64,
    /// Standard inertia −λ ∂²Ū3/∂t², N/m.
    pub standard: f64,
    /// Coriolis −2λc ∂²Ū3/∂t∂X1, N/m.
    pub coriolis: f64,
    /// Centripetal −λc² ∂²Ū3/∂X1², N/m.
    pub centripetal: f64,
}

impl MovingStrip {
    /// The vertical inertial force per metre at `count` evenly spaced points of the loaded
    /// part of the deck, from the live displacement `u`, velocity `v` and acceleration `a`
    /// (equation vectors). A term that is switched off contributes zero.
    pub fn inertial_forces(
        &self,
        model: &Model,
        [u, v, a]: [&[f64]; 3],
        t: f64,
        count: usize,
    ) -> Vec<InertialForce> {
        let front = self.front(t).min(model.span);
        let tail = (self.front(t) - self.length).max(0.0);
        if front <= tail || count == 0 {
            return Vec::new();
        }
        let (lambda, c, tm) = (self.mass, self.speed, self.terms);
        (0..count)
            .map(|k| {
                let x1 = tail + (front - tail) * (k as f64 + 0.5) / count as f64;
                let (e, xi) = model.girder_element_at(x1);
                let s = BeamShape::at(xi, model.beams[e].length);
                let (n, nx, nxx) = track_rows(&s, self.eccentricity);
                let at = |row: &Row12, q: &[f64]| row.dot(&model.beam_local_displacements(e, q));
                let on = |b: bool| if b { 1.0 } else { 0.0 };
                InertialForce {
                    x1,
                    standard: -on(tm.inertia) * lambda * at(&n[2], a),
                    coriolis: -on(tm.coriolis) * 2.0 * lambda * c * at(&nx[2], v),
                    centripetal: -on(tm.centripetal) * lambda * c * c * at(&nxx[2], u),
                }
            })
            .collect()
    }

    /// X1 of the front at time t.
    pub fn front(&self, t: f64) -> f64 {
        self.speed * t
    }

    /// The loads on every girder element the strip covers at time t (front at c t).
    pub fn element_loads(&self, model: &Model, t: f64) -> Vec<ElementLoad> {
        let front = self.front(t);
        let tail = front - self.length;
        let (lambda, c, e, tm) = (self.mass, self.speed, self.eccentricity, self.terms);
        let span = model.span;
        let point_terms = |x: f64, sign: f64, load: &mut ElementLoad, x0: f64, l: f64| {
            let s = BeamShape::at(((x - x0) / l).clamp(0.0, 1.0), l);
            let (n, nx, _) = track_rows(&s, e);
            for i in 0..3 {
                if tm.mass_flux {
                    load.damping += sign * lambda * c * n[i] * n[i].transpose();
                }
                if tm.convective_flux {
                    load.stiffness += sign * lambda * c * c * n[i] * nx[i].transpose();
                }
            }
        };
        let mut out = Vec::new();
        for &el in &model.girder_elements {
            let b = &model.beams[el];
            let x0 = model.nodes[b.nodes[0]].position.x;
            let l = b.length;
            let (xa, xb) = (
                ((tail - x0) / l).clamp(0.0, 1.0),
                ((front - x0) / l).clamp(0.0, 1.0),
            );
            let front_here = front >= x0 && front < x0 + l && front <= span;
            let tail_here = tail >= x0 && tail < x0 + l && tail >= 0.0;
            if xb <= xa && !front_here && !tail_here {
                continue;
            }
            let mut load = ElementLoad::empty(el);
            let width = xb - xa;
            if width > 0.0 {
                for &(g, w) in gauss_01(4) {
                    let s = BeamShape::at(xa + g * width, l);
                    let (n, nx, nxx) = track_rows(&s, e);
                    let dx = w * width * l;
                    if tm.gravity {
                        load.force -= dx * self.weight * n[2];
                    }
                    for i in 0..3 {
                        if tm.inertia {
                            load.mass += dx * lambda * n[i] * n[i].transpose();
                        }
                        if tm.coriolis {
                            load.damping += dx * 2.0 * c * lambda * n[i] * nx[i].transpose();
                        }
                        if tm.centripetal {
                            load.stiffness += dx * c * c * lambda * n[i] * nxx[i].transpose();
                        }
                    }
                }
            }
            if front_here {
                point_terms(front, 1.0, &mut load, x0, l);
            }
            if tail_here {
                point_terms(tail, -1.0, &mut load, x0, l);
            }
            out.push(load);
        }
        out
    }
}
