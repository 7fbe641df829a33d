use nalgebra::Isometry3;

/// A collision shape of the vehicle, in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CollisionGeometry {
    /// A box with the given half extents along its x, y, z, m.
    Box {
        /// Half extents, m.
        half_extents: [f64; 3],
    },
    /// A cylinder along its z axis (the URDF convention).
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Half the length along z, m.
        half_length: f64,
    },
    /// A capsule along its z axis.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Half the length of the segment between the two cap centres, m.
        half_length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
}

impl CollisionGeometry {
    /// Radius of the smallest sphere around the shape's origin that holds it, m.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            CollisionGeometry::Box { half_extents: h } => {
                (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt()
            }
            CollisionGeometry::Cylinder {
                radius,
                half_length,
            } => (radius * radius + half_length * half_length).sqrt(),
            CollisionGeometry::Capsule {
                radius,
                half_length,
            } => radius + half_length,
            CollisionGeometry::Sphere { radius } => radius,
        }
    }
}

/// A collision shape placed in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionShape {
    /// Pose of the shape in the body frame.
    pub pose_body: Isometry3<f64>,
    /// The shape.
    pub geometry: CollisionGeometry,
}

impl CollisionShape {
    /// Radius of the smallest sphere around the body origin that holds the shape, m.
    pub fn bounding_radius(&self) -> f64 {
        self.pose_body.translation.vector.norm() + self.geometry.bounding_radius()
    }
}
