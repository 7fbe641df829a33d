//! Obstacles as parry shapes: the conversion of [`Obstacle`] data (from `quadsim-core`) for
//! rapier and quadsim's own obstacle world.

use nalgebra::Vector3;
use quadsim_core::{Obstacle, ObstacleShape};
use rapier3d_f64::prelude::{Pose, SharedShape, Vector};

use crate::SimError;
use crate::convert::{pose_to_glam, primitive_shape, to_glam};

/// An obstacle's parry geometry.
pub trait ObstacleGeometry {
    /// The parry shape and its world pose (cylinders and capsules turned to run along z); an
    /// error names an obstacle whose mesh parry rejects.
    fn parry_shape(&self) -> Result<(SharedShape, Pose), SimError>;

    /// The smallest distance from any of `points_world` to the obstacle's surface, m (0 inside
    /// it; infinite without points).
    fn min_distance_to_points_m(&self, points_world: &[Vector3<f64>]) -> Result<f64, SimError>;
}

impl ObstacleGeometry for Obstacle {
    fn parry_shape(&self) -> Result<(SharedShape, Pose), SimError> {
        let pose = pose_to_glam(&self.pose_world);
        Ok(match &self.shape {
            ObstacleShape::Ground => (SharedShape::halfspace(Vector::Z), pose),
            ObstacleShape::Primitive(p) => {
                let (shape, local) = primitive_shape(p);
                (shape, pose * local)
            }
            ObstacleShape::TriMesh {
                vertices,
                triangles,
            } => {
                let v = vertices
                    .iter()
                    .map(|p| to_glam(&Vector3::new(p[0], p[1], p[2])))
                    .collect();
                let shape = SharedShape::trimesh(v, triangles.as_ref().clone()).map_err(|e| {
                    SimError::BadObstacle {
                        obstacle: self.name.clone(),
                        message: format!("{e:?}"),
                    }
                })?;
                (shape, pose)
            }
        })
    }

    fn min_distance_to_points_m(&self, points_world: &[Vector3<f64>]) -> Result<f64, SimError> {
        let (shape, pose) = self.parry_shape()?;
        Ok(points_world
            .iter()
            .map(|p| shape.distance_to_point(&pose, to_glam(p), true))
            .fold(f64::INFINITY, f64::min))
    }
}
