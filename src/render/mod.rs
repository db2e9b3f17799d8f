//! The 3D renderer: camera (glam), vertices from the model and a displacement vector, and
//! the wgpu pipeline shared by the window and the offscreen snapshot. It reads immutable
//! solver snapshots and never changes them.

pub mod camera;
pub mod flat;
pub mod geometry;
pub mod mesh;
pub mod offscreen;
pub mod pipeline;
pub mod scene;
