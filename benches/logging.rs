//! What logging costs: the paper's Case 1 (40 s, 40 000 steps on rapier) flown with no sink, the
//! in-memory recording, and the MCAP sink at full rate (every data channel every step; zstd on the
//! simulating thread, zstd with one worker thread, LZ4, uncompressed) and at 100 Hz. Criterion reports whole runs; divide by 40 000 for
//! the cost per step.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use quadsim::core::NullSink;
use quadsim::log::Recording;
use quadsim::mcap::{LogCompression, McapOptions, McapSink, RunInfo};
use quadsim::world::Scenario;

fn logging(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/worlds/paper_case1.toml");
    let scenario = Scenario::load(path).expect("worlds/paper_case1.toml loads");
    let info = RunInfo {
        world_name: scenario.name().to_string(),
        world_text: scenario.text().to_string(),
        physics_rate_hz: scenario.config().physics_rate_hz,
        control_rate_hz: scenario.config().control_rate_hz,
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
    for (name, compression, threads, data_rate_hz) in [
        ("mcap_full_rate_zstd", LogCompression::Zstd, 0, None),
        (
            "mcap_full_rate_zstd_1_worker",
            LogCompression::Zstd,
            1,
            None,
        ),
        ("mcap_full_rate_lz4", LogCompression::Lz4, 0, None),
        ("mcap_full_rate_uncompressed", LogCompression::None, 0, None),
        ("mcap_100_hz_zstd", LogCompression::Zstd, 0, Some(100.0)),
    ] {
        let options = McapOptions {
            compression,
            compression_threads: threads,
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
