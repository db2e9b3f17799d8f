//! Solvers: sparse linear systems, static Newton-Raphson, the dead-load zero configuration,
//! the shift-invert eigensolver, the generalized-α time integrator, and the transient runs
//! (direct, and modal superposition).

pub mod eigen;
pub mod generalized_alpha;
pub mod linear;
pub mod reduced;
pub mod static_newton;
pub mod transient;
pub mod zero_configuration;
