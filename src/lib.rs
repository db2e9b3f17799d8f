//! tiedarch: the dynamics of a tied-arch railway bridge under moving loads.
//!
//! Data flows one way: [`scenario`] → [`model`] → [`numerics`] → [`bridge`] → [`solvers`] →
//! [`analyses`] → results; each module uses only its own layer and those below (README "How
//! the code is laid out", checked by `tests/layers.rs`). Nothing here draws; the visualiser
//! depends on this core, never the reverse.

pub mod analyses;
pub mod assembly;
#[cfg(not(target_arch = "wasm32"))]
pub mod atomic_file;
pub mod bridge;
pub mod csv_text;
pub mod elements;
pub mod error;
pub mod fonts;
pub mod loads;
pub mod model;
pub mod numerics;
#[cfg(not(target_arch = "wasm32"))]
pub mod paper;
#[cfg(not(target_arch = "wasm32"))]
pub mod progress;
pub mod scenario;
#[cfg(not(target_arch = "wasm32"))]
pub mod shard;
pub mod solvers;
#[cfg(not(target_arch = "wasm32"))]
pub mod study;

#[cfg(feature = "gui")]
pub mod app;
#[cfg(feature = "gui")]
pub mod render;
