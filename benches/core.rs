//! Benchmarks of the finite-element core on paper-300 (run with `cargo bench --bench core`).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;
use tiedarch::analyses::modal;
use tiedarch::analyses::passage::{self, ModalFacts};
use tiedarch::assembly::Assembler;
use tiedarch::bridge::prestressed::PrestressedBridge;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::loads::trains::Train;
use tiedarch::model::Model;
use tiedarch::numerics::linear::LinearSolver;
use tiedarch::scenario::{Method, Scenario};
use tiedarch::solvers::reduced::{self, ReducedModel};
use tiedarch::solvers::transient::{Recording, Transient, TransientSettings};

fn core(c: &mut Criterion) {
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let bridge = PrestressedBridge::new(&scenario).unwrap();
    let q = bridge.dead.solution.q.clone();
    let prestress = bridge.dead.prestress.clone();
    c.bench_function("paper-300 build model + pattern", |b| {
        b.iter(|| {
            let m = Model::build(black_box(&scenario));
            Assembler::new(&m)
        })
    });
    c.bench_function("paper-300 assemble tangent + internal force", |b| {
        b.iter(|| {
            bridge
                .assembler
                .state(&bridge.model, black_box(&q), &prestress)
        })
    });
    c.bench_function(
        "paper-300 dead-load zero configuration (build included)",
        |b| b.iter(|| PrestressedBridge::new(black_box(&scenario)).unwrap()),
    );
    c.bench_function("paper-300 12 prestressed modes", |b| {
        b.iter(|| modal::modes(black_box(&bridge), 12).unwrap())
    });

    // The pieces of one generalized-α step: the effective matrix's supernodal LU and a solve.
    let tangent = bridge.tangent().clone();
    let mut solver = LinearSolver::new();
    c.bench_function("paper-300 LU of the effective matrix", |b| {
        b.iter(|| solver.lu(black_box(&tangent), "bench").unwrap())
    });
    let lu = solver.lu(&tangent, "bench").unwrap();
    c.bench_function("paper-300 LU solve", |b| {
        b.iter(|| {
            let mut r = vec![1.0; tangent.nrows()];
            lu.solve_in_place(black_box(&mut r));
            r
        })
    });
}

fn transit(c: &mut Criterion) {
    // Whole passages of paper-300: MFM at ϑ = 1.52 (the speed; NSA diverges there on
    // eq. 13's literal speed scale) and NSA at ϑ = 0.38, linearised and with the full tangent.
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let bridge = Arc::new(PrestressedBridge::new(&scenario).unwrap());
    let facts = ModalFacts::of(&bridge).unwrap();
    let scale = bridge.properties.as_ref().unwrap().speed_scale;
    for (model, theta) in [(MassModel::Mfm, 1.52), (MassModel::Nsa, 0.38)] {
        for linearised in [true, false] {
            let name = format!(
                "paper-300 {} transit theta {theta}, {}",
                model.name(),
                if linearised {
                    "linearised"
                } else {
                    "full tangent"
                }
            );
            c.bench_function(&name, |b| {
                b.iter(|| {
                    let settings = TransientSettings::strip(
                        &bridge,
                        model.terms(),
                        theta * scale,
                        1.0,
                        linearised,
                    );
                    let mut t = Transient::new(Arc::clone(&bridge), settings, facts.rule).unwrap();
                    while !t.is_finished() {
                        t.step().unwrap();
                    }
                    t.steps()
                })
            });
        }
    }
}

fn reduced(c: &mut Criterion) {
    // Whole linearised passages of paper-300 (the quasi-static reference, DAFs and spectrum
    // included): the reduced model itself, then one passage of each model on it (built
    // once beforehand, as in a sweep), the strip at ϑ = 0.38 and HSLM-A1 at 300 km/h,
    // recording every response and (a DAF-versus-speed curve's point) the scalar probes
    // alone, and the direct linearised solver for scale.
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let bridge = Arc::new(PrestressedBridge::new(&scenario).unwrap());
    let facts = ModalFacts::of(&bridge).unwrap();
    let speed = 0.38 * bridge.properties.as_ref().unwrap().speed_scale;
    let hslm = Train::hslm_a(1, scenario.steel.gravity).unwrap();
    let strip = |model: MassModel, method: Method| TransientSettings {
        method,
        ..TransientSettings::strip(&bridge, model.terms(), speed, 1.0, true)
    };
    let train = |model: MassModel| TransientSettings {
        method: Method::Modal,
        ..TransientSettings::train(&bridge, &hslm, model.terms(), 300.0 / 3.6, true)
    };
    let cutoff = reduced::cutoff_hz(
        &strip(MassModel::Mfm, Method::Modal),
        facts.rule,
        bridge.model.span,
    );
    c.bench_function("paper-300 reduced model (modes below 6 f6, tables)", |b| {
        b.iter(|| ReducedModel::new(black_box(&bridge), cutoff).unwrap())
    });
    facts.reduced(&bridge, cutoff).unwrap();
    let mut passage = |name: String, settings: TransientSettings| {
        c.bench_function(&name, |b| {
            b.iter(|| {
                passage::run(Arc::clone(&bridge), &facts, settings.clone(), &|| false)
                    .unwrap()
                    .steps
            })
        });
    };
    passage(
        "paper-300 mfm strip theta 0.38, direct linearised".into(),
        strip(MassModel::Mfm, Method::Direct),
    );
    for model in MassModel::ALL {
        passage(
            format!("paper-300 {} strip theta 0.38, reduced", model.name()),
            strip(model, Method::Modal),
        );
        passage(
            format!("paper-300 {} hslm-a1 300 km/h, reduced", model.name()),
            train(model),
        );
        passage(
            format!(
                "paper-300 {} strip theta 0.38, reduced, probes",
                model.name()
            ),
            TransientSettings {
                record: Recording::Probes,
                ..strip(model, Method::Modal)
            },
        );
    }
}

/// The visualiser's DAF curves of paper-300 (the four models at 50 speeds, ϑ = 0.02 …
/// 1.0, the strip, on the reduced model, on their own threads as in the app), from a
/// built bridge: its modes and base level (built side by side, as the app's load builds
/// them), then the curves, until the first 8 points have arrived, and until every case
/// has ended.
#[cfg(feature = "gui")]
fn curves(c: &mut Criterion) {
    use tiedarch::analyses::sweep::Variant;
    use tiedarch::app::curves::{self, Curves};
    use tiedarch::app::load_choice::LoadChoice;
    let v = Variant::new("paper-300", &[]).unwrap();
    let scale = v.bridge.properties.as_ref().unwrap().speed_scale;
    let thetas = curves::thetas(&LoadChoice::Strip, Some(scale), 1.0);
    let poll = |job: &mut Curves, found: &mut Vec<_>, points: usize| {
        while job.progress().is_some() && found.len() < points {
            job.poll(found, std::time::Duration::ZERO, 0);
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    };
    let mut until = |name: &str, points: usize| {
        c.bench_function(name, |b| {
            b.iter_custom(|iterations| {
                let mut timed = std::time::Duration::ZERO;
                for _ in 0..iterations {
                    let start = std::time::Instant::now();
                    // A fresh reduced-model cache each time, as after a new bridge.
                    let fresh = Variant {
                        facts: ModalFacts::with_base_level(&v.bridge).unwrap(),
                        ..v.clone()
                    };
                    let mut job = Curves::start(fresh, None, &thetas, scale, true);
                    let mut found = Vec::new();
                    poll(&mut job, &mut found, points);
                    timed += start.elapsed();
                    // Untimed: the rest of the curves, so that their threads (one may be
                    // building the highest level, which a cancel does not stop) are not
                    // still at work when the next bridge's curves start.
                    poll(&mut job, &mut found, usize::MAX);
                }
                timed
            })
        });
    };
    until("paper-300 DAF curves, first 8 points", 8);
    until("paper-300 DAF curves, every case (200)", usize::MAX);
}

#[cfg(feature = "gui")]
criterion_group! {
    name = app_curves;
    config = Criterion::default().sample_size(10);
    targets = curves
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = core
}
criterion_group! {
    name = transits;
    config = Criterion::default().sample_size(10);
    targets = transit
}
criterion_group! {
    name = reduced_passages;
    config = Criterion::default().sample_size(10);
    targets = reduced
}
#[cfg(feature = "gui")]
criterion_main!(benches, transits, reduced_passages, app_curves);
#[cfg(not(feature = "gui"))]
criterion_main!(benches, transits, reduced_passages);
