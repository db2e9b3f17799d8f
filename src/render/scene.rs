//! A scene: the triangles of one frame of the 3D view and the legend that reads them.
//! The members have their bodies: the girder as a deck of its width B with the track on
//! it, the arch ribs and the struts as boxes, the hangers as thin cylinders, all deformed
//! with their shape functions and coloured by a quantity; the undeformed bridge as a faint
//! ghost behind; the supports and the arch knuckles; the load as what it is (the strip
//! as a loaded band on the deck, a train as its vehicles and wheelsets riding on the
//! deformed deck); the comparison's girders and the inertial-force arrows.
//!
//! Sizes the model does not fix are drawn in proportion to the span L (at paper-300's
//! 300 m: deck 3 m deep, ribs 2.5 m × 2.7 m, struts 1.2 m, hangers 0.75 m thick, so that
//! they stay visible in the whole-bridge view); vehicles and the track have their real
//! sizes.

use super::geometry::{FieldState, MemberField, Quantity, SegmentKind, diverging, sequential};
use super::mesh::{End, MeshVertex, Section, prism};
use crate::loads::trains::{Train, VehicleKind};
use glam::Vec3;

/// How the deformed members are coloured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Colouring<'a> {
    /// By a member quantity of the state.
    Quantity(Quantity),
    /// By the size of the displacement (mode shapes), 0..1 of the largest.
    Displacement,
    /// By the running DAF of each hanger (index = hanger), others grey.
    HangerDaf(&'a [f64]),
}

/// Which colour map a legend uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourMap {
    /// Blue (negative) – grey – red (positive), symmetric about zero.
    Diverging,
    /// Dark blue – teal – yellow from `min` to `max`.
    Sequential,
}

/// The colour legend: what the colours mean in physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct Legend {
    /// Quantity and unit.
    pub label: String,
    /// Value at the low end, in the label's unit.
    pub min: f64,
    /// Value at the high end, in the label's unit.
    pub max: f64,
    /// The map.
    pub map: ColourMap,
}

impl Legend {
    /// The sRGB colour of a value in the legend's unit.
    pub fn colour(&self, value: f64) -> [f32; 3] {
        match self.map {
            ColourMap::Diverging => {
                let m = self.max.abs().max(self.min.abs());
                diverging(if m > 0.0 { value / m } else { 0.0 })
            }
            ColourMap::Sequential => {
                let d = self.max - self.min;
                sequential(if d > 0.0 { (value - self.min) / d } else { 0.0 })
            }
        }
    }
}

/// The load on the deck.
#[derive(Debug, Clone, Copy)]
pub enum DeckLoad<'a> {
    /// The uniform strip: its front X1 and length L_p, m.
    Strip {
        /// X1 of the front, m.
        front: f64,
        /// Length L_p, m.
        length: f64,
    },
    /// A train: its front (first axle) at X1 = `front`, m.
    Train {
        /// X1 of the first axle, m.
        front: f64,
        /// The axles and vehicles.
        train: &'a Train,
    },
}

/// One comparison girder: a state drawn in a single colour.
#[derive(Debug, Clone, Copy)]
pub struct Overlay<'a> {
    /// The state.
    pub state: &'a FieldState,
    /// sRGB colour.
    pub colour: [f32; 3],
}

/// A vertical force per metre drawn as an arrow standing on the deformed deck (pointing
/// down onto it for a downward force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arrow {
    /// Station X1, m.
    pub x1: f64,
    /// Across the deck X2, m.
    pub lateral: f64,
    /// Drawn length, m (positive up).
    pub length: f64,
    /// sRGB colour.
    pub colour: [f32; 3],
}

/// Everything a frame of the 3D view shows.
#[derive(Debug, Clone, Copy)]
pub struct SceneInput<'a> {
    /// The sampled members.
    pub field: &'a MemberField,
    /// The current state (None: the undeformed bridge only).
    pub state: Option<&'a FieldState>,
    /// Displacement scale factor.
    pub exaggeration: f64,
    /// Colouring of the deformed members.
    pub colouring: Colouring<'a>,
    /// Draw the undeformed shape as a faint ghost.
    pub ghost: bool,
    /// X2 of the track (the load's eccentricity e), m.
    pub track: f64,
    /// The load, if any.
    pub load: Option<DeckLoad<'a>>,
    /// Comparison girders.
    pub overlays: &'a [Overlay<'a>],
    /// Arrows (the strip's inertial forces).
    pub arrows: &'a [Arrow],
}

/// The triangles of a frame: the ghost's first (drawn without writing depth, so the
/// bridge in front of it hides it), then the rest.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Frame {
    /// Every vertex, three per triangle.
    pub vertices: Vec<MeshVertex>,
    /// How many of the first vertices are the ghost's.
    pub ghost: usize,
}

const GHOST: [f32; 4] = [0.62, 0.66, 0.72, 0.22];
const UNDEFORMED: [f32; 4] = [0.62, 0.66, 0.72, 1.0];
const STRIP: [f32; 4] = [0.95, 0.55, 0.05, 1.0];
const TRACK: [f32; 4] = [0.36, 0.33, 0.30, 1.0];
const CONCRETE: [f32; 4] = [0.58, 0.57, 0.54, 1.0];
const KNUCKLE: [f32; 4] = [0.36, 0.40, 0.46, 1.0];
const WHEEL: [f32; 4] = [0.16, 0.16, 0.18, 1.0];

/// Width of the track (ballast and sleepers), m.
pub const TRACK_WIDTH: f64 = 4.5;
/// Height of the track above the deck's top, m.
pub const TRACK_HEIGHT: f64 = 0.5;
/// Length of the approach track drawn beyond each abutment, as a fraction of L.
const APPROACH: f64 = 0.15;

/// Member body sizes in proportion to the span (module documentation).
struct Bodies {
    deck_depth: f32,
    rib: Section,
    strut: Section,
    hanger: Section,
}

impl Bodies {
    fn of(field: &MemberField) -> Self {
        let l = field.span as f32;
        Self {
            deck_depth: l / 100.0,
            rib: Section::Box {
                width: l / 120.0,
                height: l / 110.0,
            },
            strut: Section::Box {
                width: l / 250.0,
                height: l / 250.0,
            },
            hanger: Section::Round {
                radius: l / 800.0,
                sides: 6,
            },
        }
    }
}

fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() { v } else { 0.0 }
}

fn vec3(p: [f64; 3]) -> Vec3 {
    Vec3::new(
        finite_or_zero(p[0]) as f32,
        finite_or_zero(p[1]) as f32,
        finite_or_zero(p[2]) as f32,
    )
}

/// A deformed state with its exaggeration (None: the undeformed bridge).
#[derive(Clone, Copy)]
struct Deformed<'a> {
    field: &'a MemberField,
    state: Option<&'a FieldState>,
    scale: f64,
}

impl Deformed<'_> {
    fn sample(&self, i: usize) -> Vec3 {
        let base = vec3(self.field.base(i));
        match self.state {
            Some(s) => {
                let d = s.displacement.get(i).copied().unwrap_or([0.0; 3]);
                base + self.scale as f32 * vec3(d)
            }
            None => base,
        }
    }

    fn rotation(&self, i: usize) -> Vec3 {
        self.state.map_or(Vec3::ZERO, |s| {
            self.scale as f32 * vec3(s.rotation.get(i).copied().unwrap_or([0.0; 3]))
        })
    }

    /// The deck's top at station `x1`, `lateral` across it and `lift` above it, with the
    /// deck's lateral direction there (the section turns with the girder's twist, as the
    /// hangers' rigid arms do).
    fn deck(&self, x1: f64, lateral: f64, lift: f64) -> (Vec3, Vec3) {
        let (d, r) = match self.state {
            Some(s) => {
                let (d, r) = self.field.girder_at(s, x1);
                (self.scale as f32 * vec3(d), self.scale as f32 * vec3(r))
            }
            None => (Vec3::ZERO, Vec3::ZERO),
        };
        let across = (Vec3::Y + r.cross(Vec3::Y)).normalize_or(Vec3::Y);
        let up = Vec3::Z + r.cross(Vec3::Z);
        let p = Vec3::new(x1 as f32, 0.0, 0.0) + d + across * lateral as f32 + up * lift as f32;
        (p, across)
    }
}

/// An end whose section has u `across` and v square to it and to `along`.
fn end_across(centre: Vec3, along: Vec3, across: Vec3, colour: [f32; 4]) -> End {
    let t = along.normalize_or(Vec3::X);
    End {
        centre,
        u: across,
        v: t.cross(across).normalize_or(Vec3::Z),
        colour,
    }
}

/// Every member as its body; `colour` gives each sample's colour.
fn members(
    out: &mut Vec<MeshVertex>,
    bodies: &Bodies,
    shape: Deformed<'_>,
    colour: impl Fn(usize) -> [f32; 4],
) {
    let field = shape.field;
    for s in &field.segments {
        let (a, b) = (shape.sample(s.from), shape.sample(s.to));
        let along = b - a;
        let (ca, cb) = (colour(s.from), colour(s.to));
        let (section, ea, eb) = match s.kind {
            SegmentKind::Girder => {
                // The deck: B wide, its top on the girder's axis.
                let across = |i: usize| {
                    let r = shape.rotation(i);
                    (Vec3::Y + r.cross(Vec3::Y)).normalize_or(Vec3::Y)
                };
                let ea = end_across(a, along, across(s.from), ca);
                let eb = end_across(b, along, across(s.to), cb);
                let down = |e: End| End {
                    centre: e.centre - e.v * (0.5 * bodies.deck_depth),
                    ..e
                };
                let section = Section::Box {
                    width: field.width as f32,
                    height: bodies.deck_depth,
                };
                (section, down(ea), down(eb))
            }
            SegmentKind::Rib | SegmentKind::Strut | SegmentKind::Hanger => {
                let section = match s.kind {
                    SegmentKind::Rib => bodies.rib,
                    SegmentKind::Strut => bodies.strut,
                    _ => bodies.hanger,
                };
                (
                    section,
                    End::across(a, along, ca),
                    End::across(b, along, cb),
                )
            }
        };
        prism(out, section, &ea, &eb, false);
    }
}

/// A band `width` wide and `height` tall on the deck along X1 from `from` to `to`,
/// following the deformed deck through every girder station between.
#[allow(clippy::too_many_arguments)]
fn band(
    out: &mut Vec<MeshVertex>,
    shape: Deformed<'_>,
    from: f64,
    to: f64,
    lateral: f64,
    lift: f64,
    section: Section,
    colour: [f32; 4],
) {
    if to <= from {
        return;
    }
    let inner = shape
        .field
        .girder_stations()
        .filter(|&x| x > from && x < to);
    let xs: Vec<f64> = std::iter::once(from)
        .chain(inner)
        .chain(std::iter::once(to))
        .collect();
    for (k, w) in xs.windows(2).enumerate() {
        let (pa, across_a) = shape.deck(w[0], lateral, lift);
        let (pb, across_b) = shape.deck(w[1], lateral, lift);
        let ea = end_across(pa, pb - pa, across_a, colour);
        let eb = end_across(pb, pb - pa, across_b, colour);
        let caps = k == 0 || k + 2 == xs.len();
        prism(out, section, &ea, &eb, caps);
    }
}

/// The supports (abutment blocks under the girder's ends), the arch knuckles (the ribs'
/// feet on the girder's ends) and the track on the approaches, undeformed.
fn fixtures(out: &mut Vec<MeshVertex>, bodies: &Bodies, field: &MemberField, track: f64) {
    let (l, b) = (field.span as f32, field.width as f32);
    let depth = bodies.deck_depth;
    let block = |out: &mut Vec<MeshVertex>, bottom: Vec3, top: Vec3, section, colour| {
        let a = End::across(bottom, top - bottom, colour);
        let e = End::across(top, top - bottom, colour);
        prism(out, section, &a, &e, true);
    };
    for x in [0.0, l] {
        let abutment = Section::Box {
            width: 0.02 * l,
            height: 1.1 * b,
        };
        block(
            out,
            Vec3::new(x, 0.0, -depth - 0.03 * l),
            Vec3::new(x, 0.0, -depth),
            abutment,
            CONCRETE,
        );
        if field.height > 0.0 {
            for y in [-0.5 * b, 0.5 * b] {
                let knuckle = Section::Box {
                    width: 0.025 * l,
                    height: 0.012 * l,
                };
                block(
                    out,
                    Vec3::new(x, y, -depth),
                    Vec3::new(x, y, 0.012 * l),
                    knuckle,
                    KNUCKLE,
                );
            }
        }
    }
    let span = field.span;
    let still = Deformed {
        field,
        state: None,
        scale: 0.0,
    };
    let approach = APPROACH * span;
    let embankment = Section::Box {
        width: 2.0 * TRACK_WIDTH as f32,
        height: depth,
    };
    for (from, to) in [(-approach, 0.0), (span, span + approach)] {
        band(
            out,
            still,
            from,
            to,
            track,
            -0.5 * f64::from(depth),
            embankment,
            CONCRETE,
        );
    }
}

/// The track on the deck and its approaches.
fn track_band(out: &mut Vec<MeshVertex>, shape: Deformed<'_>, track: f64) {
    let span = shape.field.span;
    let section = Section::Box {
        width: TRACK_WIDTH as f32,
        height: TRACK_HEIGHT as f32,
    };
    let a = APPROACH * span;
    for (from, to) in [(-a, 0.0), (0.0, span), (span, span + a)] {
        band(
            out,
            shape,
            from,
            to,
            track,
            0.5 * TRACK_HEIGHT,
            section,
            TRACK,
        );
    }
}

/// The colour, height above the track and body height of a vehicle, m.
fn vehicle_look(kind: VehicleKind) -> ([f32; 4], f64, f64) {
    match kind {
        VehicleKind::PowerCar => ([0.16, 0.52, 0.36, 1.0], 1.1, 3.4),
        VehicleKind::Coach => ([0.88, 0.88, 0.84, 1.0], 1.1, 3.2),
        VehicleKind::Locomotive => ([0.45, 0.27, 0.60, 1.0], 1.1, 3.6),
        VehicleKind::Distributed => (STRIP, 0.0, 0.8),
    }
}

/// The load on the deck: the strip as a loaded band, a train as its vehicles (rigid boxes
/// whose ends ride on the deformed deck) and its wheelsets at the axles' positions.
fn load_on_deck(out: &mut Vec<MeshVertex>, shape: Deformed<'_>, track: f64, load: DeckLoad<'_>) {
    let span = shape.field.span;
    let (lo, hi) = (-APPROACH * span, (1.0 + APPROACH) * span);
    match load {
        DeckLoad::Strip { front, length } => {
            // Wider than the track, so that the load reads as a band on the deck.
            let section = Section::Box {
                width: (0.4 * shape.field.width).max(TRACK_WIDTH) as f32,
                height: 1.0,
            };
            let (tail, head) = ((front - length).max(0.0), front.min(span));
            band(
                out,
                shape,
                tail,
                head,
                track,
                TRACK_HEIGHT + 0.5,
                section,
                STRIP,
            );
        }
        DeckLoad::Train { front, train } => {
            let mut distributed = Vec::new();
            for v in &train.vehicles {
                let (colour, lift, height) = vehicle_look(v.kind);
                // Bodies a little shorter than their share, so coaches read apart.
                let gap = if v.kind == VehicleKind::Distributed {
                    0.0
                } else {
                    0.5
                };
                let (rear, head) = (front - v.rear + gap, front - v.front - gap);
                if v.kind == VehicleKind::Distributed {
                    distributed.push((rear, head));
                }
                let (rear, head) = (rear.max(lo), head.min(hi));
                if head <= rear {
                    continue;
                }
                let z = TRACK_HEIGHT + lift + 0.5 * height;
                let (pr, across_r) = shape.deck(rear, track, z);
                let (ph, across_h) = shape.deck(head, track, z);
                let width = if v.kind == VehicleKind::Distributed {
                    TRACK_WIDTH
                } else {
                    2.9
                };
                let section = Section::Box {
                    width: width as f32,
                    height: height as f32,
                };
                let er = end_across(pr, ph - pr, across_r, colour);
                let eh = end_across(ph, ph - pr, across_h, colour);
                prism(out, section, &er, &eh, true);
            }
            let wheel = Section::Round {
                radius: 0.46,
                sides: 8,
            };
            for a in &train.axles {
                let x = front - a.position;
                let lumped = distributed.iter().any(|(r, h)| (*r..=*h).contains(&x));
                if lumped || !(lo..=hi).contains(&x) {
                    continue;
                }
                let (p0, _) = shape.deck(x, track - 0.75, TRACK_HEIGHT + 0.46);
                let (p1, _) = shape.deck(x, track + 0.75, TRACK_HEIGHT + 0.46);
                let e0 = End::across(p0, p1 - p0, WHEEL);
                let e1 = End::across(p1, p1 - p0, WHEEL);
                prism(out, wheel, &e0, &e1, true);
            }
        }
    }
}

/// An arrow standing on the deck: a square shaft and a cone for its head.
fn arrow(out: &mut Vec<MeshVertex>, shape: Deformed<'_>, a: &Arrow) {
    let len = a.length;
    if !(len.is_finite() && len.abs() > 1e-3) {
        return;
    }
    let c = [a.colour[0], a.colour[1], a.colour[2], 1.0];
    let (surface, _) = shape.deck(a.x1, a.lateral, TRACK_HEIGHT);
    let up = Vec3::Z * len.abs() as f32;
    // Up: from the deck to above it; down: from above onto the deck.
    let (tail, tip) = if len > 0.0 {
        (surface, surface + up)
    } else {
        (surface + up, surface)
    };
    let dir = (tip - tail).normalize_or(Vec3::Z);
    let head = (0.35 * len.abs()).min(4.0) as f32;
    let neck = tip - dir * head;
    let shaft = Section::Box {
        width: 0.5,
        height: 0.5,
    };
    prism(
        out,
        shaft,
        &End::across(tail, dir, c),
        &End::across(neck, dir, c),
        true,
    );
    let cone = Section::Round {
        radius: 1.2,
        sides: 6,
    };
    let base = End::across(neck, dir, c);
    let point = End {
        centre: tip,
        u: Vec3::ZERO,
        v: Vec3::ZERO,
        ..base
    };
    prism(out, cone, &base, &point, true);
}

/// Builds the legend for a colouring of a state.
pub fn legend(input: &SceneInput<'_>) -> Option<Legend> {
    let state = input.state?;
    let field = input.field;
    let kn = |v: f64| v / 1e3;
    match input.colouring {
        Colouring::Quantity(q) => {
            let values = (0..field.len()).filter_map(|i| quantity_value(field, state, q, i));
            let m = values.fold(0.0f64, |m, v| m.max(finite_or_zero(v).abs()));
            Some(Legend {
                label: q.label().to_string(),
                min: -kn(m),
                max: kn(m),
                map: ColourMap::Diverging,
            })
        }
        Colouring::Displacement => Some(Legend {
            label: "displacement / largest [-]".into(),
            min: 0.0,
            max: 1.0,
            map: ColourMap::Sequential,
        }),
        Colouring::HangerDaf(dafs) => {
            let hi = dafs
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(1.0f64, f64::max);
            Some(Legend {
                label: Quantity::Daf.label().to_string(),
                min: 1.0,
                max: hi.max(1.01),
                map: ColourMap::Sequential,
            })
        }
    }
}

/// A sample's value of a quantity in SI units, or None where the quantity does not apply.
fn quantity_value(field: &MemberField, state: &FieldState, q: Quantity, i: usize) -> Option<f64> {
    let hanger = field.hanger_of(i).is_some();
    match q {
        Quantity::AxialForce => state.axial.get(i).copied(),
        Quantity::BendingMoment => (!hanger).then(|| state.moment.get(i).copied()).flatten(),
        Quantity::HangerForce => hanger.then(|| state.axial.get(i).copied()).flatten(),
        Quantity::Daf => None,
    }
}

/// The triangles of a frame and its legend.
pub fn build(input: &SceneInput<'_>) -> (Frame, Option<Legend>) {
    let field = input.field;
    let bodies = Bodies::of(field);
    let mut out = Vec::with_capacity(field.segments.len() * 60);
    let legend = legend(input);
    let still = Deformed {
        field,
        state: None,
        scale: 0.0,
    };
    if input.ghost && input.state.is_some() {
        members(&mut out, &bodies, still, |_| GHOST);
    }
    let ghost = out.len();
    fixtures(&mut out, &bodies, field, input.track);
    let scale = finite_or_zero(input.exaggeration);
    let shape = match input.state {
        None => {
            members(&mut out, &bodies, still, |_| UNDEFORMED);
            still
        }
        Some(state) => {
            let shape = Deformed {
                field,
                state: Some(state),
                scale,
            };
            let colour = member_colours(input, state, legend.as_ref());
            members(&mut out, &bodies, shape, colour);
            shape
        }
    };
    track_band(&mut out, shape, input.track);
    // The comparison's girders: tubes over the deck, side by side across it.
    for (k, o) in input.overlays.iter().enumerate() {
        let c = [o.colour[0], o.colour[1], o.colour[2], 1.0];
        let other = Deformed {
            field,
            state: Some(o.state),
            scale,
        };
        let lateral = -0.4 * field.width + 0.16 * field.width * k as f64;
        let tube = Section::Round {
            radius: (field.span / 400.0) as f32,
            sides: 6,
        };
        band(&mut out, other, 0.0, field.span, lateral, 3.0, tube, c);
    }
    if let Some(load) = input.load {
        load_on_deck(&mut out, shape, input.track, load);
    }
    for a in input.arrows {
        arrow(&mut out, shape, a);
    }
    (
        Frame {
            vertices: out,
            ghost,
        },
        legend,
    )
}

/// Each sample's colour in the input's colouring.
fn member_colours<'a>(
    input: &'a SceneInput<'a>,
    state: &'a FieldState,
    legend: Option<&'a Legend>,
) -> impl Fn(usize) -> [f32; 4] + 'a {
    let field = input.field;
    let largest = state
        .displacement
        .iter()
        .map(|d| finite_or_zero((d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()))
        .fold(0.0, f64::max);
    let grey = [0.55, 0.57, 0.60];
    move |i: usize| -> [f32; 4] {
        let rgb = match (input.colouring, legend) {
            (Colouring::Quantity(q), Some(l)) => match quantity_value(field, state, q, i) {
                Some(v) => l.colour(v / 1e3),
                None => grey,
            },
            (Colouring::Displacement, Some(l)) => {
                let d = state.displacement.get(i).copied().unwrap_or([0.0; 3]);
                let m = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                l.colour(if largest > 0.0 { m / largest } else { 0.0 })
            }
            (Colouring::HangerDaf(dafs), Some(l)) => match field.hanger_of(i) {
                Some(h) => l.colour(dafs.get(h).copied().unwrap_or(1.0)),
                None => grey,
            },
            _ => grey,
        };
        [rgb[0], rgb[1], rgb[2], 1.0]
    }
}
