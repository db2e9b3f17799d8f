//! The egui panels: status and debug readout, scenario and bridge parameters (checked
//! against the key table before they are sent), speed, mass model and its terms, playback.

use super::TiedArchApp;
use super::load_choice::{LoadChoice, USER_TRAIN_NAME};
use super::model_choice::{MassModel, TERM_INFO, label};
use super::solver::{Command, RunSettings, RunStatus, Snapshot};
use crate::render::camera::ViewPreset;
use crate::render::geometry::Quantity;
use crate::scenario::{BUILTINS, Scenario, keys};
use crate::solvers::transient::Integration;
use eframe::egui;

/// The integration choices of the panel: what each is and when to pick it.
const INTEGRATIONS: [(Integration, &str, &str); 3] = [
    (
        Integration::Reduced,
        "reduced",
        "the prestressed modes the track line reaches, with the static correction: \
         milliseconds a passage (the curves use it too)",
    ),
    (
        Integration::Linearised,
        "whole model",
        "the whole model by sparse LU, tangent frozen at the prestressed state",
    ),
    (
        Integration::Nonlinear,
        "full tangent",
        "the whole model with Newton on the full nonlinear tangent in every step (slow)",
    ),
];
/// The bridge parameters offered in the panel: (key, label).
pub const PARAMETERS: [(&str, &str); 10] = [
    ("bridge.eps_f", "εF = I2^A / I2^G"),
    ("bridge.eps_a", "εA = A^A / A^G"),
    ("bridge.hangers", "m, hangers per plane"),
    ("load.lp_ratio", "L_p / L"),
    ("load.eccentricity", "e, eccentricity [m]"),
    ("bridge.rise_ratio", "f / L"),
    ("damping.rayleigh_a", "Rayleigh a [1/s]"),
    ("damping.rayleigh_b", "Rayleigh b [s]"),
    ("run.rho_inf", "ρ∞ (generalized-α)"),
    ("bridge.span", "L, span [m]"),
];

/// Edit buffers of the parameter panel.
#[derive(Debug, Clone)]
pub struct PanelState {
    /// Scenario name (built-in) chosen.
    pub scenario_name: String,
    /// The scenario the solver was last given (values shown).
    pub scenario: Scenario,
    /// Text of each parameter field, by [`PARAMETERS`] index.
    pub text: Vec<String>,
    /// Why the text of a field is rejected, if it is.
    pub error: Vec<Option<String>>,
}

impl PanelState {
    /// Buffers filled from a scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let text = PARAMETERS
            .iter()
            .map(|(k, _)| current_value(scenario, k))
            .collect();
        Self {
            scenario_name: scenario.name.clone(),
            scenario: scenario.clone(),
            text,
            error: vec![None; PARAMETERS.len()],
        }
    }
}

/// A key's value in a scenario, as TOML text.
pub fn current_value(scenario: &Scenario, key: &str) -> String {
    let Ok(value) = toml::Value::try_from(scenario) else {
        return String::new();
    };
    let mut v = &value;
    for part in key.split('.') {
        match v.get(part) {
            Some(next) => v = next,
            None => return String::new(),
        }
    }
    match v {
        toml::Value::Float(x) => format!("{x}"),
        other => other.to_string(),
    }
}

/// Checks a new value for a key the way the solver will: the key's range from
/// [`keys::KEYS`], then the whole scenario's consistency. Returns the new scenario.
pub fn check_parameter(scenario: &Scenario, key: &str, text: &str) -> Result<Scenario, String> {
    let spec = keys::spec(key).ok_or_else(|| format!("unknown key {key}"))?;
    keys::parse_value(spec, text).map_err(|e| e.to_string())?;
    let current = toml::to_string(scenario).map_err(|e| e.to_string())?;
    Scenario::from_toml(
        &scenario.name,
        &current,
        &[format!("{key}={}", text.trim())],
    )
    .map_err(|e| e.to_string())
}

/// A red banner across the view.
pub fn banner(ui: &mut egui::Ui, text: &str) {
    egui::Frame::new()
        .fill(super::style::BANNER_FILL)
        .inner_margin(6.0)
        .show(ui, |ui| {
            ui.colored_label(egui::Color32::WHITE, text);
        });
}

/// The top bar: scenario, status, time, and the debug readout.
pub fn status_ui(ui: &mut egui::Ui, app: &TiedArchApp, snap: &Snapshot) {
    ui.horizontal(|ui| {
        ui.strong("tiedarch");
        let name = snap
            .bridge
            .as_ref()
            .map_or("…".to_string(), |b| b.scenario.name.clone());
        ui.label(format!("scenario {name}"));
        ui.separator();
        let status = match &snap.status {
            RunStatus::Building => "building the dead-load state…".to_string(),
            RunStatus::Paused => "paused".into(),
            RunStatus::Playing => "playing".into(),
            RunStatus::Finished => "finished".into(),
            RunStatus::Diverged { time, .. } => format!("diverged at {time:.3} s"),
            RunStatus::Rejected(_) => "rejected".into(),
        };
        ui.label(format!(
            "{} ϑ = {:.2}: {status}; t = {:.2} / {:.2} s, front at {:.1} m",
            label(snap.settings.model),
            snap.settings.theta,
            snap.time,
            snap.end_time,
            snap.strip_front
        ));
        ui.separator();
        if app.deterministic {
            // Snapshot tests: no wall-clock readouts.
            ui.label("timings hidden (deterministic mode)");
        } else {
            ui.label(format!(
                "frame {:.1} ms (max {:.1}), ui {:.1} ms, interval {:.0} ms, solver {:.0} steps/s",
                app.stats.frame.mean,
                app.stats.frame.max,
                app.stats.ui.mean,
                app.stats.interval.mean,
                snap.steps_per_second
            ));
        }
        if let Some(s) = snap.curve_progress {
            ui.separator();
            ui.label(format!("curves {}/{}", s.done, s.total));
        }
    });
    ui.small(format!("passage: {}", snap.engine));
}

/// The toolbar above the 3D view: presets, exaggeration, colouring, ghost.
pub fn view_toolbar_ui(ui: &mut egui::Ui, app: &mut TiedArchApp) {
    ui.horizontal_wrapped(|ui| {
        for p in ViewPreset::ALL {
            if ui.button(p.label()).clicked() {
                app.view.camera.apply(p);
            }
        }
        if ui.button("Reset view").clicked() {
            app.view.camera.apply(ViewPreset::Perspective);
        }
        ui.separator();
        ui.add(
            egui::Slider::new(&mut app.view.exaggeration, 1.0..=2000.0)
                .logarithmic(true)
                .text("exaggeration ×"),
        );
        ui.separator();
        egui::ComboBox::from_label("colour by")
            .selected_text(app.view.quantity.label())
            .show_ui(ui, |ui| {
                for q in Quantity::ALL {
                    ui.selectable_value(&mut app.view.quantity, q, q.label());
                }
            });
        ui.checkbox(&mut app.view.ghost, "undeformed ghost");
        let follow = ui
            .checkbox(&mut app.view.follow_load, "follow the load")
            .on_hover_text("the camera moves with the front of the strip or the train");
        if follow.changed() {
            if app.view.follow_load {
                let front = app.solver.latest().strip_front;
                app.view.camera.close_up(front as f32);
            } else {
                app.view.camera.apply(ViewPreset::Perspective);
            }
        }
        ui.checkbox(&mut app.view.inertial_arrows, "inertial forces")
            .on_hover_text("the strip's inertial force per metre on the deck, as arrows: standard, Coriolis and centripetal parts side by side (the terms the mass model keeps)");
    });
}

/// The speed slider's range of ϑ.
const THETA_RANGE: std::ops::RangeInclusive<f64> = 0.1..=3.0;

/// The left panel: the scenario, playback, the load, the speed, the mass model and the
/// bridge parameters, top to bottom.
pub fn controls_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, snap: &Snapshot) {
    scenario_ui(ui, app);
    ui.add_space(4.0);
    playback_ui(ui, app);
    ui.add_space(6.0);
    let mut settings = app.settings();
    load_ui(ui, app, &mut settings, snap);
    ui.add_space(6.0);
    speed_ui(ui, &mut settings, snap);
    ui.add_space(6.0);
    mass_model_ui(ui, app, &mut settings, snap);
    app.set_settings(settings);
    ui.add_space(6.0);
    bridge_parameters_ui(ui, app);
}

/// The built-in scenarios: picking one loads it and resets the parameter fields.
fn scenario_ui(ui: &mut egui::Ui, app: &mut TiedArchApp) {
    ui.heading("Scenario");
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("built-in")
            .selected_text(app.panel.scenario_name.clone())
            .show_ui(ui, |ui| {
                for (name, _) in BUILTINS {
                    if ui
                        .selectable_label(app.panel.scenario_name == *name, *name)
                        .clicked()
                        && app.panel.scenario_name != *name
                        && let Ok(s) = Scenario::load(name, &[])
                    {
                        app.panel = super::panels::PanelState::new(&s);
                        app.solver.send(Command::LoadScenario(Box::new(s)));
                    }
                }
            });
    });
}

/// Play, pause, step and reset, and the playback rate.
fn playback_ui(ui: &mut egui::Ui, app: &mut TiedArchApp) {
    ui.heading("Playback");
    ui.horizontal(|ui| {
        if ui.button("Play").clicked() {
            app.solver.send(Command::Play);
        }
        if ui.button("Pause").clicked() {
            app.solver.send(Command::Pause);
        }
        if ui.button("Step").clicked() {
            app.solver.send(Command::Step(1));
        }
        if ui.button("Reset").clicked() {
            app.solver.send(Command::Reset);
        }
    });
    let mut rate = app.playback_rate;
    if ui
        .add(
            egui::Slider::new(&mut rate, 0.01..=10.0)
                .logarithmic(true)
                .text("playback rate (sim s / s)"),
        )
        .changed()
    {
        app.playback_rate = rate;
        app.solver.send(Command::SetPlaybackRate(rate));
    }
}

/// The moving load: the strip, a code train or the user's own train.
fn load_ui(ui: &mut egui::Ui, app: &mut TiedArchApp, settings: &mut RunSettings, snap: &Snapshot) {
    ui.heading("Load");
    egui::ComboBox::from_label("moving load")
        .selected_text(settings.load.label())
        .show_ui(ui, |ui| {
            for choice in LoadChoice::all() {
                let label = choice.label();
                ui.selectable_value(&mut settings.load, choice, label);
            }
        })
        .response
        .on_hover_text(
            "The paper's uniform strip, or a code train as axle loads: LM71 (EN 1991-2 6.3.2) \
             and HSLM-A1 … A10 (Annex E), or your own train below; the mass models apply to \
             the axles' masses",
        );
    egui::CollapsingHeader::new(USER_TRAIN_NAME).show(ui, |ui| {
        let label = ui.small(
            "your train's [[axle]] tables: position (m behind the front), load (N), mass (kg, \
             optional)",
        );
        let editor = &mut app.user_train;
        ui.add(
            egui::TextEdit::multiline(&mut editor.text)
                .code_editor()
                .desired_rows(6)
                .desired_width(f32::INFINITY),
        )
        .labelled_by(label.id);
        if ui.button("run this train").clicked()
            && let Some(choice) = editor.parse()
        {
            settings.load = choice;
        }
        if let Some(e) = &editor.error {
            ui.colored_label(ui.visuals().error_fg_color, e);
        }
    });
    if settings.load != LoadChoice::Strip {
        ui.small(format!("train length {:.1} m", snap.strip_length));
    }
}

/// The speed as ϑ and km/h, with the warning past the moving mass's stability limit.
fn speed_ui(ui: &mut egui::Ui, settings: &mut RunSettings, snap: &Snapshot) {
    ui.heading("Speed");
    let scale = snap.speed_scale;
    ui.add(egui::Slider::new(&mut settings.theta, THETA_RANGE).text("ϑ"));
    let c = settings.theta * scale;
    ui.horizontal(|ui| {
        ui.label(format!("c = {c:.1} m/s ="));
        let mut kmh = c * 3.6;
        let kmh_range = (THETA_RANGE.start() * scale * 3.6)..=(THETA_RANGE.end() * scale * 3.6);
        let label = ui.label("km/h");
        if ui
            .add(
                egui::DragValue::new(&mut kmh)
                    .range(kmh_range)
                    .max_decimals(0),
            )
            .labelled_by(label.id)
            .changed()
            && scale > 0.0
        {
            settings.theta = kmh / 3.6 / scale;
        }
    });
    // The moving mass's stability limit with the whole span loaded by the strip.
    if let Some(limit) = snap.whole_span_limit()
        && settings.theta > limit
    {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            format!(
                "Past the moving mass's stability limit ϑ = {limit:.3} (c = {:.0} m/s, whole \
                 span loaded): no stable state under the centripetal term; NSA and NSA-C \
                 diverge here.",
                limit * scale
            ),
        );
    }
}

/// The mass model, its terms, the comparison of models and the integration.
fn mass_model_ui(
    ui: &mut egui::Ui,
    app: &mut TiedArchApp,
    settings: &mut RunSettings,
    snap: &Snapshot,
) {
    ui.heading("Mass model");
    ui.horizontal(|ui| {
        for m in MassModel::ALL {
            if ui
                .selectable_label(settings.model == m && settings.terms == m.terms(), label(m))
                .clicked()
            {
                settings.model = m;
                settings.terms = m.terms();
            }
        }
    });
    let mut compare = snap.comparing;
    if ui
        .checkbox(&mut compare, "compare: run the other models beside it")
        .on_hover_text(
            "MFM, SA, NSA and NSA-C at the same speed, stepped together: their girders are \
             drawn in one colour each and their histories share the plot",
        )
        .changed()
    {
        app.solver.send(Command::Compare(compare));
    }
    for info in &TERM_INFO {
        ui.horizontal(|ui| {
            ui.checkbox((info.field)(&mut settings.terms), info.name);
            ui.small(info.explanation);
        });
    }
    ui.horizontal(|ui| {
        ui.label("integration:");
        for (integration, text, hover) in INTEGRATIONS {
            ui.radio_value(&mut settings.integration, integration, text)
                .on_hover_text(hover);
        }
    });
}

/// The bridge parameters, each checked against the key table before it is sent.
fn bridge_parameters_ui(ui: &mut egui::Ui, app: &mut TiedArchApp) {
    ui.heading("Bridge parameters");
    ui.small("A change rebuilds the bridge and restarts from the dead-load state.");
    egui::Grid::new("parameters").num_columns(2).show(ui, |ui| {
        for (i, (key, label)) in PARAMETERS.iter().enumerate() {
            let name = ui
                .label(*label)
                .on_hover_text(keys::spec(key).map_or(String::new(), |s| {
                    format!("{}: {} ({})", s.key, s.meaning, keys::allowed(s))
                }));
            let edit = ui
                .add(
                    egui::TextEdit::singleline(&mut app.panel.text[i])
                        .desired_width(90.0)
                        .id_salt(key),
                )
                .labelled_by(name.id);
            if edit.changed() {
                app.panel.error[i] =
                    check_parameter(&app.panel.scenario, key, &app.panel.text[i]).err();
            }
            if (edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)))
                && app.panel.error[i].is_none()
                && app.panel.text[i].trim() != current_value(&app.panel.scenario, key)
                && let Ok(s) = check_parameter(&app.panel.scenario, key, &app.panel.text[i])
            {
                app.panel.scenario = s;
                app.solver.send(Command::SetParameter {
                    key: key.to_string(),
                    value: app.panel.text[i].trim().to_string(),
                });
            }
            ui.end_row();
            if let Some(e) = &app.panel.error[i] {
                ui.label("");
                ui.colored_label(egui::Color32::from_rgb(255, 110, 110), e);
                ui.end_row();
            }
        }
    });
    ui.small("Type a value and press Enter; rejected values are not sent.");
}
