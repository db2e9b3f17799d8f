//! egui_kittest tests of the main window: snapshots at fixed, deterministic states (the
//! solver is stepped a fixed number of steps and waited for before a frame is drawn), and
//! interaction tests that click widgets and check the solver got the command.
//! Run with `cargo test --features ui-tests`; re-record with `UPDATE_SNAPSHOTS=1`.

use eframe::egui::{self, Key, Modifiers, PointerButton, Pos2, accesskit::Role};
use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT, Queryable, by};
use std::time::{Duration, Instant};
use tiedarch::analyses::passage;
use tiedarch::analyses::sweep::{self, Case, CaseStatus, Speed, Variant};
use tiedarch::app::envelope_job::EnvelopeInputs;
use tiedarch::app::load_choice::LoadChoice;
use tiedarch::app::model_choice::MassModel;
use tiedarch::app::solver::{Command, RunSettings, RunStatus, Snapshot};
use tiedarch::app::{AppOptions, PlotTab, TiedArchApp};
use tiedarch::loads::trains::Train;
use tiedarch::render::camera::ViewPreset;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::{Integration, TransientSettings};

const WAIT: Duration = Duration::from_secs(120);

#[path = "support/rng.rs"]
mod rng;
use rng::Rng;

/// The app on paper-300, paused, without the background DAF curves (their progress
/// would change the pictures).
fn harness() -> Harness<'static, TiedArchApp> {
    harness_with(false)
}

fn harness_with(curves: bool) -> Harness<'static, TiedArchApp> {
    let options = AppOptions {
        scenario: Scenario::load("paper-300", &[]).expect("paper-300"),
        settings: RunSettings::default(),
        autoplay: false,
        deterministic: true,
        curves,
    };
    let mut h = Harness::builder()
        .with_size((1280.0, 720.0))
        .wgpu()
        .build_eframe(move |cc| TiedArchApp::new(cc, options).expect("solver thread"));
    h.state().solver.wait_for(WAIT, |s| {
        s.bridge.is_some() && s.status == RunStatus::Paused
    });
    h.run_steps(3);
    assert!(
        h.state().has_gpu(),
        "the kittest harness has no wgpu renderer"
    );
    h
}

/// Whether the UI sent a command that matches.
fn was_sent(h: &Harness<'static, TiedArchApp>, matches: impl Fn(&Command) -> bool) -> bool {
    h.state().solver.sent().iter().any(matches)
}

/// Steps the solver to the time step nearest `t` and waits for it.
fn step_to(h: &mut Harness<'static, TiedArchApp>, t: f64) {
    let dt = h.state().solver.latest().dt;
    let steps = (t / dt).round() as usize;
    h.state_mut().solver.send(Command::Step(steps));
    h.state().solver.wait_for(WAIT, |s| {
        let ended = matches!(s.status, RunStatus::Finished | RunStatus::Diverged { .. });
        (s.history.t.len() > steps || ended) && s.status != RunStatus::Playing
    });
    h.run_steps(3);
}

#[test]
fn start() {
    let mut h = harness();
    h.snapshot("start");
}

#[test]
fn mid_passage_nsa_0_38() {
    let mut h = harness();
    let snap = h.state().solver.latest();
    assert_eq!(snap.settings.model, MassModel::Nsa);
    assert!((snap.settings.theta - 0.38).abs() < 1e-12);
    let half = 0.5 * 300.0 / snap.speed_mps;
    step_to(&mut h, half);
    let front = h.state().solver.latest().strip_front;
    assert!((front - 150.0).abs() < 2.0, "front {front}");
    h.snapshot("mid_passage_nsa_0_38");
}

#[test]
fn the_daf_curves_fill_in_the_background_up_to_the_stability_limit() {
    let mut h = harness_with(true);
    h.state_mut().view.tab = PlotTab::DafCurve;
    let snap = h.state().solver.wait_for(WAIT, |s| {
        s.curve_progress.is_none() && !s.daf_curve.is_empty()
    });
    assert!(
        snap.curve_progress.is_none(),
        "the curves did not end in {WAIT:?}"
    );
    let limit = snap.stability_limit_theta.expect("paper-300 has a limit");
    assert!((limit - 0.546).abs() < 0.01, "{limit}");
    // MFM and SA at every speed; NSA and NSA-C only below the limit (not run past it).
    let count = |m| snap.daf_curve.iter().filter(|p| p.model == m).count();
    assert_eq!(count(MassModel::Mfm), 50);
    assert_eq!(count(MassModel::Sa), 50);
    for m in [MassModel::Nsa, MassModel::NsaC] {
        assert_eq!(count(m), 27, "{m:?}");
        assert!(
            snap.daf_curve
                .iter()
                .filter(|p| p.model == m)
                .all(|p| p.theta < limit)
        );
    }
    assert!(
        snap.daf_curve
            .iter()
            .all(|p| p.midspan().is_finite() && p.midspan() > 0.9)
    );
    // What the curves show is what the core computes for the same case (`sweep::run_case`,
    // as `tiedarch sweep` runs it): two points, the moving force and the consistent mass.
    let v = Variant::new("paper-300", &[]).expect("paper-300");
    let scale = v.bridge.properties.as_ref().expect("paper-300").speed_scale;
    for model in [MassModel::Mfm, MassModel::NsaC] {
        let point = snap
            .daf_curve
            .iter()
            .filter(|p| p.model == model)
            .min_by(|a, b| (a.theta - 0.38).abs().total_cmp(&(b.theta - 0.38).abs()))
            .expect("a point");
        let case = Case {
            model,
            speed: Speed::MetresPerSecond(point.theta * scale),
            lp_ratio: None,
            integration: Integration::Reduced,
        };
        let (row, _) = sweep::run_case(&v, &case, &|| false).expect("the core's case");
        let core = row.daf.girder_u3_050.expect("a midspan DAF");
        println!(
            "{model:?} at ϑ = {}: app {}, core {core}",
            point.theta,
            point.midspan()
        );
        assert!((point.midspan() / core - 1.0).abs() < 1e-9, "{model:?}");
    }
    h.run_steps(3);
    h.get_by_label_contains("past the stability limit (whole span loaded)");
    h.snapshot("daf_curve");
}

#[test]
fn spectrum() {
    let mut h = harness();
    let end = h.state().solver.latest().end_time;
    step_to(&mut h, end);
    h.state_mut().view.tab = PlotTab::Spectrum;
    h.run_steps(3);
    h.snapshot("spectrum");
}

#[test]
fn mode_viewer() {
    let mut h = harness();
    h.state_mut().view.tab = PlotTab::Modes;
    h.state_mut().view.animate_mode = false;
    h.state_mut().view.mode = 0;
    h.run_steps(3);
    assert!(h.state().solver.latest().modes.len() >= 6);
    h.snapshot("mode_viewer");
}

#[test]
fn switching_the_mass_model_sends_the_command() {
    let mut h = harness();
    h.get_by_label("SA").click();
    h.run_steps(2);
    assert!(
        h.state().solver.sent().iter().any(|c| matches!(
            c,
            Command::SetRun(s) if s.model == MassModel::Sa && s.terms == MassModel::Sa.terms()
        )),
        "sent: {:?}",
        h.state().solver.sent()
    );
    let snap = h
        .state()
        .solver
        .wait_for(WAIT, |s| s.settings.model == MassModel::Sa);
    assert_eq!(snap.settings.model, MassModel::Sa);
}

#[test]
fn turning_coriolis_off_sends_the_terms() {
    let mut h = harness();
    h.get_by_label("Coriolis").click();
    h.run_steps(2);
    assert!(h.state().solver.sent().iter().any(|c| matches!(
        c,
        Command::SetRun(s) if !s.terms.coriolis && s.terms.centripetal
    )));
}

#[test]
fn play_advances_the_run_and_the_plot_changes() {
    let mut h = harness();
    let before = h.state().solver.latest().history.t.len();
    h.get_by_label("Play").click();
    h.run_steps(2);
    assert!(h.state().solver.sent().contains(&Command::Play));
    let snap = h
        .state()
        .solver
        .wait_for(WAIT, |s| s.history.t.len() > before + 5);
    assert!(snap.history.t.len() > before + 5, "the run did not advance");
    assert!(snap.history.girder_u3_050.iter().any(|u| *u != 0.0));
    h.get_by_label("Pause").click();
    h.run_steps(2);
    assert!(h.state().solver.sent().contains(&Command::Pause));
}

#[test]
fn a_rejected_parameter_is_blocked_with_its_reason() {
    const LABEL: &str = "εF = I2^A / I2^G";
    let mut h = harness();
    h.state_mut().panel.text[0].clear();
    h.run_steps(1);
    h.get_by_role_and_label(Role::TextInput, LABEL).focus();
    h.run_steps(1);
    h.get_by_role_and_label(Role::TextInput, LABEL)
        .type_text("7");
    h.run_steps(2);
    let error = h.state().panel.error[0].clone();
    assert!(
        error.as_deref().is_some_and(|e| e.contains("bridge.eps_f")),
        "{error:?}"
    );
    assert!(
        !h.state()
            .solver
            .sent()
            .iter()
            .any(|c| matches!(c, Command::SetParameter { .. }))
    );
}

#[test]
fn a_diverged_run_shows_the_banner() {
    let mut h = harness();
    let mut settings = h.state().settings();
    settings.theta = 1.2;
    h.state_mut().set_settings(settings);
    h.state().solver.wait_for(WAIT, |s| {
        (s.settings.theta - 1.2).abs() < 1e-12 && s.status == RunStatus::Paused
    });
    // λc² beyond the critical compression: the moving-mass transient blows up.
    h.state_mut().solver.send(Command::Step(2000));
    let snap = h.state().solver.wait_for(WAIT, |s| {
        matches!(s.status, RunStatus::Diverged { .. } | RunStatus::Finished)
    });
    assert!(
        matches!(snap.status, RunStatus::Diverged { .. }),
        "{:?}",
        snap.status
    );
    h.run_steps(3);
    h.get_by_label_contains("The run diverged at t =");
    h.get_by_label_contains("Showing the last good state");
    h.snapshot("diverged");
}

#[test]
fn comparison_of_the_four_models_mid_passage() {
    let mut h = harness();
    h.get_by_label("compare: run the other models beside it")
        .click();
    h.run_steps(2);
    assert!(h.state().solver.sent().contains(&Command::Compare(true)));
    let snap = h
        .state()
        .solver
        .wait_for(WAIT, |s| s.comparing && s.status == RunStatus::Paused);
    let others: Vec<MassModel> = snap.comparison.iter().map(|t| t.model).collect();
    assert_eq!(others, [MassModel::Mfm, MassModel::Sa, MassModel::NsaC]);
    let half = 0.5 * 300.0 / snap.speed_mps;
    step_to(&mut h, half);
    let snap = h.state().solver.latest();
    // Every model advanced in lockstep with the chosen NSA, and they differ.
    let n = snap.history.t.len();
    assert!(snap.comparison.iter().all(|t| t.history.t.len() == n));
    let mid = |u: &[f64]| u[n - 1];
    let nsa = mid(&snap.history.girder_u3_050);
    for t in snap.comparison.iter() {
        let u = mid(&t.history.girder_u3_050);
        assert!(
            u.is_finite() && u != 0.0 && u != nsa,
            "{:?}: {u} vs {nsa}",
            t.model
        );
    }
    // The inertial-force arrows of NSA: all three parts are present on the strip.
    assert!(!snap.inertial.is_empty());
    assert!(
        snap.inertial
            .iter()
            .any(|f| f.coriolis != 0.0 && f.centripetal != 0.0)
    );
    h.state_mut().view.camera.apply(ViewPreset::Elevation);
    h.state_mut().view.exaggeration = 100.0;
    h.run_steps(3);
    h.snapshot("comparison_mid_passage");
}

#[test]
fn picking_a_train_runs_its_axles_and_marks_its_resonances() {
    let mut h = harness();
    h.get_by_label("moving load").click();
    h.run_steps(2);
    h.get_by_label("HSLM-A3").click();
    h.run_steps(2);
    assert!(
        was_sent(
            &h,
            |c| matches!(c, Command::SetRun(s) if s.load == LoadChoice::HslmA(3))
        ),
        "sent: {:?}",
        h.state().solver.sent()
    );
    let snap = h.state().solver.wait_for(WAIT, |s| {
        s.settings.load == LoadChoice::HslmA(3) && s.status == RunStatus::Paused
    });
    // The drawn load is the train's first to last axle; HSLM-A3's coaches are 20 m.
    let train = Train::hslm_a(3, 9.81).expect("HSLM-A3");
    assert!((snap.strip_length - train.length()).abs() < 1e-9);
    assert_eq!(snap.coach_length, Some(20.0));
    // The train on the deck: its first axle at 0.8 L, the power car and coaches riding on
    // the deformed deck.
    step_to(&mut h, 0.8 * 300.0 / snap.speed_mps);
    let front = h.state().solver.latest().strip_front;
    assert!((front - 240.0).abs() < 2.0, "front {front}");
    assert_eq!(h.state().solver.latest().train.as_deref(), Some(&train));
    // Seen by the camera that follows the load.
    h.get_by_label("follow the load").click();
    h.run_steps(3);
    assert!(h.state().view.follow_load);
    assert!((h.state().view.camera.target.x - 240.0).abs() < 2.0);
    h.snapshot("hslm_a3_passage");
    h.get_by_label("follow the load").click();
    h.run_steps(2);
    // A whole passage of the train's axles gives a DAF point.
    let end = snap.end_time;
    step_to(&mut h, end + 1.0);
    let snap = h.state().solver.latest();
    assert_eq!(snap.status, RunStatus::Finished);
    assert_core_agrees(&snap);
    h.state_mut().view.tab = PlotTab::DafCurve;
    h.run_steps(3);
    // The markers of the train's resonances are named, and the sweep is in km/h.
    h.get_by_label_contains("resonance v = n·D/i, n1 and n2 (HSLM-A3, D = 20 m)");
    h.get_by_label_contains("100 … 420 km/h, HSLM-A3");
    h.get_by_label_contains("Φ2 = ");
    h.snapshot("daf_curve_hslm_a3");
}

/// The midspan DAF of the app's finished passage `snap` against the same train's passage
/// run headless by the core (`passage::run`, as `tiedarch run` does): the app records
/// every step and computes its DAF from its own history, so the two must agree to
/// round-off, where a physical range (0.9 … 2) could not tell a wrong curve from a right one.
fn assert_core_agrees(snap: &Snapshot) {
    let v = Variant::new("paper-300", &[]).expect("paper-300");
    let settings = &snap.settings;
    let train = settings.load.train(&v.bridge).unwrap().expect("a train");
    let mut ts = TransientSettings::train(
        &v.bridge,
        &train,
        settings.terms,
        snap.speed_mps,
        settings.integration.linearised(),
    );
    ts.method = settings.integration.method();
    let core = passage::run(std::sync::Arc::clone(&v.bridge), &v.facts, ts, &|| false)
        .expect("the core's passage")
        .dafs
        .expect("its DAFs")
        .girder_u3_050
        .expect("a midspan DAF");
    let app = snap.daf_curve.first().expect("a DAF point").midspan();
    println!("midspan DAF: app {app:.9}, core {core:.9}");
    assert!(
        (app / core - 1.0).abs() < 1e-9,
        "app {app} against core {core}"
    );
}

/// Presses "run this train" once the frames after a change of its text are drawn.
fn run_this_train(h: &mut Harness<'static, TiedArchApp>) {
    h.run_steps(2);
    h.get_by_label("run this train").click();
    h.run_steps(2);
}

#[test]
fn a_train_of_the_users_runs_from_its_toml_and_a_bad_one_is_refused_naming_the_field() {
    let mut h = harness();
    h.get_by_label("your train").click();
    // Until the header's opening animation has settled, so that the button stays put.
    h.run();
    // A wrong field: refused with the field named, nothing sent, the load unchanged.
    h.state_mut().user_train.text = "[[axle]]\nposition = 0.0\nload = -250e3\n".into();
    run_this_train(&mut h);
    let error = h.state().user_train.error.clone().expect("a refused train");
    assert!(error.contains("axle[0].load"), "{error}");
    h.get_by_label_contains(&error);
    assert!(!was_sent(
        &h,
        |c| matches!(c, Command::SetRun(s) if matches!(s.load, LoadChoice::User(_)))
    ));
    // Two axles 3 m apart, the second with its own mass: the passage runs them.
    h.state_mut().user_train.text =
        "[[axle]]\nposition = 0.0\nload = 200e3\n\n[[axle]]\nposition = 3.0\nload = 100e3\nmass = 2e4\n".into();
    run_this_train(&mut h);
    assert_eq!(h.state().user_train.error, None);
    let train = Train::from_toml("your train", "test", &h.state().user_train.text).unwrap();
    assert_eq!(train.axles.len(), 2);
    assert_eq!(train.axles[1].mass, Some(2e4));
    let snap = h.state().solver.wait_for(WAIT, |s| {
        matches!(&s.settings.load, LoadChoice::User(t) if **t == train)
            && s.status == RunStatus::Paused
    });
    assert!(
        (snap.strip_length - 3.0).abs() < 1e-9,
        "{}",
        snap.strip_length
    );
    step_to(&mut h, snap.end_time + 1.0);
    let snap = h.state().solver.latest();
    assert_eq!(snap.status, RunStatus::Finished);
    assert_core_agrees(&snap);
}

#[test]
fn the_code_check_runs_an_envelope_and_names_what_governs() {
    let mut h = harness();
    h.state_mut().view.tab = PlotTab::CodeCheck;
    h.state_mut().code_check.inputs = EnvelopeInputs {
        from_kmh: 300.0,
        to_kmh: 320.0,
        step_kmh: 20.0,
        ..EnvelopeInputs::default()
    };
    h.run_steps(2);
    h.get_by_label("Run envelope (20 passages)").click();
    h.run_steps(1);
    assert!(h.state().code_check.running(&h.state().solver.latest()));
    // A safety limit only: 20 passages take 15-35 s here, several minutes on a loaded machine.
    let limit = Duration::from_secs(900);
    let started = std::time::Instant::now();
    while h.state().code_check.running(&h.state().solver.latest()) && started.elapsed() < limit {
        std::thread::sleep(Duration::from_millis(200));
        h.run_steps(1);
    }
    assert!(
        !h.state().code_check.running(&h.state().solver.latest()),
        "the envelope did not finish in {limit:?}"
    );
    h.run_steps(2);
    let snap = h.state().solver.latest();
    let envelope = h.state().code_check.envelope(&snap).expect("an envelope");
    assert_eq!(envelope.points.len(), 20);
    assert!(envelope.points.iter().all(|p| p.status == CaseStatus::Ok));
    // The verdict is the largest utilisation of all the checks.
    let governing = envelope.checks.first().expect("a check").clone();
    assert!(
        envelope
            .checks
            .iter()
            .all(|c| c.ratio <= governing.ratio && c.ratio.is_finite())
    );
    h.get_by_label_contains(&format!("Governs: {}", governing.what));
    h.snapshot("code_check");
}

/// The roles of the widgets the random run clicks, drags or types into.
const INTERACTIVE: &[Role] = &[
    Role::Button,
    Role::CheckBox,
    Role::ComboBox,
    Role::RadioButton,
    Role::Tab,
    Role::Link,
    Role::Slider,
    Role::SpinButton,
    Role::TextInput,
    Role::MultilineTextInput,
];

/// Numbers a slider or drag value is set to: inside, at and beyond any limit.
const VALUES: &[f64] = &[
    0.0,
    -1.0,
    0.5,
    1e-300,
    1e300,
    -1e300,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Text typed into a text field: numbers at and beyond the keys' limits, not numbers, and
/// trains. Never the words `NaN` or `inf` as Rust prints them, so that one of those on
/// the screen is a number the app computed, not one typed.
const TEXTS: &[&str] = &[
    "nan",
    "-infinity",
    "1e300",
    "-1e300",
    "1e-300",
    "0",
    "-0",
    "",
    "12",
    "99999999999999999999999",
    "0x10",
    "ϑ 😀 \u{202e}",
    "[[axle]]\nposition = 0.0\nload = 1e300\n",
    "[[axle]]\nposition = nan\nload = 1e5\n",
    "[[axle]]\nposition = 1e300\nload = 1e5\n[[axle]]\nposition = 0\nload = -1\n",
    "name = 3\n[[axle]]\n",
];

const KEYS: &[Key] = &[
    Key::Space,
    Key::Enter,
    Key::Escape,
    Key::Tab,
    Key::Backspace,
    Key::Delete,
    Key::ArrowLeft,
    Key::ArrowRight,
    Key::ArrowUp,
    Key::ArrowDown,
    Key::Home,
    Key::End,
    Key::PageUp,
    Key::PageDown,
    Key::A,
    Key::P,
    Key::R,
    Key::Plus,
    Key::Minus,
    Key::Num0,
];

/// A word of `text` that is a non-finite number as Rust prints it.
fn non_finite_word(text: &str) -> Option<&str> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .find(|w| *w == "NaN" || *w == "inf")
}

/// Every label and value on the screen (a text field's value is what was typed: left out).
fn screen_texts(h: &Harness<'static, TiedArchApp>) -> Vec<String> {
    h.query_all(by().include_labels())
        .flat_map(|n| {
            let node = n.accesskit_node();
            let typed = matches!(node.role(), Role::TextInput | Role::MultilineTextInput);
            [node.label(), node.value().filter(|_| !typed)]
        })
        .flatten()
        .collect()
}

/// One random interaction: a click, drag, value, text or key on a random widget, a drag
/// or scroll over the 3D view or the plots, a key press, or a new window size. Returns
/// what it did.
fn interact(h: &mut Harness<'static, TiedArchApp>, r: &mut Rng) -> String {
    let size = h.ctx.content_rect().size();
    let anywhere = |r: &mut Rng| {
        Pos2::new(
            r.uniform(0.0, size.x as f64) as f32,
            r.uniform(0.0, size.y as f64) as f32,
        )
    };
    match r.next() % 10 {
        0..=5 => {
            let nodes: Vec<_> = h
                .query_all(by().predicate(|n| {
                    INTERACTIVE.contains(&n.role())
                        && !n.is_disabled()
                        && n.bounding_box().is_some()
                }))
                .collect();
            let Some(n) = (!nodes.is_empty()).then(|| &nodes[r.next() as usize % nodes.len()])
            else {
                return "no widget".into();
            };
            let node = n.accesskit_node();
            let what = format!("{:?} {:?}", node.role(), node.label().or(node.value()));
            match node.role() {
                Role::Slider | Role::SpinButton => match r.next() % 4 {
                    0 => {
                        let v = r.pick(VALUES);
                        n.set_value_accesskit(v);
                        format!("{what} set to {v:?}")
                    }
                    1 => {
                        n.increment_accesskit();
                        format!("{what} incremented")
                    }
                    2 => {
                        let c = n.rect().center();
                        let dx = r.uniform(-400.0, 400.0) as f32;
                        h.drag_at(c);
                        h.hover_at(c + egui::vec2(dx / 2.0, 0.0));
                        h.hover_at(c + egui::vec2(dx, 0.0));
                        h.drop_at(c + egui::vec2(dx, 0.0));
                        format!("{what} dragged by {dx}")
                    }
                    _ => {
                        n.click();
                        format!("{what} clicked")
                    }
                },
                Role::TextInput | Role::MultilineTextInput => {
                    let text = r.pick(TEXTS);
                    n.focus();
                    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
                    n.type_text(text);
                    if r.chance(0.5) {
                        h.key_press(Key::Enter);
                    }
                    format!("{what} typed {text:?}")
                }
                _ => {
                    if r.chance(0.8) {
                        n.click();
                    } else {
                        n.click_secondary();
                    }
                    format!("{what} clicked")
                }
            }
        }
        6 | 7 => {
            let (from, to) = (anywhere(r), anywhere(r));
            let button = r.pick(&[
                PointerButton::Primary,
                PointerButton::Secondary,
                PointerButton::Middle,
            ]);
            let press = |pressed, pos| egui::Event::PointerButton {
                pos,
                button,
                pressed,
                modifiers: Modifiers::NONE,
            };
            h.event(press(true, from));
            for i in 1..=4 {
                h.hover_at(from + (to - from) * (i as f32 / 4.0));
            }
            h.event(press(false, to));
            h.event(egui::Event::MouseWheel {
                unit: egui::MouseWheelUnit::Point,
                delta: egui::vec2(0.0, r.uniform(-500.0, 500.0) as f32),
                phase: egui::TouchPhase::Move,
                source: egui::MouseWheelSource::Unknown,
                modifiers: Modifiers::NONE,
            });
            h.remove_cursor();
            format!("{button:?} drag {from:?} to {to:?}, scroll")
        }
        8 => {
            let key = r.pick(KEYS);
            h.key_press(key);
            format!("key {key:?}")
        }
        _ => {
            let size = r.pick(&[
                (1280.0, 720.0),
                (640.0, 400.0),
                (200.0, 150.0),
                (1920.0, 1080.0),
            ]);
            h.set_size(egui::vec2(size.0, size.1));
            format!("window {size:?}")
        }
    }
}

/// Seeded random interactions with the whole app while the passage plays (issue 14),
/// `UI_FUZZ_INTERACTIONS` of them (default 60; `UI_FUZZ_SEED`, `UI_FUZZ_LOG` prints
/// each): no panic, in the UI or on the solver's and the envelope's threads; no non-finite
/// number as text on the screen; no frame waits on the solver (each takes under two
/// seconds: a bridge is built in about as long, a code check in far longer); and closing
/// the app takes under 3 s.
#[test]
fn random_interactions_never_panic_show_nan_or_stall_a_frame() {
    let count: usize = std::env::var("UI_FUZZ_INTERACTIONS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let seed: u64 = std::env::var("UI_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(14);
    let log = std::env::var_os("UI_FUZZ_LOG").is_some();
    let mut h = harness();
    h.state_mut().solver.send(Command::Play);
    let mut r = Rng(seed);
    let mut slowest = Duration::ZERO;
    let started = Instant::now();
    for i in 0..count {
        let what = interact(&mut h, &mut r);
        for _ in 0..1 + r.next() % 3 {
            let t = Instant::now();
            h.step();
            slowest = slowest.max(t.elapsed());
        }
        let context = format!("seed {seed}, interaction {i}: {what}");
        if log {
            eprintln!("{context}");
        }
        assert!(
            slowest < Duration::from_secs(2),
            "{context}: a frame took {slowest:?}"
        );
        for text in screen_texts(&h) {
            assert!(
                non_finite_word(&text).is_none(),
                "{context}: {text:?} on the screen"
            );
        }
    }
    // The threads are alive: the solver takes a command, a cancelled envelope ends.
    assert!(
        h.state_mut().solver.send(Command::Pause),
        "the solver thread died"
    );
    h.state_mut().code_check.cancel();
    h.step();
    let limit = Instant::now();
    while h.state().code_check.running(&h.state().solver.latest())
        && limit.elapsed() < Duration::from_secs(600)
    {
        std::thread::sleep(Duration::from_millis(20));
        h.step();
    }
    assert!(
        !h.state().code_check.running(&h.state().solver.latest()),
        "a cancelled envelope still runs"
    );
    eprintln!(
        "{count} interactions in {:.1} s, the slowest frame {slowest:?}",
        started.elapsed().as_secs_f64()
    );
    // Closing the app does not wait for the solver's round. Found with
    // UI_FUZZ_SEED=21 UI_FUZZ_INTERACTIONS=2000: closing waited 67 s for a round that
    // was starting a nonlinear passage of HSLM-A4 at ϑ = 0.117 (it reads no command).
    let app = h.into_state();
    let closing = Instant::now();
    drop(app.solver);
    assert!(
        closing.elapsed() < Duration::from_secs(3),
        "closing took {:?}",
        closing.elapsed()
    );
}

/// Found by the random-click run: a window shorter than the panels gave the 3D view a
/// negative height, which egui refuses (a panic in a debug build).
#[test]
fn issue14_a_window_shorter_than_the_panels_gave_the_3d_view_a_negative_size() {
    let mut h = harness();
    h.set_size(egui::vec2(200.0, 150.0));
    h.run_steps(3);
    h.set_size(egui::vec2(1280.0, 720.0));
    h.run_steps(2);
}
