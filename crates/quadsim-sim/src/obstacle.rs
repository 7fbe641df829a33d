use std::sync::Arc;

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::{Pose, Rotation, SharedShape, Vector};

use crate::convert::{pose_to_glam, to_glam};

/// The geometry of an obstacle, in its own frame.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// The half-space below the plane `z = 0` of the obstacle's frame (the ground).
    Ground,
    /// A box with these half extents, m.
    Box {
        /// Half extents along x, y, z, m.
        half_extents: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A cylinder along the obstacle's z axis.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half the length, m.
        half_length: f64,
    },
    /// A capsule along the obstacle's z axis.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the distance between the cap centres, m.
        half_length: f64,
    },
    /// A triangle mesh.
    TriMesh {
        /// Vertices in the obstacle frame, m.
        vertices: Arc<Vec<[f64; 3]>>,
        /// Triangles as vertex indices.
        triangles: Arc<Vec<[u32; 3]>>,
    },
}

/// A fixed obstacle of a world.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Unique name (reported on collision).
    pub name: String,
    /// Pose of the obstacle frame in the world.
    pub pose_world: Isometry3<f64>,
    /// Geometry.
    pub shape: ObstacleShape,
    /// Friction coefficient (rapier's default 0.5).
    pub friction: f64,
    /// Restitution coefficient (rapier's default 0).
    pub restitution: f64,
}

impl Obstacle {
    /// The parry shape and its world pose (cylinders and capsules turned to run along z).
    pub fn parry_shape(&self) -> Result<(SharedShape, Pose), String> {
        let pose = pose_to_glam(&self.pose_world);
        let along_z = Pose::from_rotation(Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2));
        Ok(match &self.shape {
            ObstacleShape::Ground => (SharedShape::halfspace(Vector::Z), pose),
            ObstacleShape::Box { half_extents: h } => (SharedShape::cuboid(h[0], h[1], h[2]), pose),
            ObstacleShape::Sphere { radius } => (SharedShape::ball(*radius), pose),
            ObstacleShape::Cylinder {
                radius,
                half_length,
            } => (SharedShape::cylinder(*half_length, *radius), pose * along_z),
            ObstacleShape::Capsule {
                radius,
                half_length,
            } => (SharedShape::capsule_z(*half_length, *radius), pose),
            ObstacleShape::TriMesh {
                vertices,
                triangles,
            } => {
                let v = vertices
                    .iter()
                    .map(|p| to_glam(&Vector3::new(p[0], p[1], p[2])))
                    .collect();
                let shape = SharedShape::trimesh(v, triangles.as_ref().clone())
                    .map_err(|e| format!("{e:?}"))?;
                (shape, pose)
            }
        })
    }
}

impl Obstacle {
    /// The smallest distance from any of `points_world` to the obstacle's surface, m (0 inside
    /// it; infinite without points).
    pub fn min_distance_to_points_m(&self, points_world: &[Vector3<f64>]) -> Result<f64, String> {
        let (shape, pose) = self.parry_shape()?;
        Ok(points_world
            .iter()
            .map(|p| shape.distance_to_point(&pose, to_glam(p), true))
            .fold(f64::INFINITY, f64::min))
    }
}
