//! quadsim adds no allocation per physics step: counted with a global allocator, on the
//! simulating thread (the test harness's own threads may allocate meanwhile), over 10 000
//! closed-loop steps after a warm-up of 500, on both backends, in the paper world (funnel
//! controller and both UIOs), a hover world (geometric controller) and among the 61 obstacles and
//! four range-finder beams of `worlds/forest.toml`, on sensors and the EKF (`hover_sensors`:
//! IMU + motion capture; `paper_sensors`: IMU, RTK GNSS with its 100 ms latency, barometer,
//! magnetometer, turbulence); and a fleet of ten paper runs in one shared rapier world.
//!
//! rapier's own allocations are counted apart, on a bare rapier world of the same bodies whose
//! forces are set every step as quadsim sets them: stock rapier 0.36.1 allocates in every step
//! (its island solver's `StageSync::new`, and the list of modified bodies that every force
//! application pushes into, dropped after each step; `docs/upstream/rapier.md` proposes
//! the fix). On rapier the closed loop must allocate exactly as often as that bare world; on the
//! model backend, never. Among obstacles, rapier's narrow phase meeting a new collider pair
//! allocates the pair's contact manifold once: one allocation in thousands of steps.

use quadsim::sim::{BackendKind, SimulationBuilder, plant::RapierBackend};
use quadsim::world::Scenario;
use quadsim_cli::CountingAllocator;
use rapier3d_f64::prelude::*;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// Allocations per call of `step`, over 10 000 calls after 500 of warm-up.
fn allocations_per_call(mut step: impl FnMut()) -> f64 {
    for _ in 0..500 {
        step();
    }
    let before = CountingAllocator::allocations_on_this_thread();
    let calls = 10_000;
    for _ in 0..calls {
        step();
    }
    (CountingAllocator::allocations_on_this_thread() - before) as f64 / calls as f64
}

fn world(name: &str) -> Scenario {
    Scenario::load(format!(
        "{}/../../worlds/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The hover world, made long enough that the counted steps are all inside the flight (its end
/// allocates the outcome's message, once).
fn hover_world() -> SimulationBuilder {
    world("hover.toml").builder().duration_s(60.0)
}

fn allocations_per_step_in(builder: SimulationBuilder, backend: BackendKind) -> f64 {
    let mut sim = builder.backend(backend).build().unwrap();
    allocations_per_call(|| {
        sim.step();
    })
}

/// rapier's own allocations per step in a world of `bodies` vehicles (`hover.toml`'s), each with
/// its force replaced every step as quadsim replaces it.
fn allocations_per_bare_rapier_step(bodies: usize) -> f64 {
    let scenario = world("hover.toml");
    let hover = nalgebra::Vector3::new(0.0, 0.0, 2.0 * 9.81);
    if bodies == 1 {
        let mut bare = RapierBackend::new(
            scenario.model(),
            &scenario.config().plant.initial_state,
            1e-3,
        );
        return allocations_per_call(|| {
            bare.hold_force_world(&hover);
            bare.step_bare()
        });
    }
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::new(0.0, 0.0, -9.81);
    w.integration_parameters.dt = 1e-3;
    let handles: Vec<_> = (0..bodies)
        .map(|_| {
            w.insert_body(
                RigidBodyBuilder::dynamic()
                    .additional_mass(2.0)
                    .can_sleep(false)
                    .build(),
            )
        })
        .collect();
    allocations_per_call(|| {
        for &h in &handles {
            let rb = &mut w.bodies[h];
            rb.reset_forces(false);
            rb.add_force(Vector::new(hover.x, hover.y, hover.z), false);
        }
        w.step();
    })
}

/// Four vehicles in one world with live colliders, the ground, the funnel controller.
fn allocations_per_swarm_step() -> f64 {
    let mut swarm = quadsim::world::SwarmWorld::load(format!(
        "{}/../../worlds/swarms/formation.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
    .swarm()
    .unwrap();
    allocations_per_call(|| swarm.step().unwrap())
}

fn paper_world() -> SimulationBuilder {
    world("paper_case1.toml").builder()
}

fn forest_world() -> SimulationBuilder {
    world("forest.toml").builder()
}

/// Allocations per step (on the simulating thread) of `paper_case1` on the model backend logged
/// into an MCAP file at the control rate, written on this thread or on the log's own.
fn allocations_per_logged_step(writer_thread: bool) -> f64 {
    use quadsim::mcap::{McapOptions, McapSink, RunInfo};
    let scenario = world("paper_case1.toml");
    let mut sim = paper_world().backend(BackendKind::Model).build().unwrap();
    let info = RunInfo {
        physics_rate_hz: scenario.config().physics_rate_hz,
        control_rate_hz: scenario.config().stack.control_rate_hz,
        rotor_positions_body: vec![[0.2, 0.0, 0.0]; 4],
        ..RunInfo::default()
    };
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("allocations.mcap");
    let options = McapOptions {
        writer_thread,
        compression_threads: 0,
        ..McapOptions::default()
    };
    let mut sink = McapSink::create(&path, &info, options).unwrap();
    let n = allocations_per_call(|| {
        sim.step_recorded(&mut sink).unwrap();
    });
    drop(sink);
    let _ = std::fs::remove_file(&path);
    n
}

/// The MCAP sink on `paper_case1`, model backend, at the control rate: with its writer thread
/// and inline.
fn the_mcap_log_does_not_allocate_per_step() {
    let logged_inline = allocations_per_logged_step(false);
    let logged = allocations_per_logged_step(true);
    println!(
        "paper_case1 on the model backend, MCAP log at the control rate: {logged} (writer \
         thread), {logged_inline} (inline)"
    );
    // The sink encodes every message in place into a reused batch: with the log's writer
    // thread, the simulating thread allocates nothing per step (batches are recycled).
    assert!(
        logged < 0.001,
        "the MCAP log allocates {logged} times per logged step"
    );
    // Written inline, what allocates is the mcap crate's: each chunk (about every 1 400 logged
    // steps) starts a fresh message index per channel, whose vectors grow by doubling, some 90
    // allocations a chunk, 0.07 a step (45 a step before the nested messages were written in
    // place).
    assert!(
        logged_inline < 0.1,
        "the inline MCAP log allocates {logged_inline} times per logged step"
    );
}

#[test]
fn the_simulation_loop_does_not_allocate_per_step() {
    // One test function, so no other test thread allocates while counting.
    let paper_model = allocations_per_step_in(paper_world(), BackendKind::Model);
    let paper_rapier = allocations_per_step_in(paper_world(), BackendKind::Rapier);
    let model = allocations_per_step_in(hover_world(), BackendKind::Model);
    let rapier = allocations_per_step_in(hover_world(), BackendKind::Rapier);
    let bare = allocations_per_bare_rapier_step(1);
    let bare_10 = allocations_per_bare_rapier_step(10);
    let hover_sensors =
        allocations_per_step_in(world("hover_sensors.toml").builder(), BackendKind::Model);
    let paper_sensors =
        allocations_per_step_in(world("paper_sensors.toml").builder(), BackendKind::Model);
    let paper_sensors_rapier =
        allocations_per_step_in(world("paper_sensors.toml").builder(), BackendKind::Rapier);
    let forest_model = allocations_per_step_in(forest_world(), BackendKind::Model);
    let forest_rapier = allocations_per_step_in(forest_world(), BackendKind::Rapier);
    let mut fleet = quadsim::sim::Fleet::new(
        (0..10)
            .map(|_| paper_world().shared().build().unwrap())
            .collect(),
    )
    .unwrap();
    let fleet_step = allocations_per_call(|| fleet.step().unwrap());
    let swarm_step = allocations_per_swarm_step();
    println!("swarm of 4 (formation.toml): {swarm_step} per swarm step");
    println!("rapier's own, per step: one body {bare}, ten bodies {bare_10}");
    println!("fleet of 10 paper_case1 runs in one rapier world: {fleet_step} per fleet step");
    println!("paper_case1 (funnel + UIOs): model backend {paper_model}, rapier {paper_rapier}");
    println!("hover (geometric): model backend {model}, rapier {rapier}");
    println!("forest: model backend {forest_model}, rapier {forest_rapier}");
    println!(
        "on sensors and the EKF: hover_sensors {hover_sensors}, paper_sensors {paper_sensors} \
         (model backend), paper_sensors on rapier {paper_sensors_rapier}"
    );
    the_mcap_log_does_not_allocate_per_step();
    for (what, n) in [
        ("paper_case1 on the model backend", paper_model),
        ("hover on the model backend", model),
        ("forest on the model backend", forest_model),
        (
            "hover_sensors (IMU + mocap + EKF) on the model backend",
            hover_sensors,
        ),
        (
            "paper_sensors (IMU, RTK GNSS, baro, mag, EKF) on the model backend",
            paper_sensors,
        ),
    ] {
        assert_eq!(n, 0.0, "{what} allocates {n} times per step");
    }
    // On rapier, quadsim's part is what the closed loop allocates beyond rapier's own.
    for (what, n, own) in [
        ("paper_case1 on rapier", paper_rapier, bare),
        ("hover on rapier", rapier, bare),
        ("paper_sensors on rapier", paper_sensors_rapier, bare),
        ("a fleet of 10 paper_case1 runs", fleet_step, bare_10),
    ] {
        assert_eq!(
            n - own,
            0.0,
            "{what}: {n} allocations per step, rapier's own {own}"
        );
    }
    // Contact queries and four beams every step among 61 obstacles: beyond rapier's own, only its
    // narrow phase's new pairs allocate (a few in 10 000 steps).
    assert!(
        swarm_step - bare < 0.001,
        "a swarm of 4 allocates {swarm_step} times per step, rapier {bare} for one body"
    );
    assert!(
        forest_rapier - bare < 0.001,
        "rapier among obstacles allocates {forest_rapier} times per step, {bare} in free flight"
    );
}
