//! The offscreen snapshot (`tiedarch snapshot`'s pipeline) against stored images:
//! paper-300, NSA at ϑ = 0.38, the strip's front at midspan and an HSLM-A3 passage with
//! its vehicles on the deck. Needs a wgpu adapter (lavapipe in CI: `WGPU_BACKEND=vulkan`
//! with mesa-vulkan-drivers).

mod common;

use tiedarch::app::load_choice::LoadChoice;
use tiedarch::app::model_choice::MassModel;
use tiedarch::app::snapshot::{SnapshotRequest, render};
use tiedarch::app::solver::Until;
use tiedarch::render::camera::ViewPreset;
use tiedarch::render::geometry::Quantity;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::Integration;

/// paper-300, NSA at ϑ = 0.38 under `load`, stopped when its front reaches `front`, at
/// 640 × 360 in the 3D view.
fn request(load: LoadChoice, front: f64) -> SnapshotRequest {
    SnapshotRequest {
        scenario: Scenario::load("paper-300", &[]).expect("paper-300"),
        model: MassModel::Nsa,
        theta: 0.38,
        load,
        until: Until::Front(front),
        width: 640,
        height: 360,
        exaggeration: 20.0,
        integration: Integration::Reduced,
        quantity: Quantity::AxialForce,
        preset: ViewPreset::Perspective,
    }
}

#[test]
fn offscreen_snapshot_matches_the_stored_image() {
    let image = render(&request(LoadChoice::Strip, 150.0)).expect("offscreen render");
    // Something was drawn: not every pixel is the background.
    let bg = image.get_pixel(0, 0).0;
    let drawn = image.pixels().filter(|p| p.0 != bg).count();
    assert!(drawn > 2000, "only {drawn} pixels drawn");
    common::compare("offscreen_nsa_mid", &image);
}

#[test]
fn offscreen_snapshot_of_an_hslm_a3_passage_shows_its_vehicles() {
    // The front (first axle) at 0.8 L: the power car and ten coaches on the deck.
    let image = render(&request(LoadChoice::HslmA(3), 240.0)).expect("offscreen render");
    // The power car's green is drawn (lit, so darker or lighter than its colour).
    let green = image
        .pixels()
        .filter(|p| p.0[1] > 60 && p.0[1] > p.0[0] + 30 && p.0[1] > p.0[2] + 10)
        .count();
    assert!(green > 20, "only {green} power-car pixels");
    common::compare("offscreen_hslm_a3", &image);
}
