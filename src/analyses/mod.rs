//! Analyses built on the bridge and the solvers: its modes, static live-load responses,
//! passages and their DAFs, sweeps, envelopes, the code check and spectra.

pub mod bridge_code;
pub mod dynamic_amplification;
pub mod envelope;
pub mod modal;
pub mod passage;
pub mod read_back;
pub mod spectrum;
pub mod static_live;
pub mod sweep;
