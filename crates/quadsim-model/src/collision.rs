use nalgebra::Isometry3;
use quadsim_core::Primitive;

/// A collision shape placed in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionShape {
    /// Pose of the shape in the body frame.
    pub pose_body: Isometry3<f64>,
    /// The shape.
    pub geometry: Primitive,
}

impl CollisionShape {
    /// Radius of the smallest sphere around the body origin that holds the shape, m.
    pub fn bounding_radius(&self) -> f64 {
        self.pose_body.translation.vector.norm() + self.geometry.bounding_radius()
    }
}
