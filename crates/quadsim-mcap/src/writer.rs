//! The MCAP writer, on the simulating thread or on a worker thread of its own.
//!
//! On a worker ([`McapWriter::threaded`]), the simulating thread only encodes: messages are
//! appended to a batch (one buffer of bytes and one list of record headers, about 1 MiB), and a
//! full batch is handed to the worker, which writes the records, indexes them and compresses
//! the chunks, then hands the emptied batch back for reuse (nothing is allocated once the batches
//! exist). The file's bytes are those the inline writer writes: one writer, in order.

use std::collections::BTreeMap;
use std::io::{Seek, Write};
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use quadsim_core::LogError;

use crate::output::write_error;

/// A batch is handed over when its bytes reach this size.
const BATCH_BYTES: usize = 1 << 20;
/// Batches in flight (the simulating thread waits when the worker is this far behind).
const BATCHES: usize = 3;

/// One message of a batch: its record header and where its bytes end in the batch.
#[derive(Debug, Clone, Copy)]
struct Entry {
    header: mcap::records::MessageHeader,
    end: usize,
}

#[derive(Debug, Default)]
struct Batch {
    data: Vec<u8>,
    entries: Vec<Entry>,
}

impl Batch {
    fn with_capacity() -> Self {
        Self {
            data: Vec::with_capacity(BATCH_BYTES + (64 << 10)),
            entries: Vec::with_capacity(BATCH_BYTES / 32),
        }
    }
}

enum Job {
    Write(Batch),
    /// Write these metadata records, then the summary and footer.
    Finish(Vec<mcap::records::Metadata>),
}

struct Worker<W> {
    jobs: SyncSender<Job>,
    emptied: Receiver<Batch>,
    batch: Batch,
    failed: Arc<Mutex<Option<LogError>>>,
    handle: JoinHandle<Result<W, LogError>>,
}

enum Mode<W: Write + Seek> {
    Inline {
        writer: Box<mcap::Writer<W>>,
        buf: Vec<u8>,
    },
    Threaded(Worker<W>),
}

/// Writes encoded messages into an MCAP file (see the module's documentation).
pub(crate) struct McapWriter<W: Write + Seek + Send + 'static> {
    mode: Option<Mode<W>>,
    path: PathBuf,
}

/// The MCAP file on `writer` (named `path` in errors): its header, written with `options`'
/// compression.
pub(crate) fn create_mcap<W: Write + Seek>(
    writer: W,
    path: &std::path::Path,
    options: &crate::McapOptions,
) -> Result<mcap::Writer<W>, LogError> {
    let compression = match options.compression {
        crate::LogCompression::None => None,
        crate::LogCompression::Lz4 => Some(mcap::Compression::Lz4),
        crate::LogCompression::Zstd => Some(mcap::Compression::Zstd),
    };
    mcap::WriteOptions::new()
        .compression(compression)
        .compression_level(1)
        .compression_threads(options.compression_threads)
        .profile("")
        .library(concat!("quadsim ", env!("CARGO_PKG_VERSION")))
        .create(writer)
        .map_err(|e| write_error(path, e))
}

impl<W: Write + Seek + Send + 'static> McapWriter<W> {
    /// Writes `writer`'s messages on a thread of its own when `options` say so, else inline.
    pub(crate) fn start(
        writer: mcap::Writer<W>,
        path: PathBuf,
        options: &crate::McapOptions,
    ) -> Self {
        if options.writer_thread {
            Self::threaded(writer, path)
        } else {
            Self::inline(writer, path)
        }
    }

    /// Writes on the calling thread.
    pub(crate) fn inline(writer: mcap::Writer<W>, path: PathBuf) -> Self {
        Self {
            mode: Some(Mode::Inline {
                writer: Box::new(writer),
                buf: Vec::with_capacity(64 << 10),
            }),
            path,
        }
    }

    /// Writes on a worker thread (falls back to [`McapWriter::inline`] if no thread starts).
    pub(crate) fn threaded(writer: mcap::Writer<W>, path: PathBuf) -> Self {
        let (jobs, inbox) = sync_channel::<Job>(BATCHES);
        let (give_back, emptied) = sync_channel::<Batch>(BATCHES + 1);
        for _ in 0..BATCHES {
            let _ = give_back.send(Batch::with_capacity());
        }
        let failed = Arc::new(Mutex::new(None));
        let worker_failed = failed.clone();
        let worker_path = path.clone();
        let holder = Arc::new(Mutex::new(Some(writer)));
        let worker_holder = holder.clone();
        let spawned = std::thread::Builder::new()
            .name("quadsim-mcap".into())
            .spawn(move || {
                let writer = worker_holder.lock().ok().and_then(|mut w| w.take());
                let writer = writer.expect("the writer is handed over before the thread starts");
                work(writer, &worker_path, &inbox, &give_back, &worker_failed)
            });
        match spawned {
            Ok(handle) => {
                let batch = emptied.recv().unwrap_or_default();
                Self {
                    mode: Some(Mode::Threaded(Worker {
                        jobs,
                        emptied,
                        batch,
                        failed,
                        handle,
                    })),
                    path,
                }
            }
            Err(_) => {
                let writer = holder.lock().ok().and_then(|mut w| w.take());
                Self::inline(writer.expect("no thread took the writer"), path)
            }
        }
    }

    /// Appends one message: `encode` writes its bytes at the end of the buffer it is given.
    /// Returns the message's bytes (for the tee).
    pub(crate) fn message(
        &mut self,
        header: mcap::records::MessageHeader,
        encode: impl FnOnce(&mut Vec<u8>) -> Result<(), LogError>,
    ) -> Result<&[u8], LogError> {
        let Some(mode) = self.mode.as_mut() else {
            return Err(finished(&self.path));
        };
        match mode {
            Mode::Inline { writer, buf } => {
                buf.clear();
                encode(buf)?;
                writer
                    .write_to_known_channel(&header, buf)
                    .map_err(|e| write_error(&self.path, e))?;
                Ok(buf)
            }
            Mode::Threaded(worker) => {
                if worker.batch.data.len() >= BATCH_BYTES {
                    hand_over(worker)?;
                }
                let start = worker.batch.data.len();
                encode(&mut worker.batch.data)?;
                let end = worker.batch.data.len();
                worker.batch.entries.push(Entry { header, end });
                Ok(&worker.batch.data[start..end])
            }
        }
    }

    /// Writes the `metadata` records, the summary and the footer, flushes, and gives the
    /// writer back.
    pub(crate) fn finish(
        &mut self,
        metadata: Vec<mcap::records::Metadata>,
    ) -> Result<Option<W>, LogError> {
        let path = self.path.clone();
        match self.mode.take() {
            None => Ok(None),
            Some(Mode::Inline { mut writer, .. }) => {
                for record in &metadata {
                    writer
                        .write_metadata(record)
                        .map_err(|e| write_error(&path, e))?;
                }
                writer.finish().map_err(|e| write_error(&path, e))?;
                Ok(Some(writer.into_inner()))
            }
            Some(Mode::Threaded(mut worker)) => {
                let sent = hand_over(&mut worker);
                let finishing = worker.jobs.send(Job::Finish(metadata));
                drop(worker.jobs);
                let joined = worker.handle.join();
                sent?;
                let written = match joined {
                    Ok(result) => result,
                    Err(_) => Err(LogError::Encode {
                        channel: path.display().to_string(),
                        message: "the log's writer thread panicked".into(),
                    }),
                }?;
                if finishing.is_err() {
                    return Err(LogError::Encode {
                        channel: path.display().to_string(),
                        message: "the log's writer thread stopped early".into(),
                    });
                }
                Ok(Some(written))
            }
        }
    }
}

/// The error of a write after the end.
fn finished(path: &std::path::Path) -> LogError {
    LogError::Encode {
        channel: path.display().to_string(),
        message: "the log is already finished".into(),
    }
}

/// Hands the worker's full batch over and takes an emptied one (waiting if all are in flight);
/// reports the worker's first error.
fn hand_over<W>(worker: &mut Worker<W>) -> Result<(), LogError> {
    if let Some(e) = worker.failed.lock().ok().and_then(|mut f| f.take()) {
        return Err(e);
    }
    if worker.batch.entries.is_empty() {
        return Ok(());
    }
    let next = worker.emptied.recv().unwrap_or_default();
    let full = std::mem::replace(&mut worker.batch, next);
    if worker.jobs.send(Job::Write(full)).is_err() {
        // The worker has stopped: it says why.
        return match worker.failed.lock().ok().and_then(|mut f| f.take()) {
            Some(e) => Err(e),
            None => Ok(()),
        };
    }
    Ok(())
}

/// The worker: writes every batch, gives it back emptied, finishes the file.
fn work<W: Write + Seek>(
    mut writer: mcap::Writer<W>,
    path: &std::path::Path,
    inbox: &Receiver<Job>,
    give_back: &SyncSender<Batch>,
    failed: &Mutex<Option<LogError>>,
) -> Result<W, LogError> {
    let io = |e: mcap::McapError| write_error(path, e);
    let mut broken = false;
    while let Ok(job) = inbox.recv() {
        match job {
            Job::Write(mut batch) => {
                if !broken {
                    let mut start = 0;
                    for entry in &batch.entries {
                        let data = &batch.data[start..entry.end];
                        start = entry.end;
                        if let Err(e) = writer.write_to_known_channel(&entry.header, data) {
                            if let Ok(mut f) = failed.lock() {
                                *f = Some(io(e));
                            }
                            broken = true;
                            break;
                        }
                    }
                }
                batch.data.clear();
                batch.entries.clear();
                let _ = give_back.try_send(batch);
            }
            Job::Finish(metadata) => {
                if broken {
                    break;
                }
                for record in &metadata {
                    writer.write_metadata(record).map_err(io)?;
                }
                writer.finish().map_err(io)?;
                return Ok(writer.into_inner());
            }
        }
    }
    let why = failed.lock().ok().and_then(|mut f| f.take());
    Err(why.unwrap_or_else(|| LogError::Encode {
        channel: path.display().to_string(),
        message: "the log was dropped before it was finished".into(),
    }))
}

/// The metadata record named `name`.
pub(crate) fn metadata(name: &str, entries: BTreeMap<String, String>) -> mcap::records::Metadata {
    mcap::records::Metadata {
        name: name.into(),
        metadata: entries,
    }
}
