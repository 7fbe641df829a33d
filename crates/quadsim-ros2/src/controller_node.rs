//! [`ControllerNode`]: a quadsim [`Controller`] as a ROS 2 node — the other side of a
//! [`crate::Ros2Stack`] with the `wrench` input, written in Rust.

use std::time::{Duration, Instant};

use nalgebra::UnitQuaternion;
use quadsim_core::{
    AppliedInput, Command, ControlInput, Controller, FlatOutput, Measurement, RangeVec,
    VehicleParams, VehicleState,
};
use ros2_client::dds::rustdds::mio1::{Events, Interest, Poll, Token};
use ros2_client::{Context, Node};

use crate::bridge::{
    BridgeOptions, TopicPublisher, create_error, join_graph, publisher, reliable_qos, subscription,
};
use crate::error::Ros2Error;
use crate::msg::geometry_msgs::{Wrench, WrenchStamped};
use crate::msg::nav_msgs::Odometry;
use crate::msg::std_msgs::Header;

/// A quadsim [`Controller`] flying a vehicle over ROS 2: each `odom` it receives is answered
/// with one `cmd_wrench` stamped with the odometry's stamp (what lockstep waits for). The
/// measurement is the odometry (pose in `odom`, twist in `base_link` turned into the world);
/// the reference is fixed.
pub struct ControllerNode {
    controller: Box<dyn Controller>,
    reference: FlatOutput,
    odom: ros2_client::dds::Subscription<Odometry>,
    command: TopicPublisher<WrenchStamped>,
    poll: Poll,
    events: Events,
    last_stamp_s: Option<f64>,
    applied: AppliedInput,
    answered: u64,
    _node: Node,
    _context: Context,
}

impl std::fmt::Debug for ControllerNode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ControllerNode")
            .field("controller", &self.controller.name())
            .field("answered", &self.answered)
            .finish_non_exhaustive()
    }
}

const ODOM: Token = Token(1);

impl ControllerNode {
    /// The node `options.node_name`, in the vehicle's namespace `options.namespace`, flying
    /// `controller` (reset for a vehicle of `params`) toward `reference`.
    ///
    /// # Errors
    /// [`Ros2Error`] when the participant, the node or its endpoints cannot be made.
    pub fn new(
        options: &BridgeOptions,
        mut controller: Box<dyn Controller>,
        params: VehicleParams,
        reference: FlatOutput,
    ) -> Result<Self, Ros2Error> {
        let (context, mut node) = join_graph(options)?;
        let ns = format!("/{}", options.namespace.trim_matches('/'));
        let mut odom = subscription::<Odometry>(&mut node, &ns, "odom", reliable_qos())?;
        let command = publisher::<WrenchStamped>(&mut node, &ns, "cmd_wrench", reliable_qos())?;
        let poll = Poll::new().map_err(|e| create_error("a poll", e))?;
        poll.registry()
            .register(&mut odom, ODOM, Interest::READABLE)
            .map_err(|e| create_error("the odom subscription's poll", e))?;
        let at_rest = Measurement {
            time_s: 0.0,
            state: VehicleState::at_rest(reference.position_world),
            ranges_m: RangeVec::new(),
        };
        controller.reset(&params, &at_rest);
        Ok(Self {
            controller,
            reference,
            // The rotors' share is not known here: thrust and torque are what the node sent.
            applied: AppliedInput::zero(4),
            odom,
            command,
            poll,
            events: Events::with_capacity(8),
            last_stamp_s: None,
            answered: 0,
            _node: node,
            _context: context,
        })
    }

    /// Odometries answered so far.
    pub fn answered(&self) -> u64 {
        self.answered
    }

    /// Answers odometries until none has come for `idle` since the last one (the run is over),
    /// waiting at most `first` for the first one.
    ///
    /// # Errors
    /// As [`Self::spin`].
    pub fn spin_until_idle(&mut self, idle: Duration, first: Duration) -> Result<u64, Ros2Error> {
        let started = Instant::now();
        while self.answered == 0 && started.elapsed() < first {
            self.spin(Duration::from_millis(100))?;
        }
        self.spin(idle)
    }

    /// Answers odometries until none has come for `idle` (the run is over).
    ///
    /// # Errors
    /// [`Ros2Error::Publish`] when a command cannot be published, [`Ros2Error::OutOfRange`] for a
    /// controller that commands rotor thrusts.
    pub fn spin(&mut self, idle: Duration) -> Result<u64, Ros2Error> {
        let mut last = Instant::now();
        while last.elapsed() < idle {
            match self.odom.take() {
                Ok(Some((odometry, _))) => {
                    self.answer(&odometry)?;
                    last = Instant::now();
                }
                Ok(None) => {
                    let _ = self
                        .poll
                        .poll(&mut self.events, Some(Duration::from_millis(1)));
                }
                Err(_) => {}
            }
        }
        Ok(self.answered)
    }

    fn answer(&mut self, odometry: &Odometry) -> Result<(), Ros2Error> {
        let stamp_s = crate::msg::s_from_time(&odometry.header.stamp);
        let dt_s = self.last_stamp_s.map_or(0.0, |t| (stamp_s - t).max(0.0));
        self.last_stamp_s = Some(stamp_s);
        let measurement = Measurement {
            time_s: stamp_s,
            state: state_of(odometry),
            ranges_m: RangeVec::new(),
        };
        let command = self.controller.update(&ControlInput {
            dt_s,
            measurement: &measurement,
            reference: &self.reference,
            applied: &self.applied,
        });
        let (thrust_n, torque_body) = match command {
            Command::ThrustTorque {
                thrust_n,
                torque_body,
            } => (thrust_n, torque_body),
            // The wrench input takes a collective thrust and torques.
            Command::RotorThrusts(_) => {
                return Err(Ros2Error::OutOfRange {
                    field: "ControllerNode's controller",
                    value: format!("{} (commands rotor thrusts)", self.controller.name()),
                    allowed: "a controller that commands thrust and torques (Command::ThrustTorque)",
                });
            }
        };
        self.applied.thrust_n = thrust_n;
        self.applied.torque_body = torque_body;
        self.command.publish(WrenchStamped {
            header: Header::new(odometry.header.stamp, &odometry.child_frame_id),
            wrench: Wrench {
                force: nalgebra::Vector3::new(0.0, 0.0, thrust_n).into(),
                torque: torque_body.into(),
            },
        })?;
        self.answered += 1;
        Ok(())
    }
}

/// The state an odometry gives (its twist turned from the body into the world).
pub fn state_of(odometry: &Odometry) -> VehicleState {
    let p = odometry.pose.pose.position;
    let q = odometry.pose.pose.orientation;
    let attitude = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
    let velocity_body: nalgebra::Vector3<f64> = odometry.twist.twist.linear.into();
    VehicleState {
        position_world: p.into(),
        velocity_world: attitude.transform_vector(&velocity_body),
        attitude,
        rates_body: odometry.twist.twist.angular.into(),
    }
}
