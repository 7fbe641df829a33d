//! Where the sink's messages go: the MCAP writer (and, with one, the [`MessageTee`]), each
//! message encoded once into one buffer.

use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use foxglove::Encode;
use quadsim_core::LogError;

use crate::tee::MessageTee;
use crate::writer::McapWriter;

/// Nanoseconds of a simulation time, s (negative times clamp to 0).
pub(crate) fn nanos(time_s: f64) -> u64 {
    (time_s.max(0.0) * 1e9).round() as u64
}

/// An error of the MCAP writer on `path`: an I/O error (a full disk, a file size limit) names the
/// file and keeps the operating system's error; anything else is an encoding error.
pub(crate) fn write_error(path: &Path, e: mcap::McapError) -> LogError {
    match e {
        mcap::McapError::Io(source) => LogError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => LogError::Encode {
            channel: path.display().to_string(),
            message: other.to_string(),
        },
    }
}

/// A channel as the sink writes it: its id in the file and its topic.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Channel {
    pub id: u16,
    pub topic: &'static str,
}

/// The MCAP writer (inline or on its thread), the sequence counter and the tee.
pub(crate) struct Output<W: Write + Seek + Send + 'static> {
    pub writer: McapWriter<W>,
    pub path: PathBuf,
    sequence: u32,
    pub tee: Option<Box<dyn MessageTee>>,
    /// Bytes of message data written (uncompressed, without record headers).
    pub payload_bytes: u64,
}

impl<W: Write + Seek + Send + 'static> Output<W> {
    pub(crate) fn new(writer: McapWriter<W>, path: &Path) -> Self {
        Self {
            writer,
            path: path.to_path_buf(),
            sequence: 0,
            tee: None,
            payload_bytes: 0,
        }
    }

    /// Hands `message` on `channel` at `time_s` to the tee alone (what the file already holds,
    /// for a tee set after it was written: the static scene).
    pub(crate) fn tee_only<T: Encode>(&mut self, channel: Channel, time_s: f64, message: &T) {
        let Some(tee) = self.tee.as_deref_mut() else {
            return;
        };
        let mut data = Vec::new();
        if message.encode(&mut data).is_ok() {
            tee.message(channel.topic, nanos(time_s), &data);
        }
    }

    /// Encodes `message` and writes it on `channel` at `time_s` (and hands it to the tee).
    pub(crate) fn put<T: Encode>(
        &mut self,
        channel: Channel,
        time_s: f64,
        message: &T,
    ) -> Result<(), LogError> {
        let t = nanos(time_s);
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: channel.id,
            sequence: self.sequence,
            log_time: t,
            publish_time: t,
        };
        let data = self.writer.message(header, |buf| {
            message.encode(buf).map_err(|e| LogError::Encode {
                channel: channel.topic.to_string(),
                message: e.to_string(),
            })
        })?;
        self.payload_bytes += data.len() as u64;
        if let Some(tee) = self.tee.as_deref_mut() {
            tee.message(channel.topic, t, data);
        }
        Ok(())
    }
}
