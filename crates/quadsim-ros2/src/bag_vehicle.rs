//! [`BagVehicle`]: one vehicle's topics of a bag and what it writes there at each record — the
//! whole of a run's [`crate::BagSink`], one of a swarm's [`crate::SwarmBag`].

use quadsim_core::{DepthImageFrame, LogError, LogEvent, Outcome, PointCloudFrame, StepRecord};
use quadsim_model::VehicleModel;
use quadsim_sensors::ImuTruth;

use crate::bag::BagOptions;
use crate::bag_file::BagFile;
use crate::frames;
use crate::messages;
use crate::msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus};
use crate::msg::geometry_msgs::{PoseStamped, TransformStamped};
use crate::msg::nav_msgs::Odometry;
use crate::msg::rosgraph_msgs::Clock;
use crate::msg::sensor_msgs::{CameraInfo, Image, Imu, PointCloud2, Range};
use crate::msg::std_msgs::{Float64MultiArray, Header};
use crate::msg::tf2_msgs::TFMessage;
use crate::msg::time_from_s;

/// The first topic of one sensor (a camera's image, then its info; a lidar's cloud).
#[derive(Debug, Clone)]
struct SensorTopics {
    name: String,
    first: usize,
}

/// The vehicle's topics in the bag (indices into its [`BagFile`]).
#[derive(Debug, Clone, Copy)]
struct Topics {
    /// `/clock` (shared by a swarm's vehicles, recorded once per time).
    clock: usize,
    odom: usize,
    pose: usize,
    imu: usize,
    tf: usize,
    tf_static: usize,
    rotor_speeds: usize,
    diagnostics: usize,
}

/// One vehicle's topics and state in a bag.
pub(crate) struct BagVehicle {
    topics: Topics,
    cameras: Vec<SensorTopics>,
    lidars: Vec<SensorTopics>,
    /// The range finder's first topic, its range, its beams' frames (until recorded).
    ranges_first: Option<usize>,
    max_range_m: f64,
    range_frames: Vec<TransformStamped>,
    options: BagOptions,
    model: std::sync::Arc<VehicleModel>,
    imu: ImuTruth,
    /// Sim time of the next state record and the next diagnostics, s.
    next_state_s: f64,
    next_diagnostics_s: f64,
    static_transforms: Vec<TransformStamped>,
}

impl BagVehicle {
    /// Registers the topics of a vehicle of `model` flying `plant` (its cameras, lidars, range
    /// finder) at a physics step of `dt_s` in `file`, under `options`' namespace.
    pub(crate) fn new(
        file: &mut BagFile,
        model: std::sync::Arc<VehicleModel>,
        plant: &quadsim_sim::PlantConfig,
        dt_s: f64,
        options: BagOptions,
    ) -> Result<Self, LogError> {
        let ns = format!("/{}", options.namespace.trim_matches('/'));
        let topics = Topics {
            clock: file.topic::<Clock>("/clock".into(), false)?,
            odom: file.topic::<Odometry>(format!("{ns}/odom"), false)?,
            pose: file.topic::<PoseStamped>(format!("{ns}/pose"), false)?,
            imu: file.topic::<Imu>(format!("{ns}/imu"), false)?,
            tf: file.topic::<TFMessage>("/tf".into(), false)?,
            tf_static: file.topic::<TFMessage>("/tf_static".into(), true)?,
            rotor_speeds: file.topic::<Float64MultiArray>(format!("{ns}/rotor_speeds"), false)?,
            diagnostics: file.topic::<DiagnosticArray>(format!("{ns}/diagnostics"), false)?,
        };
        let mut vehicle = Self {
            topics,
            cameras: Vec::new(),
            lidars: Vec::new(),
            ranges_first: None,
            max_range_m: 0.0,
            range_frames: Vec::new(),
            imu: ImuTruth::new(dt_s),
            model,
            next_state_s: 0.0,
            next_diagnostics_s: 0.0,
            static_transforms: Vec::new(),
            options,
        };
        vehicle.add_sensor_topics(file, plant, &ns)?;
        Ok(vehicle)
    }

    /// The range finder's beams' topics, then each sensor's.
    fn add_sensor_topics(
        &mut self,
        file: &mut BagFile,
        plant: &quadsim_sim::PlantConfig,
        ns: &str,
    ) -> Result<(), LogError> {
        if let Some(r) = &plant.range_finder {
            self.max_range_m = r.max_range_m;
            for i in 0..r.directions_body.len() {
                let topic =
                    file.topic::<Range>(format!("{ns}/{}", messages::range_frame(i)), false)?;
                self.ranges_first.get_or_insert(topic);
            }
            self.range_frames = messages::range_frames(r, &self.options.frames);
        }
        for sensor in &plant.ray_sensors {
            let base = format!("{ns}/{}", sensor.name);
            let first = match sensor.kind {
                quadsim_sim::plant::RaySensorKind::DepthCamera(_) => {
                    let first = file.topic::<Image>(format!("{base}/depth"), false)?;
                    file.topic::<CameraInfo>(format!("{base}/camera_info"), false)?;
                    first
                }
                quadsim_sim::plant::RaySensorKind::Lidar(_) => {
                    file.topic::<PointCloud2>(format!("{base}/points"), false)?
                }
            };
            let topics = SensorTopics {
                name: sensor.name.clone(),
                first,
            };
            match sensor.kind {
                quadsim_sim::plant::RaySensorKind::DepthCamera(_) => self.cameras.push(topics),
                quadsim_sim::plant::RaySensorKind::Lidar(_) => self.lidars.push(topics),
            }
        }
        Ok(())
    }

    fn write_state(&mut self, file: &mut BagFile, record: &StepRecord<'_>) -> Result<(), LogError> {
        let stamp = time_from_s(record.time_s);
        let f = &self.options.frames;
        let t = record.time_s;
        if file.clock_due(stamp.to_nanos()) {
            file.write(self.topics.clock, t, &Clock { clock: stamp })?;
        }
        file.write(
            self.topics.odom,
            t,
            &frames::odometry(record.state, stamp, f),
        )?;
        file.write(
            self.topics.pose,
            t,
            &frames::pose_stamped(record.state, stamp, f),
        )?;
        let imu = messages::imu(
            record.state,
            record.sensors.zip(self.options.imu_covariances.as_ref()),
            self.imu.specific_force_body(record.state),
            stamp,
            f,
        );
        file.write(self.topics.imu, t, &imu)?;
        let tf = TFMessage {
            transforms: vec![frames::odom_to_base_link(record.state, stamp, f)],
        };
        file.write(self.topics.tf, t, &tf)?;
        let speeds = messages::rotor_speeds(&self.model, record.applied);
        file.write(self.topics.rotor_speeds, t, &speeds)?;
        let Some(first) = self.ranges_first else {
            return Ok(());
        };
        if !self.range_frames.is_empty() {
            self.static_transforms.append(&mut self.range_frames);
            let message = TFMessage {
                transforms: self.static_transforms.clone(),
            };
            file.write(self.topics.tf_static, t, &message)?;
        }
        for (i, r) in record.ranges_m.iter().enumerate() {
            let message = messages::range(i, *r, self.max_range_m, stamp, &self.options.frames);
            file.write(first + i, t, &message)?;
        }
        Ok(())
    }

    fn diagnostics(
        &self,
        file: &mut BagFile,
        time_s: f64,
        status: DiagnosticStatus,
    ) -> Result<(), LogError> {
        let message = DiagnosticArray {
            header: Header::new(time_from_s(time_s), ""),
            status: vec![status],
        };
        file.write(self.topics.diagnostics, time_s, &message)
    }

    fn add_static(
        &mut self,
        file: &mut BagFile,
        name: &str,
        mount: &quadsim_core::SensorMount,
        optical: bool,
        time_s: f64,
    ) -> Result<(), LogError> {
        let f = &self.options.frames;
        if messages::add_sensor_frames(&mut self.static_transforms, name, mount, optical, f) {
            let message = TFMessage {
                transforms: self.static_transforms.clone(),
            };
            file.write(self.topics.tf_static, time_s, &message)?;
        }
        Ok(())
    }

    /// Takes a record: the state topics at the state rate, diagnostics at 10 Hz.
    pub(crate) fn record(
        &mut self,
        file: &mut BagFile,
        record: &StepRecord<'_>,
    ) -> Result<(), LogError> {
        if record.time_s + 1e-9 >= self.next_state_s {
            self.next_state_s = record.time_s + 1.0 / self.options.state_rate_hz;
            self.write_state(file, record)?;
        }
        self.imu.observe(record.state);
        if record.time_s + 1e-9 >= self.next_diagnostics_s {
            self.next_diagnostics_s = record.time_s + 0.1;
            let status = messages::run_status(record, &self.model.name);
            self.diagnostics(file, record.time_s, status)?;
        }
        Ok(())
    }

    /// Takes an event: a contact goes to diagnostics.
    pub(crate) fn event(
        &mut self,
        file: &mut BagFile,
        event: &LogEvent<'_>,
    ) -> Result<(), LogError> {
        if event.kind != "contact" {
            return Ok(());
        }
        let status = messages::contact_status(event.message, &self.model.name);
        self.diagnostics(file, event.time_s, status)
    }

    /// Takes the outcome, to diagnostics.
    pub(crate) fn outcome(
        &mut self,
        file: &mut BagFile,
        outcome: &Outcome,
    ) -> Result<(), LogError> {
        let time_s = messages::outcome_time_s(outcome).unwrap_or(file.last_ns as f64 * 1e-9);
        let status = messages::outcome_status(outcome, &self.model.name);
        self.diagnostics(file, time_s, status)
    }

    /// Takes a depth image and its camera info (the camera's frames onto `/tf_static` first).
    pub(crate) fn depth_image(
        &mut self,
        file: &mut BagFile,
        image: &DepthImageFrame<'_>,
    ) -> Result<(), LogError> {
        let Some(first) = self
            .cameras
            .iter()
            .find(|c| c.name == image.name)
            .map(|c| c.first)
        else {
            return Ok(());
        };
        self.add_static(file, image.name, image.mount, true, image.time_s)?;
        let (message, info) = messages::depth_image(image, &self.options.frames);
        file.write(first, image.time_s, &message)?;
        file.write(first + 1, image.time_s, &info)
    }

    /// Takes a lidar scan (the lidar's frame onto `/tf_static` first).
    pub(crate) fn point_cloud(
        &mut self,
        file: &mut BagFile,
        cloud: &PointCloudFrame<'_>,
    ) -> Result<(), LogError> {
        let Some(first) = self
            .lidars
            .iter()
            .find(|l| l.name == cloud.name)
            .map(|l| l.first)
        else {
            return Ok(());
        };
        self.add_static(file, cloud.name, cloud.mount, false, cloud.time_s)?;
        let message = messages::point_cloud(cloud, &self.options.frames);
        file.write(first, cloud.time_s, &message)
    }
}
