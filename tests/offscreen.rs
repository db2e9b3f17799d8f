//! The offscreen snapshot (`tiedarch snapshot`'s pipeline) against a stored image:
//! paper-300, NSA at ϑ = 0.38, the strip's front at midspan. Needs a wgpu adapter
//! (lavapipe in CI: `WGPU_BACKEND=vulkan` with mesa-vulkan-drivers).

mod common;

use tiedarch::app::model_choice::MassModel;
use tiedarch::app::snapshot::{SnapshotRequest, render};
use tiedarch::app::solver::Until;
use tiedarch::render::camera::ViewPreset;
use tiedarch::render::geometry::Quantity;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::Integration;

#[test]
fn offscreen_snapshot_matches_the_stored_image() {
    let request = SnapshotRequest {
        scenario: Scenario::load("paper-300", &[]).expect("paper-300"),
        model: MassModel::Nsa,
        theta: 0.38,
        until: Until::Front(150.0),
        width: 640,
        height: 360,
        exaggeration: 20.0,
        integration: Integration::Reduced,
        quantity: Quantity::AxialForce,
        preset: ViewPreset::Perspective,
    };
    let image = render(&request).expect("offscreen render");
    // Something was drawn: not every pixel is the background.
    let bg = image.get_pixel(0, 0).0;
    let drawn = image.pixels().filter(|p| p.0 != bg).count();
    assert!(drawn > 2000, "only {drawn} pixels drawn");
    common::compare("offscreen_nsa_mid", &image);
}
