//! [`VehicleLog`]: one vehicle's channels and messages, written into a log's [`Output`] — the
//! whole of a run's [`crate::McapSink`], one of a swarm's [`crate::SwarmMcap`].

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

use foxglove::messages::{Log, PoseInFrame};
use quadsim_core::{EventLevel, FunnelWatch, LogError, LogEvent, StepRecord};

use crate::body_cloud::BodyCloud;
use crate::channels;
use crate::mapping::{self, DataMessages};
use crate::messages::TelemetryMsg;
use crate::naming::Naming;
use crate::options::{McapOptions, RunInfo};
use crate::output::{Channel, Output};
use crate::range_cloud::RangeCloud;
use crate::ray_images::DepthImageMsg;
use crate::registry::Registry;
use crate::scene::{self, VehicleScene};

struct Ids {
    tf: Channel,
    scene_world: Channel,
    scene_vehicle: Channel,
    log: Channel,
    state: Channel,
    reference: Channel,
    tracking_error: Channel,
    control: Channel,
    disturbance: Channel,
    ranges: Option<(Channel, Channel)>,
    estimator: Option<(Channel, Channel)>,
    reference_pose: Channel,
    telemetry: Channel,
    /// Per depth camera: its name, its image and calibration channels.
    cameras: Vec<(String, Channel, Channel)>,
    /// Per lidar: its name and its cloud's channel.
    lidars: Vec<(String, Channel)>,
}

/// Running figures for the summary metadata written at the end.
#[derive(Default)]
struct Tally {
    records: u64,
    last_time_s: f64,
    max_error_m: f64,
    outcome: Option<String>,
    events: u64,
}

/// Registers every channel of `info`'s run, named by `naming`.
fn register<W: Write + Seek>(
    w: &mut mcap::Writer<W>,
    registry: &mut Registry,
    path: &Path,
    info: &RunInfo,
    naming: &Naming,
) -> Result<Ids, LogError> {
    let mut channel = |w: &mut mcap::Writer<W>, spec: channels::ChannelSpec| {
        registry.channel(w, path, naming.channel(spec))
    };
    let mut ids = Ids {
        tf: channel(w, channels::TF)?,
        scene_world: channel(w, channels::SCENE_WORLD)?,
        scene_vehicle: channel(w, channels::SCENE_VEHICLE)?,
        log: channel(w, channels::LOG)?,
        reference_pose: channel(w, channels::REFERENCE_POSE)?,
        state: channel(w, channels::STATE)?,
        reference: channel(w, channels::REFERENCE)?,
        tracking_error: channel(w, channels::TRACKING_ERROR)?,
        control: channel(w, channels::CONTROL)?,
        disturbance: channel(w, channels::DISTURBANCE)?,
        ranges: if info.range_directions_body.is_empty() {
            None
        } else {
            Some((
                channel(w, channels::RANGES)?,
                channel(w, channels::RANGE_POINTS)?,
            ))
        },
        estimator: if info.has_estimator {
            Some((
                channel(w, channels::ESTIMATOR)?,
                channel(w, channels::SENSORS)?,
            ))
        } else {
            None
        },
        telemetry: channel(w, channels::TELEMETRY)?,
        cameras: Vec::new(),
        lidars: Vec::new(),
    };
    for sensor in &info.ray_sensors {
        if sensor.camera.is_some() {
            let image = channel(w, channels::depth_image(&sensor.name))?;
            let calibration = channel(w, channels::camera_calibration(&sensor.name))?;
            ids.cameras.push((sensor.name.clone(), image, calibration));
        } else {
            let cloud = channel(w, channels::lidar_points(&sensor.name))?;
            ids.lidars.push((sensor.name.clone(), cloud));
        }
    }
    Ok(ids)
}

/// One vehicle's channels and the messages it keeps and rewrites (nothing is allocated per
/// record).
pub(crate) struct VehicleLog {
    ids: Ids,
    /// `/scene/world`: the obstacles and the reference path in a run's log; the reference path
    /// alone under a swarm vehicle's name (the swarm draws the obstacles once).
    static_scene: foxglove::messages::SceneUpdate,
    naming: Naming,
    data_every: u64,
    /// `/scene/vehicle` and the reference pose every this many physics steps.
    scene_every: u64,
    /// `/controller/telemetry` every this many physics steps.
    telemetry_every: u64,
    messages: DataMessages,
    vehicle_scene: VehicleScene,
    reference_pose: PoseInFrame,
    range_cloud: RangeCloud,
    /// Per depth camera (in `ids.cameras`' order): its image and calibration, rewritten.
    camera_msgs: Vec<(DepthImageMsg, foxglove::messages::CameraCalibration)>,
    /// Per lidar (in `ids.lidars`' order): its cloud, rewritten.
    lidar_msgs: Vec<BodyCloud>,
    telemetry_msg: TelemetryMsg,
    rotor_frames_due: bool,
    funnel: FunnelWatch,
    tally: Tally,
}

impl VehicleLog {
    /// Registers the channels of `info`'s vehicle in `w` (the file `path`), named by `naming`.
    pub(crate) fn new<W: Write + Seek>(
        w: &mut mcap::Writer<W>,
        registry: &mut Registry,
        path: &Path,
        info: &RunInfo,
        options: &McapOptions,
        naming: Naming,
    ) -> Result<Self, LogError> {
        let ids = register(w, registry, path, info, &naming)?;
        let data_rate = options.data_rate_hz.unwrap_or(info.control_rate_hz);
        let every = |rate_hz: f64| {
            quadsim_core::PeriodSteps::of(rate_hz, 1.0 / info.physics_rate_hz).nearest()
        };
        let body_frame = naming.body();
        let optical = |name: &str| naming.frame(&crate::optical_frame(name));
        Ok(Self {
            ids,
            static_scene: if naming.is_plain() {
                scene::static_scene(info)
            } else {
                scene::reference_scene(info)
            },
            data_every: every(data_rate),
            scene_every: every(options.scene_rate_hz),
            telemetry_every: every(options.telemetry_rate_hz),
            messages: DataMessages::new(&info.rotor_positions_body, &info.ray_sensors, &naming),
            vehicle_scene: VehicleScene::new(
                info.vehicle_radius_m,
                &info.rotor_positions_body,
                &body_frame,
            ),
            reference_pose: scene::reference_pose(),
            range_cloud: RangeCloud::new(body_frame.clone(), &info.range_directions_body),
            camera_msgs: info
                .ray_sensors
                .iter()
                .filter_map(|s| {
                    let k = s.camera.as_ref()?;
                    Some((
                        DepthImageMsg::new(optical(&s.name), k),
                        crate::ray_images::calibration(optical(&s.name), k),
                    ))
                })
                .collect(),
            lidar_msgs: info
                .ray_sensors
                .iter()
                .filter(|s| s.camera.is_none())
                .map(|s| BodyCloud::new(body_frame.clone(), s.beams))
                .collect(),
            telemetry_msg: TelemetryMsg::default(),
            rotor_frames_due: true,
            funnel: FunnelWatch::new(),
            tally: Tally::default(),
            naming,
        })
    }

    /// Writes the static scene at `time_s`.
    pub(crate) fn write_static_scene<W: Write + Seek + Send + 'static>(
        &self,
        out: &mut Output<W>,
        time_s: f64,
    ) -> Result<(), LogError> {
        out.put(self.ids.scene_world, time_s, &self.static_scene)
    }

    /// Hands the static scene to the tee alone (a tee set after the file's start).
    pub(crate) fn tee_static_scene<W: Write + Seek + Send + 'static>(&self, out: &mut Output<W>) {
        out.tee_only(self.ids.scene_world, 0.0, &self.static_scene);
    }

    fn log<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        time_s: f64,
        level: EventLevel,
        kind: &str,
        message: &str,
    ) -> Result<(), LogError> {
        use foxglove::messages::log::Level;
        let log = Log {
            timestamp: Some(scene::timestamp(time_s)),
            level: match level {
                EventLevel::Info => Level::Info,
                EventLevel::Warning => Level::Warning,
                EventLevel::Error => Level::Error,
            } as i32,
            message: message.to_string(),
            name: self.naming.event(kind),
            file: String::new(),
            line: 0,
        };
        self.tally.events += 1;
        out.put(self.ids.log, time_s, &log)
    }

    /// Logs a warning on each axis whose error has just left the funnel.
    fn check_funnel<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        r: &StepRecord<'_>,
        b: [f64; 3],
    ) -> Result<(), LogError> {
        let e = mapping::position_error(r);
        let entered = self.funnel.update([e.x, e.y, e.z], b);
        for axis in (0..3).filter(|&axis| entered[axis]) {
            let name = ['x', 'y', 'z'][axis];
            let message = format!(
                "funnel violation: |e_{name}| = {:.4} m reached B_{name} = {:.4} m at t = {:.3} s",
                e[axis].abs(),
                b[axis],
                r.time_s
            );
            self.log(
                out,
                r.time_s,
                EventLevel::Warning,
                "funnel_violation",
                &message,
            )?;
        }
        Ok(())
    }

    /// The data channels of one record (with the rotor frames in `/tf` when they are due).
    fn write_data<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        r: &StepRecord<'_>,
        bound: Option<[f64; 3]>,
    ) -> Result<(), LogError> {
        let t = r.time_s;
        let rotors = std::mem::take(&mut self.rotor_frames_due);
        let m = &mut self.messages;
        out.put(self.ids.tf, t, m.tf(r, rotors))?;
        m.fill(r, bound);
        out.put(self.ids.state, t, &m.state)?;
        out.put(self.ids.reference, t, &m.reference)?;
        out.put(self.ids.tracking_error, t, &m.tracking_error)?;
        out.put(self.ids.control, t, &m.control)?;
        out.put(self.ids.disturbance, t, &m.disturbance)?;
        if let Some((ranges, points)) = self.ids.ranges {
            out.put(ranges, t, &m.ranges)?;
            let cloud = self
                .range_cloud
                .set(scene::timestamp(t), r.ranges_m.as_slice());
            out.put(points, t, cloud)?;
        }
        if let (Some((estimator, sensors)), Some(e), Some(s)) =
            (self.ids.estimator, r.estimate, r.sensors)
        {
            m.estimator = crate::messages::EstimatorMsg::of(e);
            out.put(estimator, t, &m.estimator)?;
            m.sensors = crate::messages::SensorsMsg::of(s);
            out.put(sensors, t, &m.sensors)?;
        }
        Ok(())
    }

    /// Takes one step's record (see [`quadsim_core::LogSink::record`]).
    pub(crate) fn record<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        r: &StepRecord<'_>,
    ) -> Result<(), LogError> {
        self.tally.records += 1;
        self.tally.last_time_s = r.time_s;
        let error_m = mapping::position_error(r).norm();
        self.tally.max_error_m = self.tally.max_error_m.max(error_m);
        let bound = self.messages.lookups.bound.get(r.telemetry);
        if let Some(b) = bound {
            self.check_funnel(out, r, b)?;
        }
        if r.step.is_multiple_of(self.scene_every) {
            let update = self
                .vehicle_scene
                .at(r.time_s, r.reference.position_world.into(), bound);
            out.put(self.ids.scene_vehicle, r.time_s, update)?;
            scene::set_reference_pose(&mut self.reference_pose, r);
            out.put(self.ids.reference_pose, r.time_s, &self.reference_pose)?;
            self.rotor_frames_due = true;
        }
        if r.step.is_multiple_of(self.telemetry_every) {
            self.telemetry_msg.fill_from(r.telemetry);
            out.put(self.ids.telemetry, r.time_s, &self.telemetry_msg)?;
        }
        if r.step.is_multiple_of(self.data_every) {
            self.write_data(out, r, bound)?;
        }
        Ok(())
    }

    /// Takes an event (see [`quadsim_core::LogSink::event`]).
    pub(crate) fn event<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        event: &LogEvent<'_>,
    ) -> Result<(), LogError> {
        self.log(out, event.time_s, event.level, event.kind, event.message)
    }

    /// Keeps the run's outcome for the summary.
    pub(crate) fn outcome(&mut self, outcome: &quadsim_core::Outcome) {
        self.tally.outcome = Some(outcome.to_string());
    }

    /// Takes a depth image (see [`quadsim_core::LogSink::depth_image`]).
    pub(crate) fn depth_image<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        image: &quadsim_core::DepthImageFrame<'_>,
    ) -> Result<(), LogError> {
        let Some(i) = self
            .ids
            .cameras
            .iter()
            .position(|(n, _, _)| n == image.name)
        else {
            return Ok(());
        };
        let (_, image_channel, calibration_channel) = self.ids.cameras[i];
        let stamp = scene::timestamp(image.time_s);
        let (msg, calibration) = &mut self.camera_msgs[i];
        msg.set(stamp, image);
        calibration.timestamp = Some(stamp);
        out.put(image_channel, image.time_s, &self.camera_msgs[i].0)?;
        out.put(calibration_channel, image.time_s, &self.camera_msgs[i].1)
    }

    /// Takes a lidar scan (see [`quadsim_core::LogSink::point_cloud`]).
    pub(crate) fn point_cloud<W: Write + Seek + Send + 'static>(
        &mut self,
        out: &mut Output<W>,
        cloud: &quadsim_core::PointCloudFrame<'_>,
    ) -> Result<(), LogError> {
        let Some(i) = self.ids.lidars.iter().position(|(n, _)| n == cloud.name) else {
            return Ok(());
        };
        let channel = self.ids.lidars[i].1;
        self.lidar_msgs[i].set(
            scene::timestamp(cloud.time_s),
            cloud.points_body.iter().copied(),
        );
        out.put(channel, cloud.time_s, &self.lidar_msgs[i])
    }

    /// The `quadsim.summary` metadata of the vehicle's run: outcome, records, time, largest
    /// error, events.
    pub(crate) fn summary(&self) -> BTreeMap<String, String> {
        [
            (
                "outcome",
                self.tally
                    .outcome
                    .clone()
                    .unwrap_or_else(|| "unknown: the run ended without an outcome".into()),
            ),
            ("records", self.tally.records.to_string()),
            ("sim_time_s", self.tally.last_time_s.to_string()),
            ("max_position_error_m", self.tally.max_error_m.to_string()),
            ("events", self.tally.events.to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }
}
