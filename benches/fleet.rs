//! Many vehicles: one closed-loop step of N runs of the paper world (funnel controller and both
//! UIOs on rapier) in one shared rapier world (`Fleet`) against N worlds of their own, for
//! N = 1, 10, 100. Criterion reports the time of one step of all N; divide by N for the cost per
//! vehicle-step.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use quadsim::sim::Fleet;
use quadsim::world::Scenario;

fn paper_world() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    Scenario::load(path).expect("worlds/paper_case1.toml loads")
}

/// A paper run long enough that criterion never reaches its end (past the t = 9 s transient,
/// whose ideal-actuator spins would dominate, it measures the steady flight).
fn long_run(s: &Scenario) -> quadsim::sim::SimulationBuilder {
    s.builder().duration_s(1.0e5)
}

fn fleet(c: &mut Criterion) {
    let s = paper_world();
    for n in [1usize, 10, 100] {
        let mut group = c.benchmark_group(format!("fleet/paper_case1/{n}_vehicles"));
        group.throughput(Throughput::Elements(n as u64));
        let mut shared = Fleet::new(
            (0..n)
                .map(|_| long_run(&s).shared().build().unwrap())
                .collect(),
        )
        .unwrap();
        group.bench_function("shared_world", |b| {
            b.iter(|| black_box(&mut shared).step().unwrap())
        });
        let mut separate: Vec<_> = (0..n).map(|_| long_run(&s).build().unwrap()).collect();
        group.bench_function("separate_worlds", |b| {
            b.iter(|| {
                for sim in &mut separate {
                    black_box(sim.step());
                }
            })
        });
        group.finish();
    }
}

criterion_group!(benches, fleet);
criterion_main!(benches);
