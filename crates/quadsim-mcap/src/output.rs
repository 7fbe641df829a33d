//! Where the sink's messages go: the MCAP writer (and, with one, the [`MessageTee`]), each
//! message encoded once into one buffer.

use std::io::{Seek, Write};
use std::path::{Path, PathBuf};

use foxglove::Encode;
use quadsim_core::LogError;

use crate::tee::MessageTee;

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

/// The MCAP writer, the encoding buffer, the sequence counter and the tee.
pub(crate) struct Output<W: Write + Seek> {
    pub writer: Option<mcap::Writer<W>>,
    pub path: PathBuf,
    buf: Vec<u8>,
    sequence: u32,
    pub tee: Option<Box<dyn MessageTee>>,
}

impl<W: Write + Seek> Output<W> {
    pub(crate) fn new(writer: mcap::Writer<W>, path: &Path) -> Self {
        Self {
            writer: Some(writer),
            path: path.to_path_buf(),
            buf: Vec::with_capacity(64 * 1024),
            sequence: 0,
            tee: None,
        }
    }

    /// Encodes `message` and writes it on `channel` at `time_s` (and hands it to the tee).
    pub(crate) fn put<T: Encode>(
        &mut self,
        channel: Channel,
        time_s: f64,
        message: &T,
    ) -> Result<(), LogError> {
        let Some(writer) = self.writer.as_mut() else {
            return Err(LogError::Encode {
                channel: self.path.display().to_string(),
                message: "the log is already finished".into(),
            });
        };
        self.buf.clear();
        message
            .encode(&mut self.buf)
            .map_err(|e| LogError::Encode {
                channel: channel.topic.to_string(),
                message: e.to_string(),
            })?;
        let t = nanos(time_s);
        self.sequence = self.sequence.wrapping_add(1);
        writer
            .write_to_known_channel(
                &mcap::records::MessageHeader {
                    channel_id: channel.id,
                    sequence: self.sequence,
                    log_time: t,
                    publish_time: t,
                },
                &self.buf,
            )
            .map_err(|e| write_error(&self.path, e))?;
        if let Some(tee) = self.tee.as_deref_mut() {
            tee.message(channel.topic, t, &self.buf);
        }
        Ok(())
    }
}
