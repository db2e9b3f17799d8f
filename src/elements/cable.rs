//! The hanger cable: a two-node bar with Green-Lagrange strain and second Piola-Kirchhoff
//! stress (paper Section 2.2), linear elastic, with an initial stress S0 (the hanger's
//! post-tensioning, the unknown of the zero configuration, paper eq. 1-2).
//!
//! With X the initial chord (length ℓ0) and x = X + Δu the current one,
//! ε = (x·x − X·X) / (2ℓ0²), S = S0 + E ε, and the internal force of the 6 global
//! translations `[u1, u2]` is f = (A S / ℓ0) [−x; x]. Its tangent is
//! (E A / ℓ0³) [x xᵀ, −x xᵀ; −x xᵀ, x xᵀ] + (A S / ℓ0) [I, −I; −I, I], the second term being
//! the initial-stress stiffness that gives a tensioned hanger its transverse stiffness.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A 6×6 cable matrix over `[u1, u2]` (global translations).
pub type Mat6 = SMatrix<f64, 6, 6>;
/// A 6-vector over `[u1, u2]`.
pub type Vec6 = SVector<f64, 6>;

/// A cable element's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableSection {
    /// Young's modulus, Pa.
    pub e: f64,
    /// Area, m².
    pub area: f64,
    /// Mass per metre, kg/m.
    pub mass: f64,
}

/// What the cable gives back at a displacement state.
#[derive(Debug, Clone)]
pub struct CableResponse {
    /// Internal force vector.
    pub force: Vec6,
    /// Tangent stiffness.
    pub tangent: Mat6,
    /// ∂force/∂S0, the internal force per unit initial stress.
    pub force_per_prestress: Vec6,
    /// Axial force N = S A ℓ/ℓ0 (tension positive), N.
    pub axial_force: f64,
}

/// Response at the displacement `u = [u1, u2]`, with the initial chord `chord` = X2 − X1
/// and initial stress `s0` (Pa).
pub fn response(section: &CableSection, chord: &Vector3<f64>, s0: f64, u: &Vec6) -> CableResponse {
    let stretch = Stretch::of(section, chord, s0, u);
    let Stretch { l0, x, stress } = stretch;
    let mut b = Vec6::zeros();
    b.fixed_rows_mut::<3>(0).copy_from(&(-x));
    b.fixed_rows_mut::<3>(3).copy_from(&x);
    let a = section.area;
    let mut stress_part = Mat6::zeros();
    let i = Matrix3::identity();
    stress_part.fixed_view_mut::<3, 3>(0, 0).copy_from(&i);
    stress_part.fixed_view_mut::<3, 3>(3, 3).copy_from(&i);
    stress_part.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-i));
    stress_part.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-i));
    CableResponse {
        force: (a * stress / l0) * b,
        tangent: (section.e * a / (l0 * l0 * l0)) * b * b.transpose()
            + (a * stress / l0) * stress_part,
        force_per_prestress: (a / l0) * b,
        axial_force: stretch.axial_force(section),
    }
}

/// The axial force N alone of [`response`] (a hanger's recorded force).
pub fn axial_force(section: &CableSection, chord: &Vector3<f64>, s0: f64, u: &Vec6) -> f64 {
    Stretch::of(section, chord, s0, u).axial_force(section)
}

/// The initial length ℓ0, the current chord x and the stress S at the displacement
/// `u = [u1, u2]` (module docs).
#[derive(Debug, Clone, Copy)]
struct Stretch {
    l0: f64,
    x: Vector3<f64>,
    stress: f64,
}

impl Stretch {
    fn of(section: &CableSection, chord: &Vector3<f64>, s0: f64, u: &Vec6) -> Self {
        let l0 = chord.norm();
        let du = Vector3::new(u[3] - u[0], u[4] - u[1], u[5] - u[2]);
        let x = chord + du;
        let strain = (x.dot(&x) - l0 * l0) / (2.0 * l0 * l0);
        Self {
            l0,
            x,
            stress: s0 + section.e * strain,
        }
    }

    /// N = S A ℓ/ℓ0.
    fn axial_force(&self, section: &CableSection) -> f64 {
        self.stress * section.area * self.x.norm() / self.l0
    }
}

/// The higher-order mass matrix, the mean of the consistent (μℓ0/6)[2I, I; I, 2I] and the
/// lumped (μℓ0/2)[I, 0; 0, I] ones: (μℓ0/12)[5I, I; I, 5I]. Its frequency error for a
/// tensioned string is of fourth order in the element length instead of second (T. J. R.
/// Hughes, The Finite Element Method, 1987, Section 9.2.1), so eight elements per hanger
/// give its local modes within 0.01 %.
pub fn mass(section: &CableSection, length: f64) -> Mat6 {
    let mut m = Mat6::zeros();
    let c = section.mass * length / 12.0;
    for k in 0..3 {
        m[(k, k)] = 5.0 * c;
        m[(k + 3, k + 3)] = 5.0 * c;
        m[(k, k + 3)] = c;
        m[(k + 3, k)] = c;
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_is_the_derivative_of_the_internal_force() {
        let s = CableSection {
            e: 210e9,
            area: 4e-3,
            mass: 30.0,
        };
        let chord = Vector3::new(0.3, -0.2, 9.0);
        let u = Vec6::from_fn(|i, _| 1e-3 * (i as f64 + 1.0).cos());
        let r = response(&s, &chord, 250e6, &u);
        let h = 1e-7;
        for j in 0..6 {
            let mut up = u;
            let mut um = u;
            up[j] += h;
            um[j] -= h;
            let df = (response(&s, &chord, 250e6, &up).force
                - response(&s, &chord, 250e6, &um).force)
                / (2.0 * h);
            for i in 0..6 {
                assert!((df[i] - r.tangent[(i, j)]).abs() < 1e-6 * r.tangent.abs().max());
            }
        }
    }

    #[test]
    fn unstretched_cable_carries_its_prestress() {
        let s = CableSection {
            e: 210e9,
            area: 4e-3,
            mass: 30.0,
        };
        let r = response(&s, &Vector3::new(0.0, 0.0, 10.0), 100e6, &Vec6::zeros());
        assert!((r.axial_force - 100e6 * 4e-3).abs() < 1e-6);
        // Stretching by 1e-4 of its length adds E A ε (to first order).
        let mut u = Vec6::zeros();
        u[5] = 1e-3;
        let r = response(&s, &Vector3::new(0.0, 0.0, 10.0), 0.0, &u);
        assert!((r.axial_force / (210e9 * 4e-3 * 1e-4) - 1.0).abs() < 2e-4);
    }
}
