use quadsim_core::{LogError, OutOfRange, StartRefused};

/// Why a simulation could not be built or a run could not be logged.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The estimator refused its parameters.
    #[error(transparent)]
    Estimator(#[from] quadsim_estimation::EstimatorError),
    /// A number outside its allowed range, named as [`crate::SimulationConfig`] names it
    /// (`physics_rate_hz`, `sensing.sensors.imu.gyroscope.range`).
    #[error(transparent)]
    OutOfRange(#[from] OutOfRange),
    /// The control rate does not divide the physics rate.
    #[error(
        "control_rate_hz = {control_rate_hz} does not divide physics_rate_hz = {physics_rate_hz}; \
         allowed: physics_rate_hz / control_rate_hz a whole number >= 1"
    )]
    ControlRateDoesNotDivide {
        /// Physics rate, Hz.
        physics_rate_hz: f64,
        /// Control rate, Hz.
        control_rate_hz: f64,
    },
    /// The initial state has a NaN or an infinity.
    #[error("the initial state is not finite")]
    NonFiniteInitialState,
    /// The initial position lies outside the world bounds.
    #[error("the initial position lies outside the world bounds")]
    StartsOutOfBounds,
    /// The model backend cannot start at pitch ±90° (Euler angles are singular there).
    #[error(
        "the model backend needs |pitch| < 90° at the start (Euler angles are singular at ±90°)"
    )]
    SingularInitialAttitude,
    /// The controller refuses the initial state.
    #[error(transparent)]
    StartRefused(#[from] StartRefused),
    /// An obstacle parry cannot use (a degenerate mesh).
    #[error("obstacle {obstacle}: {message}")]
    BadObstacle {
        /// The obstacle's name.
        obstacle: String,
        /// What parry said.
        message: String,
    },
    /// The vehicle starts inside an obstacle (deeper than a resting contact, 1 cm).
    #[error(
        "the vehicle starts {depth_m:.3} m inside obstacle {obstacle}; allowed: at most 0.01 m (resting on it)"
    )]
    StartsInsideObstacle {
        /// The obstacle's name.
        obstacle: String,
        /// Penetration depth, m.
        depth_m: f64,
    },
    /// A run that cannot be flown in a shared rapier world ([`crate::Fleet`]).
    #[error("this run cannot share a rapier world with others: {reason}")]
    NotShareable {
        /// Why.
        reason: String,
    },
    /// Neither a controller nor a flight stack was given to the builder.
    #[error(
        "no controller: give one with SimulationBuilder::controller (or a whole flight stack \
         with SimulationBuilder::flight_stack)"
    )]
    NoController,
    /// An estimator was given without sensors to feed it.
    #[error("an estimator needs sensors: set the sensing as well")]
    EstimatorWithoutSensors,
    /// A vehicle of a swarm could not be built or started (the vehicle named, then why).
    #[error("vehicle {vehicle}: {source}")]
    InVehicle {
        /// The vehicle's name.
        vehicle: String,
        /// Why.
        source: Box<SimError>,
    },
    /// Two vehicles of a swarm have the same name.
    #[error("two vehicles are named {name}; allowed: a different name for each")]
    DuplicateVehicle {
        /// The name.
        name: String,
    },
    /// Two vehicles of a swarm start touching or overlapping.
    #[error(
        "vehicles {first} and {second} start {depth_m:.3} m into each other; allowed: apart (more than 0.001 m)"
    )]
    VehiclesOverlap {
        /// The one listed first.
        first: String,
        /// The other.
        second: String,
        /// Penetration depth, m (0: touching).
        depth_m: f64,
    },
    /// A swarm without vehicles, or with a setting its vehicles cannot meet.
    #[error("swarm: {reason}")]
    BadSwarm {
        /// Why.
        reason: String,
    },
    /// A log sink failed.
    #[error(transparent)]
    Log(#[from] LogError),
}
