//! Benchmarks of the finite-element core on paper-300 (run with `cargo bench --bench core`).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::sync::Arc;
use tiedarch::analyses::modal;
use tiedarch::analyses::passage::ModalFacts;
use tiedarch::analyses::prestressed::PrestressedBridge;
use tiedarch::assembly::Assembler;
use tiedarch::loads::moving_strip::MassModel;
use tiedarch::model::Model;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::linear::LinearSolver;
use tiedarch::solvers::transient::{Transient, TransientSettings};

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
criterion_main!(benches, transits);
