//! What encoding a logged step costs on the simulating thread: the six data messages of one
//! step of quadsim's MCAP log at the control rate (`/tf` with the body's pose, `/vehicle/state`,
//! `/reference`, `/tracking_error`, `/control`, `/disturbance`, as a funnel run fills them),
//! protobuf-encoded into one buffer, as `McapSink` does before handing the bytes to the writer.
//! Criterion reports the time of 1 000 steps (throughput: steps).

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use foxglove::Encode;
use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3};
use quadsim_mcap::messages::Vec3;
use quadsim_mcap::{
    ControlMsg, DisturbanceMsg, ReferenceMsg, StateMsg, TfMsg, TrackingErrorMsg, TrueVsEstimated,
};

const STEPS: usize = 1_000;

fn v(t: f32, k: f32) -> Vec3 {
    Vec3 {
        x: (t * k).sin(),
        y: (t * k).cos() * 2.0,
        z: 9.0 - t * k,
    }
}

/// One step's messages at time `t`, s.
struct Step {
    tf: TfMsg,
    state: StateMsg,
    reference: ReferenceMsg,
    tracking_error: TrackingErrorMsg,
    control: ControlMsg,
    disturbance: DisturbanceMsg,
}

fn step(t: f32) -> Step {
    Step {
        tf: TfMsg(FrameTransforms {
            transforms: vec![FrameTransform {
                timestamp: Some(Timestamp::new(t as u32, (t.fract() * 1e9) as u32)),
                parent_frame_id: "world".into(),
                child_frame_id: "base_link".into(),
                translation: Some(Vector3 {
                    x: f64::from(t).sin(),
                    y: 2.0,
                    z: 9.0 - f64::from(t),
                }),
                rotation: Some(Quaternion {
                    x: 0.01,
                    y: -0.02,
                    z: f64::from(t) * 1e-3,
                    w: 0.999,
                }),
            }],
        }),
        state: StateMsg {
            position_world: v(t, 1.0),
            velocity_world: v(t, 2.0),
            attitude: quadsim_mcap::messages::Quat {
                x: 0.01,
                y: -0.02,
                z: t * 1e-3,
                w: 0.999,
            },
            rates_body: v(t, 3.0),
        },
        reference: ReferenceMsg {
            position_world: v(t, 1.1),
            velocity_world: v(t, 2.1),
            acceleration_world: v(t, 3.1),
            yaw_rad: 0.0,
            attitude_reference_rad: Some(v(t, 0.1)),
        },
        tracking_error: TrackingErrorMsg {
            error_m: v(t, 0.3),
            bound_m: Some(v(t, 0.01)),
            funnel_variable_rate: Some(v(t, 0.7)),
        },
        control: ControlMsg {
            thrust_n: 19.6 + t,
            torque_body: v(t, 0.2),
            rotor_thrusts_n: vec![4.9, 4.8 + t, 5.0, 4.9],
        },
        disturbance: DisturbanceMsg {
            force_world: v(t, 0.5),
            torque_body: v(t, 0.6),
            position: TrueVsEstimated {
                truth: v(t, 0.8),
                estimate: Some(v(t, 0.81)),
            },
            attitude: TrueVsEstimated {
                truth: v(t, 0.9),
                estimate: Some(v(t, 0.91)),
            },
        },
    }
}

fn encode(steps: &[Step], buf: &mut Vec<u8>) -> usize {
    buf.clear();
    for s in steps {
        s.tf.encode(buf).expect("encodes");
        s.state.encode(buf).expect("encodes");
        s.reference.encode(buf).expect("encodes");
        s.tracking_error.encode(buf).expect("encodes");
        s.control.encode(buf).expect("encodes");
        s.disturbance.encode(buf).expect("encodes");
    }
    buf.len()
}

fn log_encoding(c: &mut Criterion) {
    let steps: Vec<Step> = (0..STEPS).map(|i| step(i as f32 * 1e-3)).collect();
    let mut buf = Vec::with_capacity(1 << 20);
    let mut group = c.benchmark_group("log_encoding/six_data_messages");
    group.throughput(Throughput::Elements(STEPS as u64));
    group.bench_function("1000_steps", |b| {
        b.iter(|| black_box(encode(black_box(&steps), &mut buf)))
    });
    group.finish();
}

criterion_group!(benches, log_encoding);
criterion_main!(benches);
