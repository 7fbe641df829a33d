//! [`BagSink`]: a run as a ROS 2 bag — the topics the bridge publishes, recorded into rosbag2's
//! MCAP storage (profile `ros2`, `ros2msg` schemas with their dependencies, CDR messages, the
//! `rosbag2` metadata record) and its `metadata.yaml`, which ROS 2's tools, `rosbags` and
//! Foxglove read.

use std::path::Path;

use quadsim_core::{
    DepthImageFrame, LogError, LogEvent, LogSink, Outcome, PointCloudFrame, StepRecord,
};
use quadsim_model::VehicleModel;

use crate::bag_file::BagFile;
use crate::bag_vehicle::BagVehicle;
use crate::frames::VehicleFrames;
use crate::messages;
use crate::msg::visualization_msgs::MarkerArray;

/// How a bag is written.
#[derive(Debug, Clone, PartialEq)]
pub struct BagOptions {
    /// The vehicle's namespace (its topics are `/<namespace>/odom`, …).
    pub namespace: String,
    /// The vehicle's frames.
    pub frames: VehicleFrames,
    /// `/clock`, `odom`, `pose`, `imu`, `/tf` and `rotor_speeds` per second of sim time (every
    /// physics step at most); images and clouds come at their sensors' rates, diagnostics at
    /// 10 Hz.
    pub state_rate_hz: f64,
    /// The IMU model's covariances, for a world with sensors ([`messages::imu_covariances`]).
    pub imu_covariances: Option<[crate::msg::Covariance3; 2]>,
}

impl Default for BagOptions {
    fn default() -> Self {
        Self {
            namespace: "quad".into(),
            frames: VehicleFrames::default(),
            state_rate_hz: 100.0,
            imu_covariances: None,
        }
    }
}

/// A run recorded as a ROS 2 bag: a folder with `metadata.yaml` and `<folder name>_0.mcap`.
/// Hand it to the run as a sink (e.g. `quadsim_experiments::FlightOptions::sink`); finishing
/// it writes the MCAP's summary and `metadata.yaml`.
pub struct BagSink {
    file: BagFile,
    vehicle: BagVehicle,
}

impl std::fmt::Debug for BagSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BagSink")
            .field("folder", &self.file.folder())
            .finish_non_exhaustive()
    }
}

/// Records `plant`'s obstacles into `file` (`/obstacles`, latched, at t = 0).
pub(crate) fn write_obstacles(
    file: &mut BagFile,
    plant: &quadsim_sim::PlantConfig,
    frames: &VehicleFrames,
) -> Result<(), LogError> {
    let topic = file.topic::<MarkerArray>("/obstacles".into(), true)?;
    let markers = messages::obstacle_markers(&plant.environment.obstacles, frames);
    file.write(topic, 0.0, &markers)
}

impl BagSink {
    /// Creates the bag folder `folder` (it must not hold a bag already) for a run of `model`
    /// of `plant` (its cameras, lidars, range finder and obstacles), at a physics step of
    /// `dt_s`; the obstacles are recorded at once (`/obstacles`, at t = 0).
    ///
    /// # Errors
    /// [`LogError::Io`] when the folder or its MCAP file cannot be made.
    pub fn create(
        folder: &Path,
        model: std::sync::Arc<VehicleModel>,
        plant: &quadsim_sim::PlantConfig,
        dt_s: f64,
        options: BagOptions,
    ) -> Result<Self, LogError> {
        let mut file = BagFile::create(folder)?;
        let frames = options.frames.clone();
        let vehicle = BagVehicle::new(&mut file, model, plant, dt_s, options)?;
        write_obstacles(&mut file, plant, &frames)?;
        Ok(Self { file, vehicle })
    }

    /// The bag's folder.
    pub fn folder(&self) -> &Path {
        self.file.folder()
    }
}

impl LogSink for BagSink {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        self.vehicle.record(&mut self.file, record)
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.vehicle.event(&mut self.file, event)
    }

    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        self.vehicle.outcome(&mut self.file, outcome)
    }

    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        self.vehicle.depth_image(&mut self.file, image)
    }

    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        self.vehicle.point_cloud(&mut self.file, cloud)
    }

    fn finish(&mut self) -> Result<(), LogError> {
        self.file.finish()
    }
}
