//! Element kernels: pure functions of an element's geometry, section and displacements.
//!
//! - [`beam`]: the 3D Euler-Bernoulli beam of the girder spine, the arch ribs and the struts
//!   (Hermite cubic bending in both planes, linear axial and Saint-Venant torsion, consistent
//!   mass, Green-Lagrange axial strain for the geometric stiffness).
//! - [`cable`]: the hanger cable (Green-Lagrange strain, second Piola-Kirchhoff stress).
//! - [`shape`]: the shape functions both the beam and the moving loads use.

pub mod beam;
pub mod cable;
pub mod shape;

use nalgebra::{Matrix3, Vector3};

/// The rotation from global to element axes: its rows are the local x, y, z axes.
///
/// Local x runs from node 1 to node 2. Local y is horizontal, `X3 × x` normalised (for the
/// girder it is X2, so bending about local y is the vertical bending "I2" of the paper);
/// local z = x × y lies in the vertical plane through the element. A vertical element
/// takes X1 in place of X3 as reference.
pub fn element_frame(from: &Vector3<f64>, to: &Vector3<f64>) -> (f64, Matrix3<f64>) {
    let d = to - from;
    let length = d.norm();
    let ex = d / length;
    let up = Vector3::z();
    let reference = if ex.cross(&up).norm() < 1e-8 {
        Vector3::x()
    } else {
        up
    };
    let ey = reference.cross(&ex).normalize();
    let ez = ex.cross(&ey);
    (
        length,
        Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]),
    )
}
