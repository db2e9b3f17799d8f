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

/// The local dofs of a bending deflection's Hermite cubics [H1, H2/ℓ, H3, H4/ℓ] with
/// their scale and sign: v over v1 (1), θz1 (5), v2 (7), θz2 (11), θz = dv/dx.
fn v_dofs(l: f64) -> [(usize, f64, f64); 4] {
    [(1, 1.0, 1.0), (5, l, 1.0), (7, 1.0, 1.0), (11, l, 1.0)]
}

/// The same for w: w1 (2), θy1 (4), w2 (8), θy2 (10), θy = -dw/dx.
fn w_dofs(l: f64) -> [(usize, f64, f64); 4] {
    [(2, 1.0, 1.0), (4, l, -1.0), (8, 1.0, 1.0), (10, l, -1.0)]
}

/// The row of a deflection's cubics `dofs` of values `h` (the Hermite cubics or a
/// ξ-derivative of theirs) over `divisor` (ℓ to the derivative's order).
fn hermite_row(dofs: [(usize, f64, f64); 4], h: [f64; 4], divisor: f64) -> Row12 {
    let mut row = Row12::zeros();
    for ((dof, scale, sign), h) in dofs.into_iter().zip(h) {
        row[dof] = sign * scale * h / divisor;
    }
    row
}

/// A linear Lagrange row (u or φ, or its slope) with `values` on the dofs `first` and
/// `first + 6` of the two nodes.
fn lagrange_row(first: usize, values: [f64; 2]) -> Row12 {
    let mut row = Row12::zeros();
    row[first] = values[0];
    row[first + 6] = values[1];
    row
}

impl BeamShape {
    /// Evaluates every shape function at ξ on an element of length ℓ.
    pub fn at(xi: f64, length: f64) -> Self {
        let l = length;
        let (h, hx, hxx) = hermite(xi);
        // Third ξ-derivatives of [H1, H2/ℓ, H3, H4/ℓ].
        let hxxx = [12.0, 6.0, -12.0, 6.0];
        let (v, w) = (v_dofs(l), w_dofs(l));
        Self {
            u: lagrange_row(0, [1.0 - xi, xi]),
            u_x: lagrange_row(0, [-1.0 / l, 1.0 / l]),
            v: hermite_row(v, h, 1.0),
            v_x: hermite_row(v, hx, l),
            v_xx: hermite_row(v, hxx, l * l),
            v_xxx: hermite_row(v, hxxx, l * l * l),
            w: hermite_row(w, h, 1.0),
            w_x: hermite_row(w, hx, l),
            w_xx: hermite_row(w, hxx, l * l),
            phi: lagrange_row(3, [1.0 - xi, xi]),
            phi_x: lagrange_row(3, [-1.0 / l, 1.0 / l]),
        }
    }

    /// The deflection w and the twist φ alone at ξ on an element of length ℓ (what a
    /// vertical force on an eccentric line loads): [`Self::at`]'s `w` and `phi`.
    pub fn deflection_at(xi: f64, length: f64) -> (Row12, Row12) {
        (
            hermite_row(w_dofs(length), hermite(xi).0, 1.0),
            lagrange_row(3, [1.0 - xi, xi]),
        )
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
