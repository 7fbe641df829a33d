//! What the vehicle's cameras and lidars truly see: ray-cast sensors ([`DepthCamera`], [`Lidar`])
//! against the world's obstacles ([`RayScene`]), each at its own rate, and the run's set of them
//! ([`Vision`]). Their noise is the stack's (`stack/ray_readouts.rs`).

mod camera;
mod lidar;
mod scene;

pub use camera::DepthCamera;
pub use lidar::Lidar;
pub use scene::RayScene;
pub(crate) use scene::{Item, MovingBodies, Sighting, others};

use quadsim_core::{OutOfRange, PeriodSteps, VehicleState};
use quadsim_sensors::{DepthCameraParams, LidarParams};

use crate::SimError;

/// The true images and scans the plant's cameras and lidars took at one physics step: handed to
/// the flight stack with the rest of the plant's truth ([`crate::stack::PlantOutput::frames`]); the
/// stack's sensors read them with their noise ([`crate::stack::RayReadouts`]).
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

    /// The physics step they were taken at.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The cameras that took an image at the step, by name.
    pub fn cameras(&self) -> impl Iterator<Item = (&'a str, &'a DepthCamera)> + 'a {
        self.taken().filter_map(|(name, r)| match r {
            Rendered::Camera(c) => Some((name, c)),
            Rendered::Lidar(_) => None,
        })
    }

    /// The lidars that took a scan at the step, by name.
    pub fn lidars(&self) -> impl Iterator<Item = (&'a str, &'a Lidar)> + 'a {
        self.taken().filter_map(|(name, r)| match r {
            Rendered::Lidar(l) => Some((name, l)),
            Rendered::Camera(_) => None,
        })
    }

    fn taken(&self) -> impl Iterator<Item = (&'a str, Rendered<'a>)> + 'a {
        let step = self.step;
        self.vision.into_iter().flat_map(move |v| {
            v.slots
                .iter()
                .filter(move |s| s.rendered_at == Some(step))
                .map(|s| (s.name.as_str(), s.renderer.as_rendered()))
        })
    }

    /// The run's cameras and lidars, `None` without any.
    pub(crate) fn vision(&self) -> Option<&'a Vision> {
        self.vision
    }
}

/// One of the plant's ray-cast sensors, borrowed.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Rendered<'a> {
    Camera(&'a DepthCamera),
    Lidar(&'a Lidar),
}

/// A ray-cast sensor of a run: its name (unique in the run) and what it is.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RaySensor {
    /// The name (logs, Python's `sim.sensors[name]`).
    pub name: String,
    /// The sensor.
    pub kind: RaySensorKind,
}

/// What a [`RaySensor`] is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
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

impl Renderer {
    fn as_rendered(&self) -> Rendered<'_> {
        match self {
            Self::Camera(c) => Rendered::Camera(c),
            Self::Lidar(l) => Rendered::Lidar(l),
        }
    }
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
/// steps of its rate (step 0 first) from the true state.
#[derive(Debug, Clone)]
pub(crate) struct Vision {
    /// The plant's ray scene, shared with its range finder.
    scene: std::sync::Arc<RayScene>,
    /// In a swarm: the other vehicles, seen at their current poses.
    sighting: Option<scene::Sighting>,
    slots: Vec<Slot>,
}

impl Vision {
    /// The `sensors` of a run stepped every `dt_s` (`None` without any), each with its
    /// first image taken at `t = 0` from `initial` (what an observation of the start shows).
    pub(crate) fn new(
        sensors: &[RaySensor],
        scene: Option<&std::sync::Arc<RayScene>>,
        dt_s: f64,
        initial: &VehicleState,
    ) -> Result<Option<Self>, SimError> {
        let Some(scene) = scene.filter(|_| !sensors.is_empty()) else {
            return Ok(None);
        };
        let scene = std::sync::Arc::clone(scene);
        let mut slots: Vec<Slot> = Vec::with_capacity(sensors.len());
        for (i, sensor) in sensors.iter().enumerate() {
            let field = format!("plant.ray_sensors[{i}]");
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
        let mut vision = Self {
            scene,
            sighting: None,
            slots,
        };
        vision.step(0, 0.0, initial);
        Ok(Some(vision))
    }

    /// Renders the sensors due at physics step `step` (time `time_s`) from `state` (once per
    /// step).
    pub(crate) fn step(&mut self, step: u64, time_s: f64, state: &VehicleState) {
        for slot in &mut self.slots {
            if step.is_multiple_of(slot.every) && slot.rendered_at != Some(step) {
                let sighting = self.sighting.as_ref();
                match &mut slot.renderer {
                    Renderer::Camera(c) => c.render_among(&self.scene, sighting, state, time_s),
                    Renderer::Lidar(l) => l.render_among(&self.scene, sighting, state, time_s),
                }
                slot.rendered_at = Some(step);
            }
        }
    }

    /// Sees the other vehicles of a swarm from now on, the images of `t = 0` taken again from
    /// `initial` with them in view.
    pub(crate) fn see_others(&mut self, sighting: scene::Sighting, initial: &VehicleState) {
        self.sighting = Some(sighting);
        for slot in &mut self.slots {
            slot.rendered_at = None;
        }
        self.step(0, 0.0, initial);
    }

    /// Each sensor, in order: the physics step of its latest render and the sensor.
    pub(crate) fn renders(&self) -> impl Iterator<Item = (Option<u64>, Rendered<'_>)> {
        self.slots
            .iter()
            .map(|s| (s.rendered_at, s.renderer.as_rendered()))
    }

    /// Each sensor, in order, with its name.
    pub(crate) fn named_renders(&self) -> impl Iterator<Item = (&str, Rendered<'_>)> {
        self.slots
            .iter()
            .map(|s| (s.name.as_str(), s.renderer.as_rendered()))
    }

    /// The index of the sensor called `name`.
    pub(crate) fn index_of(&self, name: &str) -> Option<usize> {
        self.slots.iter().position(|s| s.name == name)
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
