//! `tiedarch snapshot`: the 3D view rendered offscreen with the same pipeline as the
//! window, from a headless run, to a PNG.

use super::model_choice::MassModel;
use super::solver::{self, RunSettings, Snapshot, Until};
use crate::render::camera::{OrbitCamera, ViewPreset};
use crate::render::geometry::{MemberField, Quantity, RibbonVertex};
use crate::render::offscreen;
use crate::render::scene::{self, Colouring, SceneInput, Strip};
use crate::scenario::Scenario;
use crate::solvers::transient::Integration;

/// What to render.
#[derive(Debug, Clone)]
pub struct SnapshotRequest {
    /// The scenario.
    pub scenario: Scenario,
    /// Mass model.
    pub model: MassModel,
    /// ϑ.
    pub theta: f64,
    /// Where the run stops.
    pub until: Until,
    /// Image width, px.
    pub width: u32,
    /// Image height, px.
    pub height: u32,
    /// Displacement exaggeration.
    pub exaggeration: f64,
    /// How the passage is integrated.
    pub integration: Integration,
    /// Colouring quantity.
    pub quantity: Quantity,
    /// View.
    pub preset: ViewPreset,
}

/// The vertices and camera matrix of a snapshot's 3D view.
pub fn scene_of(
    snap: &Snapshot,
    request: &SnapshotRequest,
) -> Option<(Vec<RibbonVertex>, glam::Mat4)> {
    let bridge = snap.bridge.as_ref()?;
    let field = MemberField::new(&bridge.model, &bridge.dead.solution.q);
    let state = field.evaluate(
        &bridge.model,
        &snap.displacement,
        Some((&snap.beam_axial, &snap.cable_axial)),
    );
    let input = SceneInput {
        field: &field,
        state: Some(&state),
        exaggeration: request.exaggeration,
        colouring: Colouring::Quantity(request.quantity),
        ghost: true,
        strip: Some(Strip {
            front: snap.strip_front,
            length: snap.strip_length,
            eccentricity: bridge.scenario.load.eccentricity,
        }),
        overlays: &[],
        arrows: &[],
    };
    let (vertices, _legend) = scene::build(&input);
    let mut camera = OrbitCamera::framing(field.span as f32, field.height as f32);
    camera.apply(request.preset);
    let aspect = request.width as f32 / request.height.max(1) as f32;
    Some((vertices, camera.view_proj(aspect)))
}

/// Runs the passage headless and renders the view to an RGBA image.
pub fn render(request: &SnapshotRequest) -> Result<image::RgbaImage, String> {
    let settings = RunSettings {
        model: request.model,
        terms: request.model.terms(),
        theta: request.theta,
        integration: request.integration,
        load: crate::app::load_choice::LoadChoice::Strip,
    };
    let snap = solver::run_headless(request.scenario.clone(), settings, request.until)?;
    let (vertices, view_proj) =
        scene_of(&snap, request).ok_or_else(|| "no bridge was built".to_string())?;
    offscreen::render_rgba(&vertices, view_proj, request.width, request.height)
        .map_err(|e| e.to_string())
}
