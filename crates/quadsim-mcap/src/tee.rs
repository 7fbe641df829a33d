//! [`MessageTee`]: somewhere else the sink's messages go, as they are written.

use crate::channels::ChannelSpec;

/// Receives every message the [`crate::McapSink`] writes, already encoded (protobuf, with the
/// schema of its channel in [`crate::channels`]): the live view is one.
pub trait MessageTee: Send {
    /// The channels the sink writes (called once, before the first message).
    fn channels(&mut self, channels: &[ChannelSpec]);
    /// One message of `topic` at `log_time_ns`.
    fn message(&mut self, topic: &'static str, log_time_ns: u64, data: &[u8]);
}
