//! The raw world file, as serde reads it. Every table denies unknown keys.

use std::path::PathBuf;

use quadsim_control::{FunnelParams, GeometricGains, SmcParams};
use quadsim_sim::{BackendKind, CollisionPolicy};

use crate::obstacle_config::{ObstacleConfig, RangeFinderConfig};
use serde::{Deserialize, Serialize};

/// A world file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorldFile {
    /// A name for tables and output folders (default: the file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Free text.
    #[serde(default)]
    pub description: Option<String>,
    /// The vehicle.
    pub vehicle: VehicleConfig,
    /// The state at `t = 0`.
    #[serde(default)]
    pub initial: InitialConfig,
    /// Rates, duration, backend.
    pub run: RunConfig,
    /// Where the vehicle may fly.
    #[serde(default)]
    pub bounds: Option<BoundsConfig>,
    /// Wind.
    #[serde(default)]
    pub wind: WindConfig,
    /// The reference.
    pub trajectory: TrajectoryConfig,
    /// The controller and its parameters.
    pub controller: ControllerConfig,
    /// External disturbances.
    #[serde(default)]
    pub disturbances: Vec<DisturbanceConfig>,
    /// Further runs of the same world from other initial states (the paper's Fig. 5).
    #[serde(default)]
    pub variants: Vec<VariantConfig>,
    /// Fixed obstacles (the ground among them, if any).
    #[serde(default)]
    pub obstacles: Vec<ObstacleConfig>,
    /// A ray-cast range finder on the vehicle.
    #[serde(default)]
    pub range_finder: Option<RangeFinderConfig>,
    /// Injected faults.
    #[serde(default)]
    pub faults: Vec<FaultConfig>,
    /// Sensors the vehicle carries (none: the controller sees the true state).
    #[serde(default)]
    pub sensors: Vec<crate::SensorConfig>,
    /// The estimator between the sensors and the controller (default: the EKF).
    #[serde(default)]
    pub estimator: Option<crate::EstimatorConfig>,
}

/// One `[[faults]]` entry, chosen by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultConfig {
    /// A rotor that fails or loses efficiency from `time_s` on.
    RotorFailure {
        /// The rotor's index in the URDF's rotor list (0-based).
        rotor: usize,
        /// From when, s.
        time_s: f64,
        /// Fraction of its thrust it still makes (default 0: it fails), in [0, 1].
        #[serde(default)]
        efficiency: f64,
    },
    /// Noise on the measurements the controller sees (its keys: [`quadsim_sim::stack::SensorNoise`]'s
    /// fields, each 0 unless given).
    SensorNoise(quadsim_sim::stack::SensorNoise),
    /// No new measurement between `start_s` and `end_s` (the last one is held).
    Dropout {
        /// Start, s.
        start_s: f64,
        /// End, s.
        end_s: f64,
    },
    /// The controller's command becomes NaN from `time_s` on (to test how runs end).
    ControllerNan {
        /// From when, s.
        time_s: f64,
    },
}

/// One `[[variants]]` entry: the world flown again from another initial state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantConfig {
    /// A name for tables (default: `variant<N>`).
    #[serde(default)]
    pub name: Option<String>,
    /// Initial position, world frame, m (default: the world's).
    #[serde(default)]
    pub initial_position: Option<[f64; 3]>,
    /// Initial roll, pitch, yaw, rad (default: the world's).
    #[serde(default)]
    pub initial_rpy: Option<[f64; 3]>,
}

/// `[vehicle]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    /// URDF file, relative to the world file.
    pub urdf: PathBuf,
    /// Rotor limits as the URDF gives them, or ideal actuators.
    #[serde(default)]
    pub actuators: ActuatorsConfig,
}

/// `vehicle.actuators`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorsConfig {
    /// Rotor thrusts held to the URDF's `[min, max]`, with its motor lag.
    #[default]
    Limited,
    /// No limits, negative thrust allowed, no lag: the paper's model (1).
    Ideal,
}

/// `[initial]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialConfig {
    /// Position, world frame, m.
    pub position: [f64; 3],
    /// Velocity, world frame, m/s.
    pub velocity: [f64; 3],
    /// Roll, pitch, yaw (ZYX), rad.
    pub rpy: [f64; 3],
    /// Body rates, rad/s.
    pub rates_body: [f64; 3],
}

impl Default for InitialConfig {
    fn default() -> Self {
        Self {
            position: [0.0; 3],
            velocity: [0.0; 3],
            rpy: [0.0; 3],
            rates_body: [0.0; 3],
        }
    }
}

/// `[run]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Physics rate, Hz (default 1000).
    #[serde(default = "default_physics_rate")]
    pub physics_rate_hz: f64,
    /// Control rate, Hz (default 1000); must divide the physics rate.
    #[serde(default = "default_control_rate")]
    pub control_rate_hz: f64,
    /// `"rapier"` (default) or `"model"`.
    #[serde(default)]
    pub backend: BackendKind,
    /// Rotors start at the hover thrust (default true).
    #[serde(default = "default_rotors_start_at_hover")]
    pub rotors_start_at_hover: bool,
    /// Adds the gyroscopic term to the model backend (default false, as model (1)).
    #[serde(default)]
    pub model_gyroscopic: bool,
    /// `"stop"` (default: the first contact with an obstacle ends the run with `collision`) or
    /// `"continue"` (contacts are physical and recorded).
    #[serde(default)]
    pub on_collision: CollisionPolicy,
}

// The defaults are the simulator's own, set once in quadsim-sim's configuration.
fn default_physics_rate() -> f64 {
    quadsim_sim::DEFAULT_PHYSICS_RATE_HZ
}

fn default_control_rate() -> f64 {
    quadsim_sim::DEFAULT_CONTROL_RATE_HZ
}

fn default_rotors_start_at_hover() -> bool {
    quadsim_sim::PlantConfig::default().rotors_start_at_hover
}

/// `[bounds]`: the fly-away rule. Leaving the box ends the run with `fly_away`. Without
/// `[bounds]` (or with only `margin_m`), the box is the reference's extent over the run and the
/// start, grown by `margin_m` on every side (default
/// [`crate::DEFAULT_FLY_AWAY_MARGIN_M`]); `min` and `max` give the box instead;
/// `fly_away = false` turns the rule off.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BoundsConfig {
    /// Lower corner, world frame, m (with `max`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<[f64; 3]>,
    /// Upper corner, world frame, m (with `min`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<[f64; 3]>,
    /// Margin of the default box around the reference and the start, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin_m: Option<f64>,
    /// `false`: no fly-away rule at all (default `true`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fly_away: Option<bool>,
}

/// `[wind]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct WindConfig {
    /// Constant wind, world frame, m/s.
    #[serde(default)]
    pub velocity_world: [f64; 3],
    /// Dryden turbulence on top of it (MIL-F-8785C, low altitude): none by default.
    #[serde(default)]
    pub turbulence: Option<quadsim_sim::plant::TurbulenceSeverity>,
    /// Seed of the turbulence.
    #[serde(default)]
    pub turbulence_seed: u64,
    /// Altitude the turbulence's intensities and scale lengths are taken at, m (default: the
    /// initial altitude).
    #[serde(default)]
    pub turbulence_altitude_m: Option<f64>,
}

/// `[trajectory]`, chosen by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum TrajectoryConfig {
    /// Hold a point.
    Hover {
        /// Where, world frame, m.
        position: [f64; 3],
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
    /// The paper's reference (50), optionally with the `y` term blended in.
    PaperReference {
        /// Blend time after `t = 9 s`, s (absent: as printed).
        #[serde(default)]
        smoothing_s: Option<f64>,
    },
    /// Straight flight at constant velocity from `start`.
    Line {
        /// Position at `t = 0`, world frame, m.
        start: [f64; 3],
        /// Velocity, world frame, m/s.
        velocity: [f64; 3],
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
    /// A horizontal circle.
    Circle {
        /// Centre, world frame, m.
        centre: [f64; 3],
        /// Radius, m.
        radius_m: f64,
        /// Time per lap, s.
        period_s: f64,
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
    /// A horizontal figure eight (lemniscate of Gerono) at the centre's height.
    Lemniscate {
        /// Centre, world frame, m.
        centre: [f64; 3],
        /// Half-width along x, m (the half-height along y is half of it).
        amplitude_m: f64,
        /// Time per figure eight, s.
        period_s: f64,
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
    /// Through waypoints, joined by minimum-jerk quintic segments (continuous position,
    /// velocity and acceleration), starting and ending at rest. Give exactly one of `times` and
    /// `max_speed_m_s`.
    Waypoints {
        /// The waypoints, world frame, m (at least 2).
        points: Vec<[f64; 3]>,
        /// When each is reached, s (increasing, one per point).
        #[serde(default)]
        times: Option<Vec<f64>>,
        /// Or: the speed limit the segment times are chosen for, m/s.
        #[serde(default)]
        max_speed_m_s: Option<f64>,
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
    /// Set-points held in turn: the reference jumps to each point at its time (a step input).
    Setpoints {
        /// The points, world frame, m (at least 1).
        points: Vec<[f64; 3]>,
        /// From when each is held, s (≥ 0, increasing, one per point; the first point is also
        /// held before its time).
        times: Vec<f64>,
        /// Yaw, rad.
        #[serde(default)]
        yaw: f64,
    },
}

/// `[controller]`, chosen by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum ControllerConfig {
    /// The geometric SE(3) baseline; any gain may be given (see `GeometricGains`).
    Geometric(GeometricGains),
    /// The paper's UIO-based appointed-time funnel controller (see `FunnelParams`; defaults are
    /// the paper's Table 2 with the spec's §8 funnel sizes).
    Funnel(FunnelParams),
    /// The paper's Case 2 comparator: continuous terminal sliding-mode control with sliding-mode
    /// observers (see `SmcParams`; defaults are the paper's gains with the spec's §8 surface).
    Smc(SmcParams),
}

/// One `[[disturbances]]` entry, chosen by `type`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum DisturbanceConfig {
    /// The paper's Table 1 sinusoids (accelerations × mass and inertia).
    PaperTable1 {
        /// Multiplier on the amplitudes (default 1).
        #[serde(default = "one")]
        scale: f64,
    },
    /// A constant wrench.
    Constant {
        /// Force, world frame, N.
        #[serde(default)]
        force_world: [f64; 3],
        /// Torque, body frame, N·m.
        #[serde(default)]
        torque_body: [f64; 3],
    },
    /// A wrench between two times.
    StepGust {
        /// Force, world frame, N.
        #[serde(default)]
        force_world: [f64; 3],
        /// Torque, body frame, N·m.
        #[serde(default)]
        torque_body: [f64; 3],
        /// Start, s.
        start_s: f64,
        /// End, s (absent: never).
        #[serde(default)]
        end_s: Option<f64>,
    },
}

fn one() -> f64 {
    1.0
}
