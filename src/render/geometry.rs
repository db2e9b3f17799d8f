//! Vertices from the model and a displacement vector: every beam element is sampled at
//! points inside it and deformed with its own shape functions (linear axial, Hermite cubic
//! bending, [`crate::elements::shape::BeamShape`]), not with a chord between its nodes;
//! cable elements are two-node bars, so their chord is exact.
//!
//! The fixed part (sample positions, shape rows, dead-state values) is built once per
//! bridge in [`MemberField::new`]; a displacement vector then gives the samples'
//! displacements and member values in [`MemberField::evaluate`].

use crate::elements::beam;
use crate::elements::shape::BeamShape;
use crate::model::{Member, Model};
use nalgebra::Vector3;

/// The most sub-segments drawn inside a beam element.
pub const SAMPLES_PER_BEAM: usize = 4;

/// The longest sub-segment drawn, as a fraction of the span: a beam element is cut into
/// as many sub-segments (1 to [`SAMPLES_PER_BEAM`]) as keep each one at most this long.
/// A 160th of the span is under 6 px across a 880 px view of the whole bridge, where the
/// cubic's deviation from its chord inside a sub-segment is below a pixel.
pub const LONGEST_SEGMENT: f64 = 1.0 / 160.0;

/// Sub-segments drawn inside a beam element `length` long on a bridge of `span`.
fn segments_in(length: f64, span: f64) -> usize {
    let pieces = (length / (LONGEST_SEGMENT * span)).ceil();
    if pieces.is_finite() {
        (pieces as usize).clamp(1, SAMPLES_PER_BEAM)
    } else {
        SAMPLES_PER_BEAM
    }
}

/// Which kind of member a segment belongs to (for widths and colour rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// Girder.
    Girder,
    /// Arch rib.
    Rib,
    /// Bracing strut.
    Strut,
    /// Hanger (cable).
    Hanger,
}

impl SegmentKind {
    fn of(member: Member) -> Self {
        match member {
            Member::Girder => Self::Girder,
            Member::Rib(_) => Self::Rib,
            Member::Strut => Self::Strut,
            Member::Hanger(_) => Self::Hanger,
        }
    }
}

/// A segment between two samples.
#[derive(Debug, Clone, Copy)]
pub struct Segment {
    /// First sample.
    pub from: usize,
    /// Second sample.
    pub to: usize,
    /// Member kind.
    pub kind: SegmentKind,
}

#[derive(Debug, Clone)]
enum SampleSource {
    /// A point inside beam element `element` at ξ.
    Beam {
        element: usize,
        shape: Box<BeamShape>,
    },
    /// End `end` of cable element `element`.
    Cable { element: usize, end: usize },
}

#[derive(Debug, Clone)]
struct Sample {
    base: Vector3<f64>,
    source: SampleSource,
}

/// The member quantity that colours the bridge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Axial force N of every member (tension positive), kN.
    AxialForce,
    /// Vertical bending moment M2 of the beams (EI w''), kN m.
    BendingMoment,
    /// Axial force of the hangers only, kN.
    HangerForce,
    /// The running dynamic amplification of the hanger forces, −.
    Daf,
}

impl Quantity {
    /// Every quantity, in the order of the selector.
    pub const ALL: [Self; 4] = [
        Self::AxialForce,
        Self::BendingMoment,
        Self::HangerForce,
        Self::Daf,
    ];

    /// Label with its unit.
    pub fn label(self) -> &'static str {
        match self {
            Self::AxialForce => "axial force N [kN]",
            Self::BendingMoment => "bending moment M2 [kN m]",
            Self::HangerForce => "hanger force N [kN]",
            Self::Daf => "DAF so far (hangers) [-]",
        }
    }
}

/// Displacements and values of every sample at one state.
#[derive(Debug, Clone, Default)]
pub struct FieldState {
    /// Displacement of every sample relative to the dead state, m.
    pub displacement: Vec<[f64; 3]>,
    /// Axial force at every sample (total state), N.
    pub axial: Vec<f64>,
    /// Bending moment M2 at every sample (beams; total state), N m.
    pub moment: Vec<f64>,
    /// Rotation vector of every sample relative to the dead state (beams: the twist φ
    /// and the slopes of their shape functions, global axes; cables: zero), rad.
    pub rotation: Vec<[f64; 3]>,
}

impl FieldState {
    /// The state a fraction `t` (0..1) of the way from `a` to `b`, written into `self`
    /// (the drawn state between two solver steps).
    pub fn lerp_into(&mut self, a: &Self, b: &Self, t: f64) {
        let mix = |x: f64, y: f64| x + (y - x) * t;
        let mix3 = |x: &[f64; 3], y: &[f64; 3]| [0, 1, 2].map(|c| mix(x[c], y[c]));
        self.displacement.clear();
        self.displacement.extend(
            a.displacement
                .iter()
                .zip(&b.displacement)
                .map(|(x, y)| mix3(x, y)),
        );
        self.rotation.clear();
        self.rotation
            .extend(a.rotation.iter().zip(&b.rotation).map(|(x, y)| mix3(x, y)));
        self.axial.clear();
        self.axial
            .extend(a.axial.iter().zip(&b.axial).map(|(x, y)| mix(*x, *y)));
        self.moment.clear();
        self.moment
            .extend(a.moment.iter().zip(&b.moment).map(|(x, y)| mix(*x, *y)));
    }
}

/// The sampled members of a model.
#[derive(Debug, Clone)]
pub struct MemberField {
    samples: Vec<Sample>,
    /// Segments between samples.
    pub segments: Vec<Segment>,
    /// The local displacements of every beam element in the dead state.
    dead_local: Vec<beam::Vec12>,
    /// Hanger index of every sample (cables only).
    hanger_of: Vec<Option<usize>>,
    /// Along-span X1 range, m.
    pub span: f64,
    /// Highest X3 of the model, m.
    pub height: f64,
    /// Deck width B: the distance between the arch planes (a twentieth of the span for a
    /// model without ribs), m.
    pub width: f64,
    /// The girder's samples by ascending X1, one per station.
    girder_line: Vec<usize>,
}

impl MemberField {
    /// Samples the model's members; `q_dead` is the dead-load state's equation vector.
    pub fn new(model: &Model, q_dead: &[f64]) -> Self {
        let mut samples = Vec::new();
        let mut segments = Vec::new();
        let mut hanger_of = Vec::new();
        for (e, el) in model.beams.iter().enumerate() {
            let (a, b) = (
                model.nodes[el.nodes[0]].position,
                model.nodes[el.nodes[1]].position,
            );
            let first = samples.len();
            let pieces = segments_in(el.length, model.span);
            for k in 0..=pieces {
                let xi = k as f64 / pieces as f64;
                samples.push(Sample {
                    base: a + (b - a) * xi,
                    source: SampleSource::Beam {
                        element: e,
                        shape: Box::new(BeamShape::at(xi, el.length)),
                    },
                });
                hanger_of.push(None);
            }
            let kind = SegmentKind::of(el.member);
            segments.extend((0..pieces).map(|k| Segment {
                from: first + k,
                to: first + k + 1,
                kind,
            }));
        }
        for (e, el) in model.cables.iter().enumerate() {
            let first = samples.len();
            for end in 0..2 {
                samples.push(Sample {
                    base: model.nodes[el.nodes[end]].position,
                    source: SampleSource::Cable { element: e, end },
                });
                hanger_of.push(Some(el.hanger));
            }
            segments.push(Segment {
                from: first,
                to: first + 1,
                kind: SegmentKind::Hanger,
            });
        }
        let dead_local = (0..model.beams.len())
            .map(|e| model.beam_local_displacements(e, q_dead))
            .collect();
        let height = model.nodes.iter().map(|n| n.position.z).fold(0.0, f64::max);
        let half = model
            .rib_nodes
            .iter()
            .flatten()
            .map(|&n| model.nodes[n].position.y.abs())
            .fold(0.0, f64::max);
        let width = if half > 0.0 {
            2.0 * half
        } else {
            model.span / 20.0
        };
        let mut girder_line: Vec<usize> = segments
            .iter()
            .filter(|s| s.kind == SegmentKind::Girder)
            .flat_map(|s| [s.from, s.to])
            .collect();
        girder_line.sort_by(|&a, &b| samples[a].base.x.total_cmp(&samples[b].base.x));
        girder_line.dedup_by(|a, b| (samples[*a].base.x - samples[*b].base.x).abs() < 1e-9);
        Self {
            samples,
            segments,
            dead_local,
            hanger_of,
            span: model.span,
            height,
            width,
            girder_line,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Undeformed position of a sample, m.
    pub fn base(&self, sample: usize) -> [f64; 3] {
        let p = self.samples[sample].base;
        [p.x, p.y, p.z]
    }

    /// The hanger a sample belongs to, if any.
    pub fn hanger_of(&self, sample: usize) -> Option<usize> {
        self.hanger_of[sample]
    }

    /// X1 of the girder's samples, ascending, m.
    pub fn girder_stations(&self) -> impl Iterator<Item = f64> + '_ {
        self.girder_line.iter().map(|&i| self.samples[i].base.x)
    }

    /// The girder's displacement and rotation at X1 = `x1` in `state`, linear between its
    /// samples; zero off the span (the track on the abutments), m and rad.
    pub fn girder_at(&self, state: &FieldState, x1: f64) -> ([f64; 3], [f64; 3]) {
        let line = &self.girder_line;
        let x = |k: usize| self.samples[line[k]].base.x;
        if line.len() < 2 || !(x(0)..=x(line.len() - 1)).contains(&x1) {
            return ([0.0; 3], [0.0; 3]);
        }
        let k = line
            .partition_point(|&i| self.samples[i].base.x <= x1)
            .clamp(1, line.len() - 1);
        let (x0, x1s) = (x(k - 1), x(k));
        let t = if x1s > x0 {
            (x1 - x0) / (x1s - x0)
        } else {
            0.0
        };
        let lerp = |v: &[[f64; 3]]| {
            let (a, b) = (
                v.get(line[k - 1]).copied().unwrap_or([0.0; 3]),
                v.get(line[k]).copied().unwrap_or([0.0; 3]),
            );
            [0, 1, 2].map(|c| a[c] + (b[c] - a[c]) * t)
        };
        (lerp(&state.displacement), lerp(&state.rotation))
    }

    /// Sample displacements for the equation vector `q` (relative to the dead state) and,
    /// where `forces` is given (axial force of every beam and cable element in the total
    /// state), the member values.
    pub fn evaluate(
        &self,
        model: &Model,
        q: &[f64],
        forces: Option<(&[f64], &[f64])>,
    ) -> FieldState {
        let n = self.samples.len();
        let mut out = FieldState {
            displacement: Vec::with_capacity(n),
            axial: Vec::with_capacity(n),
            moment: Vec::with_capacity(n),
            rotation: Vec::with_capacity(n),
        };
        let mut local_cache: Option<(usize, beam::Vec12)> = None;
        let mut cable_cache: Option<(usize, crate::elements::cable::Vec6)> = None;
        for s in &self.samples {
            match &s.source {
                SampleSource::Beam { element, shape } => {
                    let local = match local_cache {
                        Some((e, l)) if e == *element => l,
                        _ => {
                            let l = model.beam_local_displacements(*element, q);
                            local_cache = Some((*element, l));
                            l
                        }
                    };
                    let el = &model.beams[*element];
                    let d_local = Vector3::new(
                        shape.u.dot(&local),
                        shape.v.dot(&local),
                        shape.w.dot(&local),
                    );
                    // Rows of `rotation` are the local axes in global coordinates.
                    let d = el.rotation.transpose() * d_local;
                    out.displacement.push([d.x, d.y, d.z]);
                    // Local rotations: twist φ, −dw/dx about local y, dv/dx about local z.
                    let r_local = Vector3::new(
                        shape.phi.dot(&local),
                        -shape.w_x.dot(&local),
                        shape.v_x.dot(&local),
                    );
                    let r = el.rotation.transpose() * r_local;
                    out.rotation.push([r.x, r.y, r.z]);
                    let total = local + self.dead_local[*element];
                    out.moment
                        .push(el.section.e * el.section.i_y * shape.w_xx.dot(&total));
                    out.axial
                        .push(forces.map_or(0.0, |(beams, _)| beams[*element]));
                }
                SampleSource::Cable { element, end } => {
                    let u = match cable_cache {
                        Some((e, u)) if e == *element => u,
                        _ => {
                            let u = model.cable_displacements(*element, q);
                            cable_cache = Some((*element, u));
                            u
                        }
                    };
                    let k = 3 * end;
                    out.displacement.push([u[k], u[k + 1], u[k + 2]]);
                    out.rotation.push([0.0; 3]);
                    out.moment.push(0.0);
                    out.axial
                        .push(forces.map_or(0.0, |(_, cables)| cables[*element]));
                }
            }
        }
        out
    }
}

/// A diverging colour map for signed values (blue negative, light grey zero, red positive),
/// or a sequential one for `t` in 0..1; sRGB-encoded.
pub fn diverging(t: f64) -> [f32; 3] {
    // t in -1..1.
    let t = if t.is_finite() {
        t.clamp(-1.0, 1.0)
    } else {
        0.0
    } as f32;
    let mid = [0.86, 0.86, 0.86];
    let neg = [0.13, 0.40, 0.85];
    let pos = [0.85, 0.15, 0.12];
    let (end, s) = if t < 0.0 { (neg, -t) } else { (pos, t) };
    [
        mid[0] + (end[0] - mid[0]) * s,
        mid[1] + (end[1] - mid[1]) * s,
        mid[2] + (end[2] - mid[2]) * s,
    ]
}

/// A sequential colour map for `t` in 0..1 (dark blue, teal, yellow), sRGB-encoded.
pub fn sequential(t: f64) -> [f32; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    } as f32;
    let stops = [[0.18, 0.20, 0.55], [0.10, 0.62, 0.60], [0.98, 0.85, 0.15]];
    let x = t * 2.0;
    let (a, b, s) = if x < 1.0 {
        (stops[0], stops[1], x)
    } else {
        (stops[1], stops[2], x - 1.0)
    };
    [
        a[0] + (b[0] - a[0]) * s,
        a[1] + (b[1] - a[1]) * s,
        a[2] + (b[2] - a[2]) * s,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analyses::modal;
    use crate::bridge::prestressed::PrestressedBridge;
    use crate::scenario::Scenario;

    #[test]
    fn samples_follow_the_hermite_shape_not_the_chord() {
        let scenario = Scenario::load("beam", &[]).expect("beam scenario");
        let bridge = PrestressedBridge::new(&scenario).expect("bridge");
        let model = &bridge.model;
        let mode = &modal::modes(&bridge, 1).expect("modes")[0];
        let field = MemberField::new(model, &bridge.dead.solution.q);
        let state = field.evaluate(model, &mode.shape, None);
        // The beam's elements are short enough for SAMPLES_PER_BEAM sub-segments each:
        // samples 0..=SAMPLES_PER_BEAM of the first are its own.
        let first = model.girder_elements[0];
        let el = &model.beams[first];
        assert_eq!(segments_in(el.length, model.span), SAMPLES_PER_BEAM);
        let base = first * (SAMPLES_PER_BEAM + 1);
        let end = model.nodes[el.nodes[1]].position;
        assert!((Vector3::from(field.base(base + SAMPLES_PER_BEAM)) - end).norm() < 1e-9);
        let mid = base + SAMPLES_PER_BEAM / 2;
        let x_mid = field.base(mid)[0];
        let hermite = model.girder_u3_at(&mode.shape, x_mid);
        assert!((state.displacement[mid][2] - hermite).abs() <= 1e-9 * hermite.abs().max(1.0));
        let chord =
            0.5 * (state.displacement[base][2] + state.displacement[base + SAMPLES_PER_BEAM][2]);
        assert!(
            (state.displacement[mid][2] - chord).abs() > 1e-6 * hermite.abs(),
            "the first element's midpoint lies on its chord"
        );
    }

    #[test]
    fn the_deck_edges_follow_the_girder_twist_as_the_hanger_anchors_do() {
        // Rigid arms (paper eq. 7): an anchor at offset r from the spine moves by u + θ × r.
        let scenario = Scenario::load("paper-300", &[]).expect("paper-300");
        let bridge = PrestressedBridge::new(&scenario).expect("bridge");
        let model = &bridge.model;
        let modes = modal::modes(&bridge, 6).expect("modes");
        let field = MemberField::new(model, &bridge.dead.solution.q);
        for mode in &modes {
            let state = field.evaluate(model, &mode.shape, None);
            for h in &model.hangers {
                let (u, r) = field.girder_at(&state, h.x1);
                let arm = Vector3::new(0.0, model.nodes[h.anchor].position.y, 0.0);
                let edge = Vector3::from(u) + Vector3::from(r).cross(&arm);
                let anchor = model.node_displacement(&mode.shape, h.anchor);
                let anchor = Vector3::new(anchor[0], anchor[1], anchor[2]);
                let scale = anchor.norm().max(1e-12);
                assert!(
                    (edge - anchor).norm() <= 1e-6 * scale.max(1.0),
                    "{edge:?} {anchor:?}"
                );
            }
        }
        assert!((field.width - 20.0).abs() < 1e-9, "{}", field.width);
    }

    #[test]
    fn elements_are_cut_into_sub_segments_no_longer_than_a_160th_of_the_span() {
        let scenario = Scenario::load("paper-300", &[]).expect("paper-300");
        let bridge = PrestressedBridge::new(&scenario).expect("bridge");
        let model = &bridge.model;
        let field = MemberField::new(model, &bridge.dead.solution.q);
        let beams: usize = model
            .beams
            .iter()
            .map(|el| segments_in(el.length, model.span))
            .sum();
        assert_eq!(field.segments.len(), beams + model.cables.len());
        for s in field
            .segments
            .iter()
            .filter(|s| s.kind != SegmentKind::Hanger)
        {
            let d = Vector3::from(field.base(s.to)) - Vector3::from(field.base(s.from));
            // The struts (20 m) are the one member at the cap of four.
            let longest = if s.kind == SegmentKind::Strut {
                20.0 / SAMPLES_PER_BEAM as f64
            } else {
                LONGEST_SEGMENT * model.span
            };
            assert!(d.norm() <= longest + 1e-9, "{:?}: {} m", s.kind, d.norm());
        }
        // The ribs' elements (1.2-1.5 m) are drawn whole, the girder's (4.69 m) in three.
        assert_eq!(segments_in(1.4984, 300.0), 1);
        assert_eq!(segments_in(4.6875, 300.0), 3);
        assert_eq!(segments_in(f64::NAN, 300.0), SAMPLES_PER_BEAM);
    }

    #[test]
    fn colour_maps_treat_non_finite_values_as_zero() {
        assert_eq!(diverging(f64::NAN), diverging(0.0));
        assert_eq!(sequential(f64::NAN), sequential(0.0));
    }
}
