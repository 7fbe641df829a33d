//! Nothing allocates per physics step: counted with a global allocator over 10 000 closed-loop
//! steps after a warm-up of 500, on both backends, in the paper world (funnel controller and both
//! UIOs), a hover world (geometric controller) and among the 61 obstacles and four range-finder
//! beams of `worlds/forest.toml`; and a fleet of ten paper runs in one shared rapier world.
//!
//! On rapier this holds because quadsim builds rapier 0.36.1 with a two-line patch
//! (`vendor/rapier3d-f64/QUADSIM-PATCH.md`): unpatched, rapier's own step allocates twice (its
//! island solver's `StageSync::new`, and the list of modified bodies that every force application
//! pushes into, dropped after each step). The one thing left is rapier's narrow phase meeting a
//! new collider pair, which allocates the pair's contact manifold once: in the forest that is one
//! allocation in thousands of steps, as the vehicle passes new trees.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use quadsim::sim::{BackendKind, RapierBackend};
use quadsim::world::Scenario;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations per call of `step`, over 10 000 calls after 500 of warm-up.
fn allocations_per_call(mut step: impl FnMut()) -> f64 {
    for _ in 0..500 {
        step();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let calls = 10_000;
    for _ in 0..calls {
        step();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / calls as f64
}

/// The hover world, made long enough that the counted steps are all inside the flight (its end
/// allocates the outcome's message, once).
fn hover_world() -> Scenario {
    let mut s = Scenario::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/hover.toml")).unwrap();
    s.config.duration_s = 60.0;
    s
}

fn forest_world() -> Scenario {
    Scenario::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/forest.toml")).unwrap()
}

fn allocations_per_step_in(mut scenario: Scenario, backend: BackendKind) -> f64 {
    scenario.set_backend(backend);
    let mut sim = scenario.simulation().unwrap();
    allocations_per_call(|| {
        sim.step();
    })
}

fn allocations_per_step(backend: BackendKind) -> f64 {
    let mut scenario = hover_world();
    scenario.set_backend(backend);
    let mut sim = scenario.simulation().unwrap();
    allocations_per_call(|| {
        sim.step();
    })
}

fn allocations_per_bare_rapier_step() -> f64 {
    let scenario = hover_world();
    let mut bare = RapierBackend::new(&scenario.model, &scenario.config.initial_state, 1e-3);
    let hover = nalgebra::Vector3::new(0.0, 0.0, 2.0 * 9.81);
    allocations_per_call(|| {
        bare.hold_force_world(&hover);
        bare.step_bare()
    })
}

fn paper_world() -> Scenario {
    Scenario::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/worlds/paper_case1.toml"
    ))
    .unwrap()
}

#[test]
fn the_simulation_loop_does_not_allocate_per_step() {
    // One test function, so no other test thread allocates while counting.
    let paper_model = allocations_per_step_in(paper_world(), BackendKind::Model);
    let paper_rapier = allocations_per_step_in(paper_world(), BackendKind::Rapier);
    let model = allocations_per_step(BackendKind::Model);
    let rapier = allocations_per_step(BackendKind::Rapier);
    let bare = allocations_per_bare_rapier_step();
    let forest_model = allocations_per_step_in(forest_world(), BackendKind::Model);
    let forest_rapier = allocations_per_step_in(forest_world(), BackendKind::Rapier);
    let mut fleet = quadsim::sim::Fleet::new(
        (0..10)
            .map(|_| paper_world().shared_simulation().unwrap())
            .collect(),
    )
    .unwrap();
    let fleet_step = allocations_per_call(|| fleet.step().unwrap());
    println!("fleet of 10 paper_case1 runs in one rapier world: {fleet_step} per fleet step");
    println!("paper_case1 (funnel + UIOs): model backend {paper_model}, rapier {paper_rapier}");
    println!("hover (geometric): model backend {model}, rapier {rapier}, bare rapier step {bare}");
    println!("forest: model backend {forest_model}, rapier {forest_rapier}");
    for (what, n) in [
        ("paper_case1 on the model backend", paper_model),
        ("paper_case1 on rapier", paper_rapier),
        ("hover on the model backend", model),
        ("hover on rapier", rapier),
        ("a bare rapier step with its force set", bare),
        ("forest on the model backend", forest_model),
        ("a fleet of 10 paper_case1 runs", fleet_step),
    ] {
        assert_eq!(n, 0.0, "{what} allocates {n} times per step");
    }
    // Contact queries and four beams every step among 61 obstacles: on rapier, only its narrow
    // phase's new pairs allocate (a few in 10 000 steps).
    assert!(
        forest_rapier < 0.001,
        "rapier among obstacles allocates {forest_rapier} times per step"
    );
}
