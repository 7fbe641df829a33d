//! Many runs in one rapier world (`Fleet`): each vehicle flies bit for bit as in a world of its
//! own, ended runs leave the others going, obstacles still end a run, and runs that cannot share
//! a world are refused.

#[path = "../../../tests/common/mod.rs"]
mod common;

use quadsim_core::Outcome;
use quadsim_sim::{BackendKind, Fleet, SimError, SimulationBuilder};
use quadsim_world::Scenario;

fn world(name: &str) -> Scenario {
    Scenario::load(common::repo().join("worlds").join(name)).unwrap()
}

/// `paper_case1` cut to `duration_s`, started from `offset` m away from the paper's start.
fn case1(duration_s: f64, offset: [f64; 3]) -> SimulationBuilder {
    let s = world("paper_case1.toml");
    let mut initial = s.config().plant.initial_state;
    for (i, o) in offset.iter().enumerate() {
        initial.position_world[i] += o;
    }
    s.builder().duration_s(duration_s).initial_state(initial)
}

fn bits(o: &[f64; 3]) -> [u64; 3] {
    o.map(f64::to_bits)
}

#[test]
fn each_vehicle_of_a_fleet_flies_exactly_as_alone() {
    let offsets: Vec<[f64; 3]> = (0..12)
        .map(|k| {
            let k = k as f64;
            [
                0.3 * (k * 1.7).sin(),
                0.3 * (k * 2.3).cos(),
                0.2 * (k * 0.9).sin(),
            ]
        })
        .collect();
    let alone: Vec<_> = offsets
        .iter()
        .map(|o| {
            case1(12.0, *o)
                .build()
                .unwrap()
                .run(&mut quadsim_core::NullSink)
                .unwrap()
        })
        .collect();
    let mut fleet = Fleet::new(
        offsets
            .iter()
            .map(|o| case1(12.0, *o).shared().build().unwrap())
            .collect(),
    )
    .unwrap();
    assert_eq!(fleet.len(), 12);
    let together = fleet.run().unwrap();
    for (i, (a, t)) in alone.iter().zip(&together).enumerate() {
        assert_eq!(a.outcome, t.outcome, "run {i}");
        assert!(a.outcome.is_completed(), "run {i}: {}", a.outcome);
        assert_eq!(a.steps, t.steps, "run {i}");
        assert_eq!(
            bits(&a.final_position_world),
            bits(&t.final_position_world),
            "run {i}: alone {:?}, in the fleet {:?}",
            a.final_position_world,
            t.final_position_world
        );
        assert_eq!(
            a.max_position_error_m.to_bits(),
            t.max_position_error_m.to_bits(),
            "run {i}"
        );
    }
}

#[test]
fn a_run_that_ends_early_leaves_the_others_flying() {
    // One run of 2 s among runs of 5 s, and a crash among them.
    let mut crash = world("crash.toml");
    crash.set_backend(BackendKind::Rapier);
    let runs = vec![
        case1(5.0, [0.0; 3]).shared().build().unwrap(),
        case1(2.0, [0.1, 0.0, 0.0]).shared().build().unwrap(),
        crash.builder().shared().build().unwrap(),
        case1(5.0, [0.0, 0.1, 0.0]).shared().build().unwrap(),
    ];
    let mut fleet = Fleet::new(runs).unwrap();
    let s = fleet.run().unwrap();
    assert_eq!(s[0].steps, 5000);
    assert_eq!(s[1].steps, 2000);
    assert_eq!(s[3].steps, 5000);
    assert!(s[0].outcome.is_completed() && s[1].outcome.is_completed());
    match &s[2].outcome {
        Outcome::Collision {
            obstacle, time_s, ..
        } => {
            assert_eq!(obstacle, "wall");
            // At the analytic contact time, as alone.
            let contact = common::crash_contact();
            assert!(contact.matches(*time_s), "{time_s}, {contact:?}");
        }
        other => panic!("crash world in a fleet: {other}"),
    }
    // The crash does not disturb the others: run 3 flies as alone.
    let alone = case1(5.0, [0.0, 0.1, 0.0])
        .build()
        .unwrap()
        .run(&mut quadsim_core::NullSink)
        .unwrap();
    assert_eq!(
        bits(&alone.final_position_world),
        bits(&s[3].final_position_world)
    );
}

#[test]
fn runs_that_cannot_share_a_world_are_refused() {
    let e = case1(1.0, [0.0; 3])
        .backend(BackendKind::Model)
        .shared()
        .build()
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("backend model") && e.contains("allowed: rapier"),
        "{e}"
    );

    let e = world("gates.toml")
        .builder()
        .on_collision(quadsim_sim::CollisionPolicy::Continue)
        .shared()
        .build()
        .unwrap_err()
        .to_string();
    assert!(e.contains("on_collision"), "{e}");

    let own = case1(1.0, [0.0; 3]).build().unwrap();
    match Fleet::new(vec![own]) {
        Err(SimError::NotShareable { reason }) => {
            assert!(reason.contains("SimulationBuilder::shared"), "{reason}")
        }
        other => panic!("{other:?}"),
    }
    let fast = case1(1.0, [0.0; 3])
        .physics_rate_hz(2000.0)
        .control_rate_hz(1000.0);
    let e = Fleet::new(vec![
        case1(1.0, [0.0; 3]).shared().build().unwrap(),
        fast.shared().build().unwrap(),
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("physics rate"), "{e}");
}
