//! [`Ros2Stack`]: a ROS 2 node in quadsim's loop, around quadsim's own flight stack.

use std::time::{Duration, Instant};

use quadsim_core::{Estimate, FlatOutput, Outcome, SensorRecord, Telemetry, VehicleState};
use quadsim_model::VehicleModel;
use quadsim_sensors::ImuTruth;
use quadsim_sim::{
    stack::EstimationSummary, stack::FlightStack, stack::PlantOutput, stack::StackCommand,
};

use crate::bridge::{Received, Ros2Bridge};
use crate::clock::ClockMode;
use crate::error::Ros2Error;
use crate::frames::{self, VehicleFrames};
use crate::input::{self, InputLevel, NodeCommand, Refusal};
use crate::messages;
use crate::msg::rosgraph_msgs::Clock;
use crate::msg::tf2_msgs::TFMessage;
use crate::msg::{Time, time_from_s};
use crate::setpoint::SetpointHandle;

/// Telemetry keys of [`Ros2Stack`] (after the inner stack's own).
pub mod telemetry_keys {
    /// Exchanges with the node so far.
    pub const EXCHANGES: &str = "ros2_exchanges";
    /// Commands refused so far (wrong frame, wrong length, lateral force).
    pub const REFUSED: &str = "ros2_refused";
    /// Commands dropped as stale (stamped before the period awaited) so far.
    pub const STALE: &str = "ros2_stale";
    /// The last exchange's wait for the node's command, wall clock, ms.
    pub const WAIT_MS: &str = "ros2_wait_ms";
}

/// How long the first exchange waits for the node to appear at most, however short the
/// lockstep time-out: DDS discovery and a Python node's start take seconds.
const FIRST_CONTACT: Duration = Duration::from_secs(60);

/// The wall-clock waits of the node's commands, for the run's report.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExchangeStats {
    /// Exchanges made.
    pub exchanges: u64,
    /// Commands refused, with the last reason.
    pub refused: u64,
    /// The last refusal, in words.
    pub last_refusal: Option<String>,
    /// Stale commands dropped.
    pub stale: u64,
    /// Each lockstep exchange's round trip (observation published → its command taken), µs,
    /// from the second exchange on (the first includes the node's start).
    pub round_trips_us: Vec<u32>,
}

/// How the stack is set up.
#[derive(Debug, Clone)]
pub struct Ros2StackOptions {
    /// The command level.
    pub input: InputLevel,
    /// The clock.
    pub clock: ClockMode,
    /// Physics steps per exchange (the node's control period).
    pub exchange_divider: u64,
    /// The physics step, s.
    pub dt_s: f64,
    /// The vehicle's frames.
    pub frames: VehicleFrames,
    /// Who publishes `/clock` (in a swarm, shared: once per time).
    pub clock_publisher: crate::ClockPublisher,
    /// The IMU model's covariances (gyroscope, accelerometer), for a world with sensors
    /// ([`messages::imu_covariances`]).
    pub imu_covariances: Option<[crate::msg::Covariance3; 2]>,
}

/// A ROS 2 node in quadsim's loop. Every exchange period (the node's control period), at the
/// start of the physics step, the stack publishes `/clock`, `odom`, `pose`, `imu`, `/tf` and
/// `rotor_speeds` stamped with the step's sim time, then takes the node's command (in lockstep:
/// waits for the one stamped with that time).
///
/// Around quadsim's own stack (`inner`: its sensors and estimator, the world's controller):
/// with a direct input ([`InputLevel::is_direct`]) the node's command flies the vehicle and the
/// inner stack's only its sensors serve (its controller's command is not used); with a
/// set-point input the world's controller flies toward the node's set-points, through the
/// [`crate::SetpointTrajectory`] the inner stack was built with.
///
/// A non-finite command ends the run `non_finite`; a command in the wrong frame (or otherwise
/// refused, [`Refusal`]) is dropped with its reason counted and kept, and the
/// last command holds; in lockstep the stack waits on for one it can take. The counts so far:
/// [`Self::stats`], or the [`SharedStats`] it was made with.
pub struct Ros2Stack {
    bridge: Ros2Bridge,
    inner: Box<dyn FlightStack>,
    options: Ros2StackOptions,
    model: std::sync::Arc<VehicleModel>,
    setpoints: Option<SetpointHandle>,
    imu: ImuTruth,
    wall_start: Option<Instant>,
    /// The exchanges' counts, written at each exchange and read by the run's report.
    stats: SharedStats,
    telemetry: Telemetry,
    last_wait_ms: f64,
}

/// [`ExchangeStats`] shared between a running [`Ros2Stack`] and whoever reads them (the run's
/// report): updated at every exchange.
#[derive(Debug, Clone, Default)]
pub struct SharedStats(std::sync::Arc<std::sync::Mutex<ExchangeStats>>);

impl SharedStats {
    /// A copy of the stats now.
    pub fn snapshot(&self) -> ExchangeStats {
        self.lock().clone()
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, ExchangeStats> {
        self.0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

/// Checks `options` for `model`.
///
/// # Errors
/// [`Ros2Error::OutOfRange`] for an exchange period of 0 steps, or rotor speeds for a vehicle
/// without a motor model.
pub fn check(options: &Ros2StackOptions, model: &VehicleModel) -> Result<(), Ros2Error> {
    if options.exchange_divider == 0 {
        return Err(Ros2Error::OutOfRange {
            field: "ros2 rate_hz",
            value: "0 physics steps".into(),
            allowed: "at most the physics rate, and dividing it",
        });
    }
    if options.input == InputLevel::RotorSpeeds && model.rotors().iter().any(|r| r.motor.is_none())
    {
        return Err(Ros2Error::OutOfRange {
            field: "ros2 input",
            value: "rotor_speeds".into(),
            allowed: "rotor speeds need a vehicle whose rotors have a motor model (<quadsim><motor>); use `wrench`",
        });
    }
    Ok(())
}

impl std::fmt::Debug for Ros2Stack {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Ros2Stack")
            .field("inner", &self.inner.name())
            .field("options", &self.options)
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

impl Ros2Stack {
    /// The stack around `inner` for `model`, talking through `bridge`; `setpoints` feeds the
    /// trajectory `inner` was built with (set-point inputs only); the exchanges are counted
    /// into `stats`. The options must have passed [`check`] ([`crate::Ros2Attachment`] does it).
    pub fn new(
        bridge: Ros2Bridge,
        inner: Box<dyn FlightStack>,
        model: std::sync::Arc<VehicleModel>,
        setpoints: Option<SetpointHandle>,
        options: Ros2StackOptions,
        stats: SharedStats,
    ) -> Self {
        Self {
            bridge,
            inner,
            imu: ImuTruth::new(options.dt_s),
            options,
            model,
            setpoints,
            wall_start: None,
            stats,
            telemetry: Telemetry::new(),
            last_wait_ms: 0.0,
        }
    }

    /// What the exchanges so far came to.
    pub fn stats(&self) -> ExchangeStats {
        self.stats.snapshot()
    }

    /// The bridge.
    pub fn bridge(&self) -> &Ros2Bridge {
        &self.bridge
    }

    fn publish_state(&mut self, plant: &PlantOutput<'_>, stamp: Time) -> Result<(), Ros2Error> {
        let p = &self.bridge.publishers;
        let f = &self.options.frames;
        if self.options.clock_publisher.take(stamp.to_nanos()) {
            p.clock.publish(Clock { clock: stamp })?;
        }
        p.odom.publish(frames::odometry(plant.state, stamp, f))?;
        p.pose
            .publish(frames::pose_stamped(plant.state, stamp, f))?;
        p.tf.publish(TFMessage {
            transforms: vec![frames::odom_to_base_link(plant.state, stamp, f)],
        })?;
        let imu = messages::imu(
            plant.state,
            self.inner
                .sensors()
                .zip(self.options.imu_covariances.as_ref()),
            self.imu.specific_force_body(plant.state),
            stamp,
            f,
        );
        self.bridge.publishers.imu.publish(imu)?;
        let speeds = messages::rotor_speeds(&self.model, plant.applied);
        self.bridge.publishers.rotor_speeds.publish(speeds)
    }

    /// Holds the wall clock back to sim time (real-time runs).
    fn pace(&mut self, time_s: f64) {
        let start = *self.wall_start.get_or_insert_with(Instant::now);
        if self.options.clock == ClockMode::RealTime {
            let due = start + Duration::from_secs_f64(time_s);
            let now = Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            }
        }
    }

    /// A received command checked and converted, or why not.
    fn decode(&self, received: &Received, state: &VehicleState) -> Result<NodeCommand, Refusal> {
        let f = &self.options.frames;
        match received {
            Received::Wrench(m) => input::from_wrench(m, f),
            Received::RotorSpeeds(m) => input::from_rotor_speeds(m, &self.model),
            Received::Pose(m) => input::from_pose(m, f),
            Received::Velocity(m) => input::from_twist(m, f, state),
        }
    }

    /// The node's command for the exchange at `stamp`: in lockstep the first one it can take
    /// stamped so (waiting), else the newest one there now. `Err` ends the run.
    fn take_command(
        &mut self,
        plant: &PlantOutput<'_>,
        stamp_ns: i64,
    ) -> Result<Option<NodeCommand>, Outcome> {
        let started = Instant::now();
        let first = self.stats.lock().exchanges == 0;
        let timeout = match self.options.clock {
            ClockMode::Lockstep { timeout } if first => timeout.max(FIRST_CONTACT),
            ClockMode::Lockstep { timeout } => timeout,
            _ => Duration::ZERO,
        };
        let lockstep = matches!(self.options.clock, ClockMode::Lockstep { .. });
        let deadline = started + timeout;
        let mut taken = None;
        loop {
            let received = if lockstep {
                self.bridge.take_until(deadline)
            } else {
                self.bridge.try_take()
            };
            let Some(received) = received else { break };
            // Rotor speeds carry no stamp: in lockstep each answers the exchange awaited.
            let stamp = received.stamp_ns().unwrap_or(stamp_ns);
            if lockstep && stamp < stamp_ns {
                self.stats.lock().stale += 1;
                continue;
            }
            match self.decode(&received, plant.state) {
                Ok(c) => {
                    taken = Some(c);
                    if lockstep {
                        break;
                    }
                }
                Err(Refusal::NonFinite { what }) => {
                    return Err(Outcome::NonFinite {
                        time_s: plant.time_s,
                        what: non_finite_what(what),
                    });
                }
                Err(refusal) => {
                    let mut stats = self.stats.lock();
                    stats.refused += 1;
                    stats.last_refusal = Some(format!(
                        "t = {:.3} s on {}: {refusal}",
                        plant.time_s,
                        self.bridge.command_topic()
                    ));
                }
            }
        }
        let waited = started.elapsed();
        self.last_wait_ms = waited.as_secs_f64() * 1e3;
        if lockstep && taken.is_none() {
            return Err(Outcome::NodeSilent {
                time_s: plant.time_s,
                waited_s: waited.as_secs_f64(),
                topic: self.bridge.command_topic().to_string(),
            });
        }
        if lockstep && !first {
            let round_trip_us = waited.as_micros().min(u32::MAX as u128) as u32;
            self.stats.lock().round_trips_us.push(round_trip_us);
        }
        Ok(taken)
    }

    /// Publishes the state and takes the node's command: the exchange of a due step.
    fn exchange(&mut self, plant: &PlantOutput<'_>) -> Result<Option<NodeCommand>, Outcome> {
        self.pace(plant.time_s);
        let stamp = time_from_s(plant.time_s);
        let first = self.stats.lock().exchanges == 0;
        if first && matches!(self.options.clock, ClockMode::Lockstep { .. }) {
            self.wait_for_node();
        }
        if self.publish_state(plant, stamp).is_err() {
            return Err(Outcome::NodeSilent {
                time_s: plant.time_s,
                waited_s: 0.0,
                topic: self.bridge.publishers.odom.topic().to_string(),
            });
        }
        let command = self.take_command(plant, stamp.to_nanos());
        self.stats.lock().exchanges += 1;
        command
    }

    /// Waits (at most [`FIRST_CONTACT`]) until the node subscribes to the state and publishes
    /// commands: DDS drops what is published before a subscriber matches.
    fn wait_for_node(&self) {
        let started = Instant::now();
        let state_topic = self.bridge.publishers.odom.topic().to_string();
        while started.elapsed() < FIRST_CONTACT {
            if self.bridge.peers_present(&[&state_topic], true) {
                // Discovery seen; give the endpoints' matching a moment to settle.
                std::thread::sleep(Duration::from_millis(200));
                return;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

fn non_finite_what(what: &'static str) -> &'static str {
    match what {
        "wrench.force" | "wrench.torque" => "ROS 2 wrench command",
        "rotor speeds" => "ROS 2 rotor speeds command",
        _ => "ROS 2 set-point",
    }
}

impl FlightStack for Ros2Stack {
    fn name(&self) -> &str {
        if self.options.input.is_direct() {
            "ros2"
        } else {
            self.inner.name()
        }
    }

    fn step(&mut self, plant: &PlantOutput<'_>) -> StackCommand {
        let due = plant.step.is_multiple_of(self.options.exchange_divider);
        let result = if !due {
            let inner = self.inner.step(plant);
            if self.options.input.is_direct() {
                StackCommand::Hold
            } else {
                inner
            }
        } else if self.options.input.is_direct() {
            // The sensors sample this step before their reading is published.
            let _ = self.inner.step(plant);
            match self.exchange(plant) {
                Ok(Some(NodeCommand::Direct(c))) => StackCommand::New(c),
                Ok(_) => StackCommand::Hold,
                Err(outcome) => StackCommand::End(outcome),
            }
        } else {
            match self.exchange(plant) {
                Ok(command) => {
                    if let (Some(NodeCommand::Setpoint(s)), Some(h)) = (command, &self.setpoints) {
                        h.set(&s, plant.time_s);
                        // The reference of this very step is the new set-point's.
                        self.inner.advance(plant.time_s);
                    }
                    self.inner.step(plant)
                }
                Err(outcome) => StackCommand::End(outcome),
            }
        };
        self.imu.observe(plant.state);
        if let StackCommand::New(c) = &result
            && !c.is_finite()
        {
            return StackCommand::NonFinite("controller command");
        }
        result
    }

    fn reference(&self) -> &FlatOutput {
        self.inner.reference()
    }

    fn reads_ranges(&self, step: u64) -> bool {
        self.inner.reads_ranges(step)
    }

    fn advance(&mut self, time_s: f64) {
        self.inner.advance(time_s);
    }

    fn refresh_telemetry(&mut self) {
        self.inner.refresh_telemetry();
        self.telemetry.clear();
        for (k, v) in self.inner.telemetry().entries() {
            self.telemetry.push(k, *v);
        }
        let (exchanges, refused, stale) = {
            let stats = self.stats.lock();
            (stats.exchanges, stats.refused, stats.stale)
        };
        self.telemetry
            .push(telemetry_keys::EXCHANGES, exchanges as f64);
        self.telemetry.push(telemetry_keys::REFUSED, refused as f64);
        self.telemetry.push(telemetry_keys::STALE, stale as f64);
        self.telemetry
            .push(telemetry_keys::WAIT_MS, self.last_wait_ms);
    }

    fn telemetry(&self) -> &Telemetry {
        &self.telemetry
    }

    fn estimate(&self) -> Option<&Estimate> {
        self.inner.estimate()
    }

    fn estimated_state(&self) -> Option<VehicleState> {
        self.inner.estimated_state()
    }

    fn sensors(&self) -> Option<&SensorRecord> {
        self.inner.sensors()
    }

    fn estimation(&self) -> Option<EstimationSummary> {
        self.inner.estimation()
    }

    fn ray_readouts(&self) -> Option<&quadsim_sim::stack::RayReadouts> {
        self.inner.ray_readouts()
    }
}
