//! [`Registry`]: the channels of a log, registered once each with their schemas shared by name
//! (a swarm's vehicles all write their frames to the one `/tf`).

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::Path;

use quadsim_core::LogError;

use crate::channels::ChannelSpec;
use crate::output::{Channel, write_error};

/// The schemas and channels registered so far, and their specs in order (for the live view).
#[derive(Debug, Default)]
pub(crate) struct Registry {
    schema_ids: BTreeMap<&'static str, u16>,
    channels: BTreeMap<&'static str, Channel>,
    /// Every channel registered, in order.
    pub specs: Vec<ChannelSpec>,
}

impl Registry {
    /// The channel of `spec` in `w` (written by `path`), registered with its schema the first time
    /// its topic is asked for.
    pub(crate) fn channel<W: Write + Seek>(
        &mut self,
        w: &mut mcap::Writer<W>,
        path: &Path,
        spec: ChannelSpec,
    ) -> Result<Channel, LogError> {
        if let Some(&channel) = self.channels.get(spec.topic) {
            return Ok(channel);
        }
        let io = |e: mcap::McapError| write_error(path, e);
        let schema = match self.schema_ids.get(spec.schema_name) {
            Some(&id) => id,
            None => {
                let schema = spec.schema();
                let id = w
                    .add_schema(&schema.name, &schema.encoding, &schema.data)
                    .map_err(io)?;
                self.schema_ids.insert(spec.schema_name, id);
                id
            }
        };
        let id = w
            .add_channel(schema, spec.topic, "protobuf", &BTreeMap::new())
            .map_err(io)?;
        let channel = Channel {
            id,
            topic: spec.topic,
        };
        self.channels.insert(spec.topic, channel);
        self.specs.push(spec);
        Ok(channel)
    }
}
