//! Analyses built on the model and the solvers: the prestressed state, its modes, static
//! live-load responses and spectra.

pub mod bridge_code;
pub mod dynamic_amplification;
pub mod envelope;
pub mod modal;
pub mod passage;
pub mod prestressed;
pub mod read_back;
pub mod responses;
pub mod spectrum;
pub mod static_live;
pub mod sweep;
