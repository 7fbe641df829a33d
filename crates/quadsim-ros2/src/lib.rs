//! # quadsim-ros2
//!
//! quadsim on ROS 2, in pure Rust (RustDDS through `ros2-client`; no ROS installation): a run's
//! vehicle on the ROS graph in sim time, flown by a ROS 2 node.
//!
//! - quadsim is the clock: `/clock` (`rosgraph_msgs/Clock`) and every stamp are sim time, from
//!   0 at the run's start;
//! - it publishes, under the vehicle's namespace (`/quad` by default), REP 103/105 frames (ENU
//!   world `odom`, FLU body `base_link`): `odom` (`nav_msgs/Odometry`, pose in `odom`, twist in
//!   `base_link`), `pose` (`geometry_msgs/PoseStamped`), `imu` (`sensor_msgs/Imu`: quadsim's IMU
//!   model when the world has sensors, else the truth, gravity included as REP 145 says),
//!   `/tf` (`odom → base_link`) and `rotor_speeds` (`std_msgs/Float64MultiArray`, rad/s);
//! - it takes a command at one of four levels ([`InputLevel`]): the paper's thrust and torques
//!   (`cmd_wrench`), rotor speeds (`cmd_rotor_speeds`), a position set-point (`cmd_pose`) or a
//!   velocity set-point (`cmd_vel`), the set-points flown by the world's own controller;
//! - three clocks ([`ClockMode`]): lockstep (each exchange waits for the command stamped with
//!   its time; a silent node ends the run `node_silent`), real time, and as fast as possible.
//!
//! [`Ros2Attachment`] puts a [`Ros2Stack`] into a [`quadsim_sim::SimulationBuilder`]; docs/ros2.md has
//! the topics, QoS and the clocks in full, and how to run your own node.
//!
//! ```
//! use quadsim_ros2::{InputLevel, msg::RosMessage, msg::geometry_msgs::WrenchStamped};
//!
//! assert_eq!(InputLevel::from_name("wrench"), Some(InputLevel::ThrustTorque));
//! assert_eq!(InputLevel::ThrustTorque.topic(), "cmd_wrench");
//! assert_eq!((WrenchStamped::PACKAGE, WrenchStamped::NAME), ("geometry_msgs", "WrenchStamped"));
//! ```
#![warn(missing_docs)]

mod bag;
mod bag_file;
mod bag_vehicle;
mod bridge;
mod clock;
mod controller_node;
mod error;
pub mod frames;
mod input;
pub mod messages;
pub mod msg;
mod setpoint;
mod sink;
mod stack;
mod swarm_bag;

use std::sync::Arc;

use quadsim_core::FlatOutput;
use quadsim_sim::{SimulationBuilder, SimulationConfig};

pub use bag::{BagOptions, BagSink};
pub use bridge::{
    BridgeOptions, CommandSubscription, Received, Ros2Bridge, TopicPublisher, VehiclePublishers,
    domain_id_from_env, latched_qos, reliable_qos, sensor_qos, tf_qos,
};
pub use clock::{ClockMode, ClockPublisher};
pub use controller_node::{ControllerNode, state_of};
pub use error::Ros2Error;
pub use frames::VehicleFrames;
pub use input::{InputLevel, NodeCommand, Refusal, Setpoint};
pub use setpoint::{SetpointHandle, SetpointTrajectory};
pub use sink::{Ros2Sink, SensorPublishers};
pub use stack::{ExchangeStats, Ros2Stack, Ros2StackOptions, SharedStats, check, telemetry_keys};
pub use swarm_bag::{SwarmBag, SwarmBagSink, SwarmBagVehicle};

/// How a run goes onto the ROS graph.
#[derive(Debug, Clone)]
pub struct Ros2Options {
    /// Domain, namespace, node name.
    pub bridge: BridgeOptions,
    /// The command level.
    pub input: InputLevel,
    /// The clock.
    pub clock: ClockMode,
    /// Exchanges with the node per second of sim time (`None`: the world's control rate for a
    /// direct input, 50 Hz for a set-point); must divide the physics rate.
    pub rate_hz: Option<f64>,
    /// The vehicle's frames.
    pub frames: VehicleFrames,
    /// Who publishes `/clock`: the run's own by default; in a swarm one shared by every vehicle,
    /// so that `/clock` goes out once per time, from the first vehicle still flying.
    pub clock_publisher: ClockPublisher,
}

impl Default for Ros2Options {
    fn default() -> Self {
        Self {
            bridge: BridgeOptions::default(),
            input: InputLevel::ThrustTorque,
            clock: ClockMode::LOCKSTEP,
            rate_hz: None,
            frames: VehicleFrames::default(),
            clock_publisher: ClockPublisher::default(),
        }
    }
}

/// Physics steps per exchange at `rate_hz` for a physics rate of `physics_rate_hz`.
///
/// # Errors
/// [`Ros2Error::OutOfRange`] for a rate that is not finite and positive, above the physics
/// rate, or not dividing it into whole steps.
pub fn exchange_divider(rate_hz: f64, physics_rate_hz: f64) -> Result<u64, Ros2Error> {
    let ratio = physics_rate_hz / rate_hz;
    let divider = ratio.round();
    if !rate_hz.is_finite() || rate_hz <= 0.0 || divider < 1.0 || (ratio - divider).abs() > 1e-9 {
        return Err(Ros2Error::OutOfRange {
            field: "ros2 rate_hz",
            value: format!("{rate_hz} Hz (physics at {physics_rate_hz} Hz)"),
            allowed: "positive, at most the physics rate, dividing it into whole steps",
        });
    }
    Ok(divider as u64)
}

/// A run's way onto the ROS graph, ready: the bridge joined, the options checked against the
/// run's settings. [`Self::apply`] puts it into the run's builder.
pub struct Ros2Attachment {
    bridge: Ros2Bridge,
    model: Arc<quadsim_model::VehicleModel>,
    stack_options: Ros2StackOptions,
    start: FlatOutput,
    stats: SharedStats,
    sink: Option<Ros2Sink>,
}

impl std::fmt::Debug for Ros2Attachment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ros2Attachment")
            .field("stack_options", &self.stack_options)
            .finish_non_exhaustive()
    }
}

impl Ros2Attachment {
    /// Joins the ROS graph as `options` say, for a run of `model` with `config`.
    ///
    /// # Errors
    /// [`Ros2Error`] for a bad rate, domain or name, rotor speeds on a vehicle without a motor
    /// model, or a DDS participant that cannot be made.
    pub fn new(
        options: &Ros2Options,
        config: &SimulationConfig,
        model: Arc<quadsim_model::VehicleModel>,
    ) -> Result<Self, Ros2Error> {
        let rate_hz = options.rate_hz.unwrap_or(if options.input.is_direct() {
            config.stack.control_rate_hz
        } else {
            50.0_f64.min(config.stack.control_rate_hz)
        });
        let stack_options = Ros2StackOptions {
            input: options.input,
            clock: options.clock,
            exchange_divider: exchange_divider(rate_hz, config.physics_rate_hz)?,
            dt_s: 1.0 / config.physics_rate_hz,
            frames: options.frames.clone(),
            clock_publisher: options.clock_publisher.clone(),
            imu_covariances: config
                .stack
                .sensing
                .as_ref()
                .map(|s| messages::imu_covariances(s, config.physics_rate_hz)),
        };
        stack::check(&stack_options, &model)?;
        let initial = config.plant.initial_state;
        let mut bridge = Ros2Bridge::new(&options.bridge, options.input)?;
        let sensors = bridge.sensor_publishers(&config.plant)?;
        let exchange_hz = config.physics_rate_hz / stack_options.exchange_divider as f64;
        let sink = Ros2Sink::new(
            sensors,
            options.frames.clone(),
            &model.name,
            &config.plant,
            exchange_hz,
        )?;
        Ok(Self {
            sink: Some(sink),
            bridge,
            model,
            stack_options,
            start: FlatOutput::stationary(initial.position_world, initial.euler_rpy().z),
            stats: SharedStats::default(),
        })
    }

    /// The sink that publishes what the run's monitor writes (images, clouds, `/tf_static`,
    /// diagnostics): hand it to the run beside its log. `None` once taken.
    pub fn take_sink(&mut self) -> Option<Ros2Sink> {
        self.sink.take()
    }

    /// The exchanges' stats, read during and after the run.
    pub fn stats(&self) -> SharedStats {
        self.stats.clone()
    }

    /// Physics steps per exchange.
    pub fn exchange_divider(&self) -> u64 {
        self.stack_options.exchange_divider
    }

    /// `builder`'s run with the node in its loop: the flight stack the builder makes (quadsim's
    /// own, with the world's sensors and controller) wrapped in a [`Ros2Stack`]; for a set-point
    /// input the builder's trajectory replaced by a [`SetpointTrajectory`] that holds the initial
    /// position and yaw until the first set-point.
    pub fn apply(self, builder: SimulationBuilder) -> SimulationBuilder {
        let (builder, setpoints) = if self.stack_options.input.is_direct() {
            (builder, None)
        } else {
            let (trajectory, handle) = SetpointTrajectory::new(&self.start);
            (builder.trajectory(trajectory), Some(handle))
        };
        let Self {
            bridge,
            model,
            stack_options,
            stats,
            ..
        } = self;
        builder.wrap_flight_stack(move |inner| {
            Box::new(Ros2Stack::new(
                bridge,
                inner,
                model,
                setpoints,
                stack_options,
                stats,
            ))
        })
    }
}

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
