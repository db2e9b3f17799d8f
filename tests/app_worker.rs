//! The visualiser's solver under random commands (issue 14): seeded sequences of every
//! [`Command`] (scenario keys at and beyond their limits, new scenarios, run settings with
//! odd speeds, every load including the user's train, play, pause, steps, reset, playback
//! rates, compare on and off) driven at the in-frame worker ([`SolverHandle::in_frame`],
//! the browser's driver; the native thread runs the same `Worker::round`).
//!
//! After every round: no panic; every number of the published snapshot is finite; and the
//! snapshot is of one bridge: its displacement, axial forces and running hanger DAFs have
//! that bridge's sizes, and the bridge generation never goes back, so a result of an older
//! bridge is never shown as the current one.
//!
//! The code check's envelope (a job of the worker, started and cancelled by the tab through
//! `Command::StartEnvelope` and `Command::CancelEnvelope`) is started with inputs at and
//! beyond their limits, cancelled and restarted between the commands: its result and its
//! error are shown only on the bridge they were run on (the envelope's frequencies are that
//! bridge's), every number of a result is finite, a started run ends once cancelled (no
//! hang), and nothing the UI does (reading the snapshot, sending the tab's commands) waits
//! on the worker or the envelope.
//!
//! `WORKER_FUZZ_SEQUENCES` sets how many sequences run and `WORKER_FUZZ_LENGTH` how many
//! commands each (default 6 × 30, for CI's debug test step).

use std::time::{Duration, Instant};
use tiedarch::analyses::envelope::Envelope;
use tiedarch::analyses::sweep::CaseStatus;
use tiedarch::app::code_check::CodeCheck;
use tiedarch::app::envelope_job::{EnvelopeInputs, TrainSet};
use tiedarch::app::load_choice::{LoadChoice, UserTrain};
use tiedarch::app::solver::{Budget, Command, RunSettings, RunStatus, Snapshot, SolverHandle};
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::scenario::{Method, Scenario};
use tiedarch::solvers::transient::Integration;

#[path = "support/rng.rs"]
mod rng;
use rng::Rng;

/// Keys the panel sets, with values at, inside and beyond their limits.
const PARAMETERS: &[(&str, &[&str])] = &[
    (
        "bridge.hangers",
        &["3", "2", "15", "99", "100", "-1", "1.5"],
    ),
    (
        "bridge.span",
        &["300.0", "115.0", "100.0", "49.9", "600.0", "1e300", "nan"],
    ),
    ("bridge.eps_f", &["0.01", "0.2", "0.0", "1.0"]),
    ("mesh.girder_per_panel", &["1", "2", "0", "65"]),
    ("mesh.hanger_elements", &["1", "4", "128", "129"]),
    (
        "load.lp_ratio",
        &["0.001", "0.5", "1.0", "10.0", "0.0", "inf"],
    ),
    ("load.eccentricity", &["0.0", "10.0", "-10.0", "11.0"]),
    ("run.dt", &["1e-6", "0.01", "1.0", "10.0", "0.0"]),
    ("run.max_steps", &["1", "30", "50000", "0"]),
    ("run.rho_inf", &["0.0", "1.0", "1.5", "-0.1"]),
    ("spam", &["1"]),
];

const THETAS: &[f64] = &[
    0.38,
    1e-4,
    0.02,
    0.6,
    10.0,
    0.0,
    -1.0,
    1e9,
    f64::NAN,
    f64::INFINITY,
];

/// The user's trains: the example layout, a bad one and one axle.
fn user_trains() -> Vec<LoadChoice> {
    let texts = [
        include_str!("../assets/trains/lm71-axles.toml").to_string(),
        "[[axle]]\nposition = 0.0\nload = 1e5\n".to_string(),
        "[[axle]]\nposition = -1.0\nload = nan\n".to_string(),
    ];
    texts
        .into_iter()
        .filter_map(|text| UserTrain { text, error: None }.parse())
        .collect()
}

/// Envelope speeds and line speeds (km/h) at and beyond the tab's limits.
const KMH: &[f64] = &[
    300.0,
    150.0,
    2000.0,
    2000.5,
    1.0,
    0.0,
    -10.0,
    1e300,
    f64::NAN,
    f64::INFINITY,
];

/// What the fuzz does to the code check.
#[derive(Debug)]
enum CodeCheckAction {
    /// Start (in place of a running one) with these inputs.
    Start(EnvelopeInputs),
    Cancel,
}

/// Random envelope inputs: mostly one speed of one train (two passages with LM71's static
/// one), else at and beyond the limits (refused before anything runs, or a long run that
/// is cancelled).
fn envelope_inputs(r: &mut Rng) -> EnvelopeInputs {
    let method = if r.chance(0.8) {
        Method::Modal
    } else {
        Method::Direct
    };
    if r.chance(0.6) {
        let kmh = r.pick(&[300.0, 150.0, 2000.0, 1.0]);
        return EnvelopeInputs {
            trains: TrainSet::Lm71,
            from_kmh: kmh,
            to_kmh: kmh,
            step_kmh: 10.0,
            line_kmh: r.pick(&[350.0, 1.0, 2000.0]),
            method,
        };
    }
    EnvelopeInputs {
        trains: r.pick(&[TrainSet::Lm71, TrainSet::HslmA]),
        from_kmh: r.pick(KMH),
        to_kmh: r.pick(KMH),
        step_kmh: r.pick(&[10.0, 1.0, 0.5, 0.0, 1e300, f64::NAN]),
        line_kmh: r.pick(KMH),
        method,
    }
}

fn code_check_action(r: &mut Rng) -> CodeCheckAction {
    if r.chance(0.6) {
        CodeCheckAction::Start(envelope_inputs(r))
    } else {
        CodeCheckAction::Cancel
    }
}

/// A random command (never `Shutdown`, sent at the end).
fn command(r: &mut Rng, trains: &[LoadChoice]) -> Command {
    match r.next() % 10 {
        0 | 1 => {
            let (key, values) = r.pick(PARAMETERS);
            Command::SetParameter {
                key: key.to_string(),
                value: r.pick(values).to_string(),
            }
        }
        2 => {
            let sets: Vec<String> = vec![
                "mesh.girder_per_panel=1".into(),
                "mesh.arch_per_panel=2".into(),
                "mesh.hanger_elements=2".into(),
            ];
            let scenario = if r.chance(0.5) {
                Scenario::load("beam", &[])
            } else {
                Scenario::load("paper-300", &sets)
            };
            Command::LoadScenario(Box::new(scenario.expect("a built-in")))
        }
        3 | 4 => {
            let model = r.pick(&[
                MassModel::Mfm,
                MassModel::Sa,
                MassModel::Nsa,
                MassModel::NsaC,
            ]);
            let mut loads = vec![
                LoadChoice::Strip,
                LoadChoice::Lm71,
                LoadChoice::HslmA(1),
                LoadChoice::HslmA(10),
                LoadChoice::HslmA(0),
                LoadChoice::HslmA(11),
            ];
            loads.extend_from_slice(trains);
            Command::SetRun(RunSettings {
                model,
                terms: model.terms(),
                theta: r.pick(THETAS),
                integration: r.pick(&Integration::ALL),
                load: r.pick(&loads),
            })
        }
        5 => Command::Play,
        6 => Command::Pause,
        7 => Command::Step(r.pick(&[0, 1, 7, 1_000_000_000])),
        8 => r.pick(&[
            Command::Reset,
            Command::SetPlaybackRate(0.25),
            Command::SetPlaybackRate(1e9),
            Command::SetPlaybackRate(0.0),
            Command::SetPlaybackRate(-1.0),
            Command::SetPlaybackRate(f64::NAN),
        ]),
        _ => Command::Compare(r.chance(0.5)),
    }
}

/// The snapshot's property (module documentation); `generation` is the last one seen.
fn check(s: &Snapshot, generation: &mut u64, context: &str) {
    assert!(
        s.bridge_generation >= *generation,
        "{context}: generation {} after {}",
        s.bridge_generation,
        generation
    );
    *generation = s.bridge_generation;
    let scalars = [
        s.speed_mps,
        s.speed_scale,
        s.time,
        s.end_time,
        s.dt,
        s.strip_front,
        s.strip_length,
        s.steps_per_second,
        s.playback_rate,
        s.settings.theta,
    ];
    let series = [&s.history, &s.reference].into_iter().flat_map(|h| {
        [
            &h.t,
            &h.front,
            &h.girder_u3_050,
            &h.girder_u3_075,
            &h.girder_acc_050,
            &h.girder_acc_075,
            &h.crown_u3,
        ]
    });
    let fields = [
        &s.displacement,
        &s.beam_axial,
        &s.cable_axial,
        &s.hanger_daf,
    ];
    let tracks = s
        .comparison
        .iter()
        .flat_map(|t| [&*t.history.girder_u3_050, &*t.history.t, &*t.displacement]);
    let numbers = scalars
        .iter()
        .chain(series.flatten())
        .chain(fields.iter().flat_map(|f| f.iter()))
        .chain(tracks.flatten());
    for x in numbers {
        assert!(
            x.is_finite(),
            "{context}: a non-finite number in the snapshot ({x})"
        );
    }
    for p in s.daf_curve.iter() {
        assert!(
            p.theta.is_finite() && p.dafs.girder_u3_050.is_none_or(f64::is_finite),
            "{context}: a curve point {p:?}"
        );
    }
    if let Some(b) = &s.bridge {
        let m = &b.model;
        for (what, len, expected) in [
            ("displacement", s.displacement.len(), m.n_equations),
            ("beam forces", s.beam_axial.len(), m.beams.len()),
            ("cable forces", s.cable_axial.len(), m.cables.len()),
        ] {
            assert!(
                len == expected || len == 0,
                "{context}: {what} of {len} entries on a bridge of {expected}"
            );
        }
        for t in s.comparison.iter() {
            assert!(
                t.displacement.len() == m.n_equations || t.displacement.is_empty(),
                "{context}: a compared model's displacement of another bridge"
            );
        }
    }
}

/// The code check's property (module documentation) on the snapshot `s`.
fn check_code_check(check: &CodeCheck, s: &Snapshot, context: &str) {
    if let Some(e) = check.envelope(s) {
        let facts = s.facts.as_ref().expect("an envelope without modes");
        assert_eq!(
            e.vertical_hz,
            facts.vertical_frequencies_hz(),
            "{context}: an envelope of another bridge shown as the current one"
        );
        check_envelope(e, context);
    }
    if let Some(e) = check.error(s) {
        assert!(!e.is_empty(), "{context}: an empty code check error");
    }
}

/// Every number of an envelope is finite, but a diverged passage's.
fn check_envelope(e: &Envelope, context: &str) {
    let scalars = [e.band_hz, e.resolved_hz, e.line_kmh];
    let members = e.members.iter().flat_map(|m| {
        [
            m.determinant_length_m,
            m.phi2,
            m.phi3,
            m.lm71_static,
            m.real_train.careful,
            m.real_train.standard,
        ]
    });
    let marks = e
        .resonances
        .iter()
        .flat_map(|(_, m)| m)
        .chain(&e.cancellations)
        .map(|m| m.kmh);
    let checks = e.checks.iter().flat_map(|c| [c.ratio, c.kmh]);
    let points = e
        .points
        .iter()
        .chain(&e.envelope)
        .filter(|p| p.status == CaseStatus::Ok)
        .flat_map(|p| {
            [p.kmh, p.acceleration_mps2, p.dynamic.girder_m2_nm]
                .into_iter()
                .chain(p.main_dafs().into_iter().flatten())
        });
    let numbers = scalars
        .into_iter()
        .chain(e.vertical_hz.iter().copied())
        .chain(members)
        .chain(marks)
        .chain(checks)
        .chain(points);
    for x in numbers {
        assert!(
            x.is_finite(),
            "{context}: a non-finite number in the envelope ({x})"
        );
    }
}

/// Runs `f`, asserting it took under a second: the UI's side of the worker and of the
/// envelope never waits for their work (a bridge build or an envelope takes far longer).
fn at_once<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let started = Instant::now();
    let out = f();
    let took = started.elapsed();
    assert!(took < Duration::from_secs(1), "{what} took {took:?}");
    out
}

/// Rounds bounded by their step counts (`steps` of the passage, `curve_steps` of the
/// curves), not by the clock.
fn budget(steps: usize, curve_steps: usize) -> Budget {
    Budget {
        time: Duration::from_secs(3600),
        max_steps: steps,
        curve_steps,
    }
}

/// The in-frame worker on the beam at `settings`, its bridge built, without curves.
fn beam(settings: RunSettings) -> SolverHandle {
    let scenario = Scenario::load("beam", &[]).expect("beam");
    let mut h = SolverHandle::in_frame(
        scenario,
        settings,
        false,
        false,
        Box::new(|| {}),
        budget(20, 0),
    );
    h.pump();
    h.pump();
    h
}

/// What the code check did in a sequence.
#[derive(Debug, Default)]
struct Tally {
    asked: usize,
    /// Jobs that ended (refused, finished, failed or cancelled) and those whose envelope
    /// was shown.
    ended: usize,
    envelopes: usize,
}

impl Tally {
    /// Counts a job that ended in the last round (`was_running` before it).
    fn ended_now(&mut self, was_running: bool, check: &CodeCheck, s: &Snapshot) {
        if was_running && !check.running(s) {
            self.ended += 1;
            self.envelopes += usize::from(check.envelope(s).is_some());
        }
    }
}

/// One sequence of `length` commands from `seed`, each followed by one to three rounds,
/// with code check runs started and cancelled between them.
fn sequence(seed: u64, length: usize, tally: &mut Tally) {
    let mut r = Rng(seed);
    let trains = user_trains();
    let scenario = Scenario::load(
        "paper-300",
        &[
            "mesh.girder_per_panel=1".into(),
            "mesh.hanger_elements=2".into(),
        ],
    )
    .expect("paper-300");
    let mut h = SolverHandle::in_frame(
        scenario,
        RunSettings::default(),
        r.chance(0.5),
        r.chance(0.5),
        Box::new(|| {}),
        budget(20, 20),
    );
    let mut generation = 0;
    let mut code_check = CodeCheck::default();
    for i in 0..length {
        if r.chance(0.25) {
            let action = code_check_action(&mut r);
            let context = format!("seed {seed}, before command {i}, {action:?}");
            match action {
                CodeCheckAction::Start(inputs) => {
                    code_check.inputs = inputs;
                    code_check.start();
                    tally.asked += 1;
                }
                CodeCheckAction::Cancel => code_check.cancel(),
            }
            at_once("sending the code check's commands", || {
                code_check.send(&mut h)
            });
            check_code_check(&code_check, &h.latest(), &context);
        }
        let c = command(&mut r, &trains);
        let context = format!("seed {seed}, command {i} {c:?}");
        h.send(c);
        for _ in 0..1 + r.next() % 3 {
            let was_running = code_check.running(&h.latest());
            h.pump();
            let snap = at_once("reading the snapshot", || h.latest());
            check(&snap, &mut generation, &context);
            tally.ended_now(was_running, &code_check, &snap);
            check_code_check(&code_check, &snap, &context);
        }
        if let RunStatus::Rejected(why) = &h.latest().status {
            assert!(!why.is_empty(), "{context}: rejected without a reason");
        }
    }
    // The last run ends: cancelled (its passages poll the flag between steps), or left
    // to finish where it is short.
    let long = code_check.inputs.trains == TrainSet::HslmA
        || code_check.inputs.from_kmh != code_check.inputs.to_kmh;
    if long || r.chance(0.5) {
        code_check.cancel();
        code_check.send(&mut h);
    }
    let started = Instant::now();
    while code_check.running(&h.latest()) && started.elapsed() < Duration::from_secs(600) {
        std::thread::sleep(Duration::from_millis(10));
        h.pump();
        tally.ended_now(true, &code_check, &h.latest());
    }
    assert!(
        !code_check.running(&h.latest()),
        "seed {seed}: the envelope still runs after {:?}",
        started.elapsed()
    );
    check_code_check(&code_check, &h.latest(), &format!("seed {seed}, end"));
    h.send(Command::Shutdown);
    h.pump();
    check(
        &h.latest(),
        &mut generation,
        &format!("seed {seed}, shutdown"),
    );
    assert!(
        !h.send(Command::Play),
        "seed {seed}: the stopped solver took a command"
    );
}

#[test]
fn random_commands_never_panic_publish_nan_or_show_an_older_bridge() {
    let var = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default)
    };
    let length = var("WORKER_FUZZ_LENGTH", 30) as usize;
    let sequences = var("WORKER_FUZZ_SEQUENCES", 6);
    let mut tally = Tally::default();
    for seed in 0..sequences {
        sequence(seed, length, &mut tally);
    }
    eprintln!("{sequences} sequences of {length} commands; code check: {tally:?}");
}

/// Found while writing this fuzz (reading `Worker::restart`): where the new bridge could
/// not run the passage (here refused for its step count), the snapshot kept the previous
/// passage's state, forces and histories, of the previous bridge, beside the new bridge:
/// the plots showed them as its result.
#[test]
fn issue14_a_refused_passage_left_the_older_bridges_results_shown() {
    let mut h = beam(RunSettings {
        theta: 40.0,
        ..RunSettings::default()
    });
    h.send(Command::Step(5));
    h.pump();
    assert!(h.latest().history.t.len() > 1);
    let generation = h.latest().bridge_generation;
    for (key, value) in [("run.max_steps", "1"), ("beam.elements", "12")] {
        h.send(Command::SetParameter {
            key: key.into(),
            value: value.into(),
        });
        h.pump();
        let s = h.latest();
        assert!(matches!(&s.status, RunStatus::Rejected(why) if why.contains("run.max_steps = 1")));
        assert!(s.bridge_generation > generation);
        assert!(
            s.history.t.is_empty() && s.displacement.is_empty(),
            "{key}: the older passage is still shown"
        );
    }
}

/// Found by this fuzz (seed 1, command 5): `SetRun` with ϑ = inf was taken as it came, and
/// every later snapshot published ϑ = inf; a speed that is no positive number is now
/// refused with ϑ named and the settings kept.
#[test]
fn issue14_a_speed_of_infinity_was_published_in_the_snapshot() {
    let mut h = beam(RunSettings::default());
    for theta in [f64::INFINITY, f64::NAN, 0.0, -1.0] {
        h.send(Command::SetRun(RunSettings {
            theta,
            ..RunSettings::default()
        }));
        h.pump();
        let s = h.latest();
        assert_eq!(s.settings.theta, RunSettings::default().theta);
        assert!(
            matches!(&s.status, RunStatus::Rejected(why) if why.contains("`ϑ`")),
            "{:?}",
            s.status
        );
    }
}

/// The native app's solver thread on paper-300, paused, without curves.
fn paper_300_thread() -> SolverHandle {
    let scenario = Scenario::load("paper-300", &[]).expect("paper-300");
    SolverHandle::spawn(
        scenario,
        RunSettings::default(),
        false,
        false,
        Box::new(|| {}),
    )
    .expect("the solver thread")
}

/// The native app's side (issue 14): while the solver thread builds a bridge and an
/// envelope runs on its own thread, every read the UI does in a frame (the snapshot) and
/// every command it sends (the code check's included) returns at once.
#[test]
fn the_ui_never_waits_on_the_solver_thread_or_the_envelope() {
    let mut h = paper_300_thread();
    let mut code_check = CodeCheck::default();
    code_check.inputs = EnvelopeInputs {
        trains: TrainSet::Lm71,
        from_kmh: 300.0,
        to_kmh: 300.0,
        ..EnvelopeInputs::default()
    };
    let started = Instant::now();
    let mut slowest = Duration::ZERO;
    let mut frame = |h: &mut SolverHandle, code_check: &mut CodeCheck| {
        let t = Instant::now();
        let snap = h.latest();
        code_check.send(h);
        slowest = slowest.max(t.elapsed());
        std::thread::sleep(Duration::from_millis(2));
        snap
    };
    // The first bridge is built, an envelope started on it, then the bridge rebuilt
    // (hangers) while the envelope runs, and the passage played on the new one.
    while frame(&mut h, &mut code_check).facts.is_none() {
        assert!(started.elapsed() < Duration::from_secs(600), "no bridge");
    }
    let built = started.elapsed();
    let snap = h.latest();
    code_check.start();
    at_once("starting the envelope", || code_check.send(&mut h));
    assert!(
        code_check.running(&h.latest()),
        "{:?}",
        code_check.error(&snap)
    );
    for c in [
        Command::SetParameter {
            key: "bridge.hangers".into(),
            value: "12".into(),
        },
        Command::Play,
    ] {
        at_once("sending a command", || h.send(c));
    }
    while code_check.running(&h.latest()) || h.latest().bridge_generation == snap.bridge_generation
    {
        let s = frame(&mut h, &mut code_check);
        check_code_check(&code_check, &s, "the threads");
        assert!(started.elapsed() < Duration::from_secs(900), "no end");
    }
    assert!(
        slowest < Duration::from_millis(200) && slowest < built,
        "a frame's reads took {slowest:?} (the bridge took {built:?})"
    );
    assert!(code_check.envelope(&h.latest()).is_none());
}
