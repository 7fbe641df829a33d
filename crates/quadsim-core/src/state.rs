use nalgebra::{UnitQuaternion, Vector3};

use crate::euler;

/// The rigid-body state of a vehicle: where it is, how fast it moves, how it is oriented and how
/// fast it turns.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleState {
    /// Position of the centre of mass in the world frame, m.
    pub position_world: Vector3<f64>,
    /// Velocity of the centre of mass in the world frame, m/s.
    pub velocity_world: Vector3<f64>,
    /// Body-to-world rotation.
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity in the body frame, rad/s.
    pub rates_body: Vector3<f64>,
}

impl VehicleState {
    /// At rest at `position_world`, level, facing +x.
    pub fn at_rest(position_world: Vector3<f64>) -> Self {
        Self {
            position_world,
            velocity_world: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            rates_body: Vector3::zeros(),
        }
    }

    /// Roll, pitch, yaw (ZYX Euler angles), rad.
    pub fn euler_rpy(&self) -> Vector3<f64> {
        euler::rpy_from_quaternion(&self.attitude)
    }

    /// Angular velocity in the world frame, rad/s.
    pub fn rates_world(&self) -> Vector3<f64> {
        self.attitude * self.rates_body
    }

    /// True when every component is a finite number.
    pub fn is_finite(&self) -> bool {
        self.position_world.iter().all(|x| x.is_finite())
            && self.velocity_world.iter().all(|x| x.is_finite())
            && self.attitude.coords.iter().all(|x| x.is_finite())
            && self.rates_body.iter().all(|x| x.is_finite())
    }
}
