//! One physics step, bare rapier step against the closed loop, in three worlds: hover (geometric
//! controller), the paper's Case 1 (funnel controller, both UIOs, the Table 1 disturbances) and
//! the forest (61 obstacles, a four-beam range finder). The bare step is rapier's step of the same
//! world with the body held up by a constant force set anew every step (among the world's
//! obstacles); the closed loop is everything: controller, mixer, motors, forces, disturbances,
//! contacts, range finder, rapier step; and the closed loop on the model backend.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::sim::{BackendKind, StepStatus, plant::RapierBackend};
use quadsim::world::Scenario;

fn scenario(world: &str, backend: BackendKind) -> Scenario {
    let path = format!("{}/worlds/{world}.toml", env!("CARGO_MANIFEST_DIR"));
    let mut s = Scenario::load(&path).expect("the world loads");
    s.set_backend(backend);
    s
}

fn physics_step(c: &mut Criterion) {
    for world in ["hover", "paper_case1", "forest"] {
        let mut group = c.benchmark_group(format!("physics_step/{world}"));

        let s = scenario(world, BackendKind::Rapier);
        let mut bare = RapierBackend::new(
            s.model(),
            &s.config().plant.initial_state,
            1.0 / s.config().physics_rate_hz,
        );
        bare.add_obstacles(s.obstacles())
            .expect("the world's obstacles build");
        let weight = nalgebra::Vector3::new(0.0, 0.0, s.model().mass_kg() * s.model().gravity_m_s2);
        // The force is set anew every step, as the closed loop does: a body whose forces change
        // is a modified body to rapier (about 0.4 µs more per step than one left alone).
        group.bench_function("bare_rapier_step", |b| {
            b.iter(|| {
                bare.hold_force_world(&weight);
                black_box(&mut bare).step_bare()
            })
        });

        for backend in [BackendKind::Rapier, BackendKind::Model] {
            let s = scenario(world, backend);
            let mut sim = s.simulation().expect("the world builds");
            group.bench_function(format!("closed_loop_{backend}"), |b| {
                b.iter(|| {
                    // Every step measured is a step of the flight: a run that ends starts anew
                    // (a rebuild every 10 000+ steps, well inside the noise).
                    let status = sim.step();
                    if status != StepStatus::Running {
                        sim = s.simulation().expect("the world builds");
                    }
                    black_box(status)
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, physics_step);
criterion_main!(benches);
