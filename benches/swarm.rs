//! Swarms: one closed-loop step of N vehicles of the paper world (funnel controller and both UIOs
//! on rapier, its Table 1 disturbances) each hovering at its own place of a 2.5 m grid, in one
//! rapier world with every collider live and the ground (`Swarm`: contacts detected every step),
//! for N = 10, 100, 1000. Criterion reports the time of one step of all N with N elements of
//! throughput: its "elem/s" is vehicle-steps per second. Beside it, the contact-free `Fleet` of the
//! same N (the shared world without contacts).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use quadsim::core::{FlatOutput, VehicleState};
use quadsim::sim::{Fleet, SimulationBuilder, Swarm};
use quadsim::world::Scenario;

fn paper_world() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    Scenario::load(path).expect("worlds/paper_case1.toml loads")
}

/// Vehicle `k` of `n`: the paper world's run hovering at its place of a square grid 2.5 m apart,
/// 2 m up, long enough that criterion never reaches its end.
fn vehicle(s: &Scenario, k: usize, n: usize) -> SimulationBuilder {
    let side = (n as f64).sqrt().ceil() as usize;
    let place = Vector3::new(2.5 * (k % side) as f64, 2.5 * (k / side) as f64, 2.0);
    s.builder()
        .initial_state(VehicleState::at_rest(place))
        .trajectory(FlatOutput::stationary(place, 0.0))
        .bounds(None)
        .duration_s(1.0e5)
}

fn swarm(c: &mut Criterion) {
    let s = paper_world();
    let ground = quadsim::core::Obstacle {
        name: "ground".into(),
        pose_world: nalgebra::Isometry3::identity(),
        shape: quadsim::core::ObstacleShape::Ground,
        friction: 0.5,
        restitution: 0.0,
    };
    for n in [10usize, 100, 1000] {
        let mut group = c.benchmark_group(format!("swarm/paper_hover/{n}_vehicles"));
        group.throughput(Throughput::Elements(n as u64));
        if n >= 1000 {
            group.sample_size(10);
        }
        let mut builder = Swarm::builder().obstacles([ground.clone()]);
        for k in 0..n {
            builder = builder.vehicle(format!("v{k}"), vehicle(&s, k, n));
        }
        let mut swarm = builder.build().unwrap();
        group.bench_function("contacts_on", |b| {
            b.iter(|| black_box(&mut swarm).step().unwrap())
        });
        let mut fleet = Fleet::new(
            (0..n)
                .map(|k| vehicle(&s, k, n).shared().build().unwrap())
                .collect(),
        )
        .unwrap();
        group.bench_function("fleet_contact_free", |b| {
            b.iter(|| black_box(&mut fleet).step().unwrap())
        });
        group.finish();
    }
}

criterion_group!(benches, swarm);
criterion_main!(benches);
