//! The code check tab: an envelope of code trains over a speed range
//! (`tiedarch::analyses::envelope::run`, the same as `tiedarch envelope`), run in the
//! background as a job of the solver worker ([`super::envelope_job`]: its own thread, rayon
//! inside) while the passage keeps playing, then drawn
//! with the code's limits and factors: the deck-acceleration envelope over the limit bands,
//! the DAF envelopes with each member's Φ2, the resonance and cancellation speeds on the
//! speed axis, and the verdict (which check governs, at which speed).
//!
//! A page has no threads, so in the browser the tab says where to run it instead.

use super::envelope_job::{EnvelopeInputs, JobId, TrainSet};
use super::solver::{Command, Snapshot, SolverHandle};
use super::style::{
    ERROR_TEXT, MEMBER_COLOURS, OK_TEXT, PHI2_COLOUR, RESONANCE_COLOUR, acceleration_bands,
};
use crate::analyses::bridge_code::Member;
use crate::analyses::envelope::{self, Envelope, Point};
use crate::analyses::sweep::CaseStatus;
use crate::scenario::Method;
use eframe::egui;
use egui_plot::{HLine, Legend, Line, LineStyle, Plot, VLine};
use std::sync::Arc;

/// The tab's state: the inputs being edited and the envelope jobs it asks the solver
/// worker for ([`super::envelope_job`]), numbered upwards; what a job did is read from the
/// snapshots. The tab queues its commands, and the app sends them after the frame's panels
/// ([`Self::send`]).
#[derive(Default)]
pub struct CodeCheck {
    /// The inputs being edited.
    pub inputs: EnvelopeInputs,
    /// The last job asked for.
    asked: Option<JobId>,
    /// The commands not sent yet.
    outbox: Vec<Command>,
}

impl CodeCheck {
    /// Whether the job last asked for is still to be taken or still running, as of `snap`.
    pub fn running(&self, snap: &Snapshot) -> bool {
        self.asked.is_some_and(|job| snap.envelope.pending(job))
    }

    /// The finished envelope for the snapshot's bridge.
    pub fn envelope<'a>(&self, snap: &'a Snapshot) -> Option<&'a Envelope> {
        current(snap).map(|(e, _)| e.as_ref())
    }

    /// Why the last run was refused or failed, where that was on the snapshot's bridge.
    pub fn error<'a>(&self, snap: &'a Snapshot) -> Option<&'a str> {
        snap.envelope
            .error
            .as_ref()
            .filter(|(generation, _)| *generation == snap.bridge_generation)
            .map(|(_, e)| e.as_str())
    }

    /// Asks for the envelope of the tab's inputs on the worker's current bridge, in place
    /// of a running one.
    pub fn start(&mut self) {
        let job = JobId(self.asked.map_or(1, |j| j.0 + 1));
        self.asked = Some(job);
        self.outbox.push(Command::StartEnvelope {
            job,
            inputs: self.inputs.clone(),
        });
    }

    /// Asks the running envelope to stop.
    pub fn cancel(&mut self) {
        if let Some(job) = self.asked {
            self.outbox.push(Command::CancelEnvelope(job));
        }
    }

    /// Sends the queued commands to the solver worker.
    pub fn send(&mut self, solver: &mut SolverHandle) {
        for command in self.outbox.drain(..) {
            solver.send(command);
        }
    }
}

/// The finished envelope for the snapshot's bridge and its wall time, s.
fn current(snap: &Snapshot) -> Option<(&Arc<Envelope>, f64)> {
    snap.envelope
        .finished
        .as_ref()
        .filter(|f| f.generation == snap.bridge_generation)
        .map(|f| (&f.envelope, f.wall_s))
}

/// The tab; `timings` shows the envelope's wall time (hidden in deterministic tests).
pub fn code_check_ui(ui: &mut egui::Ui, check: &mut CodeCheck, snap: &Snapshot, timings: bool) {
    inputs_ui(ui, check, snap);
    if let Some(e) = check.error(snap) {
        ui.colored_label(ERROR_TEXT, e);
    }
    let Some((envelope, wall)) = current(snap) else {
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
    let running = check.running(snap);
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
    if check.running(snap) {
        let (done, total) = snap.envelope.running.map_or((0, 0), |r| (r.done, r.total));
        ui.add(
            egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                .desired_width(160.0)
                .text(format!("{done}/{total} passages")),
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
            check.start();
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
