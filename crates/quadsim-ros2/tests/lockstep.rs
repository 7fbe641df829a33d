//! A Rust controller node ([`ControllerNode`]) flying `worlds/hover.toml` through quadsim's ROS 2
//! bridge in lockstep, over real DDS on loopback: it flies, and flies the same twice.

use std::time::Duration;

use nalgebra::Vector3;
use quadsim_core::{FlatOutput, NullSink, VehicleState};
use quadsim_ros2::{BridgeOptions, ControllerNode, InputLevel, Ros2Attachment, Ros2Options};
use quadsim_world::Scenario;

fn world() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../worlds/hover.toml");
    let mut scenario = Scenario::load(path).expect("worlds/hover.toml");
    scenario.set_duration_s(3.0);
    scenario
}

/// One flight of hover by the Rust node in domain `domain`: the final state, the exchanges,
/// the node's answers.
fn fly(domain: u16) -> (VehicleState, u64, u64) {
    let scenario = world();
    let bridge = BridgeOptions {
        domain_id: Some(domain),
        ..BridgeOptions::default()
    };
    let options = Ros2Options {
        bridge: bridge.clone(),
        input: InputLevel::ThrustTorque,
        rate_hz: Some(250.0),
        ..Ros2Options::default()
    };
    let params = scenario.model().params();
    let node = std::thread::spawn(move || {
        let reference = FlatOutput::stationary(Vector3::new(0.0, 0.0, 1.0), 0.0);
        let mut node = ControllerNode::new(
            &BridgeOptions {
                node_name: "rust_controller".into(),
                ..bridge
            },
            Box::new(quadsim_control::GeometricController::default()),
            params,
            reference,
        )
        .expect("the controller node");
        node.spin(Duration::from_secs(3))
            .expect("the node's answers")
    });
    let attachment =
        Ros2Attachment::new(&options, scenario.config(), scenario.model().clone()).unwrap();
    let stats = attachment.stats();
    let mut sim = scenario
        .located(attachment.apply(scenario.builder()).build())
        .unwrap();
    let summary = sim.run(&mut NullSink).unwrap();
    assert!(summary.outcome.is_completed(), "{summary:?}");
    let answered = node.join().unwrap();
    (*sim.state(), stats.snapshot().exchanges, answered)
}

#[test]
fn a_rust_node_flies_hover_in_lockstep_and_the_same_twice() {
    let (first, exchanges, answered) = fly(71);
    // 3 s at 250 Hz: an exchange at every period's start, t = 0 to 2.996 s.
    assert_eq!(exchanges, 750);
    assert_eq!(answered, 750);
    let error = (first.position_world - Vector3::new(0.0, 0.0, 1.0)).norm();
    assert!(
        error < 0.25,
        "the node did not fly toward its set-point: {first:?}"
    );
    let (second, _, _) = fly(72);
    assert_eq!(
        first, second,
        "lockstep with the same world and node must fly bit for bit the same"
    );
}
