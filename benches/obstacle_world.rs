//! Obstacles' cost: one closed-loop physics step in `worlds/forest.toml` (61 obstacles, four
//! range-finder beams) against the same world without its obstacles; loading a world file
//! (parsing, the URDF, laying out the seeded scatter); and the clearance sweep of `quadsim check`.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::sim::{Environment, StepStatus};
use quadsim::world::Scenario;

fn path(name: &str) -> String {
    format!("{}/worlds/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Times `iters` steps of fresh runs of `scenario` among `environment`, with its range finder or
/// without, rebuilding the run (untimed) when one ends, so every step measured is a step along
/// the course.
fn time_steps(
    scenario: &Scenario,
    environment: &Arc<Environment>,
    beams: bool,
    iters: u64,
) -> Duration {
    let mut config = scenario.config().clone();
    config.plant.environment = environment.clone();
    if !beams {
        config.plant.range_finder = None;
    }
    let build = || {
        scenario
            .builder()
            .with_config(config.clone())
            .build()
            .expect("the world builds")
    };
    let mut sim = build();
    let mut total = Duration::ZERO;
    let mut done = 0;
    while done < iters {
        let start = Instant::now();
        let mut status = StepStatus::Running;
        let batch = (iters - done).min(1000);
        for _ in 0..batch {
            status = black_box(sim.step());
            if status != StepStatus::Running {
                break;
            }
        }
        total += start.elapsed();
        done += batch;
        if status != StepStatus::Running {
            sim = build();
        }
    }
    total
}

fn obstacle_world(c: &mut Criterion) {
    let forest = Scenario::load(path("forest.toml")).expect("worlds/forest.toml loads");
    let all = forest.config().plant.environment.clone();
    let bare = Arc::new(Environment::default());

    let mut group = c.benchmark_group("physics_step/forest");
    group.bench_function("61_obstacles_4_beams", |b| {
        b.iter_custom(|iters| time_steps(&forest, &all, true, iters))
    });
    group.bench_function("61_obstacles_no_beams", |b| {
        b.iter_custom(|iters| time_steps(&forest, &all, false, iters))
    });
    group.bench_function("no_obstacles_4_beams", |b| {
        b.iter_custom(|iters| time_steps(&forest, &bare, true, iters))
    });
    group.bench_function("no_obstacles_no_beams", |b| {
        b.iter_custom(|iters| time_steps(&forest, &bare, false, iters))
    });
    group.finish();

    let mut group = c.benchmark_group("world_load");
    for name in ["forest.toml", "gates.toml", "paper_case1.toml"] {
        let p = path(name);
        group.bench_function(name, |b| {
            b.iter(|| black_box(Scenario::load(&p).expect("loads")))
        });
    }
    group.finish();

    let mut group = c.benchmark_group("clearance_sweep");
    group.sample_size(10);
    for name in ["forest.toml", "paper_obstacles.toml"] {
        let s = Scenario::load(path(name)).expect("loads");
        group.bench_function(name, |b| {
            b.iter(|| black_box(s.clearance(0.01).expect("sweeps")))
        });
    }
    group.finish();
}

criterion_group!(benches, obstacle_world);
criterion_main!(benches);
