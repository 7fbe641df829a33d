//! A world built in code, not TOML: the ground and a wall across the path of a vehicle told to
//! fly through it. The run ends with a `Collision` outcome at the wall, at the time the geometry
//! says; with the wall moved aside, the same flight completes.
//!
//! `cargo run --release --example obstacle_course`

use nalgebra::{Isometry3, Translation3};
use quadsim::prelude::*;

fn obstacle(name: &str, at_world: Vector3<f64>, shape: ObstacleShape) -> Obstacle {
    Obstacle {
        name: name.into(),
        pose_world: Isometry3::from_parts(Translation3::from(at_world), UnitQuaternion::identity()),
        shape,
        friction: 0.5,
        restitution: 0.0,
    }
}

fn main() -> Result<(), quadsim::Error> {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/models/paper_quad.urdf");
    let vehicle = std::sync::Arc::new(quadsim::model::load_urdf(urdf)?.model);
    let ground = obstacle("ground", Vector3::zeros(), ObstacleShape::Ground);
    // A 0.2 m thick wall whose near face stands at x = 3 m.
    let wall_x_m = 3.1;
    let wall = |y_m: f64| {
        obstacle(
            "wall",
            Vector3::new(wall_x_m, y_m, 1.5),
            ObstacleShape::Primitive(Primitive::Box {
                half_extents: [0.1, 2.0, 1.5],
            }),
        )
    };
    let speed_m_s = 1.0;
    let course = |wall: Obstacle| {
        Simulation::builder(vehicle.clone())
            .controller(GeometricController::default())
            .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, 1.0)))
            .trajectory(Line {
                start_world: Vector3::new(0.0, 0.0, 1.0),
                velocity_world: Vector3::new(speed_m_s, 0.0, 0.0),
                yaw_rad: 0.0,
            })
            .obstacles([ground.clone(), wall])
            .duration_s(6.0)
            .build()
    };
    let summary = course(wall(0.0))?.run(&mut NullSink)?;
    // The vehicle's front reaches the wall's face when its centre is one bounding radius short.
    let radius_m = vehicle.bounding_radius_m();
    let expected_s = (wall_x_m - 0.1 - radius_m) / speed_m_s;
    match &summary.outcome {
        Outcome::Collision {
            time_s,
            obstacle,
            point_world,
        } => {
            println!(
                "collision with {obstacle} at t = {time_s:.3} s at x = {:.3} m (the geometry says by t = {expected_s:.3} s)",
                point_world[0]
            );
            assert_eq!(obstacle, "wall");
            assert!(
                (point_world[0] - (wall_x_m - 0.1)).abs() < 0.01,
                "{point_world:?}"
            );
            assert!((*time_s - expected_s).abs() < 0.05, "{time_s}");
        }
        other => panic!("expected a collision with the wall, got {other}"),
    }
    let aside = course(wall(10.0))?.run(&mut NullSink)?;
    println!("with the wall 10 m aside: {}", aside.outcome);
    assert_eq!(aside.outcome, Outcome::Completed);
    println!("checked: collision with the wall at its face and in time; completed without it");
    Ok(())
}
