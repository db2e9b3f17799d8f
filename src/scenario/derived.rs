//! The spec's derived dimensional values of the tied-arch bridge ("Derived dimensional
//! values for paper-300"), computed from the dimensionless inputs (paper eq. 10-13).

use super::Scenario;

/// Feet per metre, for the weight ratio R = a + b·L[ft] of eq. 10.
const FEET_PER_METRE: f64 = 1.0 / 0.3048;

/// Section and mass properties of one member family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Young's modulus E, Pa.
    pub e: f64,
    /// Shear modulus G, Pa.
    pub g: f64,
    /// Area A, m².
    pub area: f64,
    /// Bending inertia about the local y axis (resists local-z deflection; "I2" for the
    /// girder and the ribs, whose local y is X2), m⁴.
    pub i_y: f64,
    /// Bending inertia about the local z axis (resists local-y deflection), m⁴.
    pub i_z: f64,
    /// Saint-Venant torsion constant J, m⁴.
    pub j: f64,
    /// Mass per metre, kg/m.
    pub mass: f64,
    /// Torsional mass inertia per metre, kg m²/m.
    pub torsional_mass: f64,
}

/// Every dimensional value of the tied-arch bridge, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct TiedArchProperties {
    /// Span L, m.
    pub span: f64,
    /// Rise f, m.
    pub rise: f64,
    /// Deck width B, m.
    pub width: f64,
    /// Hangers per plane m.
    pub hangers: usize,
    /// Hanger step Δ = L/(m+1), m.
    pub hanger_step: f64,
    /// Live load p, N/m.
    pub live_load: f64,
    /// Girder dead load g^G, N/m.
    pub girder_dead_load: f64,
    /// Non-structural dead load g_nnstr^G, N/m.
    pub nonstructural_load: f64,
    /// Tie (girder steel) load g_tie^G, N/m.
    pub tie_load: f64,
    /// Weight ratio R (eq. 10).
    pub weight_ratio: f64,
    /// Arch dead load g^A, both ribs, per metre of arch axis, N/m.
    pub arch_dead_load: f64,
    /// Girder spine section.
    pub girder: BeamSection,
    /// One arch rib's section.
    pub rib: BeamSection,
    /// One strut's section.
    pub strut: BeamSection,
    /// Hanger design stress S_g^H (eq. 11), Pa.
    pub hanger_design_stress: f64,
    /// Hanger area A^H (eq. 12 read per plane), m².
    pub hanger_area: f64,
    /// Hanger mass per metre, kg/m.
    pub hanger_mass: f64,
    /// Hanger Young's modulus E^H, Pa.
    pub hanger_e: f64,
    /// Gravity g, m/s².
    pub gravity: f64,
    /// Speed per unit ϑ, m/s: c = ϑ · speed_scale (eq. 13 solved for c).
    pub speed_scale: f64,
}

impl TiedArchProperties {
    /// Applies the spec's rules and the scenario's overrides.
    pub fn from_scenario(s: &Scenario) -> Self {
        let b = &s.bridge;
        let o = &s.overrides;
        let st = &s.steel;
        let g = st.gravity;
        let e = st.e;
        let shear = e / (2.0 * (1.0 + st.nu));
        let span = b.span;
        let width = b.width_ratio * span;
        let hanger_step = span / (b.hangers as f64 + 1.0);
        let p = s.load.p;
        let girder_dead_load = o.girder_dead_load.unwrap_or(p / b.live_dead_ratio);
        let nonstructural_load = b.nonstructural_ratio * p;
        let tie_load = girder_dead_load - nonstructural_load;
        let weight_ratio = b.weight_ratio_a + b.weight_ratio_b * span * FEET_PER_METRE;
        let arch_dead_load = o.arch_dead_load.unwrap_or(
            weight_ratio * (nonstructural_load + 1.1 * p) / (1.0 - weight_ratio) - tie_load,
        );
        let girder_area = o.girder_area.unwrap_or(tie_load / st.unit_weight);
        let girder_mass = o.girder_mass.unwrap_or(girder_dead_load / g);
        let girder = BeamSection {
            e,
            g: shear,
            area: girder_area,
            i_y: b.girder_i2,
            i_z: o
                .girder_i3
                .unwrap_or(girder_area * (width / 2.0).powi(2) / 2.0),
            j: o.girder_j.unwrap_or(2.0 * b.girder_i2),
            mass: girder_mass,
            torsional_mass: o
                .girder_torsional_mass
                .unwrap_or(girder_mass * width * width / 12.0),
        };
        let rib_area = o.rib_area.unwrap_or(b.eps_a * girder_area);
        let rib_i2 = o.rib_i2.unwrap_or(b.eps_f * b.girder_i2);
        let rib_i3 = o.rib_i3.unwrap_or(rib_i2);
        let rib_mass = o.rib_mass.unwrap_or(arch_dead_load / 2.0 / g);
        let rib = BeamSection {
            e,
            g: shear,
            area: rib_area,
            i_y: rib_i2,
            i_z: rib_i3,
            j: o.rib_j.unwrap_or(rib_i2),
            mass: rib_mass,
            // Polar radius of gyration of the section, (I2 + I3) / A, times the mass.
            torsional_mass: rib_mass * (rib_i2 + rib_i3) / rib_area,
        };
        let strut_mass = st.unit_weight * s.struts.area / g;
        let strut = BeamSection {
            e,
            g: shear,
            area: s.struts.area,
            i_y: s.struts.i2,
            i_z: s.struts.i3,
            j: s.struts.j,
            mass: strut_mass,
            torsional_mass: strut_mass * (s.struts.i2 + s.struts.i3) / s.struts.area,
        };
        let allowable_stress = b.hanger_strain * e;
        let hanger_design_stress = girder_dead_load / (girder_dead_load + p) * allowable_stress;
        let hanger_area = o
            .hanger_area
            .unwrap_or((girder_dead_load / 2.0) * hanger_step / hanger_design_stress);
        let hanger_mass = o.hanger_mass.unwrap_or(st.unit_weight * hanger_area / g);
        // Eq. 13: ϑ = c sqrt(S_a μ^G / (E^H g^G B)) with S_a / E^H = hanger_strain.
        let speed_scale = 1.0 / (b.hanger_strain * girder_mass / (girder_dead_load * width)).sqrt();
        Self {
            span,
            rise: b.rise_ratio * span,
            width,
            hangers: b.hangers,
            hanger_step,
            live_load: p,
            girder_dead_load,
            nonstructural_load,
            tie_load,
            weight_ratio,
            arch_dead_load,
            girder,
            rib,
            strut,
            hanger_design_stress,
            hanger_area,
            hanger_mass,
            hanger_e: e,
            gravity: g,
            speed_scale,
        }
    }

    /// Height of the arch axis above the deck at X1 (the parabola 4 f X1 (L - X1) / L²).
    pub fn arch_height(&self, x1: f64) -> f64 {
        4.0 * self.rise * x1 * (self.span - x1) / (self.span * self.span)
    }
}
