//! The code check tab: an envelope of code trains over a speed range
//! (`tiedarch::analyses::envelope::run`, the same as `tiedarch envelope`), run in the
//! background on its own thread (rayon inside) while the passage keeps playing, then drawn
//! with the code's limits and factors: the deck-acceleration envelope over the limit bands,
//! the DAF envelopes with each member's Φ2, the resonance and cancellation speeds on the
//! speed axis, and the verdict (which check governs, at which speed).
//!
//! A page has no threads, so in the browser the tab says where to run it instead.

use super::solver::Snapshot;
use super::style::{
    ERROR_TEXT, MEMBER_COLOURS, OK_TEXT, PHI2_COLOUR, RESONANCE_COLOUR, acceleration_bands,
};
use crate::analyses::bridge_code::Member;
#[cfg(not(target_arch = "wasm32"))]
use crate::analyses::envelope::EnvelopeSpec;
use crate::analyses::envelope::{self, Envelope, Point};
use crate::analyses::sweep::{CaseStatus, grid};
#[cfg(not(target_arch = "wasm32"))]
use crate::loads::{
    moving_strip::MassModel,
    trains::{HSLM_A, Train},
};
use crate::scenario::Method;
use eframe::egui;
use egui_plot::{HLine, Legend, Line, LineStyle, Plot, VLine};
#[cfg(not(target_arch = "wasm32"))]
use std::sync::atomic::AtomicUsize;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use web_time::Instant;

/// Which trains the envelope runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainSet {
    /// HSLM-A1 … A10.
    HslmA,
    /// LM71 alone.
    Lm71,
}

impl TrainSet {
    fn label(self) -> &'static str {
        match self {
            Self::HslmA => "HSLM-A1 … A10",
            Self::Lm71 => "LM71",
        }
    }

    /// How many trains the set holds.
    #[cfg(not(target_arch = "wasm32"))]
    fn count(self) -> usize {
        match self {
            Self::HslmA => HSLM_A.len(),
            Self::Lm71 => 1,
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn trains(self, span: f64, gravity: f64) -> Result<Vec<Train>, String> {
        match self {
            Self::HslmA => Ok(Train::hslm_a_all(gravity)),
            Self::Lm71 => Train::lm71_for_span(span, gravity)
                .map(|t| vec![t])
                .map_err(|e| e.to_string()),
        }
    }
}

/// The envelope's inputs as the tab edits them.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeInputs {
    /// Trains.
    pub trains: TrainSet,
    /// Lowest speed, km/h.
    pub from_kmh: f64,
    /// Highest speed, km/h.
    pub to_kmh: f64,
    /// Speed step, km/h.
    pub step_kmh: f64,
    /// Line speed, km/h (Annex C's factor is taken there).
    pub line_kmh: f64,
    /// Modal superposition (fast) or the direct solver.
    pub method: Method,
}

impl Default for EnvelopeInputs {
    /// The README's envelope, coarser: 150 … 420 km/h every 10 km/h, line speed 350 km/h.
    fn default() -> Self {
        Self {
            trains: TrainSet::HslmA,
            from_kmh: 150.0,
            to_kmh: 420.0,
            step_kmh: 10.0,
            line_kmh: 350.0,
            method: Method::Modal,
        }
    }
}

impl EnvelopeInputs {
    /// The speeds, m/s, or what is wrong with the range (field, value, what is allowed).
    pub fn speeds_mps(&self) -> Result<Vec<f64>, String> {
        let ok = envelope::speed_allowed;
        if !ok(self.from_kmh) || !ok(self.to_kmh) || self.to_kmh < self.from_kmh {
            return Err(format!(
                "speeds {} … {} km/h: allowed 0 < from ≤ to ≤ {} km/h",
                self.from_kmh,
                self.to_kmh,
                envelope::MAX_SPEED_KMH
            ));
        }
        if !(self.step_kmh.is_finite() && self.step_kmh >= 1.0) {
            return Err(format!(
                "step {} km/h: allowed at least 1 km/h",
                self.step_kmh
            ));
        }
        let kmh = grid(self.from_kmh, self.to_kmh, self.step_kmh);
        if kmh.len() > 200 {
            return Err(format!("{} speeds: allowed at most 200", kmh.len()));
        }
        Ok(kmh.into_iter().map(|v| v / 3.6).collect())
    }
}

/// An envelope running in the background.
struct Job {
    #[cfg(not(target_arch = "wasm32"))]
    done: Arc<AtomicUsize>,
    #[cfg(not(target_arch = "wasm32"))]
    total: usize,
    cancel: Arc<AtomicBool>,
    outcome: Arc<Mutex<Option<Result<Envelope, String>>>>,
    started: Instant,
    /// The bridge it runs on ([`Snapshot::bridge_generation`] when it was started): its
    /// envelope is that bridge's, whatever bridge is current when it ends.
    generation: u64,
}

/// The tab's state.
#[derive(Default)]
pub struct CodeCheck {
    /// The inputs being edited.
    pub inputs: EnvelopeInputs,
    job: Option<Job>,
    /// The last finished envelope, and the bridge it was run on.
    result: Option<(u64, Arc<Envelope>, f64)>,
    /// The last refusal or failure, and the bridge it was of.
    error: Option<(u64, String)>,
}

impl CodeCheck {
    /// Whether an envelope is running.
    pub fn running(&self) -> bool {
        self.job.is_some()
    }

    /// The finished envelope for the snapshot's bridge.
    pub fn envelope(&self, snap: &Snapshot) -> Option<&Envelope> {
        self.current(snap).map(|(e, _)| e.as_ref())
    }

    /// Why the last run was refused or failed, where that was on the snapshot's bridge.
    pub fn error(&self, snap: &Snapshot) -> Option<&str> {
        self.error
            .as_ref()
            .filter(|(generation, _)| *generation == snap.bridge_generation)
            .map(|(_, e)| e.as_str())
    }

    /// The finished envelope for the snapshot's bridge and its wall time, s.
    fn current(&self, snap: &Snapshot) -> Option<(&Arc<Envelope>, f64)> {
        self.result
            .as_ref()
            .filter(|(generation, _, _)| *generation == snap.bridge_generation)
            .map(|(_, e, wall)| (e, *wall))
    }

    /// Starts the envelope on the snapshot's bridge in the background, in place of a
    /// running one (cancelled); `wake` repaints.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn start(&mut self, snap: &Snapshot, wake: impl Fn() + Send + Sync + 'static) {
        let generation = snap.bridge_generation;
        let (Some(bridge), Some(facts)) = (snap.bridge.clone(), snap.facts.clone()) else {
            self.error = Some((generation, "the bridge is still being built".into()));
            return;
        };
        let speeds = match self.inputs.speeds_mps() {
            Ok(v) => v,
            Err(e) => {
                self.error = Some((generation, e));
                return;
            }
        };
        let trains = match self
            .inputs
            .trains
            .trains(bridge.model.span, bridge.scenario.steel.gravity)
        {
            Ok(t) => t,
            Err(e) => {
                self.error = Some((generation, e));
                return;
            }
        };
        let spec = EnvelopeSpec {
            trains,
            speeds_mps: speeds,
            line_speed_mps: self.inputs.line_kmh / 3.6,
            model: MassModel::Mfm,
            method: self.inputs.method,
        };
        if let Err(e) = envelope::check_spec(&spec) {
            self.error = Some((generation, e.to_string()));
            return;
        }
        let job = Job {
            done: Arc::new(AtomicUsize::new(0)),
            total: spec.trains.len() * spec.speeds_mps.len(),
            cancel: Arc::new(AtomicBool::new(false)),
            outcome: Arc::new(Mutex::new(None)),
            started: Instant::now(),
            generation,
        };
        let (done, cancel, outcome) = (
            Arc::clone(&job.done),
            Arc::clone(&job.cancel),
            Arc::clone(&job.outcome),
        );
        self.cancel();
        let wake = Arc::new(wake);
        let spawned = std::thread::Builder::new()
            .name("tiedarch-envelope".into())
            .spawn(move || {
                // The modes are copied here, not in the frame that started it.
                let variant = crate::analyses::sweep::Variant {
                    sets: Vec::new(),
                    bridge,
                    facts: (*facts).clone(),
                };
                let tick = || {
                    done.fetch_add(1, Ordering::Relaxed);
                    wake();
                };
                let stop = || cancel.load(Ordering::Relaxed);
                let result = envelope::run(&variant, &spec, &tick, &stop);
                let result = match result {
                    Ok(_) if stop() => Err("cancelled".to_string()),
                    r => r.map_err(|e| e.to_string()),
                };
                match outcome.lock() {
                    Ok(mut slot) => *slot = Some(result),
                    Err(poisoned) => *poisoned.into_inner() = Some(result),
                }
                wake();
            });
        match spawned {
            Ok(_) => {
                self.error = None;
                self.job = Some(job);
            }
            Err(e) => {
                self.error = Some((
                    generation,
                    format!("could not start the envelope thread: {e}"),
                ));
            }
        }
    }

    /// Takes a finished job's outcome, tagged with the bridge it was started on (the tab
    /// calls it every frame; it never waits for the job).
    pub fn poll(&mut self) {
        let Some(job) = &self.job else {
            return;
        };
        let outcome = match job.outcome.lock() {
            Ok(mut slot) => slot.take(),
            Err(poisoned) => poisoned.into_inner().take(),
        };
        if let Some(outcome) = outcome {
            let wall = job.started.elapsed().as_secs_f64();
            match outcome {
                Ok(e) => self.result = Some((job.generation, Arc::new(e), wall)),
                Err(e) => self.error = Some((job.generation, e)),
            }
            self.job = None;
        }
    }

    /// Asks the running envelope to stop.
    pub fn cancel(&self) {
        if let Some(job) = &self.job {
            job.cancel.store(true, Ordering::Relaxed);
        }
    }
}

/// The tab; `timings` shows the envelope's wall time (hidden in deterministic tests).
pub fn code_check_ui(ui: &mut egui::Ui, check: &mut CodeCheck, snap: &Snapshot, timings: bool) {
    check.poll();
    inputs_ui(ui, check, snap);
    if let Some(e) = check.error(snap) {
        ui.colored_label(ERROR_TEXT, e);
    }
    let Some((envelope, wall)) = check.current(snap) else {
        ui.label(
            "Run an envelope: every train at every speed (MFM axle loads, linearised), its \
             deck acceleration against the limits and its DAFs against the code's Φ2.",
        );
        return;
    };
    let envelope = Arc::clone(envelope);
    let wall = timings.then_some(wall);
    let width = ui.available_width();
    let height = (ui.available_height() - 4.0).max(120.0);
    ui.horizontal_top(|ui| {
        acceleration_plot(ui, &envelope, width * 0.31, height);
        daf_plot(ui, &envelope, width * 0.31, height);
        let size = egui::vec2(ui.available_width(), height);
        ui.allocate_ui(size, |ui| {
            egui::ScrollArea::vertical()
                .id_salt("verdict")
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    ui.set_max_width(size.x - 12.0);
                    ui.vertical(|ui| verdict_ui(ui, &envelope, wall));
                });
        });
    });
}

fn inputs_ui(ui: &mut egui::Ui, check: &mut CodeCheck, snap: &Snapshot) {
    let running = check.running();
    ui.horizontal(|ui| {
        run_button(ui, check, snap);
        ui.add_enabled_ui(!running, |ui| {
            let i = &mut check.inputs;
            egui::ComboBox::from_label("trains")
                .selected_text(i.trains.label())
                .show_ui(ui, |ui| {
                    for t in [TrainSet::HslmA, TrainSet::Lm71] {
                        ui.selectable_value(&mut i.trains, t, t.label());
                    }
                });
            for (name, value) in [
                ("from km/h", &mut i.from_kmh),
                ("to", &mut i.to_kmh),
                ("every", &mut i.step_kmh),
                ("line speed", &mut i.line_kmh),
            ] {
                let label = ui.label(name);
                ui.add(egui::DragValue::new(value).range(1.0..=envelope::MAX_SPEED_KMH))
                    .labelled_by(label.id);
            }
            egui::ComboBox::from_label("method")
                .selected_text(match i.method {
                    Method::Modal => "modal",
                    Method::Direct => "direct",
                })
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut i.method, Method::Modal, "modal superposition");
                    ui.selectable_value(&mut i.method, Method::Direct, "direct");
                });
        });
    });
}

#[cfg(not(target_arch = "wasm32"))]
fn run_button(ui: &mut egui::Ui, check: &mut CodeCheck, snap: &Snapshot) {
    if let Some(job) = &check.job {
        let done = job.done.load(Ordering::Relaxed);
        ui.add(
            egui::ProgressBar::new(done as f32 / job.total.max(1) as f32)
                .desired_width(160.0)
                .text(format!("{done}/{} passages", job.total)),
        );
        if ui.button("Cancel").clicked() {
            check.cancel();
        }
        ui.ctx()
            .request_repaint_after(std::time::Duration::from_millis(250));
    } else {
        let count = check.inputs.speeds_mps().map_or(0, |v| v.len()) * check.inputs.trains.count();
        if ui
            .add_enabled(
                snap.facts.is_some(),
                egui::Button::new(format!("Run envelope ({count} passages)")),
            )
            .clicked()
        {
            let ctx = ui.ctx().clone();
            check.start(snap, move || ctx.request_repaint());
        }
    }
}

#[cfg(target_arch = "wasm32")]
fn run_button(ui: &mut egui::Ui, _check: &mut CodeCheck, _snap: &Snapshot) {
    ui.add_enabled(false, egui::Button::new("Run envelope"))
        .on_disabled_hover_text("a page has no threads");
    ui.small("The envelope runs in the desktop app and in `tiedarch envelope`.");
}

/// (km/h, value) of the points that converged.
fn series(points: &[Point], value: impl Fn(&Point) -> Option<f64>) -> Vec<[f64; 2]> {
    points
        .iter()
        .filter(|p| p.status == CaseStatus::Ok)
        .filter_map(|p| value(p).filter(|v| v.is_finite()).map(|v| [p.kmh, v]))
        .collect()
}

fn speed_marks(p: &mut egui_plot::PlotUi, e: &Envelope) {
    // The governing train's resonances (one legend entry), and the cancellations.
    let governing = e.checks.first().map(|c| c.train.as_str());
    if let Some((train, marks)) = e
        .resonances
        .iter()
        .find(|(t, _)| Some(t.as_str()) == governing)
        .or(e.resonances.first())
    {
        let name = format!("resonance n·D/i of {train}");
        for m in marks {
            p.vline(
                VLine::new(name.clone(), m.kmh)
                    .color(RESONANCE_COLOUR)
                    .style(LineStyle::dashed_loose()),
            );
        }
    }
    for m in &e.cancellations {
        p.vline(
            VLine::new("cancellation 2·n1·L/(2i−1)", m.kmh)
                .color(egui::Color32::GRAY)
                .style(LineStyle::dotted_loose()),
        );
    }
    p.vline(
        VLine::new(format!("line speed {:.0} km/h", e.line_kmh), e.line_kmh)
            .color(egui::Color32::YELLOW),
    );
}

/// A small legend at the top left: the plots are short.
fn legend() -> Legend {
    Legend::default()
        .text_style(egui::TextStyle::Small)
        .position(egui_plot::Corner::LeftTop)
        .background_alpha(0.6)
}

fn acceleration_plot(ui: &mut egui::Ui, e: &Envelope, width: f32, height: f32) {
    let top = e
        .envelope
        .iter()
        .map(|p| p.acceleration_mps2)
        .filter(|a| a.is_finite())
        .fold(0.0, f64::max);
    Plot::new("envelope_acceleration")
        .height(height)
        .width(width)
        .legend(legend())
        .x_axis_label("speed [km/h]")
        .y_axis_label(format!("deck a, ≤ {:.0} Hz [m/s²]", e.band_hz))
        .include_y(0.0)
        .include_y(6.0)
        .show(ui, |p| {
            acceleration_bands(p, 1.2 * top);
            let mut trains: Vec<&str> = e.points.iter().map(|p| p.train.as_str()).collect();
            trains.dedup();
            for t in trains {
                let of: Vec<Point> = e.points.iter().filter(|p| p.train == t).cloned().collect();
                p.line(
                    Line::new("single trains", series(&of, |p| Some(p.acceleration_mps2)))
                        .color(egui::Color32::from_gray(120))
                        .width(1.0),
                );
            }
            p.line(
                Line::new(
                    "envelope",
                    series(&e.envelope, |p| Some(p.acceleration_mps2)),
                )
                .color(egui::Color32::LIGHT_BLUE)
                .width(2.5),
            );
            speed_marks(p, e);
        });
}

fn daf_plot(ui: &mut egui::Ui, e: &Envelope, width: f32, height: f32) {
    let colours = MEMBER_COLOURS;
    Plot::new("envelope_daf")
        .height(height)
        .width(width)
        .legend(legend())
        .x_axis_label("speed [km/h]")
        .y_axis_label("DAF [-]")
        .include_y(1.0)
        .show(ui, |p| {
            for (member, colour) in colours {
                let Some(code) = e.members.iter().find(|m| m.member == member) else {
                    continue;
                };
                let value = |q: &Point| match member {
                    Member::Girder => q.daf.girder_m2_max,
                    Member::Arch => q.daf.arch_m2_max,
                    Member::Hanger => q.daf.hanger_dn_max,
                };
                let name = match member {
                    Member::Hanger => "hanger ΔN".to_string(),
                    m => format!("{} M2", m.name()),
                };
                p.line(Line::new(name, series(&e.envelope, value)).color(colour));
                p.hline(
                    HLine::new(
                        format!(
                            "Φ2 = {:.3} of the {} (LΦ = {:.0} m)",
                            code.phi2,
                            member.name(),
                            code.determinant_length_m
                        ),
                        code.phi2,
                    )
                    .color(colour)
                    .style(LineStyle::dashed_dense()),
                );
            }
            p.line(
                Line::new(
                    "girder U3 at 0.5 L",
                    series(&e.envelope, |q| q.daf.girder_u3_050),
                )
                .color(PHI2_COLOUR)
                .width(1.0),
            );
            speed_marks(p, e);
        });
}

fn verdict_ui(ui: &mut egui::Ui, e: &Envelope, wall: Option<f64>) {
    ui.strong("Verdict");
    match e.checks.first() {
        Some(c) => {
            let exceeded = c.ratio > 1.0;
            let colour = if exceeded { ERROR_TEXT } else { OK_TEXT };
            ui.add(
                egui::Label::new(
                    egui::RichText::new(format!(
                        "Governs: {} = {:.3}, {} at {:.0} km/h",
                        c.what, c.ratio, c.train, c.kmh
                    ))
                    .color(colour),
                )
                .wrap(),
            );
        }
        None => {
            ui.label("no check: every passage diverged");
        }
    }
    ui.add(
        egui::Label::new(
            egui::RichText::new(
                "Ratios: acceleration over its limit (> 1 exceeded); a member's dynamic \
                 HSLM effect (1 + φ''/2) over Φ2 × static LM71 (> 1: the dynamic analysis \
                 governs the design, ≤ 1: Φ2 · LM71 does).",
            )
            .small(),
        )
        .wrap(),
    );
    for c in &e.checks {
        let text = egui::RichText::new(format!(
            "{:.3}  {}  ({} at {:.0} km/h)",
            c.ratio, c.what, c.train, c.kmh
        ))
        .small();
        ui.add(
            egui::Label::new(if c.ratio > 1.0 {
                text.color(ERROR_TEXT)
            } else {
                text
            })
            .wrap(),
        );
    }
    let diverged = e
        .points
        .iter()
        .filter(|p| p.status != CaseStatus::Ok)
        .count();
    let wall = wall.map_or(String::new(), |w| format!(" in {w:.0} s"));
    ui.small(format!(
        "{} passages ({} diverged){wall}; band {:.0} Hz; resolved to {:.1} Hz",
        e.points.len(),
        diverged,
        e.band_hz,
        e.resolved_hz
    ));
}

#[cfg(all(test, not(target_arch = "wasm32")))]
mod tests {
    use super::*;
    use crate::analyses::sweep::Variant;

    #[test]
    fn an_envelope_of_an_older_bridge_is_never_shown_as_the_current_ones() {
        // The envelope ends after the bridge was rebuilt (generation 1 → 2): it is the
        // first bridge's, tagged when it was started, not when it was taken.
        let variant = Variant::new("beam", &[]).unwrap();
        let gravity = variant.bridge.scenario.steel.gravity;
        let spec = EnvelopeSpec {
            trains: vec![Train::hslm_a(1, gravity).unwrap()],
            speeds_mps: vec![60.0],
            line_speed_mps: 60.0,
            model: MassModel::Mfm,
            method: Method::Modal,
        };
        let envelope = envelope::run(&variant, &spec, &|| (), &|| false).unwrap();
        let mut check = CodeCheck {
            job: Some(Job {
                done: Arc::new(AtomicUsize::new(1)),
                total: 1,
                cancel: Arc::new(AtomicBool::new(false)),
                outcome: Arc::new(Mutex::new(Some(Ok(envelope)))),
                started: Instant::now(),
                generation: 1,
            }),
            ..CodeCheck::default()
        };
        let mut rebuilt = Snapshot::empty();
        rebuilt.bridge_generation = 2;
        check.poll();
        assert!(!check.running());
        assert!(check.envelope(&rebuilt).is_none());
        let mut first = Snapshot::empty();
        first.bridge_generation = 1;
        assert!(check.envelope(&first).is_some());
    }

    /// Found adding the code check to the worker fuzz (issue 14): an envelope that failed or
    /// was cancelled on a bridge since rebuilt showed its error under the new bridge.
    #[test]
    fn issue14_an_envelope_error_of_an_older_bridge_was_shown_as_the_current_ones() {
        let mut check = CodeCheck {
            job: Some(Job {
                done: Arc::new(AtomicUsize::new(0)),
                total: 1,
                cancel: Arc::new(AtomicBool::new(true)),
                outcome: Arc::new(Mutex::new(Some(Err("cancelled".into())))),
                started: Instant::now(),
                generation: 1,
            }),
            ..CodeCheck::default()
        };
        check.poll();
        let mut first = Snapshot::empty();
        first.bridge_generation = 1;
        assert_eq!(check.error(&first), Some("cancelled"));
        let mut rebuilt = Snapshot::empty();
        rebuilt.bridge_generation = 2;
        assert_eq!(check.error(&rebuilt), None);
    }

    /// Found adding the code check to the worker fuzz (issue 14): an envelope started while
    /// one ran replaced it without cancelling it, and its thread ran on to the end.
    #[test]
    fn issue14_a_restarted_envelope_left_the_older_one_running() {
        let variant = Variant::new("beam", &[]).unwrap();
        let mut snap = Snapshot::empty();
        snap.bridge = Some(Arc::clone(&variant.bridge));
        snap.facts = Some(Arc::new(variant.facts));
        let mut check = CodeCheck {
            inputs: EnvelopeInputs {
                trains: TrainSet::Lm71,
                from_kmh: 200.0,
                to_kmh: 200.0,
                ..EnvelopeInputs::default()
            },
            ..CodeCheck::default()
        };
        check.start(&snap, || ());
        let first = Arc::clone(&check.job.as_ref().expect("started").cancel);
        check.start(&snap, || ());
        assert!(first.load(Ordering::Relaxed), "the first run goes on");
        let started = Instant::now();
        while check.running() && started.elapsed().as_secs() < 600 {
            std::thread::sleep(std::time::Duration::from_millis(20));
            check.poll();
        }
        assert!(check.envelope(&snap).is_some(), "{:?}", check.error(&snap));
    }
}
