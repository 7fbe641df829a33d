//! Swarms: one closed-loop step of N vehicles of the paper world (funnel controller and both UIOs
//! on rapier, its Table 1 disturbances) each hovering at its own place of a 2.5 m grid, in one
//! rapier world with every collider live and the ground (`Swarm`: contacts detected every step),
//! for N = 10, 100, 1000. Criterion reports the time of one step of all N with N elements of
//! throughput: its "elem/s" is vehicle-steps per second. Beside it, the contact-free `Fleet` of the
//! same N (the shared world without contacts). `quadsim bench worlds/paper_case1.toml --swarm
//! 10,100,1000` measures the same swarms.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use quadsim::world::Scenario;
use quadsim_experiments::bench::{grid_fleet, grid_swarm};

fn paper_world() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    Scenario::load(path).expect("worlds/paper_case1.toml loads")
}

fn swarm(c: &mut Criterion) {
    let s = paper_world();
    for n in [10usize, 100, 1000] {
        let mut group = c.benchmark_group(format!("swarm/paper_hover/{n}_vehicles"));
        group.throughput(Throughput::Elements(n as u64));
        if n >= 1000 {
            group.sample_size(10);
        }
        let mut swarm = grid_swarm(&s, n).unwrap();
        group.bench_function("contacts_on", |b| {
            b.iter(|| black_box(&mut swarm).step().unwrap())
        });
        let mut fleet = grid_fleet(&s, n).unwrap();
        group.bench_function("fleet_contact_free", |b| {
            b.iter(|| black_box(&mut fleet).step().unwrap())
        });
        group.finish();
    }
}

criterion_group!(benches, swarm);
criterion_main!(benches);
