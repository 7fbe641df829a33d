//! The shape of a physics-based `#[test]` in your own crate: fly a world, then assert on the
//! outcome and on what the recording says. (As an example it runs from `main`; in a crate's
//! `tests/` the body of `the_vehicle_settles_and_stays_inside_one_centimetre` is the test.)
//!
//! `cargo run --release --example physics_test`

use quadsim::prelude::*;

/// Hover from 0.5 m off, on both backends: completed, inside 1 cm of the target after 4 s,
/// the rotors within their limits, and the two backends within 1 mm of each other at the end.
fn the_vehicle_settles_and_stays_inside_one_centimetre() -> Result<(), quadsim::Error> {
    let world = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/hover.toml");
    let scenario = Scenario::load(world)?;
    let mut finals = Vec::new();
    for backend in [BackendKind::Rapier, BackendKind::Model] {
        let mut sim = scenario.builder().backend(backend).build()?;
        let mut rec = Recording::new();
        let summary = sim.run(&mut rec)?;
        assert_eq!(summary.outcome, Outcome::Completed, "{backend}");
        let settled_after_s = 4.0;
        let worst_after_m = rec
            .time_s
            .iter()
            .zip(rec.position_error_world())
            .filter(|(t, _)| **t >= settled_after_s)
            .map(|(_, e)| e.norm())
            .fold(0.0, f64::max);
        let (low_n, high_n) = scenario.model().rotor_limits_n();
        let within_limits = rec.rotor_thrusts_n.iter().all(|f| {
            f.iter()
                .zip(low_n.iter().zip(high_n.iter()))
                .all(|(f, (lo, hi))| lo <= f && f <= hi)
        });
        println!(
            "{backend}: {} records, worst error after {settled_after_s} s {:.2} mm, rotors within limits: {within_limits}",
            rec.len(),
            worst_after_m * 1e3
        );
        assert!(worst_after_m < 0.01, "{backend}: {worst_after_m} m");
        assert!(within_limits, "{backend}");
        finals.push(sim.state().position_world);
    }
    let apart_m = (finals[0] - finals[1]).norm();
    println!("rapier and model (1) end {:.3} mm apart", apart_m * 1e3);
    assert!(apart_m < 1e-3, "{apart_m} m");
    Ok(())
}

fn main() -> Result<(), quadsim::Error> {
    the_vehicle_settles_and_stays_inside_one_centimetre()?;
    println!(
        "checked: both backends completed, < 1 cm after 4 s, rotors within limits, < 1 mm apart"
    );
    Ok(())
}
