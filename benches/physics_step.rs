//! One physics step of the hover world: the bare rapier step against the closed loop (controller,
//! mixer, motors, forces, rapier step), and the closed loop on the model backend.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::sim::{BackendKind, RapierBackend, StepStatus};
use quadsim::world::Scenario;

fn scenario(backend: BackendKind) -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/hover.toml");
    let mut s = Scenario::load(path).expect("worlds/hover.toml loads");
    s.set_backend(backend);
    // Long enough that criterion never reaches the end of the run.
    s.config.duration_s = 1.0e5;
    s
}

fn physics_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("physics_step/hover");

    let s = scenario(BackendKind::Rapier);
    let mut bare = RapierBackend::new(
        &s.model,
        &s.config.initial_state,
        1.0 / s.config.physics_rate_hz,
    );
    group.bench_function("bare_rapier_step", |b| {
        b.iter(|| black_box(&mut bare).step_bare())
    });

    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let mut sim = scenario(backend).simulation().expect("the world builds");
        group.bench_function(format!("closed_loop_{backend}"), |b| {
            b.iter(|| {
                let status = sim.step();
                debug_assert_eq!(status, StepStatus::Running);
                black_box(status)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, physics_step);
criterion_main!(benches);
