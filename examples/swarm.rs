//! A swarm world flown from Rust: `worlds/swarms/formation.toml`'s four vehicles, certified apart
//! before they fly, then flown in one rapier world; a row per vehicle, the closest approach beside
//! the certified margin.
//!
//! `cargo run --release --example swarm`

use quadsim::world::SwarmWorld;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = SwarmWorld::load("worlds/swarms/formation.toml")?;
    let certificate = world.separation(0.01)?;
    let margin = certificate.tightest().expect("four vehicles make pairs");
    println!(
        "certified: {} (smallest margin {:.3} m, {} and {}, t = {:.2} s)",
        certificate.certified(),
        margin.min_margin_m,
        margin.vehicles[0],
        margin.vehicles[1],
        margin.time_s
    );
    let summary = world.swarm()?.run()?;
    for row in &summary.vehicles {
        println!(
            "{:<4} {:<12} max |e| {:.4} m",
            row.name,
            row.summary.outcome.kind(),
            row.summary.max_position_error_m
        );
    }
    let closest = summary
        .smallest_separation
        .expect("four vehicles make pairs");
    println!(
        "closest: {} and {}, {:.3} m apart ({:.3} m clear of their bounding balls) at t = {:.2} s",
        closest.vehicles[0],
        closest.vehicles[1],
        closest.distance_m,
        closest.clearance_m,
        closest.time_s
    );
    assert!(summary.contacts.is_empty());
    assert!(closest.clearance_m >= margin.min_margin_m);
    Ok(())
}
