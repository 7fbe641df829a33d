//! What the vehicle sees: ray-cast sensors ([`DepthCamera`], [`Lidar`]) against the world's
//! obstacles ([`RayScene`]), each at its own rate, and the run's set of them ([`Vision`]).

mod camera;
mod lidar;
mod scene;

pub use camera::DepthCamera;
pub use lidar::Lidar;
pub use scene::RayScene;

use quadsim_core::{OutOfRange, PeriodSteps, SensorFrame, VehicleState};
use quadsim_sensors::{DepthCameraParams, LidarParams};

use crate::{Environment, SimError};

/// The images and scans the plant's cameras and lidars took at one physics step: handed to the
/// flight stack with the plant's truth ([`crate::PlantOutput::frames`]), and recorded by the
/// monitor.
#[derive(Debug, Clone, Copy)]
pub struct RayFrames<'a> {
    vision: Option<&'a Vision>,
    step: u64,
}

impl<'a> RayFrames<'a> {
    /// No frames (a run without cameras or lidars, or a step none of them is due).
    pub fn none() -> Self {
        Self {
            vision: None,
            step: 0,
        }
    }

    pub(crate) fn of(vision: Option<&'a Vision>, step: u64) -> Self {
        Self { vision, step }
    }

    /// Each image and scan taken at the step.
    pub fn iter(&self) -> impl Iterator<Item = SensorFrame<'a>> + 'a {
        let step = self.step;
        self.vision
            .into_iter()
            .flat_map(move |v| v.rendered_at(step))
    }
}

/// A ray-cast sensor of a run: its name (unique in the run) and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct RaySensor {
    /// The name (logs, Python's `sim.sensors[name]`).
    pub name: String,
    /// The sensor.
    pub kind: RaySensorKind,
}

/// What a [`RaySensor`] is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RaySensorKind {
    /// A depth camera.
    DepthCamera(DepthCameraParams),
    /// A lidar.
    Lidar(LidarParams),
}

/// One sensor of a run, rendered every `every` physics steps.
#[derive(Debug, Clone)]
enum Renderer {
    Camera(DepthCamera),
    Lidar(Lidar),
}

#[derive(Debug, Clone)]
struct Slot {
    name: String,
    every: u64,
    renderer: Renderer,
    /// The physics step of the latest render.
    rendered_at: Option<u64>,
}

/// The run's ray-cast sensors and the scene they see: each renders at the start of the physics
/// steps of its rate (step 0 first) from the true state, and its image is logged then.
#[derive(Debug, Clone)]
pub(crate) struct Vision {
    /// The plant's ray scene, shared with its range finder.
    scene: std::sync::Arc<RayScene>,
    slots: Vec<Slot>,
}

impl Vision {
    /// The sensors of `env` on a run stepped every `dt_s` (`None` without any), each with its
    /// first image taken at `t = 0` from `initial` (what an observation of the start shows).
    pub(crate) fn new(
        env: &Environment,
        scene: Option<&std::sync::Arc<RayScene>>,
        dt_s: f64,
        initial: &VehicleState,
    ) -> Result<Option<Self>, SimError> {
        let Some(scene) = scene.filter(|_| !env.ray_sensors.is_empty()) else {
            return Ok(None);
        };
        let scene = std::sync::Arc::clone(scene);
        let mut slots: Vec<Slot> = Vec::with_capacity(env.ray_sensors.len());
        for (i, sensor) in env.ray_sensors.iter().enumerate() {
            let field = format!("environment.ray_sensors[{i}]");
            if sensor.name.is_empty() || slots.iter().any(|s| s.name == sensor.name) {
                return Err(SimError::OutOfRange(OutOfRange::new(
                    format!("{field}.name"),
                    format!("{:?}", sensor.name),
                    "a name no other ray sensor of the run has",
                )));
            }
            let (renderer, rate_hz) = match &sensor.kind {
                RaySensorKind::DepthCamera(p) => (
                    Renderer::Camera(DepthCamera::new(p).map_err(|e| e.within(&field))?),
                    p.rate_hz,
                ),
                RaySensorKind::Lidar(p) => (
                    Renderer::Lidar(Lidar::new(p).map_err(|e| e.within(&field))?),
                    p.rate_hz,
                ),
            };
            slots.push(Slot {
                name: sensor.name.clone(),
                every: PeriodSteps::of(rate_hz, dt_s).nearest(),
                renderer,
                rendered_at: None,
            });
        }
        let mut vision = Self { scene, slots };
        vision.step(0, 0.0, initial);
        Ok(Some(vision))
    }

    /// Renders the sensors due at physics step `step` (time `time_s`) from `state` (once per
    /// step).
    pub(crate) fn step(&mut self, step: u64, time_s: f64, state: &VehicleState) {
        for slot in &mut self.slots {
            if step.is_multiple_of(slot.every) && slot.rendered_at != Some(step) {
                match &mut slot.renderer {
                    Renderer::Camera(c) => c.render(&self.scene, state, time_s),
                    Renderer::Lidar(l) => l.render(&self.scene, state, time_s),
                }
                slot.rendered_at = Some(step);
            }
        }
    }

    /// The images and scans rendered at `step`, for the monitor to record.
    pub(crate) fn rendered_at(&self, step: u64) -> impl Iterator<Item = SensorFrame<'_>> {
        self.slots
            .iter()
            .filter(move |s| s.rendered_at == Some(step))
            .map(|slot| match &slot.renderer {
                Renderer::Camera(c) => SensorFrame::Depth(c.frame(&slot.name)),
                Renderer::Lidar(l) => SensorFrame::Cloud(l.frame(&slot.name)),
            })
    }

    /// The camera called `name`.
    pub(crate) fn camera(&self, name: &str) -> Option<&DepthCamera> {
        self.slots.iter().find_map(|s| match &s.renderer {
            Renderer::Camera(c) if s.name == name => Some(c),
            _ => None,
        })
    }

    /// The lidar called `name`.
    pub(crate) fn lidar(&self, name: &str) -> Option<&Lidar> {
        self.slots.iter().find_map(|s| match &s.renderer {
            Renderer::Lidar(l) if s.name == name => Some(l),
            _ => None,
        })
    }

    /// The sensors' names, in order.
    pub(crate) fn names(&self) -> impl Iterator<Item = &str> {
        self.slots.iter().map(|s| s.name.as_str())
    }
}
