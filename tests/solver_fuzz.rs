//! The solver's front door under random but valid input (issue 14): seeded scenarios and
//! speeds (hanger counts 2-60 and spans 20-1000 m, four in five within 3-25 and 115-600 m;
//! ϑ from 1e-4 to 10, L_p/L from 0.001 to 1, eccentricity up to B/2, dt from 1e-5 s to 1 s
//! or the spec's rule, ρ∞ from 0 to 1, coarse to default meshes) through the static
//! analysis, the modal analysis and one passage of each mass model (MFM, SA, NSA, NSA-C)
//! on the reduced model, one of them now and then linearised and, rarely, nonlinear.
//!
//! The property of every solver run: a result whose every number is finite, an input error
//! naming a key (exit 2 on the command line), or a numerical failure that says what failed
//! and where (exit 3); never a panic. Every passage is bounded by `run.max_steps`, which
//! the generator draws too (a longer passage is refused before it starts), so no run hangs.
//!
//! Input `i` is generated from `FUZZ_SEED` (default 14) and `i` alone, so a failure named
//! by its index and `--set` list is replayed with `tiedarch run --set ...`. The default run
//! takes a few small inputs (CI's debug test step); the long one,
//! `cargo test --release --no-default-features --test solver_fuzz -- --ignored --nocapture`,
//! takes `FUZZ_INPUTS` (default 1000) on every core.

use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use tiedarch::analyses::passage::ModalFacts;
use tiedarch::analyses::sweep::{self, Case, CaseStatus, Row, Speed, Variant};
use tiedarch::analyses::{modal, static_live};
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::error::Error;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::Integration;

#[path = "support/rng.rs"]
mod rng;
use rng::Rng;

/// One generated input: a scenario's `--set` list and the passages to run on it.
#[derive(Debug, Clone)]
struct Input {
    index: usize,
    sets: Vec<String>,
    theta: f64,
    lp_ratio: f64,
    /// Which models run linearised and nonlinear (the rest on the reduced model).
    linearised: Option<MassModel>,
    nonlinear: Option<MassModel>,
}

const MODELS: [MassModel; 4] = [
    MassModel::Mfm,
    MassModel::Sa,
    MassModel::Nsa,
    MassModel::NsaC,
];

/// Input `index` of the seed `seed`; `max_steps` bounds its passages from above.
fn input(seed: u64, index: usize, max_steps: u64) -> Input {
    let mut r = Rng(seed ^ (index as u64).wrapping_mul(0x2545_f491_4f6c_dd1d));
    // Four in five where the scenario is valid (spans of 115-600 m, where the arch has a
    // positive weight, and 3 to 25 hangers, where most dead-load states are stable), the
    // rest anywhere in the issue's ranges.
    let wide = r.chance(0.2);
    let span = if wide {
        r.log_uniform(20.0, 1000.0)
    } else {
        r.log_uniform(115.0, 600.0)
    };
    let hangers = if wide { r.int(2, 60) } else { r.int(3, 25) };
    let width_ratio = 1.0 / 15.0;
    let b = width_ratio * span;
    let eccentricity = match r.int(0, 3) {
        0 => 0.0,
        1 => b / 2.0 * if r.chance(0.5) { 1.0 } else { -1.0 },
        _ => r.uniform(-b / 2.0, b / 2.0),
    };
    let rho_inf = match r.int(0, 4) {
        0 => 0.0,
        1 => 1.0,
        _ => r.unit(),
    };
    let mut sets = vec![
        format!("bridge.span={span:?}"),
        format!("bridge.hangers={hangers}"),
        format!("load.eccentricity={eccentricity:?}"),
        format!("run.rho_inf={rho_inf:?}"),
        format!("run.max_steps={}", r.int(20, max_steps)),
        format!("mesh.girder_per_panel={}", r.int(1, 4)),
        format!("mesh.arch_per_panel={}", r.int(1, 8)),
        format!("mesh.hanger_elements={}", r.int(1, 8)),
    ];
    if r.chance(0.7) {
        sets.push(format!("run.dt={:?}", r.log_uniform(1e-5, 1.0)));
    }
    let pick = |r: &mut Rng| r.pick(&MODELS);
    let linearised = r.chance(0.25).then(|| pick(&mut r));
    let nonlinear = r.chance(0.05).then(|| pick(&mut r));
    Input {
        index,
        sets,
        theta: r.log_uniform(1e-4, 10.0),
        // A whole-span strip one time in four (the moving mass's stability check).
        lp_ratio: if r.chance(0.25) {
            1.0
        } else {
            r.log_uniform(1e-3, 1.0)
        },
        linearised,
        nonlinear,
    }
}

/// How one solver run ended.
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    runs: usize,
    results: usize,
    diverged: usize,
    unstable: usize,
    input_errors: usize,
    numerical_failures: usize,
    steps: usize,
}

impl Tally {
    fn add(mut self, o: Tally) -> Tally {
        self.runs += o.runs;
        self.results += o.results;
        self.diverged += o.diverged;
        self.unstable += o.unstable;
        self.input_errors += o.input_errors;
        self.numerical_failures += o.numerical_failures;
        self.steps += o.steps;
        self
    }
}

/// The error's property: one line; an input error names a key in backticks; a numerical
/// failure says what failed (its message is more than its kind).
fn check_error(input: &Input, what: &str, e: &Error, tally: &mut Tally) {
    let text = e.to_string();
    log(input, what, &text);
    assert!(
        !text.contains('\n') && text.len() > 20,
        "input {} {:?}, {what}: the message is not one whole line: {text}",
        input.index,
        input.sets
    );
    match e {
        Error::Input(_) => {
            assert!(
                text.contains('`'),
                "input {} {:?}, {what}: an input error that names no key: {text}",
                input.index,
                input.sets
            );
            tally.input_errors += 1;
        }
        Error::Solver(_) => tally.numerical_failures += 1,
    }
}

/// Says how a run ended where `FUZZ_LOG` is set (one line per run, for the report).
fn log(input: &Input, what: &str, outcome: &str) {
    if std::env::var_os("FUZZ_LOG").is_some() {
        eprintln!("input {} {:?}, {what}: {outcome}", input.index, input.sets);
    }
}

/// The row's property: every number finite, a divergence with its reason, no more steps
/// than the scenario allows.
fn check_row(input: &Input, what: &str, row: &Row, max_steps: usize, tally: &mut Tally) {
    let d = &row.daf;
    let numbers = [
        d.girder_u3_050,
        d.girder_u3_075,
        d.arch_u3_crown,
        d.girder_m2_max,
        d.girder_n_max,
        d.arch_m2_max,
        d.arch_n_max,
        d.hanger_n_max,
        d.hanger_dn_max,
        d.hanger_n_per_hanger_max,
        d.hanger_dn_per_hanger_max,
    ]
    .into_iter()
    .flatten()
    .chain([row.speed_mps, row.alpha, row.rho_inf, row.lp_ratio])
    .chain(row.peak_frequencies_hz.iter().copied())
    .chain(row.stability_limit_mps);
    for x in numbers {
        assert!(
            x.is_finite(),
            "input {} {:?}, {what}: a non-finite number in the row {row:?}",
            input.index,
            input.sets
        );
    }
    assert!(
        row.steps <= max_steps,
        "input {} {:?}, {what}: {} steps past run.max_steps = {max_steps}",
        input.index,
        input.sets,
        row.steps
    );
    match row.status {
        CaseStatus::Ok => tally.results += 1,
        CaseStatus::Diverged => {
            assert!(row.message.is_some(), "{what}: diverged without a reason");
            tally.diverged += 1;
        }
        CaseStatus::Unstable => tally.unstable += 1,
    }
    tally.steps += row.steps;
    let message = row.message.as_deref().unwrap_or("");
    log(
        input,
        what,
        &format!("{} in {} steps {message}", row.status.name(), row.steps),
    );
}

/// Runs every solver run of `input`: static, modal, the passages.
fn run_input(input: &Input) -> Tally {
    let mut tally = Tally::default();
    let scenario = match Scenario::load("paper-300", &input.sets) {
        Ok(s) => s,
        Err(e) => {
            check_error(input, "scenario", &Error::Input(e), &mut tally);
            return tally;
        }
    };
    let max_steps = scenario.run.max_steps;
    tally.runs += 1;
    let mut bridge = match PrestressedBridge::new(&scenario) {
        Ok(b) => b,
        Err(e) => {
            check_error(input, "dead-load state", &e, &mut tally);
            return tally;
        }
    };
    match static_live::report(&mut bridge) {
        Ok(report) => {
            let l = &report.live;
            for x in [
                l.girder_u3_050,
                l.girder_u3_075,
                l.arch_u3_crown_m,
                l.hanger_dn_max_n,
            ] {
                assert!(
                    x.is_finite(),
                    "input {input:?}: a non-finite static response {x}"
                );
            }
            tally.results += 1;
        }
        Err(e) => check_error(input, "static", &e, &mut tally),
    }
    tally.runs += 1;
    match modal::modes(&bridge, 12) {
        Ok(modes) => {
            for m in &modes {
                assert!(
                    m.frequency_hz.is_finite() && m.frequency_hz > 0.0,
                    "input {input:?}: mode {} at {} Hz",
                    m.index,
                    m.frequency_hz
                );
            }
            tally.results += 1;
        }
        Err(e) => check_error(input, "modal", &e, &mut tally),
    }
    let facts = match ModalFacts::of(&bridge) {
        Ok(f) => f,
        Err(e) => {
            check_error(input, "modes of the passages", &e, &mut tally);
            return tally;
        }
    };
    let variant = Variant {
        sets: input.sets.clone(),
        bridge: Arc::new(bridge),
        facts,
    };
    let passages = MODELS
        .iter()
        .map(|&m| (m, Integration::Reduced))
        .chain(input.linearised.map(|m| (m, Integration::Linearised)))
        .chain(input.nonlinear.map(|m| (m, Integration::Nonlinear)));
    for (model, integration) in passages {
        tally.runs += 1;
        let what = format!(
            "{} {} at ϑ = {}, L_p/L = {}",
            model.name(),
            integration.name(),
            input.theta,
            input.lp_ratio
        );
        let case = Case {
            model,
            speed: Speed::Theta(input.theta),
            lp_ratio: Some(input.lp_ratio),
            integration,
        };
        match sweep::run_case(&variant, &case, &|| false) {
            Ok((row, _)) => check_row(input, &what, &row, max_steps, &mut tally),
            Err(e) => check_error(input, &what, &e, &mut tally),
        }
    }
    tally
}

/// Runs `count` inputs from `FUZZ_SEED` on the current rayon pool; a panic anywhere is
/// collected with its input, and the test fails at the end naming every one.
fn fuzz(count: usize, max_steps: u64) {
    let seed = std::env::var("FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(14);
    let outcomes: Vec<Result<Tally, String>> = (0..count)
        .into_par_iter()
        .map(|i| {
            let input = input(seed, i, max_steps);
            catch_unwind(AssertUnwindSafe(|| run_input(&input))).map_err(|p| {
                let message = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                format!("input {i} (seed {seed}) {:?}: {message}", input.sets)
            })
        })
        .collect();
    let panics: Vec<&String> = outcomes.iter().filter_map(|o| o.as_ref().err()).collect();
    let tally = outcomes
        .iter()
        .filter_map(|o| o.as_ref().ok())
        .fold(Tally::default(), |a, &t| a.add(t));
    println!(
        "{count} inputs (seed {seed}): {} solver runs ({} results, {} diverged, {} past the stability limit, {} input errors, {} numerical failures), {} steps, {} panics",
        tally.runs,
        tally.results,
        tally.diverged,
        tally.unstable,
        tally.input_errors,
        tally.numerical_failures,
        tally.steps,
        panics.len()
    );
    assert!(
        panics.is_empty(),
        "panics:\n{}",
        panics
            .iter()
            .map(|p| p.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
}

#[test]
fn a_few_random_scenarios_give_results_or_named_errors() {
    // Small enough for the debug test step: short passages, few inputs.
    fuzz(24, 300);
}

#[test]
#[ignore = "long: 1000 inputs in release (see the module documentation)"]
fn many_random_scenarios_give_results_or_named_errors() {
    let count = std::env::var("FUZZ_INPUTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    fuzz(count, 3000);
}

/// Found by this fuzz (seed 14, input 53: span 95.4 m, 5 hangers): below about 115 m the
/// spec's weight rule (eq. 10) gives the arch a negative dead load, so the ribs a negative
/// mass; the modal analysis then failed with "Lanczos: the matrix could not be
/// factorised". Such a span is now refused with the arch's weight named.
#[test]
fn issue14_a_short_span_gave_the_arch_a_negative_mass() {
    let e = Scenario::load("paper-300", &["bridge.span=95.36".into()]).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("`bridge.span`: 95.36") && text.contains("arch dead load"),
        "{text}"
    );
    assert!(Scenario::load("paper-300", &["bridge.span=120".into()]).is_ok());
}

/// The same rule's other subtraction: a non-structural load above the girder's dead load
/// left the tie (the girder's steel) a negative weight and area; refused naming the key.
#[test]
fn issue14_a_heavy_nonstructural_load_gave_the_tie_a_negative_area() {
    let sets = [
        "bridge.live_dead_ratio=5".to_string(),
        "bridge.nonstructural_ratio=0.5".to_string(),
    ];
    let text = Scenario::load("paper-300", &sets).unwrap_err().to_string();
    assert!(
        text.contains("`bridge.nonstructural_ratio`: 0.5")
            && text.contains("below 1 / bridge.live_dead_ratio = 0.200"),
        "{text}"
    );
}
