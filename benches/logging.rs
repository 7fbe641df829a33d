//! What logging costs: the paper's Case 1 (40 s, 40 000 steps on rapier) flown with no sink, the
//! in-memory recording, and the MCAP sink at full rate (every data channel every step; zstd on
//! the log's writer thread, the default on a multi-core machine; zstd, LZ4 and uncompressed on the
//! simulating thread) and at 100 Hz. Criterion reports whole runs; divide by 40 000 for the cost
//! per step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::core::NullSink;
use quadsim::log::Recording;
use quadsim::world::Scenario;
use quadsim_mcap::{LogCompression, McapOptions, McapSink, RunInfo};

fn logging(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    let scenario = Scenario::load(path).expect("worlds/paper_case1.toml loads");
    let info = RunInfo {
        world_name: scenario.name().to_string(),
        world_text: scenario.text().to_string(),
        physics_rate_hz: scenario.config().physics_rate_hz,
        control_rate_hz: scenario.config().stack.control_rate_hz,
        duration_s: scenario.config().duration_s,
        vehicle_radius_m: scenario.model().bounding_radius_m(),
        ..RunInfo::default()
    };
    let out = std::env::temp_dir().join("quadsim-bench-logging.mcap");
    let mut group = c.benchmark_group("paper_case1_run");
    group.sample_size(10);
    group.bench_function("no_sink", |b| {
        b.iter(|| black_box(scenario.simulation().unwrap().run(&mut NullSink).unwrap()))
    });
    group.bench_function("in_memory_recording", |b| {
        b.iter(|| {
            let mut rec = Recording::with_capacity(40_001);
            black_box(scenario.simulation().unwrap().run(&mut rec).unwrap())
        })
    });
    for (name, compression, writer_thread, data_rate_hz) in [
        (
            "mcap_full_rate_zstd_writer_thread",
            LogCompression::Zstd,
            true,
            None,
        ),
        (
            "mcap_full_rate_zstd_inline",
            LogCompression::Zstd,
            false,
            None,
        ),
        (
            "mcap_full_rate_lz4_inline",
            LogCompression::Lz4,
            false,
            None,
        ),
        (
            "mcap_full_rate_uncompressed_inline",
            LogCompression::None,
            false,
            None,
        ),
        (
            "mcap_100_hz_zstd_inline",
            LogCompression::Zstd,
            false,
            Some(100.0),
        ),
    ] {
        let options = McapOptions {
            compression,
            writer_thread,
            compression_threads: 0,
            data_rate_hz,
            ..McapOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut sink = McapSink::create(&out, &info, options).unwrap();
                black_box(scenario.simulation().unwrap().run(&mut sink).unwrap())
            })
        });
    }
    group.finish();
    let _ = std::fs::remove_file(&out);
}

criterion_group!(benches, logging);
criterion_main!(benches);
