//! Shape functions of the two-node beam on ξ = x / ℓ ∈ [0, 1] (paper eq. 3): linear
//! Lagrange for the axial displacement and the twist, Hermite cubics for both bending
//! deflections.
//!
//! Local degrees of freedom, 12 per element: `[u1 v1 w1 θx1 θy1 θz1, u2 v2 w2 θx2 θy2 θz2]`,
//! with θz = dv/dx and θy = -dw/dx.

use nalgebra::SVector;

/// A row of 12 coefficients over the element's local degrees of freedom.
pub type Row12 = SVector<f64, 12>;

/// Values of the shape functions and their x-derivatives at one point of an element.
#[derive(Debug, Clone, Copy)]
pub struct BeamShape {
    /// Axial displacement u.
    pub u: Row12,
    /// du/dx.
    pub u_x: Row12,
    /// Lateral deflection v (local y).
    pub v: Row12,
    /// dv/dx.
    pub v_x: Row12,
    /// d²v/dx².
    pub v_xx: Row12,
    /// d³v/dx³ (constant along the element).
    pub v_xxx: Row12,
    /// Deflection w (local z).
    pub w: Row12,
    /// dw/dx.
    pub w_x: Row12,
    /// d²w/dx².
    pub w_xx: Row12,
    /// Twist φ.
    pub phi: Row12,
    /// dφ/dx.
    pub phi_x: Row12,
}

/// Hermite cubics and their first and second ξ-derivatives:
/// `[H1, H2/ℓ, H3, H4/ℓ]` (H2, H4 multiply slopes, so they carry a length).
fn hermite(xi: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    (
        [
            1.0 - 3.0 * x2 + 2.0 * x3,
            xi - 2.0 * x2 + x3,
            3.0 * x2 - 2.0 * x3,
            -x2 + x3,
        ],
        [
            -6.0 * xi + 6.0 * x2,
            1.0 - 4.0 * xi + 3.0 * x2,
            6.0 * xi - 6.0 * x2,
            -2.0 * xi + 3.0 * x2,
        ],
        [
            -6.0 + 12.0 * xi,
            -4.0 + 6.0 * xi,
            6.0 - 12.0 * xi,
            -2.0 + 6.0 * xi,
        ],
    )
}

impl BeamShape {
    /// Evaluates every shape function at ξ on an element of length ℓ.
    pub fn at(xi: f64, length: f64) -> Self {
        let l = length;
        let (h, hx, hxx) = hermite(xi);
        // Third ξ-derivatives of [H1, H2/ℓ, H3, H4/ℓ].
        let hxxx = [12.0, 6.0, -12.0, 6.0];
        let mut s = Self {
            u: Row12::zeros(),
            u_x: Row12::zeros(),
            v: Row12::zeros(),
            v_x: Row12::zeros(),
            v_xx: Row12::zeros(),
            v_xxx: Row12::zeros(),
            w: Row12::zeros(),
            w_x: Row12::zeros(),
            w_xx: Row12::zeros(),
            phi: Row12::zeros(),
            phi_x: Row12::zeros(),
        };
        s.u[0] = 1.0 - xi;
        s.u[6] = xi;
        s.u_x[0] = -1.0 / l;
        s.u_x[6] = 1.0 / l;
        s.phi[3] = 1.0 - xi;
        s.phi[9] = xi;
        s.phi_x[3] = -1.0 / l;
        s.phi_x[9] = 1.0 / l;
        // v: dofs v1 (1), θz1 (5), v2 (7), θz2 (11); θz = dv/dx.
        // w: dofs w1 (2), θy1 (4), w2 (8), θy2 (10); θy = -dw/dx.
        let v_dofs = [(1, 1.0, 1.0), (5, l, 1.0), (7, 1.0, 1.0), (11, l, 1.0)];
        let w_dofs = [(2, 1.0, 1.0), (4, l, -1.0), (8, 1.0, 1.0), (10, l, -1.0)];
        for a in 0..4 {
            let (dof, scale, sign) = v_dofs[a];
            s.v[dof] = sign * scale * h[a];
            s.v_x[dof] = sign * scale * hx[a] / l;
            s.v_xx[dof] = sign * scale * hxx[a] / (l * l);
            s.v_xxx[dof] = sign * scale * hxxx[a] / (l * l * l);
            let (dof, scale, sign) = w_dofs[a];
            s.w[dof] = sign * scale * h[a];
            s.w_x[dof] = sign * scale * hx[a] / l;
            s.w_xx[dof] = sign * scale * hxx[a] / (l * l);
        }
        s
    }
}

/// Gauss-Legendre points and weights on [0, 1].
pub fn gauss_01(points: usize) -> &'static [(f64, f64)] {
    const G2: [(f64, f64); 2] = [
        (0.211_324_865_405_187_1, 0.5),
        (0.788_675_134_594_812_9, 0.5),
    ];
    const G3: [(f64, f64); 3] = [
        (0.112_701_665_379_258_3, 5.0 / 18.0),
        (0.5, 8.0 / 18.0),
        (0.887_298_334_620_741_7, 5.0 / 18.0),
    ];
    const G4: [(f64, f64); 4] = [
        (0.069_431_844_202_973_7, 0.173_927_422_568_726_9),
        (0.330_009_478_207_571_9, 0.326_072_577_431_273_1),
        (0.669_990_521_792_428_1, 0.326_072_577_431_273_1),
        (0.930_568_155_797_026_3, 0.173_927_422_568_726_9),
    ];
    match points {
        0..=2 => &G2,
        3 => &G3,
        _ => &G4,
    }
}
