//! [`SwarmMcap`]: a swarm written as one MCAP file, every vehicle under its own name.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use quadsim_core::{LogError, LogEvent, LogSink, StepRecord};

use crate::channels::{self, ChannelSpec};
use crate::naming::Naming;
use crate::options::{McapOptions, RunInfo};
use crate::output::{Output, write_error};
use crate::registry::Registry;
use crate::tee::MessageTee;
use crate::vehicle_log::VehicleLog;
use crate::writer::{McapWriter, create_mcap, metadata};

/// The metadata record of vehicle `name`'s run (its controller, vehicle, rates).
pub fn vehicle_metadata_name(name: &str) -> String {
    format!("quadsim.vehicle.{name}")
}

/// The summary metadata record of vehicle `name` (outcome, records, largest error).
pub fn vehicle_summary_name(name: &str) -> String {
    format!("quadsim.summary.{name}")
}

struct Vehicle {
    name: String,
    log: VehicleLog,
    finished: bool,
}

struct Shared<W: Write + Seek + Send + 'static> {
    out: Output<W>,
    vehicles: Vec<Vehicle>,
}

impl<W: Write + Seek + Send + 'static> Shared<W> {
    /// Writes every vehicle's summary and the swarm's, the index and the footer.
    fn finish(&mut self) -> Result<(), LogError> {
        let mut outcomes = Vec::with_capacity(self.vehicles.len());
        let mut records = 0u64;
        let mut summaries = Vec::with_capacity(self.vehicles.len() + 1);
        for v in &self.vehicles {
            let summary = v.log.summary();
            outcomes.push(format!("{}: {}", v.name, summary["outcome"]));
            records += summary["records"].parse::<u64>().unwrap_or(0);
            summaries.push(metadata(&vehicle_summary_name(&v.name), summary));
        }
        let swarm: BTreeMap<String, String> = [
            ("outcome", outcomes.join("; ")),
            ("records", records.to_string()),
            ("vehicles", self.vehicles.len().to_string()),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
        summaries.push(metadata("quadsim.summary", swarm));
        let Some(mut inner) = self.out.writer.finish(summaries)? else {
            return Ok(());
        };
        inner.flush().map_err(|source| LogError::Io {
            path: self.out.path.clone(),
            source,
        })
    }
}

/// A swarm's run as one MCAP file that Foxglove opens: every vehicle's channels under its name
/// (`/q0/vehicle/state`, `/q0/scene/vehicle`, …), its frames too (`world` → `q0/base_link` →
/// `q0/rotor_0`, all in the one `/tf`), the obstacles once in `/scene/world`; a `quadsim`
/// metadata record for the world (`vehicles`: the names, comma-separated), a
/// `quadsim.vehicle.<name>` record per vehicle and, when finished, `quadsim.summary.<name>`
/// per vehicle and `quadsim.summary` for the swarm. `docs/foxglove-layout-swarm.json` shows it.
///
/// Each vehicle records through its own [`SwarmVehicleSink`] ([`SwarmMcap::sinks`]), a
/// [`LogSink`] like any other; the file is finished when every vehicle's sink has finished, or
/// by [`SwarmMcap::finish`], or when it is dropped — valid whatever the outcome.
pub struct SwarmMcap<W: Write + Seek + Send + 'static> {
    shared: RefCell<Shared<W>>,
    specs: Vec<ChannelSpec>,
    path: PathBuf,
    /// `/scene/world` and the obstacles it holds (for a tee set later).
    obstacles: (crate::output::Channel, foxglove::messages::SceneUpdate),
}

impl<W: Write + Seek + Send + 'static> std::fmt::Debug for SwarmMcap<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmMcap")
            .field("path", &self.path)
            .finish()
    }
}

impl SwarmMcap<BufWriter<File>> {
    /// Creates `path` for the swarm of `world` (its name, file, obstacles) and `vehicles` (each
    /// vehicle's name and run), and writes the header, channels, metadata and static scenes.
    pub fn create(
        path: &Path,
        world: &RunInfo,
        vehicles: &[(String, RunInfo)],
        options: McapOptions,
    ) -> Result<Self, LogError> {
        let file = File::create(path).map_err(|source| LogError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let writer = BufWriter::with_capacity(1 << 20, file);
        Self::new(writer, path, world, vehicles, options)
    }
}

impl<W: Write + Seek + Send + 'static> SwarmMcap<W> {
    /// Starts the swarm's log on `writer` (see [`SwarmMcap::create`]); `path` names it in errors.
    pub fn new(
        writer: W,
        path: &Path,
        world: &RunInfo,
        vehicles: &[(String, RunInfo)],
        options: McapOptions,
    ) -> Result<Self, LogError> {
        let io = |e: mcap::McapError| write_error(path, e);
        let mut w = create_mcap(writer, path, &options)?;
        let mut registry = Registry::default();
        let obstacles = registry.channel(&mut w, path, channels::SCENE_WORLD)?;
        let mut logs = Vec::with_capacity(vehicles.len());
        for (name, info) in vehicles {
            let naming = Naming::under(name);
            let log = VehicleLog::new(&mut w, &mut registry, path, info, &options, naming)?;
            logs.push(log);
        }
        let mut world_metadata = world.metadata();
        let names: Vec<&str> = vehicles.iter().map(|(n, _)| n.as_str()).collect();
        world_metadata.insert("vehicles".into(), names.join(","));
        w.write_metadata(&metadata("quadsim", world_metadata))
            .map_err(io)?;
        for (name, info) in vehicles {
            w.write_metadata(&metadata(&vehicle_metadata_name(name), info.metadata()))
                .map_err(io)?;
        }
        let mut out = Output::new(McapWriter::start(w, path.to_path_buf(), &options), path);
        let obstacle_scene = crate::scene::obstacle_scene(&world.obstacles);
        out.put(obstacles, 0.0, &obstacle_scene)?;
        for log in &logs {
            log.write_static_scene(&mut out, 0.0)?;
        }
        let vehicles = logs
            .into_iter()
            .zip(vehicles)
            .map(|(log, (name, _))| Vehicle {
                name: name.clone(),
                log,
                finished: false,
            })
            .collect();
        Ok(Self {
            shared: RefCell::new(Shared { out, vehicles }),
            specs: registry.specs,
            path: path.to_path_buf(),
            obstacles: (obstacles, obstacle_scene),
        })
    }

    /// One sink per vehicle, in the order the swarm was created with: vehicle `i` records into
    /// `sinks()[i]` (as `Swarm::step_recorded` asks).
    pub fn sinks(&self) -> Vec<SwarmVehicleSink<'_, W>> {
        (0..self.shared.borrow().vehicles.len())
            .map(|index| SwarmVehicleSink { log: self, index })
            .collect()
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Hands every message written from now on to `tee` as well (the live view); the tee is
    /// told the channels first, then handed the static scenes the file already holds.
    pub fn set_tee(&self, mut tee: Box<dyn MessageTee>) {
        tee.channels(&self.specs);
        let mut shared = self.shared.borrow_mut();
        let Shared { out, vehicles } = &mut *shared;
        out.tee = Some(tee);
        let (channel, scene) = &self.obstacles;
        out.tee_only(*channel, 0.0, scene);
        for v in vehicles.iter() {
            v.log.tee_static_scene(out);
        }
    }

    /// Writes the summaries, the index and the footer (once; later calls do nothing).
    pub fn finish(&self) -> Result<(), LogError> {
        self.shared.borrow_mut().finish()
    }

    /// Runs `f` on vehicle `index`'s log and the file.
    fn with<T>(&self, index: usize, f: impl FnOnce(&mut VehicleLog, &mut Output<W>) -> T) -> T {
        let mut shared = self.shared.borrow_mut();
        let Shared { out, vehicles } = &mut *shared;
        f(&mut vehicles[index].log, out)
    }
}

impl<W: Write + Seek + Send + 'static> Drop for SwarmMcap<W> {
    fn drop(&mut self) {
        let _ = self.shared.get_mut().finish();
    }
}

/// One vehicle's [`LogSink`] into a [`SwarmMcap`]: what it records goes under its name.
pub struct SwarmVehicleSink<'a, W: Write + Seek + Send + 'static> {
    log: &'a SwarmMcap<W>,
    index: usize,
}

impl<W: Write + Seek + Send + 'static> std::fmt::Debug for SwarmVehicleSink<'_, W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SwarmVehicleSink")
            .field("path", &self.log.path)
            .field("index", &self.index)
            .finish()
    }
}

impl<W: Write + Seek + Send + 'static> LogSink for SwarmVehicleSink<'_, W> {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.log.with(self.index, |v, out| v.record(out, r))
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.log.with(self.index, |v, out| v.event(out, event))
    }

    fn outcome(&mut self, outcome: &quadsim_core::Outcome) -> Result<(), LogError> {
        self.log.with(self.index, |v, _| v.outcome(outcome));
        Ok(())
    }

    fn depth_image(&mut self, image: &quadsim_core::DepthImageFrame<'_>) -> Result<(), LogError> {
        self.log
            .with(self.index, |v, out| v.depth_image(out, image))
    }

    fn point_cloud(&mut self, cloud: &quadsim_core::PointCloudFrame<'_>) -> Result<(), LogError> {
        self.log
            .with(self.index, |v, out| v.point_cloud(out, cloud))
    }

    /// This vehicle is done; the file is finished with the last vehicle's.
    fn finish(&mut self) -> Result<(), LogError> {
        let mut shared = self.log.shared.borrow_mut();
        shared.vehicles[self.index].finished = true;
        if shared.vehicles.iter().all(|v| v.finished) {
            shared.finish()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::sync::{Arc, Mutex};

    use super::*;

    /// The topics a tee was handed, in order.
    #[derive(Clone, Default)]
    struct Topics(Arc<Mutex<Vec<&'static str>>>);

    impl MessageTee for Topics {
        fn channels(&mut self, _: &[ChannelSpec]) {}
        fn message(&mut self, topic: &'static str, _: u64, _: &[u8]) {
            self.0.lock().unwrap().push(topic);
        }
    }

    fn info() -> RunInfo {
        RunInfo {
            physics_rate_hz: 1000.0,
            control_rate_hz: 500.0,
            duration_s: 1.0,
            reference_path_world: vec![[0.0; 3], [1.0, 0.0, 1.0]],
            rotor_positions_body: vec![[0.1, 0.0, 0.0], [-0.1, 0.0, 0.0]],
            ..RunInfo::default()
        }
    }

    #[test]
    fn a_late_tee_is_handed_the_static_scenes_the_file_already_holds() {
        let topics = Topics::default();
        let mut run = crate::McapSink::new(
            std::io::Cursor::new(Vec::new()),
            Path::new("run.mcap"),
            &info(),
            McapOptions::default(),
        )
        .unwrap();
        run.set_tee(Box::new(topics.clone()));
        assert_eq!(*topics.0.lock().unwrap(), ["/scene/world"]);

        let topics = Topics::default();
        let vehicles = [("q0".to_string(), info()), ("q1".to_string(), info())];
        let swarm = SwarmMcap::new(
            std::io::Cursor::new(Vec::new()),
            Path::new("run.mcap"),
            &info(),
            &vehicles,
            McapOptions::default(),
        )
        .unwrap();
        swarm.set_tee(Box::new(topics.clone()));
        assert_eq!(
            *topics.0.lock().unwrap(),
            ["/scene/world", "/q0/scene/world", "/q1/scene/world"]
        );
    }

    #[test]
    fn the_file_is_finished_with_the_last_vehicles_sink_and_names_every_vehicle() {
        let path =
            std::env::temp_dir().join(format!("quadsim-swarm-log-{}.mcap", std::process::id()));
        let vehicles = [("q0".to_string(), info()), ("q1".to_string(), info())];
        let swarm = SwarmMcap::create(&path, &info(), &vehicles, McapOptions::default()).unwrap();
        let mut sinks = swarm.sinks();
        let outcome = quadsim_core::Outcome::Completed;
        sinks[1].outcome(&outcome).unwrap();
        sinks[0].finish().unwrap();
        assert!(
            crate::McapLog::open(&path).unwrap().unfinished.is_some(),
            "q1 still flies"
        );
        sinks[1].finish().unwrap();
        let log = crate::McapLog::open(&path).unwrap();
        assert!(log.unfinished.is_none());
        assert_eq!(log.vehicles(), ["q0", "q1"]);
        assert_eq!(
            log.vehicle_outcome("q1"),
            Some(outcome.to_string().as_str())
        );
        assert!(log.vehicle_outcome("q0").unwrap().starts_with("unknown"));
        assert!(log.metadata.contains_key("quadsim.vehicle.q1"));
        assert!(log.channels.contains_key("/q1/vehicle/state"));
        drop(sinks);
        drop(swarm);
        std::fs::remove_file(&path).ok();
    }
}
