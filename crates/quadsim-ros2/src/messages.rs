//! quadsim's records as ROS messages: what the bridge publishes and a bag records, made in one
//! place.

use quadsim_core::{
    AppliedInput, DepthImageFrame, Outcome, PointCloudFrame, SensorMount, SensorRecord, StepRecord,
    VehicleState, telemetry_keys,
};
use quadsim_model::VehicleModel;

use crate::frames::VehicleFrames;
use crate::msg::diagnostic_msgs::{DiagnosticStatus, KeyValue};
use crate::msg::geometry_msgs::{Point, Pose, Quaternion, Transform, TransformStamped};
use crate::msg::sensor_msgs::{
    Bytes, CameraInfo, Image, Imu, PointCloud2, PointField, Projection, RegionOfInterest,
};
use crate::msg::std_msgs::{Float64MultiArray, Header};
use crate::msg::visualization_msgs::{ColorRgba, CompressedImage, Marker, MarkerArray};
use crate::msg::{Covariance3, Time, time_from_s};

/// The covariances of quadsim's IMU model's readings (gyroscope, accelerometer), from its noise:
/// on each axis the white noise of one sample, `N² f_s` (`N` the noise density, `f_s` the IMU's
/// sample rate), plus the turn-on bias's variance `σ_b²` (the bias's random walk, which grows
/// with time, is left out).
pub fn imu_covariances(
    sensing: &quadsim_sim::stack::Sensing,
    physics_rate_hz: f64,
) -> [Covariance3; 2] {
    let params = &sensing.sensors;
    let rate_hz = physics_rate_hz / params.imu_divider.max(1) as f64;
    let variance = |axis: &quadsim_sensors::AxisNoise| {
        let v = axis.noise_density * axis.noise_density * rate_hz
            + axis.turn_on_bias_sigma * axis.turn_on_bias_sigma;
        Covariance3::diagonal([v; 3])
    };
    [
        variance(&params.imu.gyroscope),
        variance(&params.imu.accelerometer),
    ]
}

/// The IMU's reading at `state`: quadsim's IMU model's latest (`sensors`, when the world has
/// sensors, with `covariances` from [`imu_covariances`]) or the truth (`specific_force_body`
/// from the velocity's change, covariances unknown). The orientation is the true one, its
/// covariance unknown.
pub fn imu(
    state: &VehicleState,
    sensors: Option<(&SensorRecord, &[Covariance3; 2])>,
    specific_force_body: nalgebra::Vector3<f64>,
    stamp: Time,
    frames: &VehicleFrames,
) -> Imu {
    let header = Header::new(stamp, &frames.base_link);
    match sensors {
        Some((s, [gyro, accel])) => Imu {
            header,
            orientation: Quaternion::from(state.attitude),
            orientation_covariance: Covariance3::unknown(),
            angular_velocity: s.gyro_rates_body.into(),
            angular_velocity_covariance: *gyro,
            linear_acceleration: s.accel_specific_force_body.into(),
            linear_acceleration_covariance: *accel,
        },
        None => Imu {
            header,
            orientation: Quaternion::from(state.attitude),
            orientation_covariance: Covariance3::unknown(),
            angular_velocity: state.rates_body.into(),
            angular_velocity_covariance: Covariance3::unknown(),
            linear_acceleration: specific_force_body.into(),
            linear_acceleration_covariance: Covariance3::unknown(),
        },
    }
}

/// Each rotor's speed, rad/s, from the thrust it applied (NaN for a rotor without a motor
/// model), as the `rotor_speeds` message.
pub fn rotor_speeds(model: &VehicleModel, applied: &AppliedInput) -> Float64MultiArray {
    let speeds = model
        .rotors()
        .iter()
        .zip(applied.rotor_thrusts_n.iter())
        .map(|(rotor, thrust)| {
            rotor
                .motor
                .as_ref()
                .map_or(f64::NAN, |m| m.speed_for(*thrust))
        })
        .collect();
    Float64MultiArray::vector("rotors", speeds)
}

/// A depth image (`32FC1`, in `<camera>_optical`, named as `frames` name the vehicle's parts)
/// and its camera info.
pub fn depth_image(image: &DepthImageFrame<'_>, frames: &VehicleFrames) -> (Image, CameraInfo) {
    let optical = frames.part(&format!("{}_optical", image.name));
    let stamp = time_from_s(image.time_s);
    let k = image.intrinsics;
    let mut data = Vec::with_capacity(image.depth_m.len() * 4);
    for d in image.depth_m {
        data.extend_from_slice(&d.to_le_bytes());
    }
    (
        Image {
            header: Header::new(stamp, &optical),
            height: k.height,
            width: k.width,
            encoding: "32FC1".into(),
            is_bigendian: 0,
            step: k.width * 4,
            data: Bytes(data),
        },
        CameraInfo {
            header: Header::new(stamp, &optical),
            height: k.height,
            width: k.width,
            distortion_model: "plumb_bob".into(),
            d: vec![0.0; 5],
            k: Covariance3(k.k()),
            r: Covariance3::diagonal([1.0; 3]),
            p: Projection(k.p()),
            binning_x: 0,
            binning_y: 0,
            roi: RegionOfInterest::default(),
        },
    )
}

/// A lidar scan (`x y z` as `f32`, in `base_link`).
pub fn point_cloud(cloud: &PointCloudFrame<'_>, frames: &VehicleFrames) -> PointCloud2 {
    let mut data = Vec::with_capacity(cloud.points_body.len() * 12);
    for p in cloud.points_body {
        for c in p {
            data.extend_from_slice(&c.to_le_bytes());
        }
    }
    let field = |name: &str, offset: u32| PointField {
        name: name.into(),
        offset,
        datatype: 7,
        count: 1,
    };
    let n = cloud.points_body.len() as u32;
    PointCloud2 {
        header: Header::new(time_from_s(cloud.time_s), &frames.base_link),
        height: 1,
        width: n,
        fields: vec![field("x", 0), field("y", 4), field("z", 8)],
        is_bigendian: false,
        point_step: 12,
        row_step: 12 * n,
        data: Bytes(data),
        is_dense: true,
    }
}

/// The static transforms of a sensor named `name` on `mount`: `base_link → name` and, for a
/// camera (`optical`), `name → name_optical` (REP 103's optical frame); added to `transforms`
/// unless there. Whether any was added.
pub fn add_sensor_frames(
    transforms: &mut Vec<TransformStamped>,
    name: &str,
    mount: &SensorMount,
    optical: bool,
    frames: &VehicleFrames,
) -> bool {
    let link = frames.part(name);
    if transforms.iter().any(|t| t.child_frame_id == link) {
        return false;
    }
    transforms.push(TransformStamped {
        header: Header::new(Time::ZERO, &frames.base_link),
        child_frame_id: link.clone(),
        transform: Transform {
            translation: mount.position_body.into(),
            rotation: Quaternion::from(mount.rotation_body),
        },
    });
    if optical {
        transforms.push(TransformStamped {
            header: Header::new(Time::ZERO, &link),
            child_frame_id: frames.part(&format!("{name}_optical")),
            transform: Transform {
                translation: nalgebra::Vector3::zeros().into(),
                rotation: Quaternion::from(quadsim_core::optical_to_link()),
            },
        });
    }
    true
}

fn kv(key: &str, value: String) -> KeyValue {
    KeyValue {
        key: key.to_string(),
        value,
    }
}

/// The run's status at `record`: `quadsim/run`, level 0 (OK), or 1 (WARN) with the error at or
/// beyond the funnel's bound; the position error and, with a funnel, each axis's margin
/// `B_i − |e_i|`, m.
pub fn run_status(record: &StepRecord<'_>, hardware_id: &str) -> DiagnosticStatus {
    let error = record.state.position_world - record.reference.position_world;
    let mut values = vec![kv("position_error_m", format!("{:.6}", error.norm()))];
    let mut outside = false;
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        if let Some(bound) = record.telemetry.get(telemetry_keys::FUNNEL_BOUND_M[i]) {
            let margin = bound - error[i].abs();
            outside |= margin <= 0.0;
            values.push(kv(
                &format!("funnel_margin_{axis}_m"),
                format!("{margin:.6}"),
            ));
        }
    }
    let (level, message) = if outside {
        (1, "the error is at or beyond the funnel's bound")
    } else {
        (0, "flying")
    };
    DiagnosticStatus {
        level,
        name: "quadsim/run".into(),
        message: message.into(),
        hardware_id: hardware_id.into(),
        values,
    }
}

/// A contact that began: `quadsim/contact`, level 1 (WARN).
pub fn contact_status(message: &str, hardware_id: &str) -> DiagnosticStatus {
    DiagnosticStatus {
        level: 1,
        name: "quadsim/contact".into(),
        message: message.into(),
        hardware_id: hardware_id.into(),
        values: Vec::new(),
    }
}

/// The run's outcome: `quadsim/outcome`, level 0 (OK) when completed, else 2 (ERROR), the
/// outcome's kind as the value `outcome`.
pub fn outcome_status(outcome: &Outcome, hardware_id: &str) -> DiagnosticStatus {
    DiagnosticStatus {
        level: if outcome.is_completed() { 0 } else { 2 },
        name: "quadsim/outcome".into(),
        message: outcome.to_string(),
        hardware_id: hardware_id.into(),
        values: vec![kv("outcome", outcome.kind().to_string())],
    }
}

/// When `outcome` happened, s (`None` for a completed run: at its end).
pub fn outcome_time_s(outcome: &Outcome) -> Option<f64> {
    outcome.time_s()
}

const OBSTACLE_COLOR: ColorRgba = ColorRgba {
    r: 0.55,
    g: 0.55,
    b: 0.6,
    a: 1.0,
};
const GROUND_COLOR: ColorRgba = ColorRgba {
    r: 0.3,
    g: 0.45,
    b: 0.3,
    a: 1.0,
};
/// Marker types.
const CUBE: i32 = 1;
const SPHERE: i32 = 2;
const CYLINDER: i32 = 3;
const TRIANGLE_LIST: i32 = 11;

fn marker_pose(iso: &nalgebra::Isometry3<f64>) -> Pose {
    Pose {
        position: iso.translation.vector.into(),
        orientation: Quaternion::from(iso.rotation),
    }
}

/// One marker of obstacle `name`, in `odom`, added to `markers` (its id its index).
fn push_marker(
    markers: &mut Vec<Marker>,
    name: &str,
    kind: i32,
    iso: &nalgebra::Isometry3<f64>,
    scale: [f64; 3],
    points: Vec<Point>,
    frames: &VehicleFrames,
) {
    let color = if name.is_empty() {
        GROUND_COLOR
    } else {
        OBSTACLE_COLOR
    };
    markers.push(Marker {
        header: Header::new(Time::ZERO, &frames.odom),
        ns: "obstacles".into(),
        id: markers.len() as i32,
        kind,
        action: 0,
        pose: marker_pose(iso),
        scale: nalgebra::Vector3::from(scale).into(),
        color,
        lifetime: Default::default(),
        frame_locked: false,
        points,
        colors: Vec::new(),
        texture_resource: String::new(),
        texture: CompressedImage {
            header: Header::new(Time::ZERO, ""),
            format: String::new(),
            data: Bytes::default(),
        },
        uv_coordinates: Vec::new(),
        text: name.to_string(),
        mesh_resource: String::new(),
        mesh_file: Default::default(),
        mesh_use_embedded_materials: false,
    });
}

/// The world's obstacles as markers in `odom` (namespace `obstacles`, the obstacle's name as
/// each marker's `text`): a box as a `CUBE`, a sphere a `SPHERE`, a
/// cylinder a `CYLINDER` (axis z, as quadsim's), a capsule a cylinder and two spheres, a mesh a
/// `TRIANGLE_LIST`, the ground a thin 200 m square.
pub fn obstacle_markers(
    obstacles: &[quadsim_core::Obstacle],
    frames: &VehicleFrames,
) -> MarkerArray {
    use quadsim_core::{ObstacleShape, Primitive};
    let mut markers = Vec::new();
    for o in obstacles {
        let (name, iso) = (o.name.as_str(), &o.pose_world);
        let mut add = |kind, iso: &nalgebra::Isometry3<f64>, scale, points| {
            push_marker(&mut markers, name, kind, iso, scale, points, frames);
        };
        match &o.shape {
            ObstacleShape::Ground => {
                let ground = nalgebra::Translation3::new(0.0, 0.0, -0.01) * iso;
                push_marker(
                    &mut markers,
                    "",
                    CUBE,
                    &ground,
                    [200.0, 200.0, 0.02],
                    Vec::new(),
                    frames,
                );
            }
            ObstacleShape::Primitive(Primitive::Box { half_extents: h }) => {
                add(CUBE, iso, [2.0 * h[0], 2.0 * h[1], 2.0 * h[2]], Vec::new());
            }
            ObstacleShape::Primitive(Primitive::Sphere { radius: r }) => {
                add(SPHERE, iso, [2.0 * r; 3], Vec::new());
            }
            ObstacleShape::Primitive(Primitive::Cylinder {
                radius: r,
                half_length: h,
            }) => add(CYLINDER, iso, [2.0 * r, 2.0 * r, 2.0 * h], Vec::new()),
            ObstacleShape::Primitive(Primitive::Capsule {
                radius: r,
                half_length: h,
            }) => {
                add(CYLINDER, iso, [2.0 * r, 2.0 * r, 2.0 * h], Vec::new());
                for z in [*h, -h] {
                    let cap = iso * nalgebra::Translation3::new(0.0, 0.0, z);
                    add(SPHERE, &cap, [2.0 * r; 3], Vec::new());
                }
            }
            ObstacleShape::TriMesh {
                vertices,
                triangles,
            } => {
                let points = triangles
                    .iter()
                    .flat_map(|t| t.iter().map(|&i| vertices[i as usize]))
                    .map(|v| nalgebra::Vector3::from(v).into())
                    .collect();
                add(TRIANGLE_LIST, iso, [1.0; 3], points);
            }
        }
    }
    MarkerArray { markers }
}

/// The frame of the range finder's beam `i`: `range_<i>`.
pub fn range_frame(i: usize) -> String {
    format!("range_{i}")
}

/// The static transforms `base_link → range_<i>` of the range finder's beams: each frame's x
/// axis along its beam (REP's `sensor_msgs/Range` convention), at the centre of mass where
/// quadsim casts from.
pub fn range_frames(
    range_finder: &quadsim_sim::RangeFinder,
    frames: &VehicleFrames,
) -> Vec<TransformStamped> {
    range_finder
        .directions_body
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let x = nalgebra::Vector3::x();
            let rotation = nalgebra::UnitQuaternion::rotation_between(&x, d).unwrap_or_else(|| {
                // Straight back: half a turn about z.
                nalgebra::UnitQuaternion::from_axis_angle(
                    &nalgebra::Vector3::z_axis(),
                    std::f64::consts::PI,
                )
            });
            TransformStamped {
                header: Header::new(Time::ZERO, &frames.base_link),
                child_frame_id: frames.part(&range_frame(i)),
                transform: Transform {
                    translation: nalgebra::Vector3::zeros().into(),
                    rotation: Quaternion::from(rotation),
                },
            }
        })
        .collect()
}

/// Beam `i`'s reading at `stamp`: the true range, `+inf` at or beyond `max_range_m` (nothing
/// within range, REP 117), in the beam's frame as `frames` name it.
pub fn range(
    i: usize,
    range_m: f64,
    max_range_m: f64,
    stamp: Time,
    frames: &VehicleFrames,
) -> crate::msg::sensor_msgs::Range {
    crate::msg::sensor_msgs::Range {
        header: Header::new(stamp, &frames.part(&range_frame(i))),
        radiation_type: 1,
        field_of_view: 0.0,
        min_range: 0.0,
        max_range: max_range_m as f32,
        range: if range_m >= max_range_m {
            f32::INFINITY
        } else {
            range_m as f32
        },
        variance: 0.0,
    }
}
