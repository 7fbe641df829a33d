//! [`Nominal`]: the filter's full state, and its propagation by one IMU sample.

use nalgebra::{UnitQuaternion, Vector3};
use quadsim_core::STANDARD_GRAVITY_M_S2;
use quadsim_sensors::ImuReading;

/// `exp(θ)` of a rotation vector: its Taylor series below 0.01 rad (every term kept to
/// `O(θ⁵)`, below 10⁻¹² there: no trigonometry for the step of one IMU sample), nalgebra's
/// exact form above.
fn exp_small(theta: Vector3<f64>) -> UnitQuaternion<f64> {
    let t2 = theta.norm_squared();
    if t2 > 1e-4 {
        return UnitQuaternion::from_scaled_axis(theta);
    }
    // cos(θ/2) = 1 − θ²/8 + θ⁴/384, sin(θ/2)/θ = ½ − θ²/48 + θ⁴/3840.
    let w = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
    let s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(
        w,
        s * theta.x,
        s * theta.y,
        s * theta.z,
    ))
}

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
        self.attitude *= exp_small((imu.rates_body - self.gyro_bias_body) * dt_s);
        self.attitude.renormalize_fast();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_small_angle_exponential_is_the_exact_one() {
        for theta in [
            Vector3::new(1e-3, -2e-3, 5e-4),
            Vector3::new(0.0, 0.0, 0.0099),
            Vector3::new(0.2, 0.1, -0.3),
        ] {
            let exact = UnitQuaternion::from_scaled_axis(theta);
            assert!(exp_small(theta).angle_to(&exact) < 1e-12, "{theta}");
        }
    }
}
