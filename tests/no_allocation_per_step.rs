//! quadsim's loop allocates nothing per physics step: counted with a global allocator over 2 000
//! steps after a warm-up. The model backend allocates nothing at all; on rapier, the closed loop
//! allocates exactly as often as a bare rapier step whose body has its force set (rapier 0.36
//! allocates twice inside its own step: its island solver's `StageSync::new`, and its change
//! tracking (`ModifiedObjects::push_once`) whenever a body is touched, which applying forces must
//! do; quadsim adds nothing). The same
//! holds among the 61 obstacles and four range-finder beams of `worlds/forest.toml`.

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

/// Allocations per call of `step`, over 2 000 calls after 500 of warm-up.
fn allocations_per_call(mut step: impl FnMut()) -> f64 {
    for _ in 0..500 {
        step();
    }
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let calls = 2000;
    for _ in 0..calls {
        step();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / calls as f64
}

fn hover_world() -> Scenario {
    Scenario::load(concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/hover.toml")).unwrap()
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

#[test]
fn the_simulation_loop_does_not_allocate_per_step() {
    // One test function, so no other test thread allocates while counting.
    let model = allocations_per_step(BackendKind::Model);
    let rapier = allocations_per_step(BackendKind::Rapier);
    let bare = allocations_per_bare_rapier_step();
    let forest_model = allocations_per_step_in(forest_world(), BackendKind::Model);
    let forest_rapier = allocations_per_step_in(forest_world(), BackendKind::Rapier);
    println!("forest: model backend {forest_model}, rapier {forest_rapier}");
    println!(
        "allocations per step: model backend {model}, rapier closed loop {rapier}, bare rapier step with its force set {bare}"
    );
    assert_eq!(
        model, 0.0,
        "the model backend allocates {model} times per step"
    );
    assert_eq!(
        rapier, bare,
        "the closed loop allocates beyond rapier's own step"
    );
    // Among 61 obstacles, with contact queries and four range-finder beams every step: nothing on
    // the model backend (parry queries only); on rapier, its own two per step plus, rarely, one
    // when its narrow phase meets a new pair (once in the 2 000 steps measured).
    assert_eq!(
        forest_model, 0.0,
        "contacts and ranges allocate {forest_model} times per step"
    );
    assert!(
        forest_rapier - bare < 0.005,
        "rapier among obstacles allocates {forest_rapier} times per step (bare: {bare})"
    );
}
