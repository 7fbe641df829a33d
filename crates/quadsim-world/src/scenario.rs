use std::path::{Path, PathBuf};
use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_control::{
    FunnelController, GeometricController, GeometricGains, SlidingModeController,
};
use quadsim_core::disturbance::{ConstantWrench, PaperSinusoids, StepGust};
use quadsim_core::{Controller, Disturbance, Trajectory, VehicleState, Wrench, euler};
use quadsim_model::{ModelWarning, VehicleModel};
use quadsim_sim::{
    BackendKind, ClearanceReport, Environment, Obstacle, RangeFinder, SimError, Simulation,
    SimulationBuilder, SimulationConfig,
};
use quadsim_trajectory::{Circle, Hover, Lemniscate, Line, PaperReference, Timing, Waypoints};

use crate::file::{ActuatorsConfig, ControllerConfig, DisturbanceConfig, TrajectoryConfig};
use crate::obstacle_layout::{LayoutContext, build_obstacles};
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

fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn vector(a: &[f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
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
        Self::parse_unlocated(text, path).map_err(|e| e.located(text))
    }

    fn parse_unlocated(text: &str, path: &Path) -> Result<Self, WorldError> {
        let file: WorldFile = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((1, 1), |s| line_column(text, s.start));
            // Inside `type = "…"` tables serde buffers the table and toml's span is the table's
            // header: look for the key (or the bad value) in the table's own lines.
            let (line, column) =
                crate::locate::refine(text, line, e.message()).map_or((line, column), |l| (l, 1));
            let source_line = text.lines().nth(line - 1).unwrap_or("").trim();
            let message = if source_line.is_empty() {
                e.message().trim().to_string()
            } else {
                format!("{} (in `{source_line}`)", e.message().trim())
            };
            WorldError::Parse {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        })?;
        let invalid = |field: &str, value: String, reason: &str| WorldError::Invalid {
            path: path.to_path_buf(),
            line: None,
            field: field.to_string(),
            value,
            reason: reason.to_string(),
        };
        validate_numbers(&file, &invalid)?;

        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let urdf_path = dir.join(&file.vehicle.urdf);
        let loaded = quadsim_model::load_urdf(&urdf_path).map_err(|error| WorldError::Vehicle {
            path: path.to_path_buf(),
            line: None,
            error: Box::new(error),
        })?;
        let model = match file.vehicle.actuators {
            ActuatorsConfig::Limited => loaded.model,
            ActuatorsConfig::Ideal => loaded.model.with_ideal_actuators(),
        };

        let initial = VehicleState {
            position_world: vector(&file.initial.position),
            velocity_world: vector(&file.initial.velocity),
            attitude: euler::quaternion_from_rpy(&vector(&file.initial.rpy)),
            rates_body: vector(&file.initial.rates_body),
        };
        let config = SimulationConfig {
            physics_rate_hz: file.run.physics_rate_hz,
            control_rate_hz: file.run.control_rate_hz,
            duration_s: file.run.duration_s,
            backend: file.run.backend,
            initial_state: initial,
            bounds: None,
            wind_world: vector(&file.wind.velocity_world),
            rotors_start_at_hover: file.run.rotors_start_at_hover,
            model_gyroscopic: file.run.model_gyroscopic,
            environment: Arc::new(Environment::default()),
            faults: build_faults(&file, model.rotors.len(), &invalid)?,
        };
        // The rates and the duration first: the fly-away box samples the reference over the run.
        config.validate().map_err(|e| sim_error(path, &file, e))?;
        let trajectory = build_trajectory(&file.trajectory)
            .map_err(|reason| invalid("trajectory", format!("{:?}", file.trajectory), &reason))?;
        let mut config = config;
        config.bounds = crate::fly_away::fly_away_bounds(
            file.bounds.as_ref(),
            trajectory.as_ref(),
            &trajectory_type(&file.trajectory),
            file.run.duration_s,
            &initial.position_world,
            &invalid,
        )?;
        config.validate().map_err(|e| sim_error(path, &file, e))?;
        let obstacles = build_obstacles(
            &file.obstacles,
            &LayoutContext {
                dir,
                trajectory: trajectory.as_ref(),
                duration_s: file.run.duration_s,
                invalid: &invalid,
            },
        )?;
        let range_finder = match &file.range_finder {
            None => None,
            Some(r) => Some(range_finder(r, &invalid)?),
        };
        config.environment = Arc::new(Environment {
            obstacles,
            on_collision: file.run.on_collision,
            range_finder,
        });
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
            warnings: loaded.warnings,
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
                s.config.initial_state.position_world = vector(p);
            }
            if let Some(rpy) = &v.initial_rpy {
                finite3("initial_rpy", rpy, &invalid)?;
                s.config.initial_state.attitude = euler::quaternion_from_rpy(&vector(rpy));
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

    /// Switches the dynamics backend (the CLI's `--backend`).
    pub fn set_backend(&mut self, backend: BackendKind) {
        self.config.backend = backend;
    }

    /// A fresh controller as the world configures it.
    pub fn controller(&self) -> Box<dyn Controller> {
        match &self.file.controller {
            ControllerConfig::Geometric(gains) => Box::new(GeometricController::new(*gains)),
            ControllerConfig::Funnel(params) => Box::new(
                FunnelController::new(*params)
                    .expect("funnel parameters were validated by Scenario::parse"),
            ),
            ControllerConfig::Smc(params) => Box::new(SlidingModeController::new(*params)),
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
        &self.config.environment.obstacles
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
        let c = &self.config;
        let mut builder = Simulation::builder(self.model.clone())
            .controller(self.controller())
            .trajectory(self.trajectory())
            .initial_state(c.initial_state)
            .duration_s(c.duration_s)
            .physics_rate_hz(c.physics_rate_hz)
            .control_rate_hz(c.control_rate_hz)
            .backend(c.backend)
            .environment(c.environment.clone())
            .bounds(c.bounds)
            .wind_world(c.wind_world)
            .faults(c.faults.clone())
            .rotors_start_at_hover(c.rotors_start_at_hover)
            .model_gyroscopic(c.model_gyroscopic);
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
            let p = self.config.initial_state.position_world;
            file.initial.position = [p.x, p.y, p.z];
            sim_error(&self.path, &file, e).located(&self.text)
        })
    }
}

fn sim_error(path: &Path, file: &WorldFile, e: SimError) -> WorldError {
    let (field, value) = match &e {
        SimError::OutOfRange { field, value, .. } => match *field {
            "wind_world" => (
                "wind.velocity_world".to_string(),
                format!("{:?}", file.wind.velocity_world),
            ),
            f => (format!("run.{f}"), value.to_string()),
        },
        SimError::ControlRateDoesNotDivide {
            control_rate_hz, ..
        } => ("run.control_rate_hz".into(), control_rate_hz.to_string()),
        SimError::NonFiniteInitialState => ("initial".into(), format!("{:?}", file.initial)),
        SimError::StartsOutOfBounds => (
            "initial.position".into(),
            format!("{:?}", file.initial.position),
        ),
        SimError::SingularInitialAttitude => {
            ("initial.rpy".into(), format!("{:?}", file.initial.rpy))
        }
        SimError::StartRefused(_) => (
            "initial.position".into(),
            format!("{:?}", file.initial.position),
        ),
        SimError::StartsInsideObstacle { obstacle, .. } => (
            "initial.position".into(),
            format!("{:?} (inside obstacle {obstacle})", file.initial.position),
        ),
        SimError::BadObstacle { obstacle, .. } => {
            ("obstacles".into(), format!("name = {obstacle:?}"))
        }
        SimError::NotShareable { .. } => ("run".into(), String::new()),
        SimError::Log(_) => ("log".into(), String::new()),
    };
    WorldError::Invalid {
        path: path.to_path_buf(),
        line: None,
        field,
        value,
        reason: e.to_string(),
    }
}

/// The `[[faults]]` of a world, checked.
fn build_faults(
    file: &WorldFile,
    rotor_count: usize,
    invalid: &Invalid,
) -> Result<quadsim_sim::Faults, WorldError> {
    use crate::file::FaultConfig;
    let mut faults = quadsim_sim::Faults::default();
    let time = |field: String, t: f64| {
        if t.is_finite() && t >= 0.0 {
            Ok(())
        } else {
            Err(invalid(
                &field,
                t.to_string(),
                "allowed: a finite number >= 0 (s)",
            ))
        }
    };
    for (i, f) in file.faults.iter().enumerate() {
        let at = |k: &str| format!("faults[{i}].{k}");
        match f {
            FaultConfig::RotorFailure {
                rotor,
                time_s,
                efficiency,
            } => {
                if *rotor >= rotor_count {
                    return Err(invalid(
                        &at("rotor"),
                        rotor.to_string(),
                        &format!("allowed: 0 to {} (the vehicle's rotors)", rotor_count - 1),
                    ));
                }
                time(at("time_s"), *time_s)?;
                if !(0.0..=1.0).contains(efficiency) {
                    return Err(invalid(
                        &at("efficiency"),
                        efficiency.to_string(),
                        "allowed: 0 to 1",
                    ));
                }
                faults.rotors.push(quadsim_sim::RotorFault {
                    rotor: *rotor,
                    start_s: *time_s,
                    efficiency: *efficiency,
                });
            }
            FaultConfig::SensorNoise {
                position_std_m,
                velocity_std_m_s,
                attitude_std_rad,
                rates_std_rad_s,
                rates_bias_walk_rad_s,
                seed,
            } => {
                for (k, v) in [
                    ("position_std_m", position_std_m),
                    ("velocity_std_m_s", velocity_std_m_s),
                    ("attitude_std_rad", attitude_std_rad),
                    ("rates_std_rad_s", rates_std_rad_s),
                    ("rates_bias_walk_rad_s", rates_bias_walk_rad_s),
                ] {
                    if !(v.is_finite() && *v >= 0.0) {
                        return Err(invalid(
                            &at(k),
                            v.to_string(),
                            "allowed: a finite number >= 0",
                        ));
                    }
                }
                faults.noise = Some(quadsim_sim::SensorNoise {
                    position_std_m: *position_std_m,
                    velocity_std_m_s: *velocity_std_m_s,
                    attitude_std_rad: *attitude_std_rad,
                    rates_std_rad_s: *rates_std_rad_s,
                    rates_bias_walk_rad_s: *rates_bias_walk_rad_s,
                    seed: *seed,
                });
            }
            FaultConfig::Dropout { start_s, end_s } => {
                time(at("start_s"), *start_s)?;
                if !(end_s.is_finite() && end_s > start_s) {
                    return Err(invalid(
                        &at("end_s"),
                        end_s.to_string(),
                        "allowed: a finite number > start_s (s)",
                    ));
                }
                faults.dropouts.push(quadsim_sim::Dropout {
                    start_s: *start_s,
                    end_s: *end_s,
                });
            }
            FaultConfig::ControllerNan { time_s } => {
                time(at("time_s"), *time_s)?;
                faults.controller_nan_at_s = Some(*time_s);
            }
        }
    }
    Ok(faults)
}

/// Builds a [`WorldError::Invalid`] for the world file at hand: `(field, value, reason)`.
pub(crate) type Invalid<'a> = dyn Fn(&str, String, &str) -> WorldError + 'a;

/// `{ type = "…" }` of a trajectory, for messages.
fn trajectory_type(config: &TrajectoryConfig) -> String {
    let name = match config {
        TrajectoryConfig::Hover { .. } => "hover",
        TrajectoryConfig::PaperReference { .. } => "paper_reference",
        TrajectoryConfig::Line { .. } => "line",
        TrajectoryConfig::Circle { .. } => "circle",
        TrajectoryConfig::Lemniscate { .. } => "lemniscate",
        TrajectoryConfig::Waypoints { .. } => "waypoints",
    };
    format!("{{ type = \"{name}\", … }}")
}

/// The trajectory a `[trajectory]` table describes; the error says why it cannot be built.
fn build_trajectory(config: &TrajectoryConfig) -> Result<Box<dyn Trajectory>, String> {
    Ok(match config {
        TrajectoryConfig::Hover { position, yaw } => Box::new(Hover {
            position_world: vector(position),
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::PaperReference { smoothing_s } => Box::new(PaperReference {
            smoothing_s: *smoothing_s,
        }),
        TrajectoryConfig::Circle {
            centre,
            radius_m,
            period_s,
            yaw,
        } => Box::new(Circle {
            centre_world: vector(centre),
            radius_m: *radius_m,
            period_s: *period_s,
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Line {
            start,
            velocity,
            yaw,
        } => Box::new(Line {
            start_world: vector(start),
            velocity_world: vector(velocity),
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Lemniscate {
            centre,
            amplitude_m,
            period_s,
            yaw,
        } => Box::new(Lemniscate {
            centre_world: vector(centre),
            amplitude_m: *amplitude_m,
            period_s: *period_s,
            yaw_rad: *yaw,
        }),
        TrajectoryConfig::Waypoints {
            points,
            times,
            max_speed_m_s,
            yaw,
        } => {
            let timing = match (times, max_speed_m_s) {
                (Some(t), None) => Timing::Times(t.clone()),
                (None, Some(v)) => Timing::MaxSpeed(*v),
                _ => {
                    return Err(
                        "give exactly one of `times` and `max_speed_m_s`; allowed: one of them"
                            .into(),
                    );
                }
            };
            let points: Vec<_> = points.iter().map(vector).collect();
            Box::new(Waypoints::new(&points, &timing, *yaw).map_err(|e| e.to_string())?)
        }
    })
}

fn range_finder(
    r: &crate::obstacle_config::RangeFinderConfig,
    invalid: &Invalid,
) -> Result<RangeFinder, WorldError> {
    if r.directions_body.is_empty() || r.directions_body.len() > quadsim_core::MAX_RANGES {
        return Err(invalid(
            "range_finder.directions_body",
            format!("{} beams", r.directions_body.len()),
            &format!("allowed: 1 to {} beams", quadsim_core::MAX_RANGES),
        ));
    }
    let mut directions_body = Vec::with_capacity(r.directions_body.len());
    for (i, d) in r.directions_body.iter().enumerate() {
        let v = vector(d);
        if !(v.iter().all(|x| x.is_finite()) && v.norm() > 1e-9) {
            return Err(invalid(
                &format!("range_finder.directions_body[{i}]"),
                format!("{d:?}"),
                "allowed: a finite, non-zero vector",
            ));
        }
        directions_body.push(v.normalize());
    }
    positive("range_finder.max_range_m", r.max_range_m, invalid)?;
    Ok(RangeFinder {
        directions_body,
        max_range_m: r.max_range_m,
    })
}

fn finite3(field: &str, a: &[f64; 3], invalid: &Invalid) -> Result<(), WorldError> {
    if a.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(invalid(field, format!("{a:?}"), "allowed: finite numbers"))
    }
}

fn positive(field: &str, x: f64, invalid: &Invalid) -> Result<(), WorldError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            field,
            x.to_string(),
            "allowed: a finite number > 0",
        ))
    }
}

fn validate_trajectory(t: &TrajectoryConfig, invalid: &Invalid) -> Result<(), WorldError> {
    let yaw = |yaw: &f64| {
        if yaw.is_finite() {
            Ok(())
        } else {
            Err(invalid(
                "trajectory.yaw",
                yaw.to_string(),
                "allowed: a finite number (rad)",
            ))
        }
    };
    match t {
        TrajectoryConfig::Hover { position, yaw: y } => {
            finite3("trajectory.position", position, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::PaperReference { smoothing_s } => match smoothing_s {
            Some(s) => positive("trajectory.smoothing_s", *s, invalid),
            None => Ok(()),
        },
        TrajectoryConfig::Line {
            start,
            velocity,
            yaw: y,
        } => {
            finite3("trajectory.start", start, invalid)?;
            finite3("trajectory.velocity", velocity, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Circle {
            centre,
            radius_m,
            period_s,
            yaw: y,
        } => {
            finite3("trajectory.centre", centre, invalid)?;
            positive("trajectory.radius_m", *radius_m, invalid)?;
            positive("trajectory.period_s", *period_s, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Lemniscate {
            centre,
            amplitude_m,
            period_s,
            yaw: y,
        } => {
            finite3("trajectory.centre", centre, invalid)?;
            positive("trajectory.amplitude_m", *amplitude_m, invalid)?;
            positive("trajectory.period_s", *period_s, invalid)?;
            yaw(y)
        }
        TrajectoryConfig::Waypoints { points, yaw: y, .. } => {
            for (i, p) in points.iter().enumerate() {
                finite3(&format!("trajectory.points[{i}]"), p, invalid)?;
            }
            yaw(y)
        }
    }
}

fn validate_numbers(file: &WorldFile, invalid: &Invalid) -> Result<(), WorldError> {
    finite3("initial.position", &file.initial.position, invalid)?;
    finite3("initial.velocity", &file.initial.velocity, invalid)?;
    finite3("initial.rpy", &file.initial.rpy, invalid)?;
    finite3("initial.rates_body", &file.initial.rates_body, invalid)?;
    finite3("wind.velocity_world", &file.wind.velocity_world, invalid)?;
    if let Some(b) = &file.bounds
        && let (Some(min), Some(max)) = (&b.min, &b.max)
    {
        finite3("bounds.min", min, invalid)?;
        finite3("bounds.max", max, invalid)?;
        if (0..3).any(|i| min[i] >= max[i]) {
            return Err(invalid(
                "bounds.max",
                format!("{max:?}"),
                "allowed: each component greater than bounds.min's",
            ));
        }
    }
    validate_trajectory(&file.trajectory, invalid)?;
    match &file.controller {
        ControllerConfig::Geometric(g) => validate_geometric(g, invalid)?,
        ControllerConfig::Smc(p) => validate_smc(p, invalid)?,
        ControllerConfig::Funnel(params) => {
            if let Err(e) = FunnelController::new(*params) {
                let (field, value) = match &e {
                    quadsim_control::FunnelError::OutOfRange { field, value, .. } => {
                        // The funnel's own names for what the world file calls these keys.
                        let key = match *field {
                            "T" => "appointed_time_s",
                            "phi_0" => "phi0_m",
                            "phi_inf" => "phi_inf_m",
                            other => other,
                        };
                        (format!("controller.{key}"), value.to_string())
                    }
                    quadsim_control::FunnelError::StartsOutside { error_m, .. } => {
                        ("controller.phi0_m".to_string(), error_m.to_string())
                    }
                };
                return Err(invalid(&field, value, &e.to_string()));
            }
        }
    }
    for (i, d) in file.disturbances.iter().enumerate() {
        let at = |k: &str| format!("disturbances[{i}].{k}");
        match d {
            DisturbanceConfig::PaperTable1 { scale } => {
                if !scale.is_finite() {
                    return Err(invalid(
                        &at("scale"),
                        scale.to_string(),
                        "allowed: a finite number",
                    ));
                }
            }
            DisturbanceConfig::Constant {
                force_world,
                torque_body,
            } => {
                finite3(&at("force_world"), force_world, invalid)?;
                finite3(&at("torque_body"), torque_body, invalid)?;
            }
            DisturbanceConfig::StepGust {
                force_world,
                torque_body,
                start_s,
                end_s,
            } => {
                finite3(&at("force_world"), force_world, invalid)?;
                finite3(&at("torque_body"), torque_body, invalid)?;
                if !(start_s.is_finite() && *start_s >= 0.0) {
                    return Err(invalid(
                        &at("start_s"),
                        start_s.to_string(),
                        "allowed: a finite number >= 0 (s)",
                    ));
                }
                if let Some(end) = end_s
                    && !(end.is_finite() && end > start_s)
                {
                    return Err(invalid(
                        &at("end_s"),
                        end.to_string(),
                        "allowed: a finite number > start_s (s)",
                    ));
                }
            }
        }
    }
    Ok(())
}

fn validate_smc(p: &quadsim_control::SmcParams, invalid: &Invalid) -> Result<(), WorldError> {
    for (name, gains) in [
        ("ks1", p.ks1),
        ("ks2", p.ks2),
        ("ks3", p.ks3),
        ("ks4", p.ks4),
        ("ks5", p.ks5),
        ("ks6", p.ks6),
        ("observer_position.lambda", p.observer_position.lambda),
        ("observer_attitude.lambda", p.observer_attitude.lambda),
    ] {
        if !gains.iter().all(|g| g.is_finite() && *g > 0.0) {
            return Err(invalid(
                &format!("controller.{name}"),
                format!("{gains:?}"),
                "allowed: finite numbers > 0",
            ));
        }
    }
    if !(p.exponent > 1.0 && p.exponent < 2.0) {
        return Err(invalid(
            "controller.exponent",
            p.exponent.to_string(),
            "allowed: (1, 2) (a nonsingular terminal surface)",
        ));
    }
    positive(
        "controller.differentiator_tau_s",
        p.differentiator_tau_s,
        invalid,
    )
}

fn validate_geometric(g: &GeometricGains, invalid: &Invalid) -> Result<(), WorldError> {
    for (name, value) in [
        ("position", g.position),
        ("velocity", g.velocity),
        ("attitude", g.attitude),
        ("rate", g.rate),
        ("max_tilt_rad", g.max_tilt_rad),
    ] {
        positive(&format!("controller.{name}"), value, invalid)?;
    }
    for (name, value) in [
        ("integral", g.integral),
        ("integral_limit", g.integral_limit),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(invalid(
                &format!("controller.{name}"),
                value.to_string(),
                "allowed: a finite number >= 0",
            ));
        }
    }
    if g.max_tilt_rad >= std::f64::consts::FRAC_PI_2 {
        return Err(invalid(
            "controller.max_tilt_rad",
            g.max_tilt_rad.to_string(),
            "allowed: (0, π/2) rad",
        ));
    }
    Ok(())
}
