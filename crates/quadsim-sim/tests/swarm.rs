//! Swarms: vehicles in one rapier world touch each other and the obstacles, every contact named
//! by both parties and answered by the swarm's policy; vehicles apart fly clean; bad swarms are
//! refused by name; the downwash of a vehicle on the one below it is the model's formula, and off
//! it is nothing.

#[path = "../../../tests/common/mod.rs"]
mod common;

use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};
use quadsim_control::{FnController, GeometricController};
use quadsim_core::{
    Command, ControlInput, Obstacle, ObstacleShape, Outcome, Primitive, VehicleState,
};
use quadsim_model::{Downwash, VehicleModel};
use quadsim_sim::{Party, SimError, Simulation, SimulationBuilder, Swarm, SwarmContactPolicy};
use quadsim_trajectory::Line;

/// A vehicle flying the straight line from `start` at `velocity` (it starts on it, at its speed).
fn flying(start: [f64; 3], velocity: [f64; 3], duration_s: f64) -> SimulationBuilder {
    let start = Vector3::from(start);
    let velocity = Vector3::from(velocity);
    let mut initial = VehicleState::at_rest(start);
    initial.velocity_world = velocity;
    Simulation::builder(common::paper_quad())
        .controller(GeometricController::default())
        .trajectory(Line {
            start_world: start,
            velocity_world: velocity,
            yaw_rad: 0.0,
        })
        .initial_state(initial)
        .duration_s(duration_s)
}

/// Vehicles `a` and `b` on crossing lines that meet above the origin at `t = 4 s` (`b` lifted by
/// `b_lift_m`), and `c` hovering far away.
fn crossing(b_lift_m: f64, policy: SwarmContactPolicy) -> Swarm {
    Swarm::builder()
        .vehicle("a", flying([-4.0, 0.0, 2.0], [1.0, 0.0, 0.0], 6.0))
        .vehicle(
            "b",
            flying([0.0, -4.0, 2.0 + b_lift_m], [0.0, 1.0, 0.0], 6.0),
        )
        .vehicle("c", flying([10.0, 10.0, 2.0], [0.0, 0.0, 0.0], 6.0))
        .on_contact(policy)
        .build()
        .unwrap()
}

#[test]
fn vehicles_on_crossing_paths_collide_and_the_contact_names_both() {
    let mut swarm = crossing(0.0, SwarmContactPolicy::DropOut);
    let summary = swarm.run().unwrap();
    assert_eq!(summary.contacts.len(), 1, "{:?}", summary.contacts);
    let contact = &summary.contacts[0];
    assert_eq!(contact.vehicle, "a");
    assert_eq!(contact.other, Party::Vehicle("b".into()));
    // The centres are √2 |4 − t| apart: they touch before t = 4 s, once their shapes meet.
    let radius = common::paper_quad().bounding_radius_m();
    let earliest = 4.0 - 2.0 * radius / 2f64.sqrt();
    assert!(
        (earliest - 0.01..4.0).contains(&contact.time_s),
        "contact at {} s (earliest possible {earliest} s)",
        contact.time_s
    );
    let outcome = |name: &str| {
        let row = summary.vehicles.iter().find(|v| v.name == name).unwrap();
        row.summary.outcome.clone()
    };
    match (outcome("a"), outcome("b")) {
        (
            Outcome::VehicleCollision {
                time_s: ta,
                other_vehicle: oa,
                ..
            },
            Outcome::VehicleCollision {
                time_s: tb,
                other_vehicle: ob,
                ..
            },
        ) => {
            assert_eq!((oa.as_str(), ob.as_str()), ("b", "a"));
            assert_eq!(ta, contact.time_s);
            assert_eq!(tb, contact.time_s);
        }
        other => panic!("{other:?}"),
    }
    // Dropped out: the third vehicle flies its whole run.
    assert!(outcome("c").is_completed(), "{:?}", outcome("c"));
    let separation = summary.smallest_separation.unwrap();
    assert_eq!(separation.vehicles, ["a".to_string(), "b".to_string()]);
    assert!(separation.clearance_m < 0.0, "{separation:?}");
}

#[test]
fn a_stopping_swarm_ends_every_vehicle_at_the_first_contact() {
    let mut swarm = crossing(0.0, SwarmContactPolicy::Stop);
    let summary = swarm.run().unwrap();
    let time_s = summary.contacts[0].time_s;
    let c = &summary.vehicles[2];
    assert_eq!(
        c.summary.outcome,
        Outcome::SwarmStopped {
            time_s,
            contact: "a and vehicle b".into()
        }
    );
    assert!((summary.sim_time_s - time_s).abs() < 1e-9);
}

#[test]
fn the_same_paths_apart_fly_clean() {
    let mut swarm = crossing(2.0, SwarmContactPolicy::Stop);
    let summary = swarm.run().unwrap();
    assert!(summary.contacts.is_empty(), "{:?}", summary.contacts);
    for v in &summary.vehicles {
        assert!(
            v.summary.outcome.is_completed(),
            "{}: {:?}",
            v.name,
            v.summary.outcome
        );
    }
    // Closest when both pass above the origin, 2 m apart vertically.
    let separation = summary.smallest_separation.unwrap();
    assert_eq!(separation.vehicles, ["a".to_string(), "b".to_string()]);
    assert!((separation.distance_m - 2.0).abs() < 0.05, "{separation:?}");
    assert!((separation.time_s - 4.0).abs() < 0.1, "{separation:?}");
}

#[test]
fn a_swarm_flies_bit_for_bit_again() {
    let run = || {
        let mut swarm = crossing(0.0, SwarmContactPolicy::Continue);
        let summary = swarm.run().unwrap();
        let states: Vec<_> = (0..swarm.len()).map(|i| swarm.body_state(i)).collect();
        (summary.contacts, states)
    };
    let (contacts_1, states_1) = run();
    let (contacts_2, states_2) = run();
    assert_eq!(contacts_1, contacts_2);
    for (s1, s2) in states_1.iter().zip(&states_2) {
        let bits = |s: &VehicleState| s.position_world.map(f64::to_bits);
        assert_eq!(bits(s1), bits(s2));
    }
    assert!(!contacts_1.is_empty(), "contacts are physical and recorded");
}

fn box_obstacle(name: &str, center: [f64; 3]) -> Obstacle {
    Obstacle {
        name: name.into(),
        pose_world: Isometry3::translation(center[0], center[1], center[2]),
        shape: ObstacleShape::Primitive(Primitive::Box {
            half_extents: [0.5, 2.0, 2.0],
        }),
        friction: 0.5,
        restitution: 0.0,
    }
}

fn ground() -> Obstacle {
    Obstacle {
        name: "ground".into(),
        pose_world: Isometry3::identity(),
        shape: ObstacleShape::Ground,
        friction: 0.5,
        restitution: 0.0,
    }
}

#[test]
fn a_vehicle_that_hits_an_obstacle_drops_out_and_the_ground_it_left_is_no_collision() {
    let standing = |x: f64| {
        // Standing on the ground: the paper quadrotor's collision cylinder (0.08 m high about
        // its centre of mass) 5 mm above it, a resting contact.
        VehicleState::at_rest(Vector3::new(x, 0.0, 0.045))
    };
    let rise_then_cross =
        |x: f64, vx: f64| flying([x, 0.0, 1.0], [vx, 0.0, 0.0], 6.0).initial_state(standing(x));
    let mut swarm = Swarm::builder()
        .vehicle("runner", rise_then_cross(0.0, 1.0))
        .vehicle("stayer", rise_then_cross(-3.0, 0.0))
        .obstacles([ground(), box_obstacle("wall", [3.0, 0.0, 2.0])])
        .on_contact(SwarmContactPolicy::DropOut)
        .build()
        .unwrap();
    let summary = swarm.run().unwrap();
    assert_eq!(summary.contacts.len(), 1, "{:?}", summary.contacts);
    assert_eq!(summary.contacts[0].vehicle, "runner");
    assert_eq!(summary.contacts[0].other, Party::Obstacle("wall".into()));
    match &summary.vehicles[0].summary.outcome {
        Outcome::Collision {
            obstacle, time_s, ..
        } => {
            assert_eq!(obstacle, "wall");
            // The wall's face is at x = 2.5: reached near t = 2.5 s less the vehicle's reach.
            assert!((1.5..2.6).contains(time_s), "{time_s}");
        }
        other => panic!("{other:?}"),
    }
    assert!(summary.vehicles[1].summary.outcome.is_completed());
}

#[test]
fn bad_swarms_are_refused_by_name() {
    let hover = |x: f64| flying([x, 0.0, 2.0], [0.0; 3], 1.0);
    let e = Swarm::builder()
        .vehicle("a", hover(0.0))
        .vehicle("a", hover(3.0))
        .build()
        .unwrap_err();
    assert!(
        matches!(&e, SimError::DuplicateVehicle { name } if name == "a"),
        "{e}"
    );

    let e = Swarm::builder()
        .vehicle("a", hover(0.0))
        .vehicle("b", hover(0.1))
        .build()
        .unwrap_err();
    assert!(
        matches!(&e, SimError::VehiclesOverlap { first, second, .. } if first == "a" && second == "b"),
        "{e}"
    );

    let e = Swarm::builder()
        .vehicle("a", hover(0.0))
        .vehicle("b", hover(3.0))
        .obstacles([box_obstacle("block", [3.0, 0.0, 2.0])])
        .build()
        .unwrap_err();
    assert_eq!(
        e.to_string()
            .split(" m inside")
            .next()
            .unwrap()
            .split(" starts ")
            .next()
            .unwrap(),
        "vehicle b: the vehicle",
        "{e}"
    );
    assert!(e.to_string().contains("obstacle block"), "{e}");

    let e = Swarm::builder()
        .vehicle("a", hover(0.0))
        .downwash(true)
        .build()
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("vehicle a: swarm: downwash is on"),
        "{e}"
    );

    let e = Swarm::builder()
        .vehicle("a", hover(0.0).backend(quadsim_sim::BackendKind::Model))
        .build()
        .unwrap_err();
    assert!(e.to_string().starts_with("vehicle a: "), "{e}");
    assert!(Swarm::builder().build().is_err());
}

/// The vertical accelerations over the first step of two vehicles holding their hover thrust,
/// `above_m` apart one over the other (`beside_m` apart horizontally).
fn first_step_climbs(
    model: &Arc<VehicleModel>,
    above_m: f64,
    beside_m: f64,
    downwash: bool,
) -> [f64; 2] {
    let holding = |position| holding_still(model, position).duration_s(0.01);
    let mut swarm = Swarm::builder()
        .vehicle("upper", holding(Vector3::new(0.0, 0.0, 2.0 + above_m)))
        .vehicle("lower", holding(Vector3::new(beside_m, 0.0, 2.0)))
        .downwash(downwash)
        .build()
        .unwrap();
    swarm.step().unwrap();
    let dt = 0.001;
    [0, 1].map(|i| swarm.body_state(i).velocity_world.z / dt)
}

#[test]
fn the_thrust_lost_below_another_vehicle_is_the_downwash_formulas() {
    let cf2x = Arc::new(common::model("gym-pybullet-drones/cf2x.urdf"));
    assert_eq!(
        cf2x.downwash,
        Some(Downwash::CRAZYFLIE),
        "read from its URDF"
    );
    let mass = cf2x.mass_kg();
    for (above, beside) in [(1.0, 0.0), (0.8, 0.02), (2.0, 0.1)] {
        let [upper, lower] = first_step_climbs(&cf2x, above, beside, true);
        let formula = {
            let alpha = 2267.18 * (2.31348e-2 / (4.0 * above)).powi(2);
            let beta = 0.16 * above - 0.11;
            alpha * (-0.5 * (beside / beta).powi(2)).exp()
        };
        let lost = -lower * mass;
        assert!(
            (lost - formula).abs() < 1e-6 * formula,
            "{above} m above, {beside} m beside: {lost} N lost, the formula {formula} N"
        );
        assert!(formula > 0.01 * mass * 9.81, "a real push: {formula} N");
        assert!(
            upper.abs() < 1e-9,
            "nothing pushes the upper vehicle: {upper}"
        );
        // Off: nothing.
        let [upper, lower] = first_step_climbs(&cf2x, above, beside, false);
        assert!(upper.abs() < 1e-9 && lower.abs() < 1e-9, "{upper} {lower}");
    }
}

/// A vehicle of `model` holding its hover thrust at `position` for 1 s (its attitude stays
/// level: no torque).
fn holding_still(model: &Arc<VehicleModel>, position: Vector3<f64>) -> SimulationBuilder {
    let hover_n = model.mass_kg() * model.gravity_m_s2;
    Simulation::builder(Arc::clone(model))
        .initial_state(VehicleState::at_rest(position))
        .controller(FnController::new(
            "hover_thrust",
            move |_: &ControlInput<'_>| Command::ThrustTorque {
                thrust_n: hover_n,
                torque_body: Vector3::zeros(),
            },
        ))
        .duration_s(1.0)
}

/// The depth along the optical axis at which the ray of body-frame direction `(1, y, z)` from a
/// point meets the paper quadrotor's collision cylinder (radius 0.45 m, 0.08 m high, axis z)
/// whose centre is at `(ahead, 0, 0)` from it; `None` when it misses.
fn cylinder_depth(ahead: f64, y: f64, z: f64) -> Option<f64> {
    let (r, half) = (0.45, 0.04);
    let a = 1.0 + y * y;
    let disc = ahead * ahead - a * (ahead * ahead - r * r);
    let t = (ahead - disc.sqrt()) / a;
    (disc >= 0.0 && (z * t).abs() <= half).then_some(t)
}

/// Every pixel of vehicle 0's camera `front` sees vehicle 1's cylinder `ahead` m ahead at its
/// analytic depth (1e-9 m) or nothing; its range finder reads the range to it now.
fn assert_sees_the_other_vehicle(swarm: &Swarm, ahead: f64) {
    let cam = swarm.vehicle(0).camera("front").unwrap();
    let (mut hits, mut misses) = (0, 0);
    for v in 0..cam.intrinsics().height {
        for u in 0..cam.intrinsics().width {
            // Optical (x right, y down, z forward) to body (x forward, y left, z up).
            let d = cam.intrinsics().ray_optical(u as f64, v as f64);
            let got = cam.exact_depth_m()[(v * cam.intrinsics().width + u) as usize];
            match cylinder_depth(ahead, -d.x / d.z, -d.y / d.z) {
                Some(want) => {
                    assert!(
                        (got - want).abs() < 1e-9,
                        "pixel ({u}, {v}): {got} against {want}"
                    );
                    hits += 1;
                }
                None => {
                    assert_eq!(got, f64::INFINITY, "pixel ({u}, {v})");
                    misses += 1;
                }
            }
        }
    }
    assert!(
        hits >= 20 && misses > hits,
        "{hits} pixels see the vehicle, {misses} nothing"
    );
    // The range finder reads at the current state (the camera at its latest frame's).
    let now = (swarm.body_state(1).position_world - swarm.body_state(0).position_world).x;
    let ranges = swarm.vehicle(0).ranges_m();
    assert!(
        (ranges[0] - (now - 0.45)).abs() < 1e-9,
        "{ranges:?} at {now} m"
    );
    assert_eq!(ranges[1], 10.0, "nothing behind");
}

#[test]
fn a_camera_and_a_range_finder_see_another_vehicle_at_the_analytic_depth() {
    let camera = quadsim_sim::plant::RaySensor {
        name: "front".into(),
        kind: quadsim_sim::plant::RaySensorKind::DepthCamera(quadsim_sensors::DepthCameraParams {
            width: 81,
            height: 61,
            ..Default::default()
        }),
    };
    let paper = common::paper_quad();
    let looking = holding_still(&paper, Vector3::new(0.0, 0.0, 2.0))
        .ray_sensors([camera])
        .range_finder(quadsim_sim::RangeFinder {
            directions_body: vec![Vector3::x(), -Vector3::x()],
            max_range_m: 10.0,
        });
    // The other vehicle drifts away along the camera's axis at 0.5 m/s.
    let mut moving_away = VehicleState::at_rest(Vector3::new(2.0, 0.0, 2.0));
    moving_away.velocity_world.x = 0.5;
    let mut swarm = Swarm::builder()
        .vehicle("looking", looking)
        .vehicle(
            "seen",
            holding_still(&paper, Vector3::new(2.0, 0.0, 2.0)).initial_state(moving_away),
        )
        .build()
        .unwrap();
    // The image of t = 0.
    assert_sees_the_other_vehicle(&swarm, 2.0);
    // Later images see the other vehicle where it is then: the camera renders at step 33 from
    // the poses after the 33rd step.
    for _ in 0..33 {
        swarm.step().unwrap();
    }
    let ahead = swarm.body_state(1).position_world - swarm.body_state(0).position_world;
    swarm.step().unwrap();
    assert_eq!(
        swarm.vehicle(0).camera("front").unwrap().frames(),
        3,
        "t = 0 twice, then step 33"
    );
    assert!(ahead.y.abs() < 1e-12 && ahead.z.abs() < 1e-12, "{ahead:?}");
    assert!(ahead.x > 2.01, "it moved: {ahead:?}");
    assert_sees_the_other_vehicle(&swarm, ahead.x);
}
