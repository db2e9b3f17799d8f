//! Triangle meshes of the 3D view: members and vehicles as prisms (a cross-section swept
//! from one end to the other), with normals for the directional light of
//! `shaders/members.wgsl`.

use glam::{Vec2, Vec3};

/// One vertex of a lit triangle (see `shaders/members.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    /// Position, m.
    pub position: [f32; 3],
    /// Unit normal.
    pub normal: [f32; 3],
    /// Colour, sRGB-encoded RGBA in 0..1.
    pub color: [f32; 4],
}

/// The cross-section a prism sweeps, in its end frame (u across, v up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// A rectangle `width` along u by `height` along v, m, with flat faces.
    Box {
        /// Along u, m.
        width: f32,
        /// Along v, m.
        height: f32,
    },
    /// A circle of `radius`, m, as a polygon of `sides` with smooth normals.
    Round {
        /// Radius, m.
        radius: f32,
        /// Polygon sides (at least 3).
        sides: u32,
    },
}

impl Section {
    /// The faces around the section: for each, its two corners with their normals.
    fn faces(self) -> Vec<[(Vec2, Vec2); 2]> {
        match self {
            Self::Box { width, height } => {
                let (w, h) = (0.5 * width, 0.5 * height);
                let c = [
                    Vec2::new(-w, -h),
                    Vec2::new(w, -h),
                    Vec2::new(w, h),
                    Vec2::new(-w, h),
                ];
                let n = [Vec2::NEG_Y, Vec2::X, Vec2::Y, Vec2::NEG_X];
                (0..4)
                    .map(|k| [(c[k], n[k]), (c[(k + 1) % 4], n[k])])
                    .collect()
            }
            Self::Round { radius, sides } => {
                let sides = sides.max(3);
                let dir = |k: u32| {
                    let a = std::f32::consts::TAU * k as f32 / sides as f32;
                    Vec2::new(a.cos(), a.sin())
                };
                (0..sides)
                    .map(|k| [(dir(k) * radius, dir(k)), (dir(k + 1) * radius, dir(k + 1))])
                    .collect()
            }
        }
    }
}

/// One end of a prism: the centre of its section, the section's axes (u across, v up;
/// their lengths scale the section, so a zero pair makes a point, a cone's tip) and the
/// colour there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct End {
    /// Centre of the section, m.
    pub centre: Vec3,
    /// Section axis u.
    pub u: Vec3,
    /// Section axis v.
    pub v: Vec3,
    /// sRGB colour with alpha.
    pub colour: [f32; 4],
}

impl End {
    /// An end at `centre` whose section lies across the direction `along`, with u
    /// horizontal (the lateral direction of a girder or a rib) and v the upward one; for a
    /// vertical member u is X1.
    pub fn across(centre: Vec3, along: Vec3, colour: [f32; 4]) -> Self {
        let t = along.normalize_or(Vec3::X);
        let u = Vec3::Z.cross(t);
        let u = if u.length_squared() > 1e-4 {
            u.normalize()
        } else {
            (Vec3::X - t * t.x).normalize_or(Vec3::Y)
        };
        Self {
            centre,
            u,
            v: t.cross(u),
            colour,
        }
    }
}

/// Appends a prism of `section` from end `a` to end `b` (with its two end caps if
/// `caps`); a prism with a non-finite corner is skipped, so no NaN reaches the GPU.
pub fn prism(out: &mut Vec<MeshVertex>, section: Section, a: &End, b: &End, caps: bool) {
    let faces = section.faces();
    let at = |e: &End, p: Vec2| e.centre + e.u * p.x + e.v * p.y;
    let all_finite = faces.iter().all(|f| {
        f.iter()
            .all(|(p, _)| at(a, *p).is_finite() && at(b, *p).is_finite())
    });
    if !all_finite {
        return;
    }
    let normal = |e: &End, n: Vec2| (e.u * n.x + e.v * n.y).normalize_or_zero();
    let mut push = |p: Vec3, n: Vec3, c: [f32; 4]| {
        out.push(MeshVertex {
            position: p.to_array(),
            normal: n.to_array(),
            color: c,
        })
    };
    for [(p0, n0), (p1, n1)] in &faces {
        // The normals come from end a where b is a point (a cone's tip).
        let nb = |n: Vec2| {
            let m = normal(b, n);
            if m == Vec3::ZERO { normal(a, n) } else { m }
        };
        let corners = [
            (at(a, *p0), normal(a, *n0), a.colour),
            (at(a, *p1), normal(a, *n1), a.colour),
            (at(b, *p1), nb(*n1), b.colour),
            (at(b, *p0), nb(*n0), b.colour),
        ];
        for k in [0, 1, 2, 0, 2, 3] {
            let (p, n, c) = corners[k];
            push(p, n, c);
        }
    }
    if caps {
        let axis = (b.centre - a.centre).normalize_or(Vec3::X);
        for (e, n, reversed) in [(a, -axis, true), (b, axis, false)] {
            let ring: Vec<Vec3> = faces.iter().map(|f| at(e, f[0].0)).collect();
            for k in 1..ring.len().saturating_sub(1) {
                // The ring turns anticlockwise about the axis: reversed at end a, so that
                // both caps face outwards (the sides are anticlockwise seen from outside).
                let fan = if reversed {
                    [ring[0], ring[k + 1], ring[k]]
                } else {
                    [ring[0], ring[k], ring[k + 1]]
                };
                for p in fan {
                    push(p, n, e.colour);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every triangle is anticlockwise seen from outside (the side its normals point to),
    /// so the view's pipeline can cull the back faces.
    fn assert_faces_outwards(out: &[MeshVertex]) {
        for t in out.chunks(3) {
            let p = [0, 1, 2].map(|k| Vec3::from(t[k].position));
            let facing = (p[1] - p[0]).cross(p[2] - p[0]);
            let n: Vec3 = t.iter().map(|v| Vec3::from(v.normal)).sum();
            // Degenerate triangles (a cone's tip) face nowhere.
            assert!(facing.length() < 1e-9 || facing.dot(n) > 0.0, "{p:?}");
        }
    }

    #[test]
    fn round_prisms_and_cones_face_outwards() {
        let c = [1.0; 4];
        let a = End::across(Vec3::ZERO, Vec3::new(1.0, 0.3, 0.2), c);
        let b = End::across(Vec3::new(4.0, 1.2, 0.8), Vec3::new(1.0, 0.3, 0.2), c);
        let tip = End {
            u: Vec3::ZERO,
            v: Vec3::ZERO,
            ..b
        };
        let round = Section::Round {
            radius: 0.5,
            sides: 8,
        };
        let mut out = Vec::new();
        prism(&mut out, round, &a, &b, true);
        prism(&mut out, round, &a, &tip, true);
        assert_faces_outwards(&out);
    }

    #[test]
    fn a_box_prism_has_four_faces_and_two_caps_with_outward_normals() {
        let mut out = Vec::new();
        let c = [1.0; 4];
        let a = End::across(Vec3::ZERO, Vec3::X, c);
        let b = End::across(Vec3::new(10.0, 0.0, 0.0), Vec3::X, c);
        let section = Section::Box {
            width: 2.0,
            height: 1.0,
        };
        prism(&mut out, section, &a, &b, true);
        assert_eq!(out.len(), 4 * 6 + 2 * 2 * 3);
        for v in &out {
            let p = Vec3::from(v.position);
            let n = Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-6);
            // Outward: the normal points away from the axis (or along it on the caps).
            let centre = Vec3::new(p.x.clamp(0.0, 10.0), 0.0, 0.0);
            assert!(n.dot(p - centre) >= -1e-6, "{p:?} {n:?}");
        }
        assert_faces_outwards(&out);
        // u is across (X2), v up (X3).
        assert!((a.u - Vec3::Y).length() < 1e-6 && (a.v - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn a_vertical_member_gets_a_frame_and_non_finite_prisms_are_dropped() {
        let c = [1.0; 4];
        let e = End::across(Vec3::ZERO, Vec3::Z, c);
        assert!(e.u.is_finite() && e.v.is_finite() && e.u.dot(Vec3::Z).abs() < 1e-6);
        let mut out = Vec::new();
        let bad = End {
            centre: Vec3::new(f32::NAN, 0.0, 0.0),
            ..e
        };
        let round = Section::Round {
            radius: 1.0,
            sides: 6,
        };
        prism(&mut out, round, &e, &bad, false);
        assert!(out.is_empty());
        prism(
            &mut out,
            round,
            &e,
            &End::across(Vec3::Z, Vec3::Z, c),
            false,
        );
        assert_eq!(out.len(), 6 * 6);
    }
}
