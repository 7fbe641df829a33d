//! What the figures are drawn from: a flight's time series and its obstacles, built from an
//! in-memory [`Recording`] or read back from an MCAP log.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use quadsim_core::telemetry_keys as key;
use quadsim_core::{Obstacle, ObstacleShape, Primitive};
use quadsim_log::Recording;
use quadsim_mcap::messages::Vec3;
use quadsim_mcap::views::{PoseView, SceneEntityView, SceneUpdateView, Xyz};
use quadsim_mcap::{
    ControlMsg, DisturbanceMsg, McapLog, ReadError, ReferenceMsg, StateMsg, TrackingErrorMsg,
    channels,
};

/// The shape of an obstacle as drawn: a box, an ellipsoid or an upright cylinder of these half
/// extents in its pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OutlineKind {
    /// A box.
    Box,
    /// An ellipsoid (a sphere).
    Ellipsoid,
    /// A cylinder along the pose's z.
    Cylinder,
}

/// An obstacle as the 3D figure draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    /// Name.
    pub name: String,
    /// Pose of the centre.
    pub pose_world: Isometry3<f64>,
    /// Half extents, m.
    pub half_extents: Vector3<f64>,
    /// Shape.
    pub kind: OutlineKind,
}

/// A flight, as the figures need it. Optional series are absent when the controller does not
/// report them (no funnel, no observers).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FlightSeries {
    /// Legend name (the world or the variant).
    pub name: String,
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Position, world frame, m.
    pub position: Vec<[f64; 3]>,
    /// Reference position, m.
    pub reference: Vec<[f64; 3]>,
    /// Roll, pitch, yaw, rad.
    pub rpy: Vec<[f64; 3]>,
    /// Attitude reference `r_Θ` (roll, pitch from the controller; yaw from the reference), rad.
    pub rpy_reference: Option<Vec<[f64; 3]>>,
    /// Tracking error `p − r`, m.
    pub error: Vec<[f64; 3]>,
    /// Funnel `B(t)`, m.
    pub bound: Option<Vec<[f64; 3]>>,
    /// Funnel variables' derivatives `ż`.
    pub funnel_rate: Option<Vec<[f64; 3]>>,
    /// True lumped disturbance `D_p`, m/s².
    pub d_position: Vec<[f64; 3]>,
    /// Its estimate.
    pub d_position_estimate: Option<Vec<[f64; 3]>>,
    /// True lumped disturbance `D_a`, rad/s².
    pub d_attitude: Vec<[f64; 3]>,
    /// Its estimate.
    pub d_attitude_estimate: Option<Vec<[f64; 3]>>,
    /// Collective thrust, N.
    pub thrust_n: Vec<f64>,
    /// Body torques, N·m.
    pub torque_nm: Vec<[f64; 3]>,
    /// Obstacles (the ground left out).
    pub obstacles: Vec<Outline>,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

fn fox(v: &Vec3) -> [f64; 3] {
    v.to_array()
}

/// Outlines of obstacles (the ground is left out: it would flatten the 3D view).
pub fn outlines(obstacles: &[Obstacle]) -> Vec<Outline> {
    let mut out = Vec::new();
    for o in obstacles {
        let (half, kind) = match &o.shape {
            ObstacleShape::Ground => continue,
            ObstacleShape::Primitive(Primitive::Box { half_extents: h }) => {
                (Vector3::new(h[0], h[1], h[2]), OutlineKind::Box)
            }
            ObstacleShape::Primitive(Primitive::Sphere { radius }) => {
                (Vector3::repeat(*radius), OutlineKind::Ellipsoid)
            }
            ObstacleShape::Primitive(Primitive::Cylinder {
                radius,
                half_length,
            }) => (
                Vector3::new(*radius, *radius, *half_length),
                OutlineKind::Cylinder,
            ),
            ObstacleShape::Primitive(Primitive::Capsule {
                radius,
                half_length,
            }) => (
                Vector3::new(*radius, *radius, half_length + radius),
                OutlineKind::Cylinder,
            ),
            ObstacleShape::TriMesh { vertices, .. } => {
                let mut lo = Vector3::repeat(f64::INFINITY);
                let mut hi = Vector3::repeat(f64::NEG_INFINITY);
                for v in vertices.iter() {
                    let p = Vector3::new(v[0], v[1], v[2]);
                    lo = lo.inf(&p);
                    hi = hi.sup(&p);
                }
                let centre = (lo + hi) / 2.0;
                out.push(Outline {
                    name: o.name.clone(),
                    pose_world: o.pose_world * Translation3::from(centre),
                    half_extents: (hi - lo) / 2.0,
                    kind: OutlineKind::Box,
                });
                continue;
            }
        };
        out.push(Outline {
            name: o.name.clone(),
            pose_world: o.pose_world,
            half_extents: half,
            kind,
        });
    }
    out
}

fn telemetry3(rec: &Recording, names: [&str; 3]) -> Option<Vec<[f64; 3]>> {
    let x = rec.telemetry(names[0])?;
    let y = rec.telemetry(names[1])?;
    let z = rec.telemetry(names[2])?;
    Some(
        x.iter()
            .zip(&y)
            .zip(&z)
            .map(|((a, b), c)| [*a, *b, *c])
            .collect(),
    )
}

impl FlightSeries {
    /// From an in-memory recording of a run among `obstacles`.
    pub fn from_recording(name: &str, rec: &Recording, obstacles: &[Obstacle]) -> Self {
        let rpy: Vec<[f64; 3]> = rec
            .attitude
            .iter()
            .map(|q| {
                let (r, p, y) = q.euler_angles();
                [r, p, y]
            })
            .collect();
        let rpy_reference = match (
            rec.telemetry(key::ATTITUDE_REFERENCE_RAD[0]),
            rec.telemetry(key::ATTITUDE_REFERENCE_RAD[1]),
        ) {
            (Some(phi), Some(theta)) => Some(
                phi.iter()
                    .zip(&theta)
                    .zip(&rec.reference_yaw_rad)
                    .map(|((a, b), c)| [*a, *b, *c])
                    .collect(),
            ),
            _ => None,
        };
        Self {
            name: name.to_string(),
            time_s: rec.time_s.clone(),
            position: rec.position_world.iter().map(arr).collect(),
            reference: rec.reference_position_world.iter().map(arr).collect(),
            rpy,
            rpy_reference,
            error: rec.position_error_world().map(|e| arr(&e)).collect(),
            bound: telemetry3(rec, key::FUNNEL_BOUND_M),
            funnel_rate: telemetry3(rec, key::FUNNEL_VARIABLE_RATE),
            d_position: rec.lumped_acceleration_world.iter().map(arr).collect(),
            d_position_estimate: telemetry3(rec, key::POSITION_DISTURBANCE_ESTIMATE),
            d_attitude: rec
                .lumped_angular_acceleration_body
                .iter()
                .map(arr)
                .collect(),
            d_attitude_estimate: telemetry3(rec, key::ATTITUDE_DISTURBANCE_ESTIMATE),
            thrust_n: rec.thrust_n.clone(),
            torque_nm: rec.torque_body.iter().map(arr).collect(),
            obstacles: Vec::new(),
        }
        .with_obstacles(outlines(obstacles))
    }

    fn with_obstacles(mut self, obstacles: Vec<Outline>) -> Self {
        self.obstacles = obstacles;
        self
    }

    /// Every series cut to the shortest one's length: a log cut short (a crash, a full disk)
    /// ends its channels at different records, and the figures index them together.
    fn cut_to_common_length(mut self) -> Self {
        let optional = [
            &self.rpy_reference,
            &self.bound,
            &self.funnel_rate,
            &self.d_position_estimate,
            &self.d_attitude_estimate,
        ];
        let n = [
            self.time_s.len(),
            self.position.len(),
            self.reference.len(),
            self.rpy.len(),
            self.error.len(),
            self.d_position.len(),
            self.d_attitude.len(),
            self.thrust_n.len(),
            self.torque_nm.len(),
        ]
        .into_iter()
        .chain(optional.iter().filter_map(|v| v.as_ref().map(Vec::len)))
        .min()
        .unwrap_or(0);
        self.time_s.truncate(n);
        for v in [
            &mut self.position,
            &mut self.reference,
            &mut self.rpy,
            &mut self.error,
            &mut self.d_position,
            &mut self.d_attitude,
            &mut self.torque_nm,
        ] {
            v.truncate(n);
        }
        self.thrust_n.truncate(n);
        for v in [
            &mut self.rpy_reference,
            &mut self.bound,
            &mut self.funnel_rate,
            &mut self.d_position_estimate,
            &mut self.d_attitude_estimate,
        ]
        .into_iter()
        .flatten()
        {
            v.truncate(n);
        }
        self
    }

    /// Read back from a quadsim MCAP log (its data channels and `/scene/world`).
    pub fn from_mcap(name: &str, log: &McapLog) -> Result<Self, ReadError> {
        Self::from_mcap_under(name, log, "")
    }

    /// Vehicle `vehicle` of a swarm's MCAP log (its channels `/<vehicle>/…`; the obstacles of
    /// the shared `/scene/world`), named `vehicle`.
    pub fn from_swarm_mcap(log: &McapLog, vehicle: &str) -> Result<Self, ReadError> {
        Self::from_mcap_under(vehicle, log, &format!("/{vehicle}"))
    }

    /// The data channels under `prefix` (`""`, or `/<vehicle>` in a swarm's log).
    fn from_mcap_under(name: &str, log: &McapLog, prefix: &str) -> Result<Self, ReadError> {
        let topic = |spec: channels::ChannelSpec| format!("{prefix}{}", spec.topic);
        let states: Vec<(u64, StateMsg)> = log.decode_timed(&topic(channels::STATE))?;
        let refs: Vec<ReferenceMsg> = log.decode(&topic(channels::REFERENCE))?;
        let errors: Vec<TrackingErrorMsg> = log.decode(&topic(channels::TRACKING_ERROR))?;
        let controls: Vec<ControlMsg> = log.decode(&topic(channels::CONTROL))?;
        let disturbances: Vec<DisturbanceMsg> = log.decode(&topic(channels::DISTURBANCE))?;
        let scenes: Vec<SceneUpdateView> = log.decode(channels::SCENE_WORLD.topic)?;
        let all3 = |v: &[Option<Vec3>]| -> Option<Vec<[f64; 3]>> {
            v.iter().map(|o| o.as_ref().map(fox)).collect()
        };
        let rpy_reference: Option<Vec<[f64; 3]>> = refs
            .iter()
            .map(|r| r.attitude_reference_rad.as_ref().map(fox))
            .collect();
        let obstacles = scenes
            .iter()
            .flat_map(|update| update.entities.iter())
            .flat_map(entity_outlines)
            .collect();
        let bounds: Vec<Option<Vec3>> = errors.iter().map(|e| e.bound_m).collect();
        let rates: Vec<Option<Vec3>> = errors.iter().map(|e| e.funnel_variable_rate).collect();
        let dp: Vec<Option<Vec3>> = disturbances.iter().map(|d| d.position.estimate).collect();
        let da: Vec<Option<Vec3>> = disturbances.iter().map(|d| d.attitude.estimate).collect();
        Ok(Self {
            name: name.to_string(),
            time_s: states.iter().map(|(t, _)| *t as f64 * 1e-9).collect(),
            position: states.iter().map(|(_, s)| fox(&s.position_world)).collect(),
            reference: refs.iter().map(|r| fox(&r.position_world)).collect(),
            rpy: states.iter().map(|(_, s)| s.attitude.rpy_rad()).collect(),
            rpy_reference,
            error: errors.iter().map(|e| fox(&e.error_m)).collect(),
            bound: all3(&bounds),
            funnel_rate: all3(&rates),
            d_position: disturbances
                .iter()
                .map(|d| fox(&d.position.truth))
                .collect(),
            d_position_estimate: all3(&dp),
            d_attitude: disturbances
                .iter()
                .map(|d| fox(&d.attitude.truth))
                .collect(),
            d_attitude_estimate: all3(&da),
            thrust_n: controls.iter().map(|c| f64::from(c.thrust_n)).collect(),
            torque_nm: controls.iter().map(|c| fox(&c.torque_body)).collect(),
            obstacles,
        }
        .cut_to_common_length())
    }
}

/// A Foxglove pose as an isometry.
fn isometry(p: &PoseView) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.position.x, p.position.y, p.position.z),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            p.orientation.w,
            p.orientation.x,
            p.orientation.y,
            p.orientation.z,
        )),
    )
}

/// The outlines of one entity of `/scene/world`: its boxes, cylinders, spheres (not a capsule's
/// end caps) and meshes (as their bounding boxes); none for the reference path and the ground.
fn entity_outlines(e: &SceneEntityView) -> Vec<Outline> {
    let name = e.id.to_string();
    if name == "reference_path" || name == "ground" {
        return Vec::new();
    }
    let half = |s: &Xyz| Vector3::new(s.x, s.y, s.z) / 2.0;
    let outline = |pose: &PoseView, size: &Xyz, kind| Outline {
        name: name.clone(),
        pose_world: isometry(pose),
        half_extents: half(size),
        kind,
    };
    let mut out = Vec::new();
    // The ground plane is drawn as a 200 m slab: not an obstacle outline.
    for c in e.cubes.iter().filter(|c| c.size.x < 100.0) {
        out.push(outline(&c.pose, &c.size, OutlineKind::Box));
    }
    if e.cylinders.is_empty() {
        for s in e.spheres.iter() {
            out.push(outline(&s.pose, &s.size, OutlineKind::Ellipsoid));
        }
    }
    for c in e.cylinders.iter() {
        out.push(outline(&c.pose, &c.size, OutlineKind::Cylinder));
    }
    for t in e.triangles.iter() {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in t.points.iter() {
            let v = Vector3::new(p.x, p.y, p.z);
            lo = lo.inf(&v);
            hi = hi.sup(&v);
        }
        out.push(Outline {
            name: name.clone(),
            pose_world: isometry(&t.pose) * Translation3::from((lo + hi) / 2.0),
            half_extents: (hi - lo) / 2.0,
            kind: OutlineKind::Box,
        });
    }
    out
}
