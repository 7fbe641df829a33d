//! The rapier backend leaves the vehicle's colliders and rapier's continuous collision detection
//! off until there is something to hit: a body alone in its world integrates exactly as with them
//! on, and colliders added to the world later are still hit.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::{RotorVec, VehicleState, Wrench};
use quadsim_sim::{plant::ExternalForces, plant::RapierBackend};
use rapier3d_f64::prelude::{ColliderBuilder, Vector};

fn start() -> VehicleState {
    VehicleState {
        position_world: Vector3::new(0.3, -0.2, 2.0),
        velocity_world: Vector3::new(1.5, -0.5, 0.2),
        attitude: UnitQuaternion::from_euler_angles(0.3, -0.2, 0.5),
        rates_body: Vector3::new(0.4, -0.3, 1.2),
    }
}

/// Unequal rotor thrusts that change every step, a disturbance and wind: the body rolls,
/// pitches, yaws and drifts.
fn forces(k: usize) -> ExternalForces {
    let t = k as f64 * 1e-3;
    ExternalForces {
        rotor_thrusts_n: RotorVec::from_slice(&[
            4.0 + (3.0 * t).sin(),
            4.2 - 0.5 * (2.0 * t).cos(),
            3.9 + 0.3 * t,
            4.1,
        ]),
        disturbance: Wrench {
            force_world: Vector3::new(0.5 * t.sin(), 0.2, -0.1),
            torque_body: Vector3::new(0.01, -0.02 * t.cos(), 0.005),
        },
        wind_world: Vector3::new(1.0, 0.5, 0.0),
    }
}

fn bits(s: &VehicleState) -> Vec<u64> {
    let q = s.attitude.quaternion();
    [
        s.position_world.as_slice(),
        s.velocity_world.as_slice(),
        s.rates_body.as_slice(),
        &[q.i, q.j, q.k, q.w],
    ]
    .concat()
    .into_iter()
    .map(f64::to_bits)
    .collect()
}

#[test]
fn a_body_with_nothing_to_hit_flies_as_one_whose_collisions_are_on() {
    let model = quadsim_model::paper_quadrotor();
    let mut off = RapierBackend::new(&model, &start(), 1e-3);
    let mut on = RapierBackend::new(&model, &start(), 1e-3);
    on.physics_world_mut(); // switches the colliders and the swept-motion checks on
    for k in 0..3000 {
        let f = forces(k);
        off.step(&f);
        on.step(&f);
        assert_eq!(bits(&off.state()), bits(&on.state()), "step {k}");
    }
    let moved = (off.state().position_world - start().position_world).norm();
    assert!(moved > 1.0, "the body moved {moved} m");
}

#[test]
fn a_collider_added_through_the_world_is_hit() {
    let model = quadsim_model::paper_quadrotor();
    let mut b = RapierBackend::new(
        &model,
        &VehicleState::at_rest(Vector3::new(0.0, 0.0, 0.5)),
        1e-3,
    );
    // A floor: a box whose top face is at z = 0.
    b.physics_world_mut().insert_collider(
        ColliderBuilder::cuboid(5.0, 5.0, 0.5)
            .translation(Vector::new(0.0, 0.0, -0.5))
            .user_data(1)
            .build(),
        None,
    );
    let falling = ExternalForces {
        rotor_thrusts_n: RotorVec::zeros(4),
        disturbance: Wrench::zero(),
        wind_world: Vector3::zeros(),
    };
    let mut touched = None;
    for k in 0..1500 {
        b.step(&falling);
        let mut contacts = 0;
        b.for_each_contact(0.0, |obstacle, _, _| {
            assert_eq!(obstacle, 0);
            contacts += 1;
        });
        if contacts > 0 {
            touched = Some(k);
            break;
        }
    }
    let k = touched.expect("the falling vehicle touches the floor");
    // From 0.5 m the centre falls to the floor in about √(2 · 0.5 / g) ≈ 0.32 s, less the
    // vehicle's half-height.
    assert!((150..=330).contains(&k), "touched at step {k}");
    // rapier's contact holds it up: half a second later it rests on the floor, not below it.
    for _ in 0..500 {
        b.step(&falling);
    }
    let z = b.state().position_world.z;
    assert!(z > 0.0 && z < 0.2, "resting at z = {z} m");
}
