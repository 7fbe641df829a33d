//! Fixed obstacles of a world as data: shapes, poses, names (no physics engine; `quadsim-sim`
//! turns them into parry shapes).

use std::sync::Arc;

use nalgebra::Isometry3;

use crate::Primitive;

/// The geometry of an obstacle, in its own frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleShape {
    /// The half-space below the plane `z = 0` of the obstacle's frame (the ground).
    Ground,
    /// A box, sphere, cylinder or capsule.
    Primitive(Primitive),
    /// A triangle mesh.
    TriMesh {
        /// Vertices in the obstacle frame, m.
        vertices: Arc<Vec<[f64; 3]>>,
        /// Triangles as vertex indices.
        triangles: Arc<Vec<[u32; 3]>>,
    },
}

/// A fixed obstacle of a world.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
