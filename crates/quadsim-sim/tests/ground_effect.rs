//! Ground effect: a vehicle holding the hover thrust rises near the ground by exactly the extra
//! thrust the formula gives at its rotors' height, on both backends, and not at all without a
//! ground; gym-pybullet-drones' URDFs bring their own coefficient.

#[path = "../../../tests/common/mod.rs"]
mod common;

use nalgebra::{Isometry3, Vector3};
use quadsim_control::FnController;
use quadsim_core::{Command, ControlInput, Obstacle, ObstacleShape, VehicleState};
use quadsim_model::GroundEffect;
use quadsim_sim::{BackendKind, Simulation};

fn ground() -> Obstacle {
    Obstacle {
        name: "ground".into(),
        pose_world: Isometry3::identity(),
        shape: ObstacleShape::Ground,
        friction: 0.5,
        restitution: 0.0,
    }
}

/// The vertical acceleration over the first step of a vehicle at rest at `height_m`, holding the
/// hover thrust.
fn initial_climb(
    effect: Option<GroundEffect>,
    with_ground: bool,
    height_m: f64,
    backend: BackendKind,
) -> f64 {
    let mut model = quadsim_model::paper_quadrotor();
    model.ground_effect = effect;
    let hover_n = model.mass_kg() * model.gravity_m_s2;
    let dt = 0.001;
    let mut sim = Simulation::builder(model)
        .initial_state(VehicleState::at_rest(Vector3::new(0.0, 0.0, height_m)))
        .backend(backend)
        .obstacles(if with_ground { vec![ground()] } else { vec![] })
        .controller(FnController::new(
            "hover_thrust",
            move |_: &ControlInput<'_>| Command::ThrustTorque {
                thrust_n: hover_n,
                torque_body: Vector3::zeros(),
            },
        ))
        .duration_s(0.01)
        .build()
        .unwrap();
    sim.step();
    sim.state().velocity_world.z / dt
}

#[test]
fn the_extra_thrust_near_the_ground_is_the_formulas() {
    let model = quadsim_model::paper_quadrotor();
    let g = model.gravity_m_s2;
    // The paper quadrotor's hubs lie in the plane of its centre of mass.
    let hub_z = model.rotors()[0].position_body.z - model.mass().com_body.z;
    let effect = GroundEffect::CheesemanBennett {
        rotor_radius_m: 0.25,
    };
    for backend in [BackendKind::Model, BackendKind::Rapier] {
        for height in [0.3, 0.5, 1.0] {
            let ratio = effect.thrust_ratio(height + hub_z);
            let want = (ratio - 1.0) * g;
            let got = initial_climb(Some(effect), true, height, backend);
            assert!(
                (got - want).abs() < 1e-6 * g.max(want.abs()) + 1e-9,
                "{backend:?} at {height} m: {got} against {want} (ratio {ratio})"
            );
            assert!(want > 0.0);
        }
        // No ground, or no ground effect: the hover thrust holds the vehicle.
        assert!(initial_climb(Some(effect), false, 0.3, backend).abs() < 1e-9);
        assert!(initial_climb(None, true, 0.3, backend).abs() < 1e-9);
    }
}

#[test]
fn gym_pybullet_drones_urdfs_bring_their_ground_effect() {
    let loaded =
        quadsim_model::load_urdf(common::repo().join("models/gym-pybullet-drones/cf2x.urdf"))
            .unwrap();
    match loaded.model.ground_effect {
        Some(GroundEffect::Empirical {
            coefficient,
            rotor_radius_m,
        }) => {
            assert_eq!(coefficient, 11.36859);
            assert_eq!(rotor_radius_m, 2.31348e-2);
        }
        other => panic!("{other:?}"),
    }
    assert!(
        loaded
            .warnings
            .iter()
            .all(|w| !w.message.contains("ground effect")),
        "{:?}",
        loaded.warnings
    );
}
