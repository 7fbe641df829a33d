use nalgebra::{UnitQuaternion, Vector3};

/// Where a sensor sits on the vehicle: the pose of its own frame in the body frame (REP 103:
/// the sensor's frame is x-forward, y-left, z-up like the body's, so the identity looks along
/// the body's x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorMount {
    /// The sensor frame's origin in the body frame (from the body-frame origin, the centre of
    /// mass), m.
    pub position_body: Vector3<f64>,
    /// The rotation from the sensor frame to the body frame.
    pub rotation_body: UnitQuaternion<f64>,
}

impl SensorMount {
    /// A sensor at `xyz` (body frame, m) turned by roll, pitch, yaw `rpy` (rad, ZYX: yaw first),
    /// as world files give it.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            position_body: Vector3::from(xyz),
            rotation_body: UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        }
    }

    /// The rotation from a camera's optical frame (REP 103's `_optical`: z forward, x right,
    /// y down) to the body frame.
    pub fn optical_rotation_body(&self) -> UnitQuaternion<f64> {
        self.rotation_body * optical_to_link()
    }
}

impl Default for SensorMount {
    /// At the centre of mass, looking forward.
    fn default() -> Self {
        Self {
            position_body: Vector3::zeros(),
            rotation_body: UnitQuaternion::identity(),
        }
    }
}

/// The rotation from an optical frame (z forward, x right, y down) to its link frame (x forward,
/// y left, z up): optical z is link x, optical x is link −y, optical y is link −z.
pub fn optical_to_link() -> UnitQuaternion<f64> {
    let m = nalgebra::Matrix3::new(
        0.0, 0.0, 1.0, //
        -1.0, 0.0, 0.0, //
        0.0, -1.0, 0.0,
    );
    UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_optical_axes_are_the_links_forward_right_and_down() {
        let q = optical_to_link();
        assert!((q * Vector3::z() - Vector3::x()).norm() < 1e-12);
        assert!((q * Vector3::x() + Vector3::y()).norm() < 1e-12);
        assert!((q * Vector3::y() + Vector3::z()).norm() < 1e-12);
        let down =
            SensorMount::from_xyz_rpy([0.1, 0.0, 0.0], [0.0, std::f64::consts::FRAC_PI_2, 0.0]);
        // Pitched down by 90°: the optical axis looks along the body's −z.
        assert!((down.optical_rotation_body() * Vector3::z() + Vector3::z()).norm() < 1e-12);
    }
}
