//! [`SwarmBag`]: a swarm's run as one ROS 2 bag, every vehicle under its namespace.

use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use quadsim_core::{
    DepthImageFrame, LogError, LogEvent, LogSink, Outcome, PointCloudFrame, StepRecord,
};
use quadsim_model::VehicleModel;

use crate::bag::{BagOptions, write_obstacles};
use crate::bag_file::BagFile;
use crate::bag_vehicle::BagVehicle;
use crate::frames::VehicleFrames;

/// One vehicle of a [`SwarmBag`]: its name (its namespace), model, plant and physics step.
#[derive(Debug, Clone)]
pub struct SwarmBagVehicle<'a> {
    /// The vehicle's name: its topics are `/<name>/odom`, …, its body frame `<name>/base_link`.
    pub name: &'a str,
    /// Its model (rotor speeds from thrusts).
    pub model: Arc<VehicleModel>,
    /// Its plant (cameras, lidars, range finder; the first vehicle's obstacles are recorded).
    pub plant: &'a quadsim_sim::PlantConfig,
    /// Its physics step, s.
    pub dt_s: f64,
    /// Its IMU model's covariances, for a vehicle with sensors.
    pub imu_covariances: Option<[crate::msg::Covariance3; 2]>,
}

struct Shared {
    file: BagFile,
    vehicles: Vec<(BagVehicle, bool)>,
}

/// A swarm's run as one ROS 2 bag (rosbag2's MCAP storage and `metadata.yaml`, as
/// [`crate::BagSink`] writes one vehicle's): every vehicle's topics under its name
/// (`/q0/odom`, `/q0/imu`, `/q0/diagnostics`, …), its frames `q0/base_link` under the shared
/// `odom` in the one `/tf` and `/tf_static`, one `/clock` (once per time, from the first
/// vehicle still flying),
/// the obstacles once. Each vehicle records through its own [`SwarmBagSink`]
/// ([`SwarmBag::sinks`]); the bag is finished with the last vehicle's sink, or when dropped.
pub struct SwarmBag {
    shared: RefCell<Shared>,
    folder: PathBuf,
}

impl std::fmt::Debug for SwarmBag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmBag")
            .field("folder", &self.folder)
            .finish_non_exhaustive()
    }
}

impl SwarmBag {
    /// Creates the bag folder `folder` for `vehicles`, their state topics at `state_rate_hz`
    /// of sim time; the obstacles are recorded at once.
    ///
    /// # Errors
    /// [`LogError::Io`] when the folder or its MCAP file cannot be made.
    pub fn create(
        folder: &Path,
        vehicles: &[SwarmBagVehicle<'_>],
        state_rate_hz: f64,
    ) -> Result<Self, LogError> {
        let mut file = BagFile::create(folder)?;
        let mut logs = Vec::with_capacity(vehicles.len());
        for v in vehicles {
            let options = BagOptions {
                namespace: v.name.to_string(),
                frames: VehicleFrames::of_vehicle(v.name),
                state_rate_hz,
                imu_covariances: v.imu_covariances,
            };
            let log = BagVehicle::new(&mut file, v.model.clone(), v.plant, v.dt_s, options)?;
            logs.push((log, false));
        }
        if let Some(first) = vehicles.first() {
            write_obstacles(&mut file, first.plant, &VehicleFrames::default())?;
        }
        Ok(Self {
            shared: RefCell::new(Shared {
                file,
                vehicles: logs,
            }),
            folder: folder.to_path_buf(),
        })
    }

    /// The bag's folder.
    pub fn folder(&self) -> &Path {
        &self.folder
    }

    /// One sink per vehicle, in the order given to [`SwarmBag::create`].
    pub fn sinks(&self) -> Vec<SwarmBagSink<'_>> {
        (0..self.shared.borrow().vehicles.len())
            .map(|index| SwarmBagSink { bag: self, index })
            .collect()
    }

    /// Writes the summary and `metadata.yaml` (once; later calls do nothing).
    pub fn finish(&self) -> Result<(), LogError> {
        self.shared.borrow_mut().file.finish()
    }

    fn with<T>(&self, index: usize, f: impl FnOnce(&mut BagVehicle, &mut BagFile) -> T) -> T {
        let mut shared = self.shared.borrow_mut();
        let Shared { file, vehicles } = &mut *shared;
        f(&mut vehicles[index].0, file)
    }
}

impl Drop for SwarmBag {
    fn drop(&mut self) {
        let _ = self.shared.get_mut().file.finish();
    }
}

/// One vehicle's [`LogSink`] into a [`SwarmBag`].
pub struct SwarmBagSink<'a> {
    bag: &'a SwarmBag,
    index: usize,
}

impl std::fmt::Debug for SwarmBagSink<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmBagSink")
            .field("index", &self.index)
            .finish_non_exhaustive()
    }
}

impl LogSink for SwarmBagSink<'_> {
    fn record(&mut self, record: &StepRecord<'_>) -> Result<(), LogError> {
        self.bag.with(self.index, |v, file| v.record(file, record))
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.bag.with(self.index, |v, file| v.event(file, event))
    }

    fn outcome(&mut self, outcome: &Outcome) -> Result<(), LogError> {
        self.bag
            .with(self.index, |v, file| v.outcome(file, outcome))
    }

    fn depth_image(&mut self, image: &DepthImageFrame<'_>) -> Result<(), LogError> {
        self.bag
            .with(self.index, |v, file| v.depth_image(file, image))
    }

    fn point_cloud(&mut self, cloud: &PointCloudFrame<'_>) -> Result<(), LogError> {
        self.bag
            .with(self.index, |v, file| v.point_cloud(file, cloud))
    }

    /// This vehicle is done; the bag is finished with the last vehicle's.
    fn finish(&mut self) -> Result<(), LogError> {
        let mut shared = self.bag.shared.borrow_mut();
        shared.vehicles[self.index].1 = true;
        if shared.vehicles.iter().all(|(_, done)| *done) {
            shared.file.finish()?;
        }
        Ok(())
    }
}
