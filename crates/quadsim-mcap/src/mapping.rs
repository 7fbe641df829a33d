//! One simulation step ([`StepRecord`]) mapped to the messages of the data channels, written
//! into messages the sink keeps (nothing is allocated per step).

use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion};
use quadsim_core::StepRecord;
use quadsim_core::telemetry_keys as key;

use crate::channels::{WORLD_FRAME, rotor_frame};
use crate::messages::{
    ControlMsg, DisturbanceMsg, RangesMsg, ReferenceMsg, StateMsg, TrackingErrorMsg,
    TrueVsEstimated, Vec3,
};
use crate::naming::Naming;
use crate::scene::{timestamp, vector3};
use crate::telemetry_lookup::TelemetryLookup;
use crate::tf::TfMsg;

/// The telemetry the data channels read at every record.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Lookups {
    /// The funnel `B(t)`.
    pub bound: TelemetryLookup<3>,
    attitude_reference: TelemetryLookup<2>,
    funnel_variable_rate: TelemetryLookup<3>,
    position_estimate: TelemetryLookup<3>,
    attitude_estimate: TelemetryLookup<3>,
}

impl Default for Lookups {
    fn default() -> Self {
        Self {
            bound: TelemetryLookup::new(key::FUNNEL_BOUND_M),
            attitude_reference: TelemetryLookup::new([
                key::ATTITUDE_REFERENCE_RAD[0],
                key::ATTITUDE_REFERENCE_RAD[1],
            ]),
            funnel_variable_rate: TelemetryLookup::new(key::FUNNEL_VARIABLE_RATE),
            position_estimate: TelemetryLookup::new(key::POSITION_DISTURBANCE_ESTIMATE),
            attitude_estimate: TelemetryLookup::new(key::ATTITUDE_DISTURBANCE_ESTIMATE),
        }
    }
}

fn vec3(v: [f64; 3]) -> Vec3 {
    Vec3 {
        x: v[0] as f32,
        y: v[1] as f32,
        z: v[2] as f32,
    }
}

/// The true position error `p - p_r`, world frame, m.
pub(crate) fn position_error(r: &StepRecord<'_>) -> nalgebra::Vector3<f64> {
    r.state.position_world - r.reference.position_world
}

/// The messages of the data channels, kept by the sink and rewritten at every record.
#[derive(Debug, Default)]
pub(crate) struct DataMessages {
    /// `/tf` with `world` → `base_link` only.
    pub tf_body: TfMsg,
    /// `/tf` with the rotor frames too.
    pub tf_all: TfMsg,
    pub state: StateMsg,
    pub reference: ReferenceMsg,
    pub tracking_error: TrackingErrorMsg,
    pub control: ControlMsg,
    pub disturbance: DisturbanceMsg,
    pub ranges: RangesMsg,
    pub estimator: crate::messages::EstimatorMsg,
    pub sensors: crate::messages::SensorsMsg,
    pub lookups: Lookups,
}

fn transform(parent: &str, child: &str) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(0.0)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(vector3([0.0; 3])),
        rotation: Some(Quaternion {
            w: 1.0,
            ..Quaternion::default()
        }),
    }
}

impl DataMessages {
    /// The messages of a vehicle with rotor hubs at `rotors_body` (body frame, m) and the
    /// ray-cast sensors `sensors` (each a frame under `base_link`; a camera's optical frame under
    /// that), every frame but `world` named by `naming`.
    pub(crate) fn new(
        rotors_body: &[[f64; 3]],
        sensors: &[crate::RaySensorInfo],
        naming: &Naming,
    ) -> Self {
        let body_frame = naming.body();
        let body = transform(WORLD_FRAME, &body_frame);
        let mut all = vec![body.clone()];
        for (i, p) in rotors_body.iter().enumerate() {
            let mut rotor = transform(&body_frame, &naming.frame(&rotor_frame(i)));
            rotor.translation = Some(vector3(*p));
            all.push(rotor);
        }
        let quaternion = |q: &nalgebra::UnitQuaternion<f64>| Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        };
        for sensor in sensors {
            let link_frame = naming.frame(&sensor.name);
            let mut link = transform(&body_frame, &link_frame);
            link.translation = Some(vector3(sensor.mount.position_body.into()));
            link.rotation = Some(quaternion(&sensor.mount.rotation_body));
            all.push(link);
            if sensor.camera.is_some() {
                let optical_frame = naming.frame(&crate::optical_frame(&sensor.name));
                let mut optical = transform(&link_frame, &optical_frame);
                optical.rotation = Some(quaternion(&quadsim_core::optical_to_link()));
                all.push(optical);
            }
        }
        Self {
            tf_body: TfMsg(FrameTransforms {
                transforms: vec![body],
            }),
            tf_all: TfMsg(FrameTransforms { transforms: all }),
            control: ControlMsg {
                rotor_thrusts_n: Vec::with_capacity(quadsim_core::MAX_ROTORS),
                ..ControlMsg::default()
            },
            ..Self::default()
        }
    }

    /// `/tf` at `r`: the body's pose, and with `rotors` the rotor frames (their timestamps).
    pub(crate) fn tf(&mut self, r: &StepRecord<'_>, rotors: bool) -> &TfMsg {
        let t = timestamp(r.time_s);
        let q = r.state.attitude;
        let tf = if rotors {
            &mut self.tf_all
        } else {
            &mut self.tf_body
        };
        for transform in &mut tf.0.transforms {
            transform.timestamp = Some(t);
        }
        let body = &mut tf.0.transforms[0];
        body.translation = Some(vector3(r.state.position_world.into()));
        body.rotation = Some(Quaternion {
            x: q.i,
            y: q.j,
            z: q.k,
            w: q.w,
        });
        tf
    }

    /// The data channels' messages at `r`, with the funnel's `bound`.
    pub(crate) fn fill(&mut self, r: &StepRecord<'_>, bound: Option<[f64; 3]>) {
        let s = r.state;
        self.state = StateMsg {
            position_world: s.position_world.into(),
            velocity_world: s.velocity_world.into(),
            attitude: s.attitude.into(),
            rates_body: s.rates_body.into(),
        };
        let t = r.telemetry;
        let attitude_reference = self
            .lookups
            .attitude_reference
            .get(t)
            .map(|[x, y]| vec3([x, y, r.reference.yaw_rad]));
        self.reference = ReferenceMsg {
            position_world: r.reference.position_world.into(),
            velocity_world: r.reference.velocity_world.into(),
            acceleration_world: r.reference.acceleration_world.into(),
            yaw_rad: r.reference.yaw_rad as f32,
            attitude_reference_rad: attitude_reference,
        };
        self.tracking_error = TrackingErrorMsg {
            error_m: position_error(r).into(),
            bound_m: bound.map(vec3),
            funnel_variable_rate: self.lookups.funnel_variable_rate.get(t).map(vec3),
        };
        self.control.thrust_n = r.applied.thrust_n as f32;
        self.control.torque_body = r.applied.torque_body.into();
        self.control.rotor_thrusts_n.clear();
        self.control
            .rotor_thrusts_n
            .extend(r.applied.rotor_thrusts_n.iter().map(|&f| f as f32));
        self.disturbance = DisturbanceMsg {
            force_world: r.disturbance.force_world.into(),
            torque_body: r.disturbance.torque_body.into(),
            position: TrueVsEstimated {
                truth: r.lumped.acceleration_world.into(),
                estimate: self.lookups.position_estimate.get(t).map(vec3),
            },
            attitude: TrueVsEstimated {
                truth: r.lumped.angular_acceleration_body.into(),
                estimate: self.lookups.attitude_estimate.get(t).map(vec3),
            },
        };
        self.ranges.ranges_m.clear();
        self.ranges
            .ranges_m
            .extend(r.ranges_m.iter().map(|&d| d as f32));
    }
}
