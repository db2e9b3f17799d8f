//! Numerics on an assembled system: sparse linear systems, static Newton-Raphson and the
//! shift-invert eigensolver. They know a model and its assembler, never a bridge.

pub mod eigen;
pub mod linear;
pub mod static_newton;
