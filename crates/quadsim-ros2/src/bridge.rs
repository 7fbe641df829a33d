//! [`Ros2Bridge`]: quadsim's DDS participant, its node, the vehicle's publishers and the command
//! subscription, over RustDDS (no ROS installation).

use std::time::{Duration, Instant};

use ros2_client::dds::rustdds::mio1::{Events, Interest, Poll, Token};
use ros2_client::qos::{Durability, History, Reliability, WhenFull};
use ros2_client::{Context, MessageTypeName, Name, Node, NodeName, NodeOptions, QosProfile};
use serde::de::DeserializeOwned;

use crate::error::Ros2Error;
use crate::input::InputLevel;
use crate::msg::RosMessage;
use crate::msg::geometry_msgs::{PoseStamped, TwistStamped, WrenchStamped};
use crate::msg::nav_msgs::Odometry;
use crate::msg::rosgraph_msgs::Clock;
use crate::msg::sensor_msgs::Imu;
use crate::msg::std_msgs::Float64MultiArray;
use crate::msg::tf2_msgs::TFMessage;

/// Where the bridge is on the ROS graph.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BridgeOptions {
    /// The DDS domain (ROS_DOMAIN_ID); `None`: the environment's `ROS_DOMAIN_ID`, else 0.
    pub domain_id: Option<u16>,
    /// The vehicle's namespace (its topics are `/<namespace>/odom`, …), without slashes.
    pub namespace: String,
    /// quadsim's node name.
    pub node_name: String,
}

impl Default for BridgeOptions {
    fn default() -> Self {
        Self {
            domain_id: None,
            namespace: "quad".to_string(),
            node_name: "quadsim".to_string(),
        }
    }
}

/// The domain of `ROS_DOMAIN_ID` (RustDDS does not read it), 0 when unset.
///
/// # Errors
/// [`Ros2Error::DomainId`] for a value that is not a domain id (0–232).
pub fn domain_id_from_env() -> Result<u16, Ros2Error> {
    match std::env::var("ROS_DOMAIN_ID") {
        Err(_) => Ok(0),
        Ok(v) if v.trim().is_empty() => Ok(0),
        Ok(v) => match v.trim().parse::<u16>() {
            Ok(id) if id <= 232 => Ok(id),
            _ => Err(Ros2Error::DomainId { value: v }),
        },
    }
}

/// Sensor data: best effort, the last 5 (ROS's `qos_profile_sensor_data`).
pub fn sensor_qos() -> QosProfile {
    QosProfile::subscription_default().history(History::KeepLast { depth: 5 })
}

/// State and commands: reliable, the last 10 (ROS's default).
pub fn reliable_qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability(Reliability::Reliable {
            when_full: WhenFull::Wait(Duration::from_millis(100)),
        })
        .history(History::KeepLast { depth: 10 })
}

/// `/tf`: reliable, the last 100 (tf2's listener's).
pub fn tf_qos() -> QosProfile {
    reliable_qos().history(History::KeepLast { depth: 100 })
}

/// Latched (`/tf_static`, the world's markers): reliable, transient local, the last 1.
pub fn latched_qos() -> QosProfile {
    reliable_qos()
        .durability(Durability::TransientLocal)
        .history(History::KeepLast { depth: 1 })
}

/// A publisher with the topic it publishes on.
pub struct TopicPublisher<M: RosMessage> {
    topic: String,
    publisher: ros2_client::dds::Publisher<M>,
}

impl<M: RosMessage> TopicPublisher<M> {
    /// The topic's full name.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Publishes `message`.
    ///
    /// # Errors
    /// [`Ros2Error::Publish`] when RustDDS cannot write it.
    pub fn publish(&self, message: M) -> Result<(), Ros2Error> {
        self.publisher
            .publish(message)
            .map_err(|e| Ros2Error::Publish {
                topic: self.topic.clone(),
                message: format!("{e:?}"),
            })
    }
}

/// The subscription to the commands of the run's input level.
pub enum CommandSubscription {
    /// `cmd_wrench`.
    Wrench(ros2_client::dds::Subscription<WrenchStamped>),
    /// `cmd_rotor_speeds`.
    RotorSpeeds(ros2_client::dds::Subscription<Float64MultiArray>),
    /// `cmd_pose`.
    Pose(ros2_client::dds::Subscription<PoseStamped>),
    /// `cmd_vel`.
    Velocity(ros2_client::dds::Subscription<TwistStamped>),
}

/// A command as received, before it is checked.
#[derive(Debug, Clone, PartialEq)]
pub enum Received {
    /// From `cmd_wrench`.
    Wrench(WrenchStamped),
    /// From `cmd_rotor_speeds` (no header: stamped by the time it answers, see
    /// [`crate::Ros2Stack`]).
    RotorSpeeds(Float64MultiArray),
    /// From `cmd_pose`.
    Pose(PoseStamped),
    /// From `cmd_vel`.
    Velocity(TwistStamped),
}

impl Received {
    /// The stamp, ns (`None` for rotor speeds, which have no header).
    pub fn stamp_ns(&self) -> Option<i64> {
        match self {
            Received::Wrench(m) => Some(m.header.stamp.to_nanos()),
            Received::RotorSpeeds(_) => None,
            Received::Pose(m) => Some(m.header.stamp.to_nanos()),
            Received::Velocity(m) => Some(m.header.stamp.to_nanos()),
        }
    }
}

/// The vehicle's publishers.
pub struct VehiclePublishers {
    /// `/clock`.
    pub clock: TopicPublisher<Clock>,
    /// `odom`.
    pub odom: TopicPublisher<Odometry>,
    /// `pose`.
    pub pose: TopicPublisher<PoseStamped>,
    /// `imu`.
    pub imu: TopicPublisher<Imu>,
    /// `/tf`.
    pub tf: TopicPublisher<TFMessage>,
    /// `rotor_speeds`.
    pub rotor_speeds: TopicPublisher<Float64MultiArray>,
}

/// quadsim on the ROS graph: one DDS participant, one node, the vehicle's publishers and the
/// command subscription of one input level.
pub struct Ros2Bridge {
    node: Node,
    /// The vehicle's publishers.
    pub publishers: VehiclePublishers,
    commands: CommandSubscription,
    command_topic: String,
    poll: Poll,
    events: Events,
    namespace: String,
    // Last: the participant outlives its node's entities.
    _context: Context,
}

pub(crate) fn create_error(what: impl Into<String>, e: impl std::fmt::Debug) -> Ros2Error {
    Ros2Error::Create {
        what: what.into(),
        message: format!("{e:?}"),
    }
}

fn name(namespace: &str, base: &str) -> Result<Name, Ros2Error> {
    Name::new(namespace, base).map_err(|e| Ros2Error::Name {
        name: format!("{namespace}/{base}"),
        message: format!("{e:?}"),
    })
}

pub(crate) fn publisher<M: RosMessage>(
    node: &mut Node,
    namespace: &str,
    base: &str,
    qos: QosProfile,
) -> Result<TopicPublisher<M>, Ros2Error> {
    let topic_name = name(namespace, base)?;
    let topic = node
        .create_topic(&topic_name, MessageTypeName::new(M::PACKAGE, M::NAME), &qos)
        .map_err(|e| create_error(format!("topic {topic_name}"), e))?;
    let publisher = node
        .create_publisher::<M>(&topic, Some(qos))
        .map_err(|e| create_error(format!("a publisher on {topic_name}"), e))?;
    Ok(TopicPublisher {
        topic: full_name(namespace, base),
        publisher,
    })
}

pub(crate) fn subscription<M: RosMessage + DeserializeOwned + 'static>(
    node: &mut Node,
    namespace: &str,
    base: &str,
    qos: QosProfile,
) -> Result<ros2_client::dds::Subscription<M>, Ros2Error> {
    let topic_name = name(namespace, base)?;
    let topic = node
        .create_topic(&topic_name, MessageTypeName::new(M::PACKAGE, M::NAME), &qos)
        .map_err(|e| create_error(format!("topic {topic_name}"), e))?;
    node.create_subscription::<M>(&topic, Some(qos))
        .map_err(|e| create_error(format!("a subscription to {topic_name}"), e))
}

fn full_name(namespace: &str, base: &str) -> String {
    if namespace == "/" {
        format!("/{base}")
    } else {
        format!("{namespace}/{base}")
    }
}

const COMMANDS: Token = Token(1);

/// A DDS participant in `options`' domain (else `ROS_DOMAIN_ID`'s) and a node named
/// `options.node_name` on it.
///
/// # Errors
/// [`Ros2Error`] for a bad domain id or node name, or when RustDDS cannot make them.
pub(crate) fn join_graph(options: &BridgeOptions) -> Result<(Context, Node), Ros2Error> {
    let domain_id = match options.domain_id {
        Some(id) => id,
        None => domain_id_from_env()?,
    };
    let context =
        Context::with_options(ros2_client::dds::ContextOptions::new().domain_id(domain_id))
            .map_err(|e| create_error("the DDS participant", e))?;
    let node_name = NodeName::new("/", &options.node_name).map_err(|e| Ros2Error::Name {
        name: options.node_name.clone(),
        message: format!("{e:?}"),
    })?;
    let node = context
        .new_node(node_name, NodeOptions::new().enable_rosout(false))
        .map_err(|e| create_error("the node", e))?;
    Ok((context, node))
}

impl Ros2Bridge {
    /// Joins the ROS graph (DDS domain of `options`) with the vehicle's publishers and a
    /// subscription to the commands of `input`.
    ///
    /// # Errors
    /// [`Ros2Error`] when a name is not a ROS name, the domain id is bad, or RustDDS cannot make
    /// the participant or an entity.
    pub fn new(options: &BridgeOptions, input: InputLevel) -> Result<Self, Ros2Error> {
        let (context, mut node) = join_graph(options)?;
        let ns = format!("/{}", options.namespace.trim_matches('/'));
        let publishers = VehiclePublishers {
            clock: publisher(&mut node, "/", "clock", reliable_qos())?,
            odom: publisher(&mut node, &ns, "odom", reliable_qos())?,
            pose: publisher(&mut node, &ns, "pose", reliable_qos())?,
            imu: publisher(&mut node, &ns, "imu", sensor_qos())?,
            tf: publisher(&mut node, "/", "tf", tf_qos())?,
            rotor_speeds: publisher(&mut node, &ns, "rotor_speeds", sensor_qos())?,
        };
        let topic = input.topic();
        let qos = reliable_qos();
        let mut commands = match input {
            InputLevel::ThrustTorque => {
                CommandSubscription::Wrench(subscription(&mut node, &ns, topic, qos)?)
            }
            InputLevel::RotorSpeeds => {
                CommandSubscription::RotorSpeeds(subscription(&mut node, &ns, topic, qos)?)
            }
            InputLevel::Pose => {
                CommandSubscription::Pose(subscription(&mut node, &ns, topic, qos)?)
            }
            InputLevel::Velocity => {
                CommandSubscription::Velocity(subscription(&mut node, &ns, topic, qos)?)
            }
        };
        let poll = Poll::new().map_err(|e| create_error("a poll", e))?;
        let registry = poll.registry();
        let registered = match &mut commands {
            CommandSubscription::Wrench(s) => registry.register(s, COMMANDS, Interest::READABLE),
            CommandSubscription::RotorSpeeds(s) => {
                registry.register(s, COMMANDS, Interest::READABLE)
            }
            CommandSubscription::Pose(s) => registry.register(s, COMMANDS, Interest::READABLE),
            CommandSubscription::Velocity(s) => registry.register(s, COMMANDS, Interest::READABLE),
        };
        registered.map_err(|e| create_error("the command subscription's poll", e))?;
        Ok(Self {
            node,
            publishers,
            commands,
            command_topic: full_name(&ns, topic),
            poll,
            events: Events::with_capacity(8),
            namespace: ns,
            _context: context,
        })
    }

    /// The publishers of what the monitor writes for a run of `plant` (a
    /// [`crate::Ros2Sink`]'s).
    ///
    /// # Errors
    /// [`Ros2Error`] when a sensor's name is not a ROS name or a publisher cannot be made.
    pub fn sensor_publishers(
        &mut self,
        plant: &quadsim_sim::PlantConfig,
    ) -> Result<crate::sink::SensorPublishers, Ros2Error> {
        let ns = self.namespace.clone();
        crate::sink::SensorPublishers::new(&mut self.node, &ns, plant)
    }

    /// The command topic's full name.
    pub fn command_topic(&self) -> &str {
        &self.command_topic
    }

    /// The vehicle's namespace, `/quad`.
    pub fn namespace(&self) -> &str {
        &self.namespace
    }

    /// The next command received, if one is there now.
    pub fn try_take(&mut self) -> Option<Received> {
        fn take<M: DeserializeOwned + 'static>(s: &ros2_client::dds::Subscription<M>) -> Option<M> {
            // A sample that cannot be decoded is skipped (and the next one read).
            loop {
                match s.take() {
                    Ok(Some((m, _))) => return Some(m),
                    Ok(None) => return None,
                    Err(_) => continue,
                }
            }
        }
        match &self.commands {
            CommandSubscription::Wrench(s) => take(s).map(Received::Wrench),
            CommandSubscription::RotorSpeeds(s) => take(s).map(Received::RotorSpeeds),
            CommandSubscription::Pose(s) => take(s).map(Received::Pose),
            CommandSubscription::Velocity(s) => take(s).map(Received::Velocity),
        }
    }

    /// The next command, waiting for it until `deadline` (`None` past it).
    pub fn take_until(&mut self, deadline: Instant) -> Option<Received> {
        loop {
            if let Some(r) = self.try_take() {
                return Some(r);
            }
            let now = Instant::now();
            if now >= deadline {
                return None;
            }
            // Woken by the subscription; a short cap so that a wake-up missed between the take
            // above and the poll costs at most a millisecond.
            let wait = (deadline - now).min(Duration::from_millis(1));
            let _ = self.poll.poll(&mut self.events, Some(wait));
        }
    }

    /// Whether the ROS graph has a subscriber to each of `topics` and a publisher of the
    /// command topic (`commands_too`): the node on the other side is there. Counts DDS
    /// discovery (no spinner).
    pub fn peers_present(&self, topics: &[&str], commands_too: bool) -> bool {
        topics.iter().all(|t| self.node.subscription_count(t) > 0)
            && (!commands_too || self.node.publisher_count(&self.command_topic) > 0)
    }
}
