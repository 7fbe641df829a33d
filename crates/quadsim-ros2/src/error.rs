//! What can go wrong on ROS 2's side.

/// Why the bridge could not be set up or used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Ros2Error {
    /// The DDS participant, a node, a topic, a publisher or a subscription could not be made.
    #[error("ROS 2: cannot create {what}: {message}")]
    Create {
        /// What.
        what: String,
        /// What RustDDS said.
        message: String,
    },
    /// A name (namespace, topic) is not a ROS name.
    #[error("ROS 2: `{name}` is not a valid ROS name: {message}")]
    Name {
        /// The name.
        name: String,
        /// Why not.
        message: String,
    },
    /// `ROS_DOMAIN_ID` (or `--domain-id`) is not a domain id.
    #[error("ROS_DOMAIN_ID = `{value}`: must be a whole number from 0 to 232")]
    DomainId {
        /// The value given.
        value: String,
    },
    /// An option is out of range.
    #[error("{field} = {value}: {allowed}")]
    OutOfRange {
        /// The option.
        field: &'static str,
        /// Its value.
        value: String,
        /// What is allowed.
        allowed: &'static str,
    },
    /// A message could not be published.
    #[error("ROS 2: cannot publish on {topic}: {message}")]
    Publish {
        /// The topic.
        topic: String,
        /// What RustDDS said.
        message: String,
    },
}
