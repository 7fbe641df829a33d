//! [`Nominal`]: the filter's full state, and its propagation by one IMU sample.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::STANDARD_GRAVITY_M_S2;
use quadsim_sensors::ImuReading;

/// Position, velocity, attitude and the sensor biases the filter estimates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Nominal {
    pub(crate) position_world: Vector3<f64>,
    pub(crate) velocity_world: Vector3<f64>,
    pub(crate) attitude: UnitQuaternion<f64>,
    pub(crate) gyro_bias_body: Vector3<f64>,
    pub(crate) accel_bias_body: Vector3<f64>,
    pub(crate) barometer_bias_m: f64,
}

impl Nominal {
    /// The specific force the IMU read, bias removed, body frame, m/s².
    pub(crate) fn specific_force_body(&self, imu: &ImuReading) -> Vector3<f64> {
        imu.specific_force_body - self.accel_bias_body
    }

    /// Advances by `dt_s` on the IMU sample that covers that interval: the acceleration
    /// `R (f − b_a) + g`, the rotation `exp((ω − b_g) dt)` in the body frame.
    pub(crate) fn propagate(&mut self, imu: &ImuReading, dt_s: f64) {
        let gravity = Vector3::new(0.0, 0.0, -STANDARD_GRAVITY_M_S2);
        let acceleration = self.attitude * self.specific_force_body(imu) + gravity;
        self.position_world += self.velocity_world * dt_s + acceleration * (0.5 * dt_s * dt_s);
        self.velocity_world += acceleration * dt_s;
        let turn = UnitQuaternion::from_scaled_axis((imu.rates_body - self.gyro_bias_body) * dt_s);
        self.attitude *= turn;
        self.attitude.renormalize_fast();
    }
}
