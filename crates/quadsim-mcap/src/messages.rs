//! quadsim's own channels: JSON messages with the schemas in `schemas/quadsim/`.

use std::borrow::Cow;
use std::collections::BTreeMap;

use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize};

use crate::foxglove::{Quaternion, Time, Vector3};

/// `quadsim.State` on `/vehicle/state`: the true state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateMsg {
    /// Time.
    pub timestamp: Time,
    /// Position, world frame, m.
    pub position_world: Vector3,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vector3,
    /// Body-to-world attitude.
    pub attitude: Quaternion,
    /// Roll, pitch, yaw (ZYX), rad.
    pub rpy_rad: Vector3,
    /// Body rates, rad/s.
    pub rates_body: Vector3,
}

/// `quadsim.Reference` on `/reference`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReferenceMsg {
    /// Time.
    pub timestamp: Time,
    /// Position, world frame, m.
    pub position_world: Vector3,
    /// Velocity, world frame, m/s.
    pub velocity_world: Vector3,
    /// Acceleration, world frame, m/s².
    pub acceleration_world: Vector3,
    /// Yaw, rad.
    pub yaw_rad: f64,
    /// Attitude reference (roll, pitch from the controller's `r_Θ`, yaw from the reference), rad;
    /// null when the controller reports none.
    pub attitude_reference_rad: Option<Vector3>,
}

/// `quadsim.TrackingError` on `/tracking_error`: `e = p − r` with the funnel `±B(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackingErrorMsg {
    /// Time.
    pub timestamp: Time,
    /// `p − r`, world frame, m.
    pub error_m: Vector3,
    /// The funnel `B(t)` per axis, m (null without a funnel controller).
    pub bound_m: Option<Vector3>,
    /// The funnel variables' derivatives `ż` (null without a funnel controller).
    pub funnel_variable_rate: Option<Vector3>,
}

/// `quadsim.Control` on `/control`: what the actuators produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlMsg<'a> {
    /// Time.
    pub timestamp: Time,
    /// Collective thrust `u_T`, N.
    pub thrust_n: f64,
    /// Torques `u_φ, u_θ, u_ψ`, body frame, N·m.
    pub torque_body: Vector3,
    /// Rotor thrusts, N.
    pub rotor_thrusts_n: Cow<'a, [f64]>,
}

/// One observer channel: the true lumped disturbance and its estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrueVsEstimated {
    /// The true value.
    pub truth: Vector3,
    /// The observer's estimate (null when the controller has no such observer).
    pub estimate: Option<Vector3>,
}

/// `quadsim.Disturbance` on `/disturbance`: external wrench and, per observer, true lumped
/// disturbance against its estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DisturbanceMsg {
    /// Time.
    pub timestamp: Time,
    /// External force, world frame, N.
    pub force_world: Vector3,
    /// External torque, body frame, N·m.
    pub torque_body: Vector3,
    /// Position level `D_p`, world frame, m/s².
    pub position: TrueVsEstimated,
    /// Attitude level `D_a`, rad/s².
    pub attitude: TrueVsEstimated,
}

/// `quadsim.Ranges` on `/ranges`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RangesMsg<'a> {
    /// Time.
    pub timestamp: Time,
    /// One reading per beam, m.
    pub ranges_m: Cow<'a, [f64]>,
}

/// `quadsim.Telemetry` on `/controller/telemetry`: whatever the controller reports, by name
/// (null for a value that is not finite).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TelemetryMsg {
    /// Time.
    pub timestamp: Time,
    /// Values by name.
    pub values: BTreeMap<String, Option<f64>>,
}

/// Writes a `quadsim.Telemetry` from the controller's telemetry without allocating.
pub(crate) struct TelemetryOut<'a> {
    pub timestamp: Time,
    pub values: &'a quadsim_core::Telemetry,
}

impl Serialize for TelemetryOut<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        struct Values<'b>(&'b quadsim_core::Telemetry);
        impl Serialize for Values<'_> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let entries = self.0.entries();
                let mut m = s.serialize_map(Some(entries.len()))?;
                for (k, v) in entries {
                    m.serialize_entry(k, &v.is_finite().then_some(*v))?;
                }
                m.end()
            }
        }
        let mut m = s.serialize_map(Some(2))?;
        m.serialize_entry("timestamp", &self.timestamp)?;
        m.serialize_entry("values", &Values(self.values))?;
        m.end()
    }
}
