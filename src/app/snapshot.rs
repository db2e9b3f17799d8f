//! `tiedarch snapshot`: the 3D view rendered offscreen with the same pipeline as the
//! window, from a headless run, to a PNG.

use super::load_choice::LoadChoice;
use super::model_choice::MassModel;
use super::solver::{self, RunSettings, Snapshot, Until};
use crate::render::camera::{OrbitCamera, ViewPreset};
use crate::render::geometry::{MemberField, Quantity};
use crate::render::offscreen::{self, Offscreen};
use crate::render::scene::{self, Colouring, Frame, SceneInput};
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
    /// The moving load: the scenario's strip or a train.
    pub load: LoadChoice,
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

/// The triangles and camera matrix of a snapshot's 3D view.
pub fn scene_of(snap: &Snapshot, request: &SnapshotRequest) -> Option<(Frame, glam::Mat4)> {
    let bridge = snap.bridge.as_ref()?;
    let field = MemberField::new(&bridge.model, &bridge.dead.solution.q);
    Some(frame_of(snap, request, &field))
}

/// The triangles and camera matrix of a snapshot's 3D view over the sampled members.
fn frame_of(
    snap: &Snapshot,
    request: &SnapshotRequest,
    field: &MemberField,
) -> (Frame, glam::Mat4) {
    let Some(bridge) = snap.bridge.as_ref() else {
        return (Frame::default(), glam::Mat4::IDENTITY);
    };
    let state = field.evaluate(
        &bridge.model,
        &snap.displacement,
        Some((&snap.beam_axial, &snap.cable_axial)),
    );
    let input = SceneInput {
        field,
        state: Some(&state),
        exaggeration: request.exaggeration,
        colouring: Colouring::Quantity(request.quantity),
        ghost: true,
        track: bridge.scenario.load.eccentricity,
        load: Some(super::deck_load(snap, snap.strip_front)),
        overlays: &[],
        arrows: &[],
    };
    let (frame, _legend) = scene::build(&input);
    let mut camera = OrbitCamera::framing(field.span as f32, field.height as f32);
    camera.apply(request.preset);
    let aspect = request.width as f32 / request.height.max(1) as f32;
    (frame, camera.view_proj(aspect))
}

/// Runs the request's passage headless to its stop.
fn passage(request: &SnapshotRequest) -> Result<Snapshot, String> {
    let settings = RunSettings {
        model: request.model,
        terms: request.model.terms(),
        theta: request.theta,
        integration: request.integration,
        load: request.load.clone(),
    };
    solver::run_headless(request.scenario.clone(), settings, request.until)
}

/// Runs the passage headless and renders the view to an RGBA image.
pub fn render(request: &SnapshotRequest) -> Result<image::RgbaImage, String> {
    let snap = passage(request)?;
    let (frame, view_proj) =
        scene_of(&snap, request).ok_or_else(|| "no bridge was built".to_string())?;
    offscreen::render_rgba(&frame, view_proj, request.width, request.height)
        .map_err(|e| e.to_string())
}

/// Frame times of the 3D view alone, ms: building its triangles from the state (the
/// members sampled once, as the window does) and rendering them on the GPU, waited for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewTimes {
    /// Frames timed.
    pub frames: usize,
    /// Triangles per frame.
    pub triangles: usize,
    /// MSAA samples per pixel.
    pub samples: u32,
    /// Mean and largest time to build a frame's triangles, ms.
    pub build_ms: (f64, f64),
    /// Mean and largest time to render a frame and wait for it, ms.
    pub render_ms: (f64, f64),
}

/// A passage stopped where its request says, its members sampled once (as the window
/// samples them) and an offscreen device with the view's pipeline: the 3D view built and
/// rendered again and again, for the renderer's benchmarks (`tiedarch snapshot --bench`,
/// `benches/view3d.rs`).
pub struct ViewRig {
    request: SnapshotRequest,
    snap: Snapshot,
    field: MemberField,
    gpu: Offscreen,
}

impl ViewRig {
    /// Runs the request's passage headless to its stop and opens the device with at most
    /// `max_samples` MSAA samples (1: none).
    pub fn new(request: &SnapshotRequest, max_samples: u32) -> Result<Self, String> {
        let snap = passage(request)?;
        let bridge = snap.bridge.as_ref().ok_or("no bridge was built")?;
        let field = MemberField::new(&bridge.model, &bridge.dead.solution.q);
        let gpu = Offscreen::new(max_samples).map_err(|e| e.to_string())?;
        Ok(Self {
            request: request.clone(),
            snap,
            field,
            gpu,
        })
    }

    /// The view's triangles and camera matrix, built from the stopped state.
    pub fn build(&self) -> (Frame, glam::Mat4) {
        frame_of(&self.snap, &self.request, &self.field)
    }

    /// Renders a built view at the request's size and waits for the GPU.
    pub fn render(&mut self, frame: &Frame, view_proj: glam::Mat4) -> Result<(), String> {
        let (w, h) = (self.request.width, self.request.height);
        self.gpu
            .draw(frame, view_proj, w, h)
            .map_err(|e| e.to_string())
    }

    /// MSAA samples per pixel.
    pub fn samples(&self) -> u32 {
        self.gpu.samples()
    }
}

/// Runs the passage headless, then builds and renders its view `frames` times (after one
/// untimed frame) with at most `max_samples` MSAA samples, for the renderer's benchmark
/// (`tiedarch snapshot --bench`).
pub fn bench(
    request: &SnapshotRequest,
    frames: usize,
    max_samples: u32,
) -> Result<ViewTimes, String> {
    let mut rig = ViewRig::new(request, max_samples)?;
    let (frame, view_proj) = rig.build();
    rig.render(&frame, view_proj)?;
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
        (mean, v.iter().copied().fold(0.0, f64::max))
    };
    let (mut build, mut render) = (Vec::new(), Vec::new());
    for _ in 0..frames.max(1) {
        let t0 = web_time::Instant::now();
        let (frame, view_proj) = rig.build();
        let t1 = web_time::Instant::now();
        rig.render(&frame, view_proj)?;
        build.push((t1 - t0).as_secs_f64() * 1e3);
        render.push(t1.elapsed().as_secs_f64() * 1e3);
    }
    Ok(ViewTimes {
        frames: build.len(),
        triangles: frame.vertices.len() / 3,
        samples: rig.samples(),
        build_ms: stats(&build),
        render_ms: stats(&render),
    })
}
