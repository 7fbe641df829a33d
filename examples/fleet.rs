//! Many vehicles in one rapier world: 50 runs of the paper's Case 1, each from its own start,
//! stepped together by one rapier world (`Fleet`), each vehicle bit for bit as if alone.
//!
//! `cargo run --release --example fleet`

use quadsim::prelude::*;

fn main() -> Result<(), quadsim::Error> {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    let scenario = Scenario::load(world)?;
    let start = scenario.config().plant.initial_state;
    let run = |k: usize| {
        let mut initial = start;
        let a = k as f64;
        initial.position_world += Vector3::new(0.3 * (1.7 * a).sin(), 0.3 * (2.3 * a).cos(), 0.0);
        scenario.builder().initial_state(initial).duration_s(12.0)
    };
    let vehicles = 50;
    let runs = (0..vehicles)
        .map(|k| run(k).shared().build())
        .collect::<Result<Vec<_>, _>>()?;
    let mut fleet = Fleet::new(runs)?;
    let started = std::time::Instant::now();
    let summaries = fleet.run()?;
    let wall_s = started.elapsed().as_secs_f64();
    let completed = summaries
        .iter()
        .filter(|s| s.outcome.is_completed())
        .count();
    let worst_final_m = summaries
        .iter()
        .map(|s| s.final_position_error_m)
        .fold(0.0, f64::max);
    println!(
        "{vehicles} vehicles × 12 s in one rapier world: {completed} completed, worst final error {:.1} mm, {:.2} µs per vehicle-step",
        worst_final_m * 1e3,
        wall_s * 1e6 / (vehicles as f64 * 12_000.0)
    );
    assert_eq!(completed, vehicles);
    assert!(worst_final_m < 0.05, "{worst_final_m} m");
    // One of them again, alone in a world of its own: the very same bits.
    let alone = run(7).build()?.run(&mut NullSink)?;
    assert_eq!(
        alone.final_position_world.map(f64::to_bits),
        summaries[7].final_position_world.map(f64::to_bits)
    );
    println!(
        "checked: all completed, worst final error < 5 cm, run 7 alone = run 7 in the fleet, bit for bit"
    );
    Ok(())
}
