//! The 3-D scene of `/scene/world` (obstacles, the reference path; once) and `/scene/vehicle`
//! (the vehicle's disc and rotor hubs, and the funnel's tube around the reference; at its rate),
//! as Foxglove `SceneUpdate`s.

use std::borrow::Cow;

use quadsim_core::{Obstacle, ObstacleShape};

use crate::foxglove::{
    Color, CubePrimitive, CylinderPrimitive, KeyValuePair, LinePrimitive, Pose, SceneEntity,
    SceneUpdate, SpherePrimitive, Time, TriangleListPrimitive, Vector3,
};
use crate::options::RunInfo;

const OBSTACLE_COLOR: Color = Color {
    r: 0.55,
    g: 0.55,
    b: 0.58,
    a: 0.9,
};
const GROUND_COLOR: Color = Color {
    r: 0.35,
    g: 0.4,
    b: 0.35,
    a: 0.6,
};
const REFERENCE_COLOR: Color = Color {
    r: 0.2,
    g: 0.8,
    b: 0.3,
    a: 1.0,
};
const VEHICLE_COLOR: Color = Color {
    r: 0.1,
    g: 0.3,
    b: 0.9,
    a: 0.5,
};
const HUB_COLOR: Color = Color {
    r: 0.9,
    g: 0.4,
    b: 0.1,
    a: 1.0,
};
const FUNNEL_COLOR: Color = Color {
    r: 1.0,
    g: 0.8,
    b: 0.0,
    a: 0.25,
};

/// The static scene: every obstacle and the reference path, in the `world` frame.
pub(crate) fn static_scene(info: &RunInfo) -> SceneUpdate<'static> {
    let t = Time::default();
    let mut entities: Vec<SceneEntity<'static>> = Vec::with_capacity(info.obstacles.len() + 1);
    entities.extend(info.obstacles.iter().map(|o| obstacle_entity(o, t)));
    let points: Vec<Vector3> = info
        .reference_path_world
        .iter()
        .map(|p| Vector3::from(*p))
        .collect();
    let line = LinePrimitive {
        line_type: 0,
        pose: Pose::default(),
        thickness: 0.03,
        scale_invariant: false,
        points: Cow::Owned(points),
        color: REFERENCE_COLOR,
        colors: Cow::Borrowed(&[]),
        indices: Cow::Borrowed(&[]),
    };
    let mut reference = SceneEntity::empty(t, "world", "reference_path");
    reference.lines = Cow::Owned(vec![line]);
    entities.push(reference);
    SceneUpdate {
        deletions: Cow::Borrowed(&[]),
        entities: Cow::Owned(entities),
    }
}

/// What `/scene/vehicle` draws at one instant.
pub(crate) struct VehicleScene<'a> {
    /// The record's time, s.
    pub time_s: f64,
    /// Rotor hubs relative to the centre of mass, body frame, m.
    pub rotors_body: &'a [[f64; 3]],
    /// The vehicle's bounding radius, m.
    pub radius_m: f64,
    /// The reference position, world frame, m (the funnel tube's centre).
    pub reference_world: Vector3,
    /// The funnel's half-widths, m, if the controller has a funnel.
    pub funnel_bound_m: Option<Vector3>,
}

/// Builds the vehicle's `SceneUpdate` on the stack (no allocation) and hands it to `write`.
pub(crate) fn with_vehicle_scene<R>(
    scene: &VehicleScene<'_>,
    write: impl FnOnce(&SceneUpdate<'_>) -> R,
) -> R {
    let t = Time::from_nanos(crate::sink::nanos(scene.time_s));
    let body = [CylinderPrimitive {
        pose: Pose::default(),
        size: Vector3 {
            x: 2.0 * scene.radius_m,
            y: 2.0 * scene.radius_m,
            z: 0.04,
        },
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: VEHICLE_COLOR,
    }];
    let mut hubs = [SpherePrimitive {
        pose: Pose::default(),
        size: Vector3::from([0.1; 3]),
        color: HUB_COLOR,
    }; quadsim_core::MAX_ROTORS];
    let n = scene.rotors_body.len().min(quadsim_core::MAX_ROTORS);
    for (hub, p) in hubs.iter_mut().zip(scene.rotors_body) {
        hub.pose.position = Vector3::from(*p);
    }
    let mut vehicle = SceneEntity::empty(t, "vehicle", "vehicle");
    vehicle.frame_locked = true;
    vehicle.cylinders = Cow::Borrowed(&body);
    vehicle.spheres = Cow::Borrowed(&hubs[..n]);
    let tube = scene.funnel_bound_m.map(|b| CubePrimitive {
        pose: Pose {
            position: scene.reference_world,
            ..Pose::default()
        },
        size: Vector3 {
            x: 2.0 * b.x,
            y: 2.0 * b.y,
            z: 2.0 * b.z,
        },
        color: FUNNEL_COLOR,
    });
    let mut funnel = SceneEntity::empty(t, "world", "funnel");
    funnel.cubes = Cow::Borrowed(tube.as_slice());
    let entities = [vehicle, funnel];
    write(&SceneUpdate {
        deletions: Cow::Borrowed(&[]),
        entities: Cow::Borrowed(&entities),
    })
}

/// One obstacle as a scene entity named after it, in the `world` frame.
pub(crate) fn obstacle_entity(o: &Obstacle, t: Time) -> SceneEntity<'static> {
    let mut e = SceneEntity::empty(t, "world", "");
    e.id = Cow::Owned(o.name.clone());
    e.metadata = Cow::Owned(vec![KeyValuePair {
        key: Cow::Borrowed("obstacle"),
        value: Cow::Owned(o.name.clone()),
    }]);
    let pose = Pose::from(o.pose_world);
    let color = OBSTACLE_COLOR;
    let cylinder = |radius: f64, half_length: f64| CylinderPrimitive {
        pose,
        size: Vector3::from([2.0 * radius, 2.0 * radius, 2.0 * half_length]),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    };
    match &o.shape {
        ObstacleShape::Ground => {
            let mut p = pose;
            p.position.z -= 0.01;
            e.cubes = Cow::Owned(vec![CubePrimitive {
                pose: p,
                size: Vector3::from([200.0, 200.0, 0.02]),
                color: GROUND_COLOR,
            }]);
        }
        ObstacleShape::Box { half_extents: h } => {
            e.cubes = Cow::Owned(vec![CubePrimitive {
                pose,
                size: Vector3::from([2.0 * h[0], 2.0 * h[1], 2.0 * h[2]]),
                color,
            }]);
        }
        ObstacleShape::Sphere { radius } => {
            e.spheres = Cow::Owned(vec![SpherePrimitive {
                pose,
                size: Vector3::from([2.0 * radius; 3]),
                color,
            }]);
        }
        ObstacleShape::Cylinder {
            radius,
            half_length,
        } => e.cylinders = Cow::Owned(vec![cylinder(*radius, *half_length)]),
        ObstacleShape::Capsule {
            radius,
            half_length,
        } => {
            let cap = |z: f64| SpherePrimitive {
                pose: Pose::from(o.pose_world * nalgebra::Translation3::new(0.0, 0.0, z)),
                size: Vector3::from([2.0 * radius; 3]),
                color,
            };
            e.cylinders = Cow::Owned(vec![cylinder(*radius, *half_length)]);
            e.spheres = Cow::Owned(vec![cap(*half_length), cap(-half_length)]);
        }
        ObstacleShape::TriMesh {
            vertices,
            triangles,
        } => {
            let points = triangles
                .iter()
                .flat_map(|t| t.iter().map(|&i| Vector3::from(vertices[i as usize])))
                .collect();
            e.triangles = Cow::Owned(vec![TriangleListPrimitive {
                pose,
                points: Cow::Owned(points),
                color,
                colors: Cow::Borrowed(&[]),
                indices: Cow::Borrowed(&[]),
            }]);
        }
    }
    e
}
