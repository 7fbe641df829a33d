use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_control::{FunnelController, GeometricController, SlidingModeController};
use quadsim_core::disturbance::{ConstantWrench, PaperSinusoids, StepGust};
use quadsim_core::{Controller, Disturbance, Obstacle, Trajectory, VehicleState, Wrench, euler};
use quadsim_model::{ModelWarning, VehicleModel};
use quadsim_sim::{
    BackendKind, ClearanceReport, Environment, MonitorConfig, PlantConfig, SimError, Simulation,
    SimulationBuilder, SimulationConfig, StackConfig,
};

use crate::building::{
    build_faults, build_trajectory, environment, load_vehicle, trajectory_type, vector,
};
use crate::error_mapping::{parse_toml, sim_error};
use crate::file::{ControllerConfig, DisturbanceConfig, TrajectoryConfig};
use crate::validation::{finite3, validate_numbers};
use crate::{WorldError, WorldFile};

/// A validated world: the vehicle loaded, every number checked. Build runs from it with
/// [`Scenario::simulation`], [`Scenario::simulation_with`] your own controller, or
/// [`Scenario::builder`] to replace any part; each run is identical (same inputs, same bits).
///
/// ```
/// use quadsim_core::NullSink;
/// use quadsim_world::Scenario;
///
/// # let dir = std::env::temp_dir().join(format!("quadsim-doc-{}", std::process::id()));
/// # std::fs::create_dir_all(&dir)?;
/// # std::fs::write(dir.join("paper_quad.urdf"), quadsim_model::PAPER_QUAD_URDF)?;
/// // A world file beside the vehicle's URDF (every key: the repository's worlds/README.md).
/// let world = r#"
///     [vehicle]
///     urdf = "paper_quad.urdf"
///
///     [initial]
///     position = [0.5, -0.3, 0.6]
///
///     [run]
///     duration_s = 10.0
///
///     [trajectory]
///     type = "hover"
///     position = [0.0, 0.0, 1.0]
///
///     [controller]
///     type = "geometric"
/// "#;
/// let scenario = Scenario::parse(world, &dir.join("hover.toml"))?;
/// // The world as written, but one second long and on the paper's model (1):
/// let mut sim = scenario
///     .builder()
///     .duration_s(1.0)
///     .backend(quadsim_sim::BackendKind::Model)
///     .build()?;
/// let summary = sim.run(&mut NullSink)?;
/// assert!(summary.outcome.is_completed());
/// assert_eq!(summary.steps, 1000);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Scenario {
    name: String,
    path: PathBuf,
    text: String,
    file: WorldFile,
    model: Arc<VehicleModel>,
    warnings: Vec<ModelWarning>,
    config: SimulationConfig,
}

impl Scenario {
    /// The world's name (its `name`, else the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The world file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The world file's text, as read (for logs' metadata).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The vehicle, with the actuators the world asks for.
    pub fn model(&self) -> &Arc<VehicleModel> {
        &self.model
    }

    /// What the vehicle loader warned about.
    pub fn warnings(&self) -> &[ModelWarning] {
        &self.warnings
    }

    /// The run settings: rates, duration, backend, initial state, bounds, wind, environment,
    /// faults.
    pub fn config(&self) -> &SimulationConfig {
        &self.config
    }

    /// The controller as the world configures it.
    pub fn controller_config(&self) -> &ControllerConfig {
        &self.file.controller
    }

    /// The world's obstacle entries as written (before gates, grids and scatters are expanded
    /// into [`Self::obstacles`]).
    pub fn obstacle_configs(&self) -> &[crate::ObstacleConfig] {
        &self.file.obstacles
    }

    /// Reads, parses and validates a world file.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, WorldError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| WorldError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and validates world-file text; `path` names it and anchors relative paths.
    pub fn parse(text: &str, path: &Path) -> Result<Self, WorldError> {
        if crate::SwarmWorld::is_swarm(text) {
            return Err(WorldError::Invalid {
                path: path.to_path_buf(),
                line: crate::locate::line_of(text, "vehicles"),
                field: "vehicles".into(),
                value: String::new(),
                reason: "a world of several vehicles ([[vehicles]]): read it as a \
                         quadsim_world::SwarmWorld (`quadsim run` flies either kind)"
                    .into(),
            });
        }
        Self::parse_unlocated(text, path).map_err(|e| e.located(text))
    }

    /// Parses one vehicle's world of a swarm file (the world's tables with the vehicle's merged
    /// in): its errors are located in the swarm file by the caller.
    pub(crate) fn parse_merged(text: &str, path: &Path) -> Result<Self, WorldError> {
        Self::parse_unlocated(text, path)
    }

    fn parse_unlocated(text: &str, path: &Path) -> Result<Self, WorldError> {
        let file = parse_toml(text, path)?;
        let invalid = |field: &str, value: String, reason: &str| WorldError::Invalid {
            path: path.to_path_buf(),
            line: None,
            field: field.to_string(),
            value,
            reason: reason.to_string(),
        };
        validate_numbers(&file, &invalid)?;

        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let (model, warnings) = load_vehicle(&file, path)?;

        let config = simulation_config(&file, model.rotors().len(), &invalid)?;
        let initial = config.plant.initial_state;
        // The rates and the duration first: the fly-away box samples the reference over the run.
        config
            .validate_timing()
            .map_err(|e| sim_error(path, &file, e))?;
        let trajectory = build_trajectory(&file.trajectory)
            .map_err(|reason| invalid("trajectory", format!("{:?}", file.trajectory), &reason))?;
        let mut config = config;
        config.monitor.bounds = crate::fly_away::fly_away_bounds(
            file.bounds.as_ref(),
            trajectory.as_ref(),
            &trajectory_type(&file.trajectory),
            file.run.duration_s,
            &initial.position_world,
            &invalid,
        )?;
        config.validate().map_err(|e| sim_error(path, &file, e))?;
        config.plant.environment =
            Arc::new(environment(&file, dir, trajectory.as_ref(), &invalid)?);
        let name = file.name.clone().unwrap_or_else(|| {
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "world".into())
        });
        Ok(Self {
            name,
            path: path.to_path_buf(),
            text: text.to_string(),
            file,
            model: Arc::new(model),
            warnings,
            config,
        })
    }

    /// The world's `[[variants]]`, each a scenario of its own (same world, other initial state),
    /// checked like the world itself.
    pub fn variants(&self) -> Result<Vec<Scenario>, WorldError> {
        let mut out = Vec::new();
        for (i, v) in self.file.variants.iter().enumerate() {
            let invalid = |field: &str, value: String, reason: &str| WorldError::Invalid {
                path: self.path.clone(),
                line: crate::locate::line_of(&self.text, &format!("variants[{i}].{field}")),
                field: format!("variants[{i}].{field}"),
                value,
                reason: reason.to_string(),
            };
            let mut s = self.clone();
            s.name = v.name.clone().unwrap_or_else(|| format!("variant{i}"));
            if let Some(p) = &v.initial_position {
                finite3("initial_position", p, &invalid)?;
                s.config.plant.initial_state.position_world = vector(p);
            }
            if let Some(rpy) = &v.initial_rpy {
                finite3("initial_rpy", rpy, &invalid)?;
                s.config.plant.initial_state.attitude = euler::quaternion_from_rpy(&vector(rpy));
            }
            s.config.validate().map_err(|e| {
                invalid(
                    "initial_position",
                    format!("{:?}", v.initial_position),
                    &e.to_string(),
                )
            })?;
            s.file.variants.clear();
            out.push(s);
        }
        Ok(out)
    }

    pub(crate) fn config_mut(&mut self) -> &mut SimulationConfig {
        &mut self.config
    }

    pub(crate) fn set_model(&mut self, model: Arc<VehicleModel>) {
        self.model = model;
    }

    pub(crate) fn disturbance_configs_mut(&mut self) -> &mut [DisturbanceConfig] {
        &mut self.file.disturbances
    }

    /// Changes the run's duration, s (checked when a simulation is built).
    pub fn set_duration_s(&mut self, duration_s: f64) {
        self.config.duration_s = duration_s;
    }

    /// Switches the dynamics backend (the CLI's `--backend`).
    pub fn set_backend(&mut self, backend: BackendKind) {
        self.config.plant.backend = backend;
    }

    /// Replaces the world's sensors and estimator (`None`: the controller sees the true state;
    /// `quadsim bench` times a sensor world both ways).
    pub fn set_sensing(&mut self, sensing: Option<quadsim_sim::stack::Sensing>) {
        self.config.stack.sensing = sensing;
    }

    /// Replaces the world's Dryden turbulence (`None`: the constant wind alone; `quadsim bench`
    /// replays a closed loop's forces on a bare body, which knows the constant wind only).
    pub fn set_turbulence(&mut self, turbulence: Option<quadsim_sim::Turbulence>) {
        self.config.plant.turbulence = turbulence;
    }

    /// Takes the depth cameras and lidars off the vehicle (what they cost is then measured
    /// against the same flight without them; the flight itself does not change).
    pub fn remove_ray_sensors(&mut self) {
        self.config.plant.ray_sensors.clear();
    }

    /// A fresh controller as the world configures it.
    pub fn controller(&self) -> Box<dyn Controller> {
        match &self.file.controller {
            ControllerConfig::Geometric(gains) => Box::new(
                GeometricController::new(*gains)
                    .expect("geometric gains were validated by Scenario::parse"),
            ),
            ControllerConfig::Funnel(params) => Box::new(
                FunnelController::new(*params)
                    .expect("funnel parameters were validated by Scenario::parse"),
            ),
            ControllerConfig::Smc(params) => Box::new(
                SlidingModeController::new(*params)
                    .expect("sliding-mode gains were validated by Scenario::parse"),
            ),
        }
    }

    /// The same world with another controller (`quadsim compare`).
    pub fn with_controller(&self, controller: ControllerConfig) -> Result<Scenario, WorldError> {
        let mut file = self.file.clone();
        file.controller = controller;
        let invalid = |field: &str, value: String, reason: &str| WorldError::Invalid {
            path: self.path.clone(),
            line: None,
            field: field.to_string(),
            value,
            reason: reason.to_string(),
        };
        validate_numbers(&file, &invalid)?;
        let mut s = self.clone();
        s.file = file;
        Ok(s)
    }

    /// The funnel of each axis, when the controller is the funnel controller.
    pub fn funnels(&self) -> Option<[quadsim_control::FunnelBoundary; 3]> {
        match &self.file.controller {
            ControllerConfig::Funnel(params) => {
                let c = FunnelController::new(*params).ok()?;
                Some([*c.funnel(0), *c.funnel(1), *c.funnel(2)])
            }
            ControllerConfig::Geometric(_) | ControllerConfig::Smc(_) => None,
        }
    }

    /// Warnings about the controller's configuration: for the funnel controller, the paper's
    /// sufficient gain conditions (33) that do not hold (it flies anyway).
    pub fn controller_warnings(&self) -> Vec<String> {
        match &self.file.controller {
            ControllerConfig::Funnel(params) => FunnelController::new(*params)
                .map(|c| {
                    c.gain_conditions()
                        .into_iter()
                        .filter(|g| !g.holds())
                        .map(|g| {
                            format!(
                                "{}: warning: gain condition (33) {} = {} = {:.3} is not > 0 (sufficient, not necessary: flying anyway)",
                                self.path.display(),
                                g.name,
                                g.expression,
                                g.value
                            )
                        })
                        .collect()
                })
                .unwrap_or_default(),
            ControllerConfig::Geometric(_) | ControllerConfig::Smc(_) => Vec::new(),
        }
    }

    /// True when the world flies the paper's reference (50), so the paper's Table 3 applies.
    pub fn is_paper_world(&self) -> bool {
        matches!(
            self.file.trajectory,
            TrajectoryConfig::PaperReference { .. }
        )
    }

    /// The reference trajectory.
    pub fn trajectory(&self) -> Box<dyn Trajectory> {
        build_trajectory(&self.file.trajectory)
            .expect("the trajectory was validated by Scenario::parse")
    }

    /// The world's obstacles, expanded (gates into bars, grids and scatters into copies).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.config.plant.environment.obstacles
    }

    /// The per-axis bound on the position error the controller guarantees at `t_s`, m: the funnel
    /// `B(t)` for the funnel controller, `None` for controllers without a guarantee.
    pub fn error_bound(&self) -> Option<impl Fn(f64) -> Vector3<f64> + use<>> {
        let funnels = self.funnels()?;
        Some(move |t: f64| {
            Vector3::new(
                funnels[0].value(t),
                funnels[1].value(t),
                funnels[2].value(t),
            )
        })
    }

    /// The clearance certificate (`quadsim check`): the reference swept over the run, inflated by
    /// the funnel (when the controller has one) and the vehicle's bounding radius, against every
    /// obstacle, sampled every `step_s`.
    pub fn clearance(&self, step_s: f64) -> Result<ClearanceReport, WorldError> {
        let trajectory = self.trajectory();
        let zero = |_: f64| Vector3::zeros();
        let bound = self.error_bound();
        let half_width: &dyn Fn(f64) -> Vector3<f64> = match &bound {
            Some(b) => b,
            None => &zero,
        };
        quadsim_sim::sweep_clearance(
            self.obstacles(),
            trajectory.as_ref(),
            half_width,
            self.model.bounding_radius_m(),
            self.config.duration_s,
            step_s,
        )
        .map_err(|e| sim_error(&self.path, &self.file, e).located(&self.text))
    }

    /// Fresh disturbance sources.
    pub fn disturbances(&self) -> Vec<Box<dyn Disturbance>> {
        self.file
            .disturbances
            .iter()
            .map(|d| -> Box<dyn Disturbance> {
                match d {
                    DisturbanceConfig::PaperTable1 { scale } => {
                        Box::new(PaperSinusoids { scale: *scale })
                    }
                    DisturbanceConfig::Constant {
                        force_world,
                        torque_body,
                    } => Box::new(ConstantWrench {
                        wrench: Wrench {
                            force_world: vector(force_world),
                            torque_body: vector(torque_body),
                        },
                    }),
                    DisturbanceConfig::StepGust {
                        force_world,
                        torque_body,
                        start_s,
                        end_s,
                    } => Box::new(StepGust {
                        wrench: Wrench {
                            force_world: vector(force_world),
                            torque_body: vector(torque_body),
                        },
                        start_s: *start_s,
                        end_s: end_s.unwrap_or(f64::INFINITY),
                    }),
                }
            })
            .collect()
    }

    /// A builder pre-filled with everything of this world (vehicle, controller, trajectory,
    /// disturbances, rates, duration, backend, initial state, bounds, wind, obstacles, sensors,
    /// faults): replace any part, then build.
    pub fn builder(&self) -> SimulationBuilder {
        let mut builder = Simulation::builder(self.model.clone())
            .controller(self.controller())
            .trajectory(self.trajectory())
            .with_config(self.config.clone());
        for d in self.disturbances() {
            builder = builder.disturbance(d);
        }
        builder
    }

    /// A ready run of this world.
    pub fn simulation(&self) -> Result<Simulation, WorldError> {
        self.located(self.builder().build())
    }

    /// A ready run of this world flown by `controller` instead of the world's own.
    pub fn simulation_with(
        &self,
        controller: impl Into<Box<dyn Controller>>,
    ) -> Result<Simulation, WorldError> {
        self.located(self.builder().controller(controller).build())
    }

    /// A built run, or its error as one of this world file's (the field named, its line found).
    pub fn located(&self, built: Result<Simulation, SimError>) -> Result<Simulation, WorldError> {
        built.map_err(|e| {
            let mut file = self.file.clone();
            let p = self.config.plant.initial_state.position_world;
            file.initial.position = [p.x, p.y, p.z];
            sim_error(&self.path, &file, e).located(&self.text)
        })
    }
}

/// The world file's run, plant and stack settings (its bounds and its environment come after:
/// they need the trajectory and the files beside the world).
fn simulation_config(
    file: &WorldFile,
    rotor_count: usize,
    invalid: &crate::validation::Invalid,
) -> Result<SimulationConfig, WorldError> {
    let initial = VehicleState {
        position_world: vector(&file.initial.position),
        velocity_world: vector(&file.initial.velocity),
        attitude: euler::quaternion_from_rpy(&vector(&file.initial.rpy)),
        rates_body: vector(&file.initial.rates_body),
    };
    let (rotor_faults, stack_faults) = build_faults(file, rotor_count, invalid)?;
    Ok(SimulationConfig {
        physics_rate_hz: file.run.physics_rate_hz,
        duration_s: file.run.duration_s,
        plant: PlantConfig {
            backend: file.run.backend,
            initial_state: initial,
            wind_world: vector(&file.wind.velocity_world),
            turbulence: file.wind.turbulence.map(|level| quadsim_sim::Turbulence {
                severity: level,
                altitude_m: file
                    .wind
                    .turbulence_altitude_m
                    .unwrap_or(initial.position_world.z),
                seed: file.wind.turbulence_seed,
            }),
            rotors_start_at_hover: file.run.rotors_start_at_hover,
            model_gyroscopic: file.run.model_gyroscopic,
            environment: Arc::new(Environment::default()),
            range_finder: file
                .range_finder
                .as_ref()
                .map(|r| crate::building::range_finder(r, invalid))
                .transpose()?,
            ray_sensors: crate::sensors_config::build_ray_sensors(file, invalid)?,
            rotor_faults,
        },
        stack: StackConfig {
            control_rate_hz: file.run.control_rate_hz,
            sensing: crate::sensors_config::build_sensing(file, invalid)?,
            faults: stack_faults,
        },
        monitor: MonitorConfig::default(),
    })
}
