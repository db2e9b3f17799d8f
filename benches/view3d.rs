//! The renderer's cost (run with `cargo bench --bench view3d`): the 3D view alone,
//! offscreen at 1280×720 on whatever adapter wgpu finds (`WGPU_BACKEND` picks the backend;
//! lavapipe on a machine without a GPU), paper-300 with an HSLM-A3 train whose front is at
//! midspan, as `tiedarch snapshot --load hslm-a3 --bench N` draws it: building the
//! triangles from the state, and rendering them with 4 and with 1 MSAA samples.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use tiedarch::app::load_choice::LoadChoice;
use tiedarch::app::model_choice::MassModel;
use tiedarch::app::snapshot::{SnapshotRequest, ViewRig};
use tiedarch::app::solver::Until;
use tiedarch::render::camera::ViewPreset;
use tiedarch::render::geometry::Quantity;
use tiedarch::scenario::Scenario;
use tiedarch::solvers::transient::Integration;

fn view3d(c: &mut Criterion) {
    let scenario = Scenario::load("paper-300", &[]).unwrap();
    let request = SnapshotRequest {
        until: Until::Front(0.5 * scenario.bridge.span),
        scenario,
        model: MassModel::Nsa,
        theta: 0.38,
        load: LoadChoice::HslmA(3),
        width: 1280,
        height: 720,
        exaggeration: 20.0,
        integration: Integration::Reduced,
        quantity: Quantity::AxialForce,
        preset: ViewPreset::Perspective,
    };
    let mut group = c.benchmark_group("3D view, paper-300, HSLM-A3 at midspan, 1280x720");
    for max_samples in [4, 1] {
        let mut rig = ViewRig::new(&request, max_samples).unwrap();
        if max_samples == 4 {
            group.bench_function("build the triangles", |b| b.iter(|| rig.build()));
        }
        let (frame, view_proj) = rig.build();
        let name = format!("render, {} MSAA samples", rig.samples());
        group.bench_function(name, |b| {
            b.iter(|| rig.render(black_box(&frame), view_proj).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = view3d
}
criterion_main!(benches);
