use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// What a state estimator reports at one step, for logs and statistics: its state at its own time
/// horizon (behind the present by the latest latency of its sensors), the uncertainty it claims,
/// the biases it has estimated and the innovations of its latest updates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The physics step the filter's state is at.
    pub horizon_step: u64,
    /// Its time, s.
    pub horizon_time_s: f64,
    /// Estimated position at the horizon, world frame, m.
    pub position_world: Vector3<f64>,
    /// Estimated velocity at the horizon, world frame, m/s.
    pub velocity_world: Vector3<f64>,
    /// Estimated attitude at the horizon (body to world).
    pub attitude: UnitQuaternion<f64>,
    /// Covariance of the position error, world frame, m².
    pub position_covariance: Matrix3<f64>,
    /// Covariance of the velocity error, world frame, (m/s)².
    pub velocity_covariance: Matrix3<f64>,
    /// Standard deviation of the attitude error about each world axis, rad.
    pub sigma_attitude_rad: Vector3<f64>,
    /// Estimated gyroscope bias, body frame, rad/s.
    pub gyro_bias_body: Vector3<f64>,
    /// Estimated accelerometer bias, body frame, m/s².
    pub accel_bias_body: Vector3<f64>,
    /// Estimated barometer bias, m.
    pub barometer_bias_m: f64,
    /// Innovation of the latest position update, world frame, m (0 before the first).
    pub innovation_position_m: Vector3<f64>,
    /// Innovation of the latest velocity update, world frame, m/s.
    pub innovation_velocity_m_s: Vector3<f64>,
    /// Innovation of the latest attitude update (motion capture), world frame, rad.
    pub innovation_attitude_rad: Vector3<f64>,
    /// Innovation of the latest barometer update, m.
    pub innovation_barometer_m: f64,
    /// Innovation of the latest magnetometer update, body frame, gauss.
    pub innovation_magnetometer_gauss: Vector3<f64>,
    /// Normalised innovation squared of the latest position update (χ² with 3 degrees of
    /// freedom when the filter is consistent).
    pub nis_position: f64,
    /// Measurement updates so far.
    pub updates: u64,
}

impl Estimate {
    /// An estimate of `position_world` at rest, with no uncertainty, at step 0.
    pub fn at(position_world: Vector3<f64>) -> Self {
        Self {
            horizon_step: 0,
            horizon_time_s: 0.0,
            position_world,
            velocity_world: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            position_covariance: Matrix3::zeros(),
            velocity_covariance: Matrix3::zeros(),
            sigma_attitude_rad: Vector3::zeros(),
            gyro_bias_body: Vector3::zeros(),
            accel_bias_body: Vector3::zeros(),
            barometer_bias_m: 0.0,
            innovation_position_m: Vector3::zeros(),
            innovation_velocity_m_s: Vector3::zeros(),
            innovation_attitude_rad: Vector3::zeros(),
            innovation_barometer_m: 0.0,
            innovation_magnetometer_gauss: Vector3::zeros(),
            nis_position: 0.0,
            updates: 0,
        }
    }
}
