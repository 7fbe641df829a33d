//! A Rust controller node for quadsim: quadsim's geometric controller flying a vehicle over
//! ROS 2 (`cmd_wrench`), answering each `odom` — the other side of `quadsim ros2 --input
//! wrench`, in any process.
//!
//! ```sh
//! cargo run --release -p quadsim-cli -- ros2 worlds/hover.toml --input wrench &
//! cargo run --release -p quadsim-ros2 --example rust_controller -- 0 0 1
//! ```
//!
//! Arguments: the set-point `x y z` (m, default 0 0 1). The vehicle is the paper's quadrotor
//! (`models/paper_quad.urdf`); the node stops after 3 s without an odometry.

use std::time::Duration;

use nalgebra::Vector3;
use quadsim_core::FlatOutput;
use quadsim_ros2::{BridgeOptions, ControllerNode};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse())
        .collect::<Result<_, _>>()?;
    let target = match args.as_slice() {
        [] => Vector3::new(0.0, 0.0, 1.0),
        [x, y, z] => Vector3::new(*x, *y, *z),
        _ => return Err("expected the set-point as x y z (m)".into()),
    };
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/paper_quad.urdf");
    let model = quadsim_model::load_urdf(urdf)?.model;
    let mut node = ControllerNode::new(
        &BridgeOptions {
            node_name: "rust_controller".into(),
            ..BridgeOptions::default()
        },
        Box::new(quadsim_control::GeometricController::default()),
        model.params(),
        FlatOutput::stationary(target, 0.0),
    )?;
    eprintln!("rust_controller: answering /quad/odom on /quad/cmd_wrench");
    let answered = node.spin_until_idle(Duration::from_secs(3), Duration::from_secs(120))?;
    eprintln!("rust_controller: {answered} odometries answered");
    Ok(())
}
