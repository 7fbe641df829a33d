//! What the `mcap` crate's writer costs per message, against what compressing the same bytes
//! costs: the measurement behind `docs/upstream/mcap.md`.
//!
//! A step of quadsim's log at the control rate is six messages of ~78 bytes (pose, state,
//! reference, tracking error, control, disturbance). Each group writes 1 000 such steps (6 000
//! messages) and reports the time per message. The payloads are laid out as quadsim's are
//! (protobuf keys and little-endian `f32`s of signals that change a little from step to step),
//! so they compress about as a real log does (random bytes would not: zstd passes them through
//! at a fraction of the cost):
//! - `mcap_zstd`, `mcap_lz4`, `mcap_uncompressed`: `mcap::Writer::write_to_known_channel` into
//!   memory, chunks compressed with zstd at level 1 on the writing thread (quadsim's setting:
//!   `compression_threads(0)`), LZ4, or not at all;
//! - `zstd_bulk`: the same records' bytes (header and payload, as the chunk holds them)
//!   compressed by zstd at level 1 in one call per 64 KiB, what the writer would pay for
//!   compression if it handed the compressor whole records in large pieces.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::io::Cursor;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

const STEPS: u64 = 1_000;
const CHANNELS: u16 = 6;
const PAYLOAD_BYTES: usize = 78;

/// The payloads of every step: per channel, key bytes and `f32` values of smooth signals
/// (`PAYLOAD_BYTES` long), different at every step as a flight's are.
fn payloads() -> Vec<Vec<Vec<u8>>> {
    (0..STEPS)
        .map(|step| {
            let t = step as f32 * 1e-3;
            (0..CHANNELS)
                .map(|c| {
                    let mut p = Vec::with_capacity(PAYLOAD_BYTES);
                    let mut k = 0u8;
                    while p.len() + 5 <= PAYLOAD_BYTES {
                        k += 1;
                        let f = f32::from(c) + f32::from(k) * 0.37;
                        p.push((k << 3) | 5);
                        p.extend_from_slice(&((f * t).sin() * (1.0 + f)).to_le_bytes());
                    }
                    p.resize(PAYLOAD_BYTES, 0);
                    p
                })
                .collect()
        })
        .collect()
}

fn write_mcap(compression: Option<mcap::Compression>, payloads: &[Vec<Vec<u8>>]) -> usize {
    let mut w = mcap::WriteOptions::new()
        .compression(compression)
        .compression_level(1)
        .compression_threads(0)
        .create(Cursor::new(Vec::with_capacity(1 << 20)))
        .expect("an in-memory writer");
    let schema = w.add_schema("s", "protobuf", b"").expect("a schema");
    let channels: Vec<u16> = (0..CHANNELS)
        .map(|c| {
            w.add_channel(schema, &format!("/c{c}"), "protobuf", &BTreeMap::new())
                .expect("a channel")
        })
        .collect();
    for step in 0..STEPS {
        for (k, &channel_id) in channels.iter().enumerate() {
            let header = mcap::records::MessageHeader {
                channel_id,
                sequence: step as u32,
                log_time: step * 1_000_000,
                publish_time: step * 1_000_000,
            };
            w.write_to_known_channel(&header, &payloads[step as usize][k])
                .expect("a message");
        }
    }
    w.finish().expect("finished");
    w.into_inner().into_inner().len()
}

/// The records as a chunk holds them: opcode, length, channel, sequence, two times, payload.
fn records(payloads: &[Vec<Vec<u8>>]) -> Vec<u8> {
    let mut out = Vec::new();
    for (step, messages) in (0..STEPS).zip(payloads) {
        for (k, p) in messages.iter().enumerate() {
            out.push(0x05);
            out.extend_from_slice(&((2 + 4 + 8 + 8 + p.len()) as u64).to_le_bytes());
            out.extend_from_slice(&(k as u16).to_le_bytes());
            out.extend_from_slice(&(step as u32).to_le_bytes());
            out.extend_from_slice(&(step * 1_000_000).to_le_bytes());
            out.extend_from_slice(&(step * 1_000_000).to_le_bytes());
            out.extend_from_slice(p);
        }
    }
    out
}

fn mcap_writer(c: &mut Criterion) {
    let payloads = payloads();
    let bytes = records(&payloads);
    let bulk: usize = bytes
        .chunks(64 << 10)
        .map(|b| zstd::bulk::compress(b, 1).expect("compressed").len())
        .sum();
    eprintln!(
        "{} bytes of records, {bulk} through zstd level 1 (a 20 s paper_case1 log: 1.63x smaller)",
        bytes.len()
    );
    let mut group = c.benchmark_group("mcap_writer/6000_messages_of_78_bytes");
    group.throughput(Throughput::Elements(STEPS * u64::from(CHANNELS)));
    group.bench_function("mcap_zstd", |b| {
        b.iter(|| black_box(write_mcap(Some(mcap::Compression::Zstd), &payloads)))
    });
    group.bench_function("mcap_lz4", |b| {
        b.iter(|| black_box(write_mcap(Some(mcap::Compression::Lz4), &payloads)))
    });
    group.bench_function("mcap_uncompressed", |b| {
        b.iter(|| black_box(write_mcap(None, &payloads)))
    });
    group.bench_function("zstd_bulk", |b| {
        b.iter(|| {
            let mut total = 0;
            for block in bytes.chunks(64 << 10) {
                total += zstd::bulk::compress(black_box(block), 1)
                    .expect("compressed")
                    .len();
            }
            black_box(total)
        })
    });
    group.finish();
}

criterion_group!(benches, mcap_writer);
criterion_main!(benches);
