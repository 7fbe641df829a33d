//! What the MCAP log costs: the closed loop logged at the control rate with each chunk
//! compression, its time and its bytes.

use quadsim_mcap::{LogCompression, McapOptions, McapSink, RunInfo};
use quadsim_world::Scenario;
use serde::Serialize;

use super::timing::{AllocationCounter, Timed, time_run};
use crate::ExperimentError;

/// The chunk compressions `quadsim bench` times, each in a row of its own.
pub const COMPRESSIONS: [LogCompression; 3] = [
    LogCompression::None,
    LogCompression::Lz4,
    LogCompression::Zstd,
];

/// The name of a compression as the command line writes it (`--compression`).
pub fn compression_name(compression: LogCompression) -> &'static str {
    match compression {
        LogCompression::None => "none",
        LogCompression::Lz4 => "lz4",
        LogCompression::Zstd => "zstd",
    }
}

/// What the MCAP log of a timed run weighed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct LogSize {
    /// The messages' data per physics step, bytes (uncompressed, without record headers and
    /// indexes).
    pub payload_bytes_per_step: f64,
    /// The file per physics step, bytes (as written).
    pub file_bytes_per_step: f64,
}

/// The closed loop of `s` logged with `compression` to a temporary MCAP file, and the log's
/// size per step.
pub(super) fn time_mcap(
    count: AllocationCounter,
    s: &Scenario,
    steps: u64,
    compression: LogCompression,
) -> Result<(Timed, LogSize), ExperimentError> {
    let file = std::env::temp_dir().join(format!(
        "quadsim-bench-{}-{}-{}.mcap",
        std::process::id(),
        s.name(),
        compression_name(compression)
    ));
    let info = RunInfo {
        world_name: s.name().to_string(),
        physics_rate_hz: s.config().physics_rate_hz,
        control_rate_hz: s.config().stack.control_rate_hz,
        duration_s: s.config().duration_s,
        range_directions_body: crate::range_directions(s),
        has_estimator: s.config().stack.sensing.is_some(),
        ..RunInfo::default()
    };
    let options = McapOptions {
        compression,
        ..McapOptions::default()
    };
    let mut mcap =
        McapSink::create(&file, &info, options).map_err(|source| ExperimentError::Output {
            context: format!("creating {}", file.display()),
            source: Box::new(source),
        })?;
    let t = time_run(count, s, steps, &mut mcap)?;
    let n = t.0.max(1) as f64;
    let size = LogSize {
        payload_bytes_per_step: mcap.payload_bytes() as f64 / n,
        file_bytes_per_step: std::fs::metadata(&file).map_or(f64::NAN, |m| m.len() as f64) / n,
    };
    drop(mcap);
    let _ = std::fs::remove_file(&file);
    Ok((t, size))
}
