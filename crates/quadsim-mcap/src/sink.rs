//! [`McapSink`]: a run written as an MCAP file that Foxglove opens.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use quadsim_core::{LogError, LogEvent, LogSink, StepRecord};

use crate::channels::ChannelSpec;
use crate::naming::Naming;
use crate::options::{McapOptions, RunInfo};
use crate::output::{Output, write_error};
use crate::registry::Registry;
use crate::tee::MessageTee;
use crate::vehicle_log::VehicleLog;
use crate::writer::{McapWriter, create_mcap};

/// A [`LogSink`] writing an MCAP file: Foxglove's `FrameTransforms`, `SceneUpdate` and `Log`
/// channels and quadsim's own (see [`crate::channels`]), protobuf-encoded with their schemas
/// embedded, plus a `quadsim` metadata record (world file, seed, backend, version) and, when
/// finished, a `quadsim.summary` one. With a [`MessageTee`] (the live view), every message
/// written is handed to it too, encoded once.
///
/// [`LogSink::finish`] writes the index and footer: the file is valid whatever the outcome.
/// Dropping an unfinished sink finishes it too. Per record nothing is allocated: the messages
/// are kept and rewritten in place, and encoded into one buffer.
pub struct McapSink<W: Write + Seek + Send + 'static> {
    out: Output<W>,
    vehicle: VehicleLog,
    specs: Vec<ChannelSpec>,
}

impl<W: Write + Seek + Send + 'static> std::fmt::Debug for McapSink<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapSink")
            .field("path", &self.out.path)
            .finish()
    }
}

impl McapSink<BufWriter<File>> {
    /// Creates `path` and writes the header, schemas, channels, metadata and the static scene.
    pub fn create(path: &Path, info: &RunInfo, options: McapOptions) -> Result<Self, LogError> {
        let file = File::create(path).map_err(|source| LogError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::new(BufWriter::with_capacity(1 << 20, file), path, info, options)
    }
}

impl<W: Write + Seek + Send + 'static> McapSink<W> {
    /// Starts a log on `writer`; `path` names it in errors.
    pub fn new(
        writer: W,
        path: &Path,
        info: &RunInfo,
        options: McapOptions,
    ) -> Result<Self, LogError> {
        let mut w = create_mcap(writer, path, &options)?;
        let mut registry = Registry::default();
        let vehicle =
            VehicleLog::new(&mut w, &mut registry, path, info, &options, Naming::plain())?;
        w.write_metadata(&mcap::records::Metadata {
            name: "quadsim".into(),
            metadata: info.metadata(),
        })
        .map_err(|e| write_error(path, e))?;
        let writer = McapWriter::start(w, path.to_path_buf(), &options);
        let mut out = Output::new(writer, path);
        vehicle.write_static_scene(&mut out, 0.0)?;
        Ok(Self {
            out,
            vehicle,
            specs: registry.specs,
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.out.path
    }

    /// Bytes of message data written so far: the messages' encoded size, before compression and
    /// without the records' headers and the file's indexes.
    pub fn payload_bytes(&self) -> u64 {
        self.out.payload_bytes
    }

    /// Hands every message written from now on to `tee` as well (the live view); the tee is
    /// told the channels first, then handed the static scene the file already holds.
    pub fn set_tee(&mut self, mut tee: Box<dyn MessageTee>) {
        tee.channels(&self.specs);
        self.out.tee = Some(tee);
        self.vehicle.tee_static_scene(&mut self.out);
    }
}

impl<W: Write + Seek + Send + 'static> LogSink for McapSink<W> {
    fn record(&mut self, r: &StepRecord<'_>) -> Result<(), LogError> {
        self.vehicle.record(&mut self.out, r)
    }

    fn event(&mut self, event: &LogEvent<'_>) -> Result<(), LogError> {
        self.vehicle.event(&mut self.out, event)
    }

    fn outcome(&mut self, outcome: &quadsim_core::Outcome) -> Result<(), LogError> {
        self.vehicle.outcome(outcome);
        Ok(())
    }

    fn depth_image(&mut self, image: &quadsim_core::DepthImageFrame<'_>) -> Result<(), LogError> {
        self.vehicle.depth_image(&mut self.out, image)
    }

    fn point_cloud(&mut self, cloud: &quadsim_core::PointCloudFrame<'_>) -> Result<(), LogError> {
        self.vehicle.point_cloud(&mut self.out, cloud)
    }

    fn finish(&mut self) -> Result<(), LogError> {
        let summary = crate::writer::metadata("quadsim.summary", self.vehicle.summary());
        let Some(mut inner) = self.out.writer.finish(vec![summary])? else {
            return Ok(());
        };
        inner.flush().map_err(|source| LogError::Io {
            path: self.out.path.clone(),
            source,
        })
    }
}

impl<W: Write + Seek + Send + 'static> Drop for McapSink<W> {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
