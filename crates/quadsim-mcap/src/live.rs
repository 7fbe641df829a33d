//! The live view (feature `live`): a Foxglove WebSocket server (`foxglove.websocket.v1`) fed by
//! the sink as the run flies, with the log's channels and schemas.
//!
//! Connect the Foxglove app with *Open connection → Foxglove WebSocket → `ws://localhost:8765`*.
//! A viewer that connects late still gets the static scene (obstacles, reference path): the
//! last message of each once-written channel is kept and sent to each new subscriber. The server
//! never blocks the run: a client that is slow has messages dropped by the SDK's bounded queue,
//! one that disconnects is removed, and without clients a message costs a check.

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{Context, PartialMetadata, RawChannel, WebSocketServer, WebSocketServerHandle};

use crate::channels::{Cadence, ChannelSpec};
use crate::tee::MessageTee;

/// Why the live view could not start.
#[derive(Debug, thiserror::Error)]
#[error("the live view could not listen on {host}:{port}: {message}")]
pub struct LiveError {
    /// The host asked for.
    pub host: String,
    /// The port asked for.
    pub port: u16,
    /// What the SDK said.
    pub message: String,
}

/// A message kept for subscribers to come: its channel, log time (ns) and bytes.
type Kept = (Arc<RawChannel>, u64, Vec<u8>);

/// The last message of each once-written channel (`/scene/world`), by topic.
#[derive(Default)]
struct Latched {
    messages: Mutex<BTreeMap<String, Kept>>,
}

impl ServerListener for Latched {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let Ok(messages) = self.messages.lock() else {
            return;
        };
        if let Some((raw, log_time, data)) = messages.get(channel.topic()) {
            raw.log_with_meta_to_sink(
                data,
                PartialMetadata::with_log_time(*log_time),
                client.sink_id(),
            );
        }
    }
}

/// A running live view: the server and the context its channels live in.
pub struct LiveView {
    server: Option<WebSocketServerHandle>,
    context: Arc<Context>,
    latched: Arc<Latched>,
}

impl std::fmt::Debug for LiveView {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveView")
            .field("port", &self.port())
            .finish()
    }
}

impl LiveView {
    /// Starts a server on `host:port` (port 0: any free port) named `name`.
    pub fn start(host: &str, port: u16, name: &str) -> Result<Self, LiveError> {
        let context = Context::new();
        let latched = Arc::new(Latched::default());
        let server = WebSocketServer::new()
            .name(name)
            .bind(host, port)
            .context(&context)
            .listener(latched.clone())
            .start_blocking()
            .map_err(|e| LiveError {
                host: host.to_string(),
                port,
                message: e.to_string(),
            })?;
        Ok(Self {
            server: Some(server),
            context,
            latched,
        })
    }

    /// The port the server listens on.
    pub fn port(&self) -> u16 {
        self.server.as_ref().map_or(0, |s| s.port())
    }

    /// Clients connected now.
    pub fn client_count(&self) -> usize {
        self.server.as_ref().map_or(0, |s| s.client_count())
    }

    /// The tee to hand to [`crate::McapSink::set_tee`].
    pub fn tee(&self) -> Box<dyn MessageTee> {
        Box::new(LiveTee {
            context: self.context.clone(),
            latched: self.latched.clone(),
            channels: Vec::new(),
        })
    }

    /// Stops the server, closing every connection, and waits for it.
    pub fn stop(mut self) {
        if let Some(server) = self.server.take() {
            server.stop().wait_blocking();
        }
    }
}

impl Drop for LiveView {
    fn drop(&mut self) {
        if let Some(server) = self.server.take() {
            server.stop().wait_blocking();
        }
    }
}

/// The sink's side of the live view: one raw channel per log channel.
struct LiveTee {
    context: Arc<Context>,
    latched: Arc<Latched>,
    channels: Vec<(&'static str, Cadence, Arc<RawChannel>)>,
}

impl MessageTee for LiveTee {
    fn channels(&mut self, channels: &[ChannelSpec]) {
        for spec in channels {
            let built = self
                .context
                .channel_builder(spec.topic)
                .message_encoding("protobuf")
                .schema(spec.schema())
                .build_raw();
            if let Ok(raw) = built {
                self.channels.push((spec.topic, spec.cadence, raw));
            }
        }
    }

    fn message(&mut self, topic: &'static str, log_time_ns: u64, data: &[u8]) {
        let Some((_, cadence, raw)) = self.channels.iter().find(|(t, _, _)| *t == topic) else {
            return;
        };
        if *cadence == Cadence::Once
            && let Ok(mut latched) = self.latched.messages.lock()
        {
            latched.insert(topic.to_string(), (raw.clone(), log_time_ns, data.to_vec()));
        }
        if raw.has_sinks() {
            raw.log_with_meta(data, PartialMetadata::with_log_time(log_time_ns));
        }
    }
}
