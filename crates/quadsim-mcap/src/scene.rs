//! The 3-D scene of `/scene/world` (obstacles, the reference path; once) and `/scene/vehicle`
//! (the vehicle's disc and rotor hubs, and the funnel's tube around the reference; at its rate),
//! as Foxglove `SceneUpdate`s.

use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, KeyValuePair, LinePrimitive, Point3, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, TriangleListPrimitive, Vector3,
};
use quadsim_core::{Obstacle, ObstacleShape, Primitive};

use crate::channels::WORLD_FRAME;
use crate::options::RunInfo;

const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}
const OBSTACLE_COLOR: Color = rgba(0.55, 0.55, 0.58, 0.9);
const GROUND_COLOR: Color = rgba(0.35, 0.4, 0.35, 0.6);
const REFERENCE_COLOR: Color = rgba(0.2, 0.8, 0.3, 1.0);
const VEHICLE_COLOR: Color = rgba(0.1, 0.3, 0.9, 0.5);
const HUB_COLOR: Color = rgba(0.9, 0.4, 0.1, 1.0);
const FUNNEL_COLOR: Color = rgba(1.0, 0.8, 0.0, 0.25);

/// A Foxglove timestamp of a simulation time, s.
pub(crate) fn timestamp(time_s: f64) -> Timestamp {
    let ns = crate::output::nanos(time_s);
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

pub(crate) fn vector3(v: [f64; 3]) -> Vector3 {
    Vector3 {
        x: v[0],
        y: v[1],
        z: v[2],
    }
}

fn pose(p: &nalgebra::Isometry3<f64>) -> Pose {
    let q = p.rotation;
    Pose {
        position: Some(vector3(p.translation.vector.into())),
        orientation: Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        }),
    }
}

fn at(position: [f64; 3]) -> Option<Pose> {
    Some(Pose {
        position: Some(vector3(position)),
        orientation: Some(Quaternion {
            w: 1.0,
            ..Quaternion::default()
        }),
    })
}

fn entity(frame_id: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(Timestamp::new(0, 0)),
        frame_id: frame_id.into(),
        id: id.into(),
        ..SceneEntity::default()
    }
}

/// The static scene: every obstacle and the reference path, in the `world` frame.
pub(crate) fn static_scene(info: &RunInfo) -> SceneUpdate {
    let mut scene = obstacle_scene(&info.obstacles);
    scene.entities.push(reference_path(info));
    scene
}

/// The obstacles, in the `world` frame (a swarm's shared `/scene/world`).
pub(crate) fn obstacle_scene(obstacles: &[Obstacle]) -> SceneUpdate {
    SceneUpdate {
        deletions: Vec::new(),
        entities: obstacles.iter().map(obstacle_entity).collect(),
    }
}

/// The reference path alone (a swarm vehicle's `/<name>/scene/world`).
pub(crate) fn reference_scene(info: &RunInfo) -> SceneUpdate {
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![reference_path(info)],
    }
}

/// The reference path, sampled, as a line strip in `world`.
fn reference_path(info: &RunInfo) -> SceneEntity {
    let points = info
        .reference_path_world
        .iter()
        .map(|p| Point3 {
            x: p[0],
            y: p[1],
            z: p[2],
        })
        .collect();
    let mut reference = entity(WORLD_FRAME, "reference_path");
    reference.lines = vec![LinePrimitive {
        r#type: foxglove::messages::line_primitive::Type::LineStrip as i32,
        pose: at([0.0; 3]),
        thickness: 0.03,
        points,
        color: Some(REFERENCE_COLOR),
        ..LinePrimitive::default()
    }];
    reference
}

/// `/scene/vehicle`, built once and updated in place at every scene tick (nothing allocated
/// after the first): the vehicle's disc and hubs locked to `base_link`, and the funnel's box
/// of half-widths `B(t)` around the reference.
pub(crate) struct VehicleScene {
    update: SceneUpdate,
}

impl VehicleScene {
    /// The vehicle of `radius_m` with hubs at `rotors_body` (body frame, m), drawn in
    /// `body_frame` (its `base_link`).
    pub(crate) fn new(radius_m: f64, rotors_body: &[[f64; 3]], body_frame: &str) -> Self {
        let mut vehicle = entity(body_frame, "vehicle");
        vehicle.frame_locked = true;
        vehicle.cylinders = vec![CylinderPrimitive {
            pose: at([0.0; 3]),
            size: Some(vector3([2.0 * radius_m, 2.0 * radius_m, 0.04])),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(VEHICLE_COLOR),
        }];
        vehicle.spheres = rotors_body
            .iter()
            .map(|p| SpherePrimitive {
                pose: at(*p),
                size: Some(vector3([0.1; 3])),
                color: Some(HUB_COLOR),
            })
            .collect();
        let mut funnel = entity(WORLD_FRAME, "funnel");
        funnel.cubes = Vec::with_capacity(1);
        Self {
            update: SceneUpdate {
                deletions: Vec::new(),
                entities: vec![vehicle, funnel],
            },
        }
    }

    /// The update at `time_s`, with the funnel's box around `reference_world` when there is a
    /// funnel.
    pub(crate) fn at(
        &mut self,
        time_s: f64,
        reference_world: [f64; 3],
        funnel_bound_m: Option<[f64; 3]>,
    ) -> &SceneUpdate {
        let t = timestamp(time_s);
        for e in &mut self.update.entities {
            e.timestamp = Some(t);
        }
        let cubes = &mut self.update.entities[1].cubes;
        match funnel_bound_m {
            Some(b) => {
                let cube = CubePrimitive {
                    pose: at(reference_world),
                    size: Some(vector3([2.0 * b[0], 2.0 * b[1], 2.0 * b[2]])),
                    color: Some(FUNNEL_COLOR),
                };
                match cubes.first_mut() {
                    Some(c) => *c = cube,
                    None => cubes.push(cube),
                }
            }
            None => cubes.clear(),
        }
        &self.update
    }
}

/// `/reference/pose`, to be rewritten in place by [`set_reference_pose`].
pub(crate) fn reference_pose() -> foxglove::messages::PoseInFrame {
    foxglove::messages::PoseInFrame {
        timestamp: Some(Timestamp::new(0, 0)),
        frame_id: WORLD_FRAME.into(),
        pose: at([0.0; 3]),
    }
}

/// The reference's position and yaw at `r`, in `world`.
pub(crate) fn set_reference_pose(
    pose: &mut foxglove::messages::PoseInFrame,
    r: &quadsim_core::StepRecord<'_>,
) {
    let half = 0.5 * r.reference.yaw_rad;
    pose.timestamp = Some(timestamp(r.time_s));
    pose.pose = Some(Pose {
        position: Some(vector3(r.reference.position_world.into())),
        orientation: Some(Quaternion {
            x: 0.0,
            y: 0.0,
            z: half.sin(),
            w: half.cos(),
        }),
    });
}

/// A triangle mesh as a triangle list (three points a triangle), at `pose`.
fn triangle_list(
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    pose: Option<foxglove::messages::Pose>,
    color: Option<foxglove::messages::Color>,
) -> TriangleListPrimitive {
    let points = triangles
        .iter()
        .flat_map(|t| {
            t.iter().map(|&i| {
                let v = vertices[i as usize];
                Point3 {
                    x: v[0],
                    y: v[1],
                    z: v[2],
                }
            })
        })
        .collect();
    TriangleListPrimitive {
        pose,
        points,
        color,
        ..TriangleListPrimitive::default()
    }
}

/// One obstacle as a scene entity named after it, in the `world` frame.
pub(crate) fn obstacle_entity(o: &Obstacle) -> SceneEntity {
    let mut e = entity(WORLD_FRAME, &o.name);
    e.metadata = vec![KeyValuePair {
        key: "obstacle".into(),
        value: o.name.clone(),
    }];
    let p = Some(pose(&o.pose_world));
    let color = Some(OBSTACLE_COLOR);
    let cylinder = |radius: f64, half_length: f64| CylinderPrimitive {
        pose: p,
        size: Some(vector3([2.0 * radius, 2.0 * radius, 2.0 * half_length])),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    };
    match &o.shape {
        ObstacleShape::Ground => {
            let ground = nalgebra::Translation3::new(0.0, 0.0, -0.01) * o.pose_world;
            e.cubes = vec![CubePrimitive {
                pose: Some(pose(&ground)),
                size: Some(vector3([200.0, 200.0, 0.02])),
                color: Some(GROUND_COLOR),
            }];
        }
        ObstacleShape::Primitive(Primitive::Box { half_extents: h }) => {
            e.cubes = vec![CubePrimitive {
                pose: p,
                size: Some(vector3([2.0 * h[0], 2.0 * h[1], 2.0 * h[2]])),
                color,
            }];
        }
        ObstacleShape::Primitive(Primitive::Sphere { radius }) => {
            e.spheres = vec![SpherePrimitive {
                pose: p,
                size: Some(vector3([2.0 * radius; 3])),
                color,
            }];
        }
        ObstacleShape::Primitive(Primitive::Cylinder {
            radius,
            half_length,
        }) => e.cylinders = vec![cylinder(*radius, *half_length)],
        ObstacleShape::Primitive(Primitive::Capsule {
            radius,
            half_length,
        }) => {
            let cap = |z: f64| SpherePrimitive {
                pose: Some(pose(
                    &(o.pose_world * nalgebra::Translation3::new(0.0, 0.0, z)),
                )),
                size: Some(vector3([2.0 * radius; 3])),
                color,
            };
            e.cylinders = vec![cylinder(*radius, *half_length)];
            e.spheres = vec![cap(*half_length), cap(-half_length)];
        }
        ObstacleShape::TriMesh {
            vertices,
            triangles,
        } => e.triangles = vec![triangle_list(vertices, triangles, p, color)],
    }
    e
}
