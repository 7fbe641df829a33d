//! quadsim's own channels: protobuf messages derived with the Foxglove SDK's
//! [`Encode`](foxglove::Encode), their schemas (protobuf `FileDescriptorSet`s) carried in the
//! file under `quadsim.*` names.
//!
//! Values are single precision (`float`, 7 significant digits: 0.1 µm on a 1 m position), which
//! keeps a step of the data channels near 350 bytes; the vehicle's pose in `/tf` and the scene
//! are double precision (Foxglove's schemas). A message carries no timestamp of its own: its
//! time is the MCAP record's log time (the simulation time), which Foxglove's plots use.
//!
//! The same structs read back both this format and the JSON of quadsim 0.1.0 (`{x, y, z}`
//! objects, a `timestamp` field, ignored): see [`crate::McapLog::decode`].

use serde::Deserialize;

use crate::nested::{nested_f32_message, nested_message};

/// A number read back: a JSON number, or `null` (how 0.1.0 wrote a NaN) or `"NaN"`, `"inf"`,
/// `"-inf"` (how the reader renders a non-finite protobuf value).
pub(crate) fn number<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f32, D::Error> {
    number64(d).map(|v| v as f32)
}

/// [`number`] in double precision.
pub(crate) fn number64<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Number {
        Finite(f64),
        Text(String),
        Null(()),
    }
    Ok(match Option::<Number>::deserialize(d)? {
        Some(Number::Finite(v)) => v,
        Some(Number::Text(t)) => t.parse().unwrap_or(f64::NAN),
        Some(Number::Null(())) | None => f64::NAN,
    })
}

/// A vector of three single-precision components (`x`, `y`, `z`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
pub struct Vec3 {
    /// x.
    #[serde(deserialize_with = "number")]
    pub x: f32,
    /// y.
    #[serde(deserialize_with = "number")]
    pub y: f32,
    /// z.
    #[serde(deserialize_with = "number")]
    pub z: f32,
}

nested_f32_message!(Vec3 { x, y, z });
nested_f32_message!(Quat { x, y, z, w });
nested_message!(TrueVsEstimated { truth: Vec3, estimate: Option<Vec3> });
nested_message!(NamedValue {
    name: String,
    value: f64
});

impl Vec3 {
    /// As double-precision components.
    pub fn to_array(self) -> [f64; 3] {
        [f64::from(self.x), f64::from(self.y), f64::from(self.z)]
    }
}

impl From<nalgebra::Vector3<f64>> for Vec3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Self {
            x: v.x as f32,
            y: v.y as f32,
            z: v.z as f32,
        }
    }
}

/// A unit quaternion, single precision (`x`, `y`, `z`, `w`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct Quat {
    /// x.
    #[serde(deserialize_with = "number")]
    pub x: f32,
    /// y.
    #[serde(deserialize_with = "number")]
    pub y: f32,
    /// z.
    #[serde(deserialize_with = "number")]
    pub z: f32,
    /// w.
    #[serde(deserialize_with = "number")]
    pub w: f32,
}

impl Default for Quat {
    fn default() -> Self {
        Self {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

impl From<nalgebra::UnitQuaternion<f64>> for Quat {
    fn from(q: nalgebra::UnitQuaternion<f64>) -> Self {
        Self {
            x: q.i as f32,
            y: q.j as f32,
            z: q.k as f32,
            w: q.w as f32,
        }
    }
}

impl Quat {
    /// Roll, pitch, yaw (ZYX), rad.
    pub fn rpy_rad(&self) -> [f64; 3] {
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            f64::from(self.w),
            f64::from(self.x),
            f64::from(self.y),
            f64::from(self.z),
        ));
        let (r, p, y) = q.euler_angles();
        [r, p, y]
    }
}

/// `quadsim.State` on `/vehicle/state`: the true state.
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct StateMsg {
    /// Position, world frame, m.
    pub position_world: Vec3,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vec3,
    /// Body-to-world attitude.
    pub attitude: Quat,
    /// Body rates, rad/s.
    pub rates_body: Vec3,
}

/// `quadsim.Reference` on `/reference`.
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct ReferenceMsg {
    /// Position, world frame, m.
    pub position_world: Vec3,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vec3,
    /// Acceleration, world frame, m/s².
    pub acceleration_world: Vec3,
    /// Yaw, rad.
    #[serde(deserialize_with = "number")]
    pub yaw_rad: f32,
    /// Attitude reference (roll, pitch from the controller's `r_Θ`, yaw from the reference),
    /// rad; absent when the controller reports none.
    #[serde(default)]
    pub attitude_reference_rad: Option<Vec3>,
}

/// `quadsim.TrackingError` on `/tracking_error`: `e = p − r` with the funnel `±B(t)`.
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct TrackingErrorMsg {
    /// `p − r`, world frame, m.
    pub error_m: Vec3,
    /// The funnel `B(t)` per axis, m (absent without a funnel controller).
    #[serde(default)]
    pub bound_m: Option<Vec3>,
    /// The funnel variables' derivatives `ż` (absent without a funnel controller).
    #[serde(default)]
    pub funnel_variable_rate: Option<Vec3>,
}

/// `quadsim.Control` on `/control`: what the actuators produced.
#[derive(Debug, Clone, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct ControlMsg {
    /// Collective thrust `u_T`, N.
    #[serde(deserialize_with = "number")]
    pub thrust_n: f32,
    /// Torques `u_φ, u_θ, u_ψ`, body frame, N·m.
    pub torque_body: Vec3,
    /// Rotor thrusts, N.
    #[serde(default)]
    pub rotor_thrusts_n: Vec<f32>,
}

/// One observer channel: the true lumped disturbance and its estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
pub struct TrueVsEstimated {
    /// The true value.
    pub truth: Vec3,
    /// The observer's estimate (absent when the controller has no such observer).
    #[serde(default)]
    pub estimate: Option<Vec3>,
}

/// `quadsim.Disturbance` on `/disturbance`: external wrench and, per observer, true lumped
/// disturbance against its estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct DisturbanceMsg {
    /// External force, world frame, N.
    pub force_world: Vec3,
    /// External torque, body frame, N·m.
    pub torque_body: Vec3,
    /// Position level `D_p`, world frame, m/s².
    pub position: TrueVsEstimated,
    /// Attitude level `D_a`, rad/s².
    pub attitude: TrueVsEstimated,
}

/// `quadsim.Estimator` on `/estimator` (runs with `[[sensors]]`): the EKF's state at its horizon
/// (behind the record's time by the sensors' latest latency), the uncertainty it claims, its
/// bias estimates and the innovations of its latest updates.
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct EstimatorMsg {
    /// The time the filter's state is at, s.
    #[serde(deserialize_with = "number64")]
    pub horizon_time_s: f64,
    /// Estimated position, world frame, m.
    pub position_world: Vec3,
    /// Estimated velocity, world frame, m/s.
    pub velocity_world: Vec3,
    /// Estimated attitude (body to world).
    pub attitude: Quat,
    /// Standard deviation of the position error per world axis, m.
    pub sigma_position_m: Vec3,
    /// Standard deviation of the velocity error per world axis, m/s.
    pub sigma_velocity_m_s: Vec3,
    /// Standard deviation of the attitude error about each world axis, rad.
    pub sigma_attitude_rad: Vec3,
    /// Gyroscope bias estimate, body frame, rad/s.
    pub gyro_bias_body: Vec3,
    /// Accelerometer bias estimate, body frame, m/s².
    pub accel_bias_body: Vec3,
    /// Barometer bias estimate, m.
    #[serde(deserialize_with = "number")]
    pub barometer_bias_m: f32,
    /// Latest position innovation, world frame, m.
    pub innovation_position_m: Vec3,
    /// Latest velocity innovation, world frame, m/s.
    pub innovation_velocity_m_s: Vec3,
    /// Latest attitude innovation, world frame, rad.
    pub innovation_attitude_rad: Vec3,
    /// Latest barometer innovation, m.
    #[serde(deserialize_with = "number")]
    pub innovation_barometer_m: f32,
    /// Latest magnetometer innovation, body frame, gauss.
    pub innovation_magnetometer_gauss: Vec3,
    /// Normalised innovation squared of the latest position update.
    #[serde(deserialize_with = "number")]
    pub nis_position: f32,
}

impl EstimatorMsg {
    /// The message of `e`.
    pub fn of(e: &quadsim_core::Estimate) -> Self {
        let sigma = |m: &nalgebra::Matrix3<f64>| {
            Vec3::from(nalgebra::Vector3::from_fn(|i, _| m[(i, i)].max(0.0).sqrt()))
        };
        Self {
            horizon_time_s: e.horizon_time_s,
            position_world: e.position_world.into(),
            velocity_world: e.velocity_world.into(),
            attitude: e.attitude.into(),
            sigma_position_m: sigma(&e.position_covariance),
            sigma_velocity_m_s: sigma(&e.velocity_covariance),
            sigma_attitude_rad: e.sigma_attitude_rad.into(),
            gyro_bias_body: e.gyro_bias_body.into(),
            accel_bias_body: e.accel_bias_body.into(),
            barometer_bias_m: e.barometer_bias_m as f32,
            innovation_position_m: e.innovation_position_m.into(),
            innovation_velocity_m_s: e.innovation_velocity_m_s.into(),
            innovation_attitude_rad: e.innovation_attitude_rad.into(),
            innovation_barometer_m: e.innovation_barometer_m as f32,
            innovation_magnetometer_gauss: e.innovation_magnetometer_gauss.into(),
            nis_position: e.nis_position as f32,
        }
    }
}

/// `quadsim.Sensors` on `/sensors` (runs with `[[sensors]]`): each sensor's latest reading, as
/// the estimator was fed it (held until the sensor's next sample; absent before its first).
#[derive(Debug, Clone, Copy, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct SensorsMsg {
    /// Gyroscope, body frame, rad/s.
    pub gyro_rates_body: Vec3,
    /// Accelerometer (specific force), body frame, m/s².
    pub accel_specific_force_body: Vec3,
    /// Position sensor, world frame, m.
    #[serde(default)]
    pub position_world: Option<Vec3>,
    /// When that position was measured, s.
    #[serde(default, deserialize_with = "number64")]
    pub position_measured_at_s: f64,
    /// GNSS velocity, world frame, m/s.
    #[serde(default)]
    pub velocity_world: Option<Vec3>,
    /// Barometric altitude, m.
    #[serde(default)]
    pub barometer_m: Option<f32>,
    /// Magnetometer, body frame, gauss.
    #[serde(default)]
    pub magnetometer_body_gauss: Option<Vec3>,
}

impl SensorsMsg {
    /// The message of `r`.
    pub fn of(r: &quadsim_core::SensorRecord) -> Self {
        Self {
            gyro_rates_body: r.gyro_rates_body.into(),
            accel_specific_force_body: r.accel_specific_force_body.into(),
            position_world: r.position_world.map(Vec3::from),
            position_measured_at_s: r.position_measured_at_s,
            velocity_world: r.velocity_world.map(Vec3::from),
            barometer_m: r.barometer_m.map(|b| b as f32),
            magnetometer_body_gauss: r.magnetometer_body_gauss.map(Vec3::from),
        }
    }
}

/// `quadsim.Ranges` on `/ranges`: the range finder's beams.
#[derive(Debug, Clone, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct RangesMsg {
    /// One reading per beam, m.
    #[serde(default)]
    pub ranges_m: Vec<f32>,
}

/// One named value of `quadsim.Telemetry`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
pub struct NamedValue {
    /// The name (a key of `quadsim_core::telemetry_keys` or the controller's own).
    pub name: String,
    /// The value, double precision (NaN stays NaN).
    #[serde(deserialize_with = "number64")]
    pub value: f64,
}

/// `quadsim.Telemetry` on `/controller/telemetry`: whatever the controller reports, by name,
/// at the telemetry rate (the values the figures need are in the data channels).
#[derive(Debug, Clone, Default, PartialEq, foxglove::Encode, Deserialize)]
pub struct TelemetryMsg {
    /// Values in the controller's order.
    pub values: Vec<NamedValue>,
}

impl TelemetryMsg {
    /// Rewrites the values from the controller's telemetry, reusing the names already held
    /// (a controller reports the same names every update: nothing is allocated then).
    pub fn fill_from(&mut self, telemetry: &quadsim_core::Telemetry) {
        let entries = telemetry.entries();
        self.values.truncate(entries.len());
        for (i, (name, value)) in entries.iter().enumerate() {
            match self.values.get_mut(i) {
                Some(v) => {
                    if v.name != *name {
                        v.name.clear();
                        v.name.push_str(name);
                    }
                    v.value = *value;
                }
                None => self.values.push(NamedValue {
                    name: (*name).to_string(),
                    value: *value,
                }),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use foxglove::Encode;
    use serde::de::DeserializeOwned;

    use super::*;
    use crate::channels;

    /// `message` encoded, decoded with its channel's schema (as a reader would) and read back.
    fn round_trip<T: Encode + DeserializeOwned>(spec: channels::ChannelSpec, message: &T) -> T {
        let mut buf = Vec::new();
        message.encode(&mut buf).unwrap();
        let schema = spec.schema();
        let d = crate::decode::descriptor(&schema.name, &schema.data).unwrap();
        T::deserialize(crate::decode::to_json(&d, &buf).unwrap()).unwrap()
    }

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3 { x, y, z }
    }

    /// Present and absent estimates, a NaN among the values.
    fn sample_disturbance() -> DisturbanceMsg {
        DisturbanceMsg {
            force_world: v(1.0, -2.0, 3.5),
            torque_body: v(0.0, 0.0, -1e-3),
            position: TrueVsEstimated {
                truth: v(4.0, 5.0, 6.0),
                estimate: Some(v(4.5, 5.5, f32::NAN)),
            },
            attitude: TrueVsEstimated {
                truth: v(-7.0, 8.0, 9.0),
                estimate: None,
            },
        }
    }

    fn sample_state() -> StateMsg {
        StateMsg {
            position_world: v(0.5, -0.3, 0.6),
            velocity_world: v(1.0, 2.0, 3.0),
            attitude: Quat {
                x: 0.1,
                y: 0.2,
                z: 0.3,
                w: 0.9,
            },
            rates_body: v(-1.0, 0.0, 1.0),
        }
    }

    #[test]
    fn nested_messages_round_trip_through_their_schemas_present_or_absent() {
        let d = sample_disturbance();
        let back = round_trip(channels::DISTURBANCE, &d);
        assert_eq!(back.force_world, d.force_world);
        assert_eq!(back.attitude, d.attitude);
        assert_eq!(back.position.truth, d.position.truth);
        let e = back.position.estimate.unwrap();
        assert_eq!((e.x, e.y), (4.5, 5.5));
        assert!(e.z.is_nan());
        let s = sample_state();
        assert_eq!(round_trip(channels::STATE, &s), s);
        let mut t = TelemetryMsg::default();
        t.values.push(NamedValue {
            name: "funnel_bound_x_m".into(),
            value: 0.25,
        });
        assert_eq!(round_trip(channels::TELEMETRY, &t), t);
        let c = ControlMsg {
            thrust_n: 19.6,
            torque_body: v(0.1, 0.2, 0.3),
            rotor_thrusts_n: vec![4.9, 4.8, 5.0, 4.9],
        };
        assert_eq!(round_trip(channels::CONTROL, &c), c);
    }

    #[test]
    fn the_encoded_length_is_what_is_written() {
        // The derive leaves a nested message's length prefix out of `encoded_len`; the
        // hand-written nested messages count it.
        let d = DisturbanceMsg::default();
        let mut buf = Vec::new();
        d.encode(&mut buf).unwrap();
        assert_eq!(Some(buf.len()), d.encoded_len());
    }

    /// The bytes of quadsim's messages, as the SDK's field-by-field encoding wrote them before
    /// the fixed-size fast path of `Vec3` and `Quat` (`nested_f32_message!`): present and absent
    /// optional fields, NaN, infinity, −0 and a subnormal-sized value among them.
    #[test]
    fn the_encoding_is_byte_for_byte_the_sdks_field_by_field_one() {
        let v = |x: f32, y: f32, z: f32| Vec3 { x, y, z };
        let mut buf = Vec::new();
        let state = sample_state();
        state.encode(&mut buf).unwrap();
        assert_eq!(state.encoded_len(), Some(buf.len()));
        ReferenceMsg {
            position_world: v(1.5, 2.5, -3.5),
            velocity_world: v(0.0, -0.0, 1e-30),
            acceleration_world: v(f32::NAN, f32::INFINITY, 7.0),
            yaw_rad: 0.25,
            attitude_reference_rad: Some(v(0.01, 0.02, 0.25)),
        }
        .encode(&mut buf)
        .unwrap();
        TrackingErrorMsg {
            error_m: v(1e-3, -2e-3, 3e-3),
            bound_m: None,
            funnel_variable_rate: Some(v(4.0, 5.0, 6.0)),
        }
        .encode(&mut buf)
        .unwrap();
        ControlMsg {
            thrust_n: 19.6,
            torque_body: v(0.1, 0.2, 0.3),
            rotor_thrusts_n: vec![4.9, 4.8, 5.0, 4.9],
        }
        .encode(&mut buf)
        .unwrap();
        sample_disturbance().encode(&mut buf).unwrap();
        let mut t = TelemetryMsg::default();
        t.values.push(NamedValue {
            name: "funnel_bound_x_m".into(),
            value: 0.25,
        });
        t.values.push(NamedValue {
            name: "z".into(),
            value: -1.0,
        });
        t.encode(&mut buf).unwrap();
        let golden: String = [
            "0a0f0d0000003f159a9999be1d9a99193f120f0d0000803f15000000401d000040401a140dcdcccc3d15cdcc4c3e1d9a",
            "99993e256666663f220f0d000080bf15000000001d0000803f0a0f0d0000c03f15000020401d000060c0120f0d000000",
            "0015000000801d6042a20d1a0f0d0000c07f150000807f1d0000e040250000803e2a0f0d0ad7233c150ad7a33c1d0000",
            "803e0a0f0d6f12833a156f1203bb1da69b443b1a0f0d00008040150000a0401d0000c0400dcdcc9c41120f0dcdcccc3d",
            "15cdcc4c3e1d9a99993e1dcdcc9c401d9a9999401d0000a0401dcdcc9c400a0f0d0000803f15000000c01d0000604012",
            "0f0d0000000015000000001d6f1283ba1a220a0f0d00008040150000a0401d0000c040120f0d00009040150000b0401d",
            "0000c07f22110a0f0d0000e0c015000000411d000010410a1b0a1066756e6e656c5f626f756e645f785f6d1100000000",
            "0000d03f0a0c0a017a11000000000000f0bf",
        ]
        .concat();
        let hex: String = buf.iter().map(|b| format!("{b:02x}")).collect();
        assert_eq!(hex, golden);
    }
}
