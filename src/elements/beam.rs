//! The 3D two-node Euler-Bernoulli beam (paper Section 2.2).
//!
//! Kinematics in the element's fixed local frame: axial displacement u linear, deflections
//! v and w Hermite cubic, twist φ linear. The axial strain is the Green-Lagrange measure of
//! the beam axis, ε = u' + ½(u'² + v'² + w'²), averaged over the element
//! (ε̄ = (1/ℓ)∫ε dx, so the axial force N = EA ε̄ is constant along the element and a
//! straight element does not lock). The strain energy is
//!
//! Π = ½ EA ℓ ε̄² + ½ ∫ (EI_z v''² + EI_y w''² + GJ φ'²) dx,
//!
//! whose gradient is the internal force vector and whose Hessian is the tangent stiffness:
//! the material part plus the geometric (initial-stress) part N ∫ (u'u'ᵀ + v'v'ᵀ + w'w'ᵀ) dx.

use super::shape::{BeamShape, Row12, gauss_01};
use crate::scenario::derived::BeamSection;
use nalgebra::{Matrix3, SMatrix, SVector};

/// A 12×12 element matrix.
pub type Mat12 = SMatrix<f64, 12, 12>;
/// A 12-vector over the element's degrees of freedom.
pub type Vec12 = SVector<f64, 12>;

/// What the element gives back at a displacement state (local axes).
#[derive(Debug, Clone)]
pub struct BeamResponse {
    /// Internal force vector ∂Π/∂q.
    pub force: Vec12,
    /// Tangent stiffness ∂²Π/∂q².
    pub tangent: Mat12,
    /// Axial force N = EA ε̄ (tension positive), N.
    pub axial_force: f64,
}

/// Internal force, tangent stiffness and axial force at local displacements `q`.
pub fn response(section: &BeamSection, length: f64, q: &Vec12) -> BeamResponse {
    let ea = section.e * section.area;
    let (eiy, eiz, gj) = (
        section.e * section.i_y,
        section.e * section.i_z,
        section.g * section.j,
    );
    let mut eps = 0.0;
    let mut deps = Row12::zeros();
    let mut geometric = Mat12::zeros();
    let mut material = Mat12::zeros();
    for &(xi, w) in gauss_01(3) {
        let s = BeamShape::at(xi, length);
        let (ux, vx, wx) = (s.u_x.dot(q), s.v_x.dot(q), s.w_x.dot(q));
        eps += w * green_strain(ux, vx, wx);
        deps += w * ((1.0 + ux) * s.u_x + vx * s.v_x + wx * s.w_x);
        let dx = w * length;
        geometric += dx
            * (s.u_x * s.u_x.transpose() + s.v_x * s.v_x.transpose() + s.w_x * s.w_x.transpose());
        material += dx
            * (eiz * s.v_xx * s.v_xx.transpose()
                + eiy * s.w_xx * s.w_xx.transpose()
                + gj * s.phi_x * s.phi_x.transpose());
    }
    let axial_force = ea * eps;
    BeamResponse {
        force: ea * length * eps * deps + material * q,
        tangent: ea * length * deps * deps.transpose() + axial_force * geometric + material,
        axial_force,
    }
}

/// The axial force N = EA ε̄ alone (what [`response`] computes, without the vectors).
pub fn axial_force(section: &BeamSection, length: f64, q: &Vec12) -> f64 {
    let eps: f64 = gauss_01(3)
        .iter()
        .map(|&(xi, w)| {
            let s = BeamShape::at(xi, length);
            w * green_strain(s.u_x.dot(q), s.v_x.dot(q), s.w_x.dot(q))
        })
        .sum();
    section.e * section.area * eps
}

/// The Green-Lagrange strain of the beam axis, ε = u' + ½(u'² + v'² + w'²), from the local
/// slopes at a point.
pub fn green_strain(ux: f64, vx: f64, wx: f64) -> f64 {
    ux + 0.5 * (ux * ux + vx * vx + wx * wx)
}

/// The consistent mass matrix ∫ [μ (NuᵀNu + NvᵀNv + NwᵀNw) + I_m NφᵀNφ] dx, with I_m the
/// torsional mass inertia per metre.
pub fn mass(section: &BeamSection, length: f64) -> Mat12 {
    let mut m = Mat12::zeros();
    for &(xi, w) in gauss_01(4) {
        let s = BeamShape::at(xi, length);
        m += w
            * length
            * (section.mass
                * (s.u * s.u.transpose() + s.v * s.v.transpose() + s.w * s.w.transpose())
                + section.torsional_mass * s.phi * s.phi.transpose());
    }
    m
}

/// Work-equivalent nodal loads of a load per metre `[p_x, p_y, p_z, m_x]` (local axes;
/// m_x a torque per metre) acting on the part ξ ∈ [ξa, ξb] of the element, integrated
/// exactly with Gauss points on that sub-interval.
pub fn distributed_load(length: f64, load: [f64; 4], xi_a: f64, xi_b: f64) -> Vec12 {
    let mut f = Vec12::zeros();
    let span = xi_b - xi_a;
    if span <= 0.0 {
        return f;
    }
    for &(g, w) in gauss_01(4) {
        let s = BeamShape::at(xi_a + g * span, length);
        f += w * span * length * (load[0] * s.u + load[1] * s.v + load[2] * s.w + load[3] * s.phi);
    }
    f
}

/// Bending moments `(M_y, M_z)` at ξ: M_y = EI_y w'' (for the girder and the ribs this is
/// the vertical bending moment M2, sagging positive), M_z = EI_z v''.
pub fn bending_moments(section: &BeamSection, length: f64, q: &Vec12, xi: f64) -> (f64, f64) {
    let s = BeamShape::at(xi, length);
    (
        section.e * section.i_y * s.w_xx.dot(q),
        section.e * section.i_z * s.v_xx.dot(q),
    )
}

/// The 12×12 block-diagonal transformation Λ from global to local degrees of freedom
/// (q_local = Λ q_global), built from the element frame's rotation.
pub fn transformation(rotation: &Matrix3<f64>) -> Mat12 {
    let mut t = Mat12::zeros();
    for b in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(rotation);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section() -> BeamSection {
        BeamSection {
            e: 210e9,
            g: 80e9,
            area: 0.5,
            i_y: 2.0,
            i_z: 3.0,
            j: 1.5,
            mass: 1.0e4,
            torsional_mass: 2.0e4,
        }
    }

    #[test]
    fn tangent_is_the_derivative_of_the_internal_force() {
        // Central differences of the internal force against the analytic tangent at a
        // displaced, stretched state: checks the Green-Lagrange terms.
        let s = section();
        let l = 7.0;
        let q = Vec12::from_fn(|i, _| 1e-3 * ((i as f64 * 1.7).sin() + 0.3));
        let r = response(&s, l, &q);
        let h = 1e-7;
        for j in 0..12 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let df = (response(&s, l, &qp).force - response(&s, l, &qm).force) / (2.0 * h);
            for i in 0..12 {
                let scale = r.tangent.abs().max();
                assert!(
                    (df[i] - r.tangent[(i, j)]).abs() < 1e-6 * scale,
                    "K[{i},{j}] = {} but dF/dq = {}",
                    r.tangent[(i, j)],
                    df[i]
                );
            }
        }
    }

    #[test]
    fn stiffness_is_symmetric_with_six_rigid_body_modes() {
        let s = section();
        let k = response(&s, 5.0, &Vec12::zeros()).tangent;
        assert!((k - k.transpose()).abs().max() < 1e-6 * k.abs().max());
        let eig = k.symmetric_eigen();
        let max = eig.eigenvalues.abs().max();
        let zeros = eig
            .eigenvalues
            .iter()
            .filter(|e| e.abs() < 1e-9 * max)
            .count();
        assert_eq!(zeros, 6, "eigenvalues {:?}", eig.eigenvalues);
        // The geometric stiffness of the rigid rotations of a stressed element is a
        // separate question; here, at zero stress, the six rigid motions have no energy.
    }

    #[test]
    fn mass_is_symmetric_positive_definite_with_the_element_mass() {
        let s = section();
        let l = 4.0;
        let m = mass(&s, l);
        assert!((m - m.transpose()).abs().max() < 1e-9 * m.abs().max());
        assert!(m.symmetric_eigen().eigenvalues.min() > 0.0);
        // A unit rigid translation along local z carries the whole element mass μℓ.
        let mut t = Vec12::zeros();
        t[2] = 1.0;
        t[8] = 1.0;
        let total = (t.transpose() * m * t)[(0, 0)];
        assert!((total - s.mass * l).abs() < 1e-9 * s.mass * l);
        // A unit twist carries I_m ℓ.
        let mut r = Vec12::zeros();
        r[3] = 1.0;
        r[9] = 1.0;
        let polar = (r.transpose() * m * r)[(0, 0)];
        assert!((polar - s.torsional_mass * l).abs() < 1e-9 * s.torsional_mass * l);
    }

    #[test]
    fn uniform_load_gives_the_fixed_end_forces() {
        // A uniform load q over the whole element: end shears qℓ/2 and end moments qℓ²/12
        // (classic fixed-end forces, e.g. Przemieniecki, Theory of Matrix Structural
        // Analysis, 1968, Table 5.3).
        let (l, q) = (6.0, -1000.0);
        let f = distributed_load(l, [0.0, 0.0, q, 0.0], 0.0, 1.0);
        assert!((f[2] - q * l / 2.0).abs() < 1e-9);
        assert!((f[8] - q * l / 2.0).abs() < 1e-9);
        // θy = -w': the moment about y at node 1 is -qℓ²/12 for w-load q.
        assert!((f[4] + q * l * l / 12.0).abs() < 1e-9);
        assert!((f[10] - q * l * l / 12.0).abs() < 1e-9);
        // Half the element loaded: the two halves add up to the whole.
        let a = distributed_load(l, [0.0, 0.0, q, 0.0], 0.0, 0.4);
        let b = distributed_load(l, [0.0, 0.0, q, 0.0], 0.4, 1.0);
        assert!((a + b - f).abs().max() < 1e-9);
    }
}
