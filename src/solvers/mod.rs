//! Solvers: the generalized-α time integrator and the transient runs (direct, and modal
//! superposition) of a prestressed bridge, each recording its responses at every step.

pub mod generalized_alpha;
pub mod reduced;
pub mod transient;
