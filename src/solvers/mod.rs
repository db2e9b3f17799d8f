//! Solvers: sparse linear systems, static Newton-Raphson, the dead-load zero configuration,
//! the shift-invert eigensolver and the generalized-α time integrator.

pub mod eigen;
pub mod generalized_alpha;
pub mod linear;
pub mod static_newton;
pub mod transient;
pub mod zero_configuration;
