use nalgebra::Vector3;

/// The latest reading of each of a vehicle's sensors at one step, for logs: what the estimator
/// was fed (each value held until its sensor delivers the next one).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorRecord {
    /// The gyroscope's latest sample, body frame, rad/s.
    pub gyro_rates_body: Vector3<f64>,
    /// The accelerometer's latest sample (specific force), body frame, m/s².
    pub accel_specific_force_body: Vector3<f64>,
    /// The position sensor's latest delivered sample, world frame, m (`None` before the first).
    pub position_world: Option<Vector3<f64>>,
    /// When that sample was taken, s.
    pub position_measured_at_s: f64,
    /// The GNSS velocity of that sample, world frame, m/s.
    pub velocity_world: Option<Vector3<f64>>,
    /// The barometer's latest altitude, m.
    pub barometer_m: Option<f64>,
    /// The magnetometer's latest field, body frame, gauss.
    pub magnetometer_body_gauss: Option<Vector3<f64>>,
}
