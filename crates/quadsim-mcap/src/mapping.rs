//! One simulation step ([`StepRecord`]) mapped to the messages of the data channels.

use std::borrow::Cow;

use quadsim_core::StepRecord;
use quadsim_core::telemetry_keys as key;

use crate::foxglove::{FrameTransform, Time, Vector3};
use crate::messages::{
    ControlMsg, DisturbanceMsg, RangesMsg, ReferenceMsg, StateMsg, TrackingErrorMsg,
    TrueVsEstimated,
};

/// Three telemetry signals as a vector, if the controller reports all three.
pub(crate) fn telemetry3(r: &StepRecord<'_>, names: [&str; 3]) -> Option<Vector3> {
    let t = r.telemetry;
    Some(Vector3 {
        x: t.get(names[0])?,
        y: t.get(names[1])?,
        z: t.get(names[2])?,
    })
}

/// The true position error `p - p_r`, world frame, m.
pub(crate) fn position_error(r: &StepRecord<'_>) -> nalgebra::Vector3<f64> {
    r.state.position_world - r.reference.position_world
}

/// `/tf`: world → vehicle.
pub(crate) fn transform(r: &StepRecord<'_>, ts: Time) -> FrameTransform<'static> {
    FrameTransform {
        timestamp: ts,
        parent_frame_id: Cow::Borrowed("world"),
        child_frame_id: Cow::Borrowed("vehicle"),
        translation: r.state.position_world.into(),
        rotation: r.state.attitude.into(),
    }
}

/// `/vehicle/state`.
pub(crate) fn state(r: &StepRecord<'_>, ts: Time) -> StateMsg {
    let s = r.state;
    StateMsg {
        timestamp: ts,
        position_world: s.position_world.into(),
        velocity_world: s.velocity_world.into(),
        attitude: s.attitude.into(),
        rpy_rad: s.euler_rpy().into(),
        rates_body: s.rates_body.into(),
    }
}

/// `/reference`, with the attitude reference when the controller reports one.
pub(crate) fn reference(r: &StepRecord<'_>, ts: Time) -> ReferenceMsg {
    let attitude = match (
        r.telemetry.get(key::ATTITUDE_REFERENCE_RAD[0]),
        r.telemetry.get(key::ATTITUDE_REFERENCE_RAD[1]),
    ) {
        (Some(x), Some(y)) => Some(Vector3 {
            x,
            y,
            z: r.reference.yaw_rad,
        }),
        _ => None,
    };
    ReferenceMsg {
        timestamp: ts,
        position_world: r.reference.position_world.into(),
        velocity_world: r.reference.velocity_world.into(),
        acceleration_world: r.reference.acceleration_world.into(),
        yaw_rad: r.reference.yaw_rad,
        attitude_reference_rad: attitude,
    }
}

/// `/tracking_error`: the true error against the funnel's bound.
pub(crate) fn tracking_error(
    r: &StepRecord<'_>,
    ts: Time,
    bound: Option<Vector3>,
) -> TrackingErrorMsg {
    TrackingErrorMsg {
        timestamp: ts,
        error_m: position_error(r).into(),
        bound_m: bound,
        funnel_variable_rate: telemetry3(r, key::FUNNEL_VARIABLE_RATE),
    }
}

/// `/control`: what the rotors applied.
pub(crate) fn control<'a>(r: &'a StepRecord<'_>, ts: Time) -> ControlMsg<'a> {
    ControlMsg {
        timestamp: ts,
        thrust_n: r.applied.thrust_n,
        torque_body: r.applied.torque_body.into(),
        rotor_thrusts_n: Cow::Borrowed(r.applied.rotor_thrusts_n.as_slice()),
    }
}

/// `/disturbance`: the applied disturbance, and the lumped one against the observers' estimates.
pub(crate) fn disturbance(r: &StepRecord<'_>, ts: Time) -> DisturbanceMsg {
    DisturbanceMsg {
        timestamp: ts,
        force_world: r.disturbance.force_world.into(),
        torque_body: r.disturbance.torque_body.into(),
        position: TrueVsEstimated {
            truth: r.lumped.acceleration_world.into(),
            estimate: telemetry3(r, key::POSITION_DISTURBANCE_ESTIMATE),
        },
        attitude: TrueVsEstimated {
            truth: r.lumped.angular_acceleration_body.into(),
            estimate: telemetry3(r, key::ATTITUDE_DISTURBANCE_ESTIMATE),
        },
    }
}

/// `/ranges`: the range finder's beams.
pub(crate) fn ranges<'a>(r: &'a StepRecord<'_>, ts: Time) -> RangesMsg<'a> {
    RangesMsg {
        timestamp: ts,
        ranges_m: Cow::Borrowed(r.ranges_m.as_slice()),
    }
}
