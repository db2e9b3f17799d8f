//! The prestressed bridge: the dead-load zero configuration (paper Section 2.1), the state
//! built on it, and the responses measured about it (its probes and samples). Solvers step
//! this structure and record through it; they know nothing of the analyses above.

pub mod prestressed;
pub mod responses;
pub mod zero_configuration;
