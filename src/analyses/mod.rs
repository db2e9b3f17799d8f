//! Analyses built on the model and the solvers: the prestressed state, its modes, static
//! live-load responses and spectra.

pub mod modal;
pub mod prestressed;
pub mod spectrum;
pub mod static_live;
