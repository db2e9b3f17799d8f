//! The interactive visualiser (eframe + egui, wgpu backend): panels for the scenario, the
//! bridge parameters, the speed and the mass model; the 3D view; live plots. The solver
//! runs on its own thread ([`solver`]); the UI only reads its snapshots and sends commands.

pub mod append_only;
pub mod code_check;
pub mod curves;
pub mod envelope_job;
pub mod flat_shapes;
pub mod fonts;
pub mod load_choice;
pub mod model_choice;
pub mod panels;
pub mod plots;
pub mod snapshot;
pub mod solver;
pub mod style;
pub mod view3d;
#[cfg(target_arch = "wasm32")]
pub mod web;

use crate::render::camera::OrbitCamera;
use crate::render::geometry::{FieldState, MemberField, Quantity};
use crate::render::scene::{self, Colouring, DeckLoad, Frame, Legend, Overlay, SceneInput};
use crate::scenario::Scenario;
use eframe::egui;
use model_choice::MassModel;
use solver::{RunSettings, Snapshot, SolverHandle};
use std::sync::Arc;
use web_time::Instant;

/// Options the app starts with.
#[derive(Debug, Clone)]
pub struct AppOptions {
    /// Scenario to open.
    pub scenario: Scenario,
    /// Run settings.
    pub settings: RunSettings,
    /// Start playing at once.
    pub autoplay: bool,
    /// Deterministic mode for tests: animations use egui's (mocked) clock only.
    pub deterministic: bool,
    /// Compute the DAF curves of every bridge and load in the background (off for the
    /// UI tests' fixed states, where the curves' progress would change the picture).
    pub curves: bool,
}

impl AppOptions {
    /// paper-300, NSA at ϑ = 0.38 (near the fundamental's resonance), playing.
    pub fn paper_300() -> Result<Self, crate::error::InputError> {
        Ok(Self {
            scenario: Scenario::load("paper-300", &[])?,
            settings: RunSettings::default(),
            autoplay: true,
            deterministic: false,
            curves: true,
        })
    }
}

/// Which plot the bottom panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotTab {
    /// Time history with the quasi-static reference, and the running DAF.
    History,
    /// DAF versus ϑ.
    DafCurve,
    /// Amplitude spectrum of the acceleration.
    Spectrum,
    /// Mode viewer.
    Modes,
    /// The code check: an envelope of code trains, the limits, the verdict.
    CodeCheck,
}

impl PlotTab {
    /// Every tab.
    pub const ALL: [Self; 5] = [
        Self::History,
        Self::DafCurve,
        Self::Spectrum,
        Self::Modes,
        Self::CodeCheck,
    ];

    /// Tab label.
    pub fn label(self) -> &'static str {
        match self {
            Self::History => "Time history",
            Self::DafCurve => "DAF vs ϑ",
            Self::Spectrum => "Spectrum",
            Self::Modes => "Modes",
            Self::CodeCheck => "Code check",
        }
    }
}

/// The response shown in the time history and the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Response {
    /// Girder at 0.5 L.
    GirderMid,
    /// Girder at 0.75 L.
    GirderThreeQuarter,
    /// Arch crown.
    Crown,
}

impl Response {
    /// Every response.
    pub const ALL: [Self; 3] = [Self::GirderMid, Self::GirderThreeQuarter, Self::Crown];

    /// Label.
    pub fn label(self) -> &'static str {
        match self {
            Self::GirderMid => "girder U3 at 0.5 L",
            Self::GirderThreeQuarter => "girder U3 at 0.75 L",
            Self::Crown => "arch crown U3",
        }
    }
}

/// What the 3D view and the plots are set to; everything the user can change that is
/// not a solver command.
#[derive(Debug, Clone)]
pub struct ViewState {
    /// Camera.
    pub camera: OrbitCamera,
    /// Displacement exaggeration.
    pub exaggeration: f64,
    /// Colouring quantity.
    pub quantity: Quantity,
    /// Show the undeformed ghost.
    pub ghost: bool,
    /// Bottom panel tab.
    pub tab: PlotTab,
    /// Selected response.
    pub response: Response,
    /// Mode shown by the mode viewer (index into the modes), when the Modes tab is open.
    pub mode: usize,
    /// Animate the mode shape.
    pub animate_mode: bool,
    /// Draw the strip's inertial force per metre as arrows, split into its parts.
    pub inertial_arrows: bool,
    /// The camera follows the front of the load.
    pub follow_load: bool,
}

/// The last 120 values of a timing, ms, with their mean and largest.
#[derive(Debug, Clone, Default)]
pub struct Timing {
    /// The values, oldest first.
    pub recent: Vec<f32>,
    /// Their mean.
    pub mean: f32,
    /// Their largest.
    pub max: f32,
}

impl Timing {
    fn push(&mut self, ms: f32) {
        if !(ms.is_finite() && ms >= 0.0) {
            return;
        }
        if self.recent.len() >= 120 {
            self.recent.remove(0);
        }
        self.recent.push(ms);
        self.max = self.recent.iter().copied().fold(0.0, f32::max);
        self.mean = self.recent.iter().sum::<f32>() / self.recent.len() as f32;
    }
}

/// Frame-time statistics for the debug readout.
#[derive(Debug, Clone, Default)]
pub struct FrameStats {
    /// CPU time of the app's `ui` (panels, plots, scene building), ms.
    pub ui: Timing,
    /// CPU time of the whole previous frame as eframe measures it (ui, tessellation,
    /// rendering and submission, without the wait for vsync), ms.
    pub frame: Timing,
    /// Wall time between frames (egui's frame interval), ms.
    pub interval: Timing,
    /// The in-frame solver's part of `ui` ([`solver::RoundTimes`]; zeros natively, where
    /// the solver has its thread), ms: handling commands (building a bridge), stepping the
    /// passage, stepping the DAF curves, publishing.
    pub solver: [Timing; 4],
    /// Frames drawn.
    pub frames: u64,
}

/// The drawn state between two solver publications ("fix your timestep"): the view
/// shows the state at `shown_t`, which runs at the playback rate from where the view was
/// when the latest state arrived (`from_t`) to that state's time (`to_t`) and waits there.
#[derive(Debug, Clone, Copy, Default)]
struct Motion {
    from_t: f64,
    to_t: f64,
    shown_t: f64,
    from_front: f64,
    to_front: f64,
}

impl Motion {
    /// How far from the start to the latest state the view is, 0..1.
    fn alpha(&self) -> f64 {
        let span = self.to_t - self.from_t;
        if span > 0.0 {
            ((self.shown_t - self.from_t) / span).clamp(0.0, 1.0)
        } else {
            1.0
        }
    }

    /// The load's front as drawn, m.
    fn front(&self) -> f64 {
        self.from_front + (self.to_front - self.from_front) * self.alpha()
    }
}

/// The fixed geometry of the current bridge, rebuilt when a new bridge arrives.
struct GeometryCache {
    generation: u64,
    field: MemberField,
    serial: u64,
    /// The latest published state.
    state: FieldState,
    /// Where the drawn state's interpolation starts.
    from: FieldState,
    /// The drawn state while it is between `from` and `state`.
    shown: FieldState,
    motion: Motion,
    mode_key: Option<(usize, u64)>,
    mode_state: FieldState,
    /// The comparison's other models, sampled like `state`.
    comparison: Vec<(MassModel, FieldState)>,
}

/// The eframe application.
pub struct TiedArchApp {
    /// Solver thread handle.
    pub solver: SolverHandle,
    /// View settings.
    pub view: ViewState,
    /// Frame statistics.
    pub stats: FrameStats,
    /// The parameter panel's edit buffers.
    pub panel: panels::PanelState,
    /// The code check tab (envelope of code trains, verdict).
    pub code_check: code_check::CodeCheck,
    /// The user's train being written in the Load panel (kept across scenarios).
    pub user_train: load_choice::UserTrain,
    settings: RunSettings,
    playback_rate: f64,
    geometry: Option<GeometryCache>,
    gpu: bool,
    deterministic: bool,
    frame_log: bool,
    last_frame_log: Instant,
}

impl TiedArchApp {
    /// Builds the app: installs the wgpu pipeline and starts the solver thread.
    pub fn new(cc: &eframe::CreationContext<'_>, options: AppOptions) -> std::io::Result<Self> {
        let gpu = view3d::install(cc) && flat_shapes::install(cc);
        fonts::install_fallback(&cc.egui_ctx);
        let ctx = cc.egui_ctx.clone();
        let solver = SolverHandle::spawn(
            options.scenario.clone(),
            options.settings.clone(),
            options.autoplay,
            options.curves,
            Box::new(move || ctx.request_repaint()),
        )?;
        let b = &options.scenario.bridge;
        Ok(Self {
            solver,
            view: ViewState {
                camera: OrbitCamera::framing(b.span as f32, (b.span * b.rise_ratio) as f32),
                exaggeration: 20.0,
                quantity: Quantity::AxialForce,
                ghost: true,
                tab: PlotTab::History,
                response: Response::GirderMid,
                mode: 0,
                animate_mode: true,
                inertial_arrows: true,
                follow_load: false,
            },
            stats: FrameStats::default(),
            panel: panels::PanelState::new(&options.scenario),
            code_check: code_check::CodeCheck::default(),
            user_train: load_choice::UserTrain::default(),
            settings: options.settings,
            playback_rate: solver::DEFAULT_PLAYBACK_RATE,
            geometry: None,
            gpu,
            deterministic: options.deterministic,
            frame_log: std::env::var_os("TIEDARCH_FRAME_LOG").is_some(),
            last_frame_log: Instant::now(),
        })
    }

    /// The run settings the UI holds (what it last sent).
    pub fn settings(&self) -> RunSettings {
        self.settings.clone()
    }

    /// Sends new run settings (restarts the run from the dead-load state).
    pub fn set_settings(&mut self, settings: RunSettings) {
        if settings != self.settings {
            self.settings = settings.clone();
            self.solver.send(solver::Command::SetRun(settings));
        }
    }

    /// Whether the 3D view can draw (a wgpu renderer was found).
    pub fn has_gpu(&self) -> bool {
        self.gpu
    }

    fn refresh_geometry(&mut self, snap: &Snapshot) {
        let Some(bridge) = snap.bridge.as_ref() else {
            return;
        };
        let stale = self
            .geometry
            .as_ref()
            .is_none_or(|g| g.generation != snap.bridge_generation);
        if stale {
            let field = MemberField::new(&bridge.model, &bridge.dead.solution.q);
            self.view.camera.span = field.span as f32;
            self.view.camera.height = field.height as f32;
            self.geometry = Some(GeometryCache {
                generation: snap.bridge_generation,
                field,
                serial: u64::MAX,
                state: FieldState::default(),
                from: FieldState::default(),
                shown: FieldState::default(),
                motion: Motion::default(),
                mode_key: None,
                mode_state: FieldState::default(),
                comparison: Vec::new(),
            });
        }
        let Some(g) = self.geometry.as_mut() else {
            return;
        };
        if g.serial != snap.serial && snap.displacement.len() == bridge.model.n_equations {
            let state = g.field.evaluate(
                &bridge.model,
                &snap.displacement,
                Some((&snap.beam_axial, &snap.cable_axial)),
            );
            let m = g.motion;
            // Playing on in the same run: glide on from what is drawn; else jump.
            let glide = !self.deterministic
                && snap.status == solver::RunStatus::Playing
                && g.serial != u64::MAX
                && snap.time >= m.shown_t
                && snap.time - m.shown_t < 1.0;
            if glide {
                if m.alpha() < 1.0 {
                    std::mem::swap(&mut g.from, &mut g.shown);
                } else {
                    std::mem::swap(&mut g.from, &mut g.state);
                }
                g.motion.from_t = m.shown_t;
                g.motion.from_front = m.front();
            } else {
                g.motion.from_t = snap.time;
                g.motion.shown_t = snap.time;
                g.motion.from_front = snap.strip_front;
            }
            g.motion.to_t = snap.time;
            g.motion.to_front = snap.strip_front;
            g.state = state;
            g.comparison = snap
                .comparison
                .iter()
                .filter(|t| t.displacement.len() == bridge.model.n_equations)
                .map(|t| {
                    let state = g.field.evaluate(&bridge.model, &t.displacement, None);
                    (t.model, state)
                })
                .collect();
            g.serial = snap.serial;
        }
    }

    /// Moves the drawn state on by a frame of `dt` s of wall time at the playback rate.
    fn glide(&mut self, dt: f64) {
        let Some(g) = self.geometry.as_mut() else {
            return;
        };
        let m = &mut g.motion;
        let step = if dt.is_finite() {
            dt.clamp(0.0, 0.1)
        } else {
            0.0
        };
        m.shown_t = (m.shown_t + step * self.playback_rate).clamp(m.from_t, m.to_t);
        let alpha = m.alpha();
        if alpha < 1.0 {
            g.shown.lerp_into(&g.from, &g.state, alpha);
        }
    }

    /// The triangles and legend of this frame.
    fn scene(&mut self, snap: &Snapshot, time: f64) -> (Frame, Option<Legend>) {
        let Some(bridge) = snap.bridge.as_ref() else {
            return (Frame::default(), None);
        };
        let Some(g) = self.geometry.as_mut() else {
            return (Frame::default(), None);
        };
        let track = bridge.scenario.load.eccentricity;
        if self.view.tab == PlotTab::Modes
            && let Some(mode) = snap.modes.get(self.view.mode)
        {
            let key = (self.view.mode, snap.bridge_generation);
            if g.mode_key != Some(key) {
                g.mode_state = g.field.evaluate(&bridge.model, &mode.shape, None);
                // Scale so that the largest displacement is 1 m before the exaggeration.
                let largest = g
                    .mode_state
                    .displacement
                    .iter()
                    .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
                    .filter(|v| v.is_finite())
                    .fold(0.0, f64::max);
                if largest > 0.0 {
                    for d in &mut g.mode_state.displacement {
                        for c in d.iter_mut() {
                            *c /= largest;
                        }
                    }
                }
                g.mode_key = Some(key);
            }
            // Shown at 5 % of the span at the peak of the cycle.
            let phase = if self.view.animate_mode {
                (2.0 * std::f64::consts::PI * 0.5 * time).sin()
            } else {
                1.0
            };
            let input = SceneInput {
                field: &g.field,
                state: Some(&g.mode_state),
                exaggeration: 0.05 * g.field.span * phase,
                colouring: Colouring::Displacement,
                ghost: self.view.ghost,
                track,
                load: None,
                overlays: &[],
                arrows: &[],
            };
            return scene::build(&input);
        }
        let colouring = match self.view.quantity {
            Quantity::Daf => Colouring::HangerDaf(&snap.hanger_daf),
            q => Colouring::Quantity(q),
        };
        let arrows = if self.view.inertial_arrows {
            inertial_arrows(bridge, snap)
        } else {
            Vec::new()
        };
        // Comparing: the chosen model's girder in its colour, then the others' in theirs.
        let chosen = (snap.comparing && g.serial != u64::MAX).then_some(Overlay {
            state: &g.state,
            colour: style::colour(snap.settings.model),
        });
        let overlays: Vec<Overlay<'_>> = chosen
            .into_iter()
            .chain(g.comparison.iter().map(|(m, state)| Overlay {
                state,
                colour: style::colour(*m),
            }))
            .collect();
        let drawn = if g.motion.alpha() < 1.0 {
            &g.shown
        } else {
            &g.state
        };
        let front = g.motion.front();
        if self.view.follow_load {
            self.view.camera.follow(front as f32);
        }
        let input = SceneInput {
            field: &g.field,
            state: (g.serial != u64::MAX).then_some(drawn),
            exaggeration: self.view.exaggeration,
            colouring,
            ghost: self.view.ghost,
            track,
            load: Some(deck_load(snap, front)),
            overlays: &overlays,
            arrows: &arrows,
        };
        scene::build(&input)
    }
}

impl eframe::App for TiedArchApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = Instant::now();
        self.solver.pump();
        let round = self.solver.round_times();
        for (t, ms) in self.stats.solver.iter_mut().zip([
            round.commands,
            round.passage,
            round.curves,
            round.publish,
        ]) {
            t.push(ms);
        }
        let snap = self.solver.latest();
        self.refresh_geometry(&snap);
        let time = ui.input(|i| i.time);
        self.glide(f64::from(ui.input(|i| i.stable_dt)));
        egui::Panel::top("status").show(ui, |ui| panels::status_ui(ui, self, &snap));
        egui::Panel::left("controls")
            .default_size(330.0)
            .resizable(true)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| panels::controls_ui(ui, self, &snap));
            });
        egui::Panel::bottom("plots")
            .exact_size(260.0)
            .resizable(true)
            .show(ui, |ui| plots::plots_ui(ui, self, &snap));
        let (triangles, legend) = self.scene(&snap, time);
        let gpu = self.gpu;
        egui::CentralPanel::default().show(ui, |ui| {
            panels::view_toolbar_ui(ui, self);
            if let solver::RunStatus::Diverged { cause, .. } = &snap.status {
                panels::banner(
                    ui,
                    &format!("The run {cause}. Showing the last good state."),
                );
            }
            if let solver::RunStatus::Rejected(why) = &snap.status {
                panels::banner(ui, &format!("The bridge could not be built: {why}"));
            }
            let caption = caption(&snap, &self.view);
            view3d::view_ui(
                ui,
                &mut self.view.camera,
                Arc::new(triangles),
                legend.as_ref(),
                &view_key(
                    &snap,
                    self.view.inertial_arrows && self.view.tab != PlotTab::Modes,
                ),
                &caption,
                gpu,
            );
        });
        #[cfg(target_arch = "wasm32")]
        web::frame_ui(ui, self, &snap);
        self.code_check.send(&mut self.solver);
        let busy = matches!(
            snap.status,
            solver::RunStatus::Playing | solver::RunStatus::Building
        ) || snap.curve_progress.is_some();
        // Playing (or animating a mode): redraw at the display's rate.
        let animating = snap.status == solver::RunStatus::Playing
            || (self.view.tab == PlotTab::Modes && self.view.animate_mode);
        if animating && !self.deterministic {
            ui.ctx().request_repaint();
        } else if busy && !self.deterministic {
            ui.ctx()
                .request_repaint_after(std::time::Duration::from_millis(100));
        }
        self.stats.ui.push(started.elapsed().as_secs_f32() * 1e3);
        self.stats.interval.push(ui.input(|i| i.unstable_dt) * 1e3);
        if let Some(cpu) = frame.info().cpu_usage {
            self.stats.frame.push(cpu * 1e3);
        }
        self.stats.frames += 1;
        if self.frame_log && self.last_frame_log.elapsed().as_secs_f32() > 1.0 {
            self.last_frame_log = Instant::now();
            eprintln!(
                "frame: cpu {:.2} ms mean, {:.2} ms max; ui {:.2} ms mean, {:.2} ms max; interval {:.1} ms mean, {:.1} ms max; over {} frames ({} in all); solver {:.0} steps/s; curves {:?}",
                self.stats.frame.mean,
                self.stats.frame.max,
                self.stats.ui.mean,
                self.stats.ui.max,
                self.stats.interval.mean,
                self.stats.interval.max,
                self.stats.ui.recent.len(),
                self.stats.frames,
                snap.steps_per_second,
                snap.curve_progress
            );
        }
    }
}

/// The largest |part| of the strip's inertial force, N/m, for each part.
fn inertial_peaks(snap: &Snapshot) -> [f64; 3] {
    let mut m = [0.0f64; 3];
    for f in snap.inertial.iter() {
        for (m, v) in m.iter_mut().zip([f.standard, f.coriolis, f.centripetal]) {
            if v.is_finite() {
                *m = m.max(v.abs());
            }
        }
    }
    m
}

/// The load on the deck in a snapshot, its front at X1 = `front`: its train, or the
/// strip.
pub fn deck_load(snap: &Snapshot, front: f64) -> DeckLoad<'_> {
    match snap.train.as_deref() {
        Some(train) => DeckLoad::Train { front, train },
        None => DeckLoad::Strip {
            front,
            length: snap.strip_length,
        },
    }
}

/// The scale of the inertial-force arrows, N/m per metre drawn: the round number (1, 2 or
/// 5 times a power of ten) that draws the largest part at most 6 % of the span long.
fn arrow_scale(snap: &Snapshot, span: f64) -> Option<f64> {
    let largest = inertial_peaks(snap).into_iter().fold(0.0, f64::max);
    if !(largest > 0.0 && largest.is_finite() && span > 0.0) {
        return None;
    }
    let wanted = largest / (0.06 * span);
    let decade = 10f64.powf(wanted.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&s| s >= wanted)
}

/// The strip's inertial force per metre as vertical arrows standing on the deformed deck,
/// the three parts side by side across the track, in the scale of [`arrow_scale`].
fn inertial_arrows(
    bridge: &crate::bridge::prestressed::PrestressedBridge,
    snap: &Snapshot,
) -> Vec<scene::Arrow> {
    let Some(scale) = arrow_scale(snap, bridge.model.span) else {
        return Vec::new();
    };
    let e = bridge.scenario.load.eccentricity;
    let mut out = Vec::new();
    for f in snap.inertial.iter() {
        for (k, v) in [f.standard, f.coriolis, f.centripetal]
            .into_iter()
            .enumerate()
        {
            if v == 0.0 || !v.is_finite() {
                continue;
            }
            out.push(scene::Arrow {
                x1: f.x1,
                lateral: e + 1.5 * (k as f64 - 1.0),
                length: v / scale,
                colour: style::INERTIAL_COLOURS[k],
            });
        }
    }
    out
}

/// The names of what the view draws in fixed colours: the comparison's girders and the
/// inertial-force arrows with their largest values.
fn view_key(snap: &Snapshot, arrows: bool) -> Vec<(String, egui::Color32)> {
    let mut key = comparison_key(snap);
    let span = snap.bridge.as_ref().map_or(0.0, |b| b.model.span);
    if arrows && let Some(scale) = arrow_scale(snap, span) {
        key.push((
            format!("arrows: 1 m drawn = {} kN/m", scale / 1e3),
            egui::Color32::GRAY,
        ));
        let names = ["standard −λü", "Coriolis −2λc u̇'", "centripetal −λc²u''"];
        for ((name, peak), c) in names
            .iter()
            .zip(inertial_peaks(snap))
            .zip(style::INERTIAL_COLOURS)
        {
            if peak > 0.0 {
                key.push((
                    format!("{name}: up to {:.1} kN/m", peak / 1e3),
                    style::rgb32(c),
                ));
            }
        }
    }
    key
}

/// The "what you are seeing" sentence under the view: the mode shown, or the load and
/// what the mass model adds, with the scale of the picture.
fn caption(snap: &Snapshot, view: &ViewState) -> String {
    if view.tab == PlotTab::Modes
        && let Some(m) = snap.modes.get(view.mode)
    {
        return format!(
            "Mode {} ({:.3} Hz, {}): the bridge's free vibration about the prestressed \
             dead-load state, its largest displacement drawn 5 % of the span; ghost: the \
             undeformed bridge.",
            m.index,
            m.frequency_hz,
            m.class.name()
        );
    }
    let load = match snap.train.as_deref() {
        Some(t) => format!("{}: {} axles", t.name, t.axles.len()),
        None => format!("the strip p over L_p = {:.0} m", snap.strip_length),
    };
    let arrows = if view.inertial_arrows && !snap.inertial.is_empty() {
        " Arrows: the strip's inertial force per metre in its parts, in the key's scale."
    } else {
        ""
    };
    format!(
        "{load} at c = {:.1} m/s; {}. Displacements drawn {:.0}× larger, coloured by {}.{arrows}",
        snap.speed_mps,
        model_choice::meaning(snap.settings.model),
        view.exaggeration,
        view.quantity.label()
    )
}

/// The colours of the comparison's girders, named (empty unless comparing).
fn comparison_key(snap: &Snapshot) -> Vec<(String, egui::Color32)> {
    if !snap.comparing {
        return Vec::new();
    }
    let chosen = snap.settings.model;
    let chosen_name = if snap.settings.terms == chosen.terms() {
        model_choice::label(chosen)
    } else {
        format!("{} (terms switched)", model_choice::label(chosen))
    };
    std::iter::once((chosen_name, style::colour32(chosen)))
        .chain(snap.comparison.iter().map(|t| {
            let name = match &t.diverged {
                Some((time, _)) => {
                    format!("{} diverged at {time:.2} s", model_choice::label(t.model))
                }
                None => model_choice::label(t.model),
            };
            (name, style::colour32(t.model))
        }))
        .collect()
}

/// Opens the window (wgpu backend) and runs the app until it is closed.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(options: AppOptions) -> Result<(), String> {
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("tiedarch: tied-arch bridge under a moving train")
            .with_inner_size([1280.0, 720.0]),
        renderer: eframe::Renderer::Wgpu,
        // Two frames in flight, not eframe's one: the UI thread lays out and tessellates
        // the next frame while the adapter still draws the last (on a software rasteriser
        // such as lavapipe, its threads rasterise while the UI thread works).
        wgpu_options: eframe::egui_wgpu::WgpuConfiguration::default()
            .with_surface_config(eframe::egui_wgpu::SurfaceConfig::HIGH_THROUGHPUT),
        // Undithered, as the kittest snapshots are: egui's flat colours do not dither
        // anyway, and our flat shapes (`flat_shapes`) then give egui's pixels.
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "tiedarch",
        native,
        Box::new(move |cc| {
            let app = TiedArchApp::new(cc, options)?;
            Ok(Box::new(app) as Box<dyn eframe::App>)
        }),
    )
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_drawn_state_glides_from_where_it_was_to_the_latest_and_waits_there() {
        let state = |w: f64| FieldState {
            displacement: vec![[0.0, 0.0, w]],
            axial: vec![10.0 * w],
            moment: vec![0.0],
            rotation: vec![[w, 0.0, 0.0]],
        };
        let (from, to) = (state(0.0), state(-2.0));
        let mut m = Motion {
            from_t: 1.0,
            to_t: 1.1,
            shown_t: 1.0,
            from_front: 100.0,
            to_front: 112.0,
        };
        assert_eq!(m.alpha(), 0.0);
        m.shown_t = 1.025;
        assert!((m.alpha() - 0.25).abs() < 1e-12);
        assert!((m.front() - 103.0).abs() < 1e-9);
        let mut shown = FieldState::default();
        shown.lerp_into(&from, &to, m.alpha());
        assert!((shown.displacement[0][2] + 0.5).abs() < 1e-12);
        assert!((shown.axial[0] + 5.0).abs() < 1e-12);
        assert!((shown.rotation[0][0] + 0.5).abs() < 1e-12);
        // Past the latest state's time the view waits there; a jump has nothing to glide.
        m.shown_t = 2.0;
        assert_eq!(m.alpha(), 1.0);
        assert_eq!(m.front(), 112.0);
        let jump = Motion {
            from_t: 3.0,
            to_t: 3.0,
            shown_t: 3.0,
            from_front: 7.0,
            to_front: 7.0,
        };
        assert_eq!(jump.alpha(), 1.0);
    }

    #[test]
    fn the_arrow_scale_is_a_round_number_that_keeps_the_largest_part_within_6_percent() {
        use crate::loads::moving_strip::InertialForce;
        let mut snap = Snapshot::empty();
        snap.inertial = Arc::new(vec![InertialForce {
            x1: 10.0,
            standard: 13.6e3,
            coriolis: -30.0e3,
            centripetal: 20.8e3,
        }]);
        // 30 kN/m over 6 % of 300 m = 18 m wants 1.67 kN/m per metre: 2 kN/m.
        let scale = arrow_scale(&snap, 300.0).expect("a scale");
        assert!((scale - 2e3).abs() < 1e-9, "{scale}");
        assert!(30.0e3 / scale <= 0.06 * 300.0);
        snap.inertial = Arc::new(Vec::new());
        assert_eq!(arrow_scale(&snap, 300.0), None);
    }
}
