use std::sync::Arc;

use nalgebra::Vector3;
use quadsim_core::{OutOfRange, VehicleState};

use crate::RotorFault;
use crate::stack::faults::StackFaults;
use crate::{BackendKind, Environment, SimError};

/// An axis-aligned box the vehicle must stay inside; leaving it ends the run with
/// [`crate::Outcome::FlyAway`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    /// Lower corner, world frame, m.
    pub min_world: Vector3<f64>,
    /// Upper corner, world frame, m.
    pub max_world: Vector3<f64>,
}

impl Bounds {
    /// True when `p` is inside (boundary included).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.min_world[i] && p[i] <= self.max_world[i])
    }
}

/// The physics rate a run takes when none is given, Hz (the builder's and the world files').
pub const DEFAULT_PHYSICS_RATE_HZ: f64 = 1000.0;
/// The control rate a run takes when none is given, Hz.
pub const DEFAULT_CONTROL_RATE_HZ: f64 = 1000.0;
/// The builder's duration when none is given, s (a world file must give its own).
pub const DEFAULT_DURATION_S: f64 = 10.0;

/// How to run, in the three parts of the step: the run's clock (physics rate and duration), the
/// plant's, the flight stack's and the monitor's settings (set through
/// [`crate::SimulationBuilder`], read back with [`crate::Simulation::config`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationConfig {
    /// Physics rate, Hz.
    pub physics_rate_hz: f64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// The true world.
    pub plant: PlantConfig,
    /// What flies it.
    pub stack: StackConfig,
    /// What watches it.
    pub monitor: MonitorConfig,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            physics_rate_hz: DEFAULT_PHYSICS_RATE_HZ,
            duration_s: DEFAULT_DURATION_S,
            plant: PlantConfig::default(),
            stack: StackConfig::default(),
            monitor: MonitorConfig::default(),
        }
    }
}

/// The plant's settings: its dynamics, where it starts, the air, the surroundings, the ray-cast
/// sensors it carries (their true readings; their noise is the stack's), the rotors' faults.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// Dynamics backend.
    pub backend: BackendKind,
    /// State at `t = 0`.
    pub initial_state: VehicleState,
    /// Constant wind, world frame, m/s.
    pub wind_world: Vector3<f64>,
    /// Dryden turbulence on top of the wind (none by default).
    pub turbulence: Option<Turbulence>,
    /// Rotors start at the hover thrust (a vehicle already flying) rather than at 0.
    pub rotors_start_at_hover: bool,
    /// Adds the gyroscopic term `−J⁻¹(ω × Jω)` to the model backend (model (1) omits it; rapier
    /// always has it).
    pub model_gyroscopic: bool,
    /// Obstacles and the collision policy (shared between runs).
    pub environment: Arc<Environment>,
    /// A range finder on the vehicle (none by default).
    pub range_finder: Option<crate::RangeFinder>,
    /// Depth cameras and lidars on the vehicle, cast against the obstacles (none by default).
    pub ray_sensors: Vec<crate::RaySensor>,
    /// Rotors that fail or weaken (none by default).
    pub rotor_faults: Vec<RotorFault>,
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            backend: BackendKind::Rapier,
            initial_state: VehicleState::at_rest(Vector3::zeros()),
            wind_world: Vector3::zeros(),
            turbulence: None,
            rotors_start_at_hover: true,
            model_gyroscopic: false,
            environment: Arc::new(Environment::default()),
            range_finder: None,
            ray_sensors: Vec::new(),
            rotor_faults: Vec::new(),
        }
    }
}

/// The flight stack's settings: the control rate, the sensors and estimator it flies on, the
/// faults of what it sees and does.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StackConfig {
    /// Controller rate, Hz; must divide the physics rate.
    pub control_rate_hz: f64,
    /// Sensors and the estimator the controller flies on (`None`, the default: the controller
    /// sees the true state).
    pub sensing: Option<crate::Sensing>,
    /// Measurement noise and dropouts, a controller's NaN (none by default).
    pub faults: StackFaults,
}

impl Default for StackConfig {
    fn default() -> Self {
        Self {
            control_rate_hz: DEFAULT_CONTROL_RATE_HZ,
            sensing: None,
            faults: StackFaults::default(),
        }
    }
}

/// The monitor's settings: where the vehicle may fly.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MonitorConfig {
    /// Where the vehicle may fly (`None`: anywhere).
    pub bounds: Option<Bounds>,
}

/// Dryden turbulence of a run (see [`crate::plant::Dryden`]): its severity, the altitude its intensities
/// and scale lengths are taken at, and its seed. The airspeed of the frozen-turbulence hypothesis
/// is the mean wind's speed (at least 1 m/s); the longitudinal gust blows along the mean wind's
/// horizontal direction (world x in still air).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Turbulence {
    /// MIL-F-8785C's level.
    pub severity: crate::TurbulenceSeverity,
    /// Altitude of the model, m (below 10 ft, 10 ft).
    pub altitude_m: f64,
    /// Seed of the gusts.
    pub seed: u64,
}

impl Turbulence {
    /// The gust process for a run of `config` stepped every `dt_s`, and the rotation from its
    /// `(u, v, w)` axes to the world frame.
    pub(crate) fn process(
        &self,
        wind_world: &Vector3<f64>,
        dt_s: f64,
    ) -> (crate::Dryden, nalgebra::Rotation3<f64>) {
        let params =
            crate::DrydenParams::low_altitude(self.severity, self.altitude_m, wind_world.norm());
        let heading = if wind_world.x.hypot(wind_world.y) > 1e-9 {
            wind_world.y.atan2(wind_world.x)
        } else {
            0.0
        };
        (
            crate::Dryden::new(params, dt_s, self.seed),
            nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), heading),
        )
    }
}

impl SimulationConfig {
    /// Physics steps per control update; an error unless the control rate divides the physics
    /// rate exactly.
    pub fn control_divider(&self) -> Result<u64, SimError> {
        quadsim_core::PeriodSteps::of(self.stack.control_rate_hz, 1.0 / self.physics_rate_hz)
            .exact()
            .ok_or(SimError::ControlRateDoesNotDivide {
                physics_rate_hz: self.physics_rate_hz,
                control_rate_hz: self.stack.control_rate_hz,
            })
    }

    /// Number of physics steps of the run.
    pub fn total_steps(&self) -> u64 {
        (self.duration_s * self.physics_rate_hz).round() as u64
    }

    /// Whether a run of these settings can share a rapier world with others (a [`crate::Fleet`]):
    /// the rapier backend and, among obstacles, `on_collision = "stop"` (a shared world has no
    /// contact response).
    pub fn check_shareable(&self) -> Result<(), SimError> {
        if self.plant.backend != BackendKind::Rapier {
            return Err(SimError::NotShareable {
                reason: format!("backend {}; allowed: rapier", self.plant.backend),
            });
        }
        if !self.plant.environment.obstacles.is_empty()
            && self.plant.environment.on_collision != crate::CollisionPolicy::Stop
        {
            return Err(SimError::NotShareable {
                reason: "on_collision = \"continue\" among obstacles (a shared world has no \
                         contact response); allowed: \"stop\""
                    .into(),
            });
        }
        Ok(())
    }

    /// Whether a run of these settings can be a vehicle of a [`crate::Swarm`]: the rapier
    /// backend (the swarm's world detects the contacts and answers them by its own policy).
    pub fn check_swarmable(&self) -> Result<(), SimError> {
        if self.plant.backend != BackendKind::Rapier {
            return Err(SimError::NotShareable {
                reason: format!("backend {}; allowed in a swarm: rapier", self.plant.backend),
            });
        }
        Ok(())
    }

    /// Checks the rates and the duration alone (what sampling the reference over the run needs
    /// before the rest of the configuration exists); [`Self::validate`] includes it.
    pub fn validate_timing(&self) -> Result<(), SimError> {
        let positive = |field: &str, value: f64, max: f64| {
            OutOfRange::check(
                field,
                value,
                value.is_finite() && value > 0.0 && value <= max,
                format!("(0, {max}]"),
            )
        };
        positive("physics_rate_hz", self.physics_rate_hz, 1.0e6)?;
        positive("control_rate_hz", self.stack.control_rate_hz, 1.0e6)?;
        positive("duration_s", self.duration_s, 1.0e6)?;
        self.control_divider()?;
        if self.total_steps() > 1_000_000_000 {
            return Err(SimError::OutOfRange(OutOfRange::new(
                "duration_s",
                self.duration_s,
                format!(
                    "at most 1e9 physics steps ({} s at this rate)",
                    1e9 / self.physics_rate_hz
                ),
            )));
        }
        Ok(())
    }

    /// Checks every number; see [`SimError`] for what is rejected.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_timing()?;
        if !self.plant.initial_state.is_finite() {
            return Err(SimError::NonFiniteInitialState);
        }
        if !self.plant.wind_world.iter().all(|x| x.is_finite()) {
            let w = self.plant.wind_world;
            return Err(SimError::OutOfRange(OutOfRange::new(
                "wind_world",
                format!("[{}, {}, {}]", w.x, w.y, w.z),
                "finite numbers (m/s)",
            )));
        }
        if let Some(b) = &self.monitor.bounds
            && !b.contains(&self.plant.initial_state.position_world)
        {
            return Err(SimError::StartsOutOfBounds);
        }
        if let Some(n) = &self.stack.faults.noise {
            n.validate().map_err(|e| e.within("faults.noise"))?;
        }
        if let Some(s) = &self.stack.sensing {
            s.validate().map_err(|e| e.within("sensing"))?;
        }
        Ok(())
    }
}
