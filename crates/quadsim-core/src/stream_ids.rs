//! The ids of quadsim's random streams, in one table: each seeded block draws from
//! [`SplitMix64::stream`](crate::SplitMix64::stream)`(seed, id)` with its own id, so two blocks
//! given the same seed never draw the same numbers. A new block takes a new id here; the test
//! below fails on a clash.
//!
//! (Seeded sweeps draw sample `k` from `stream(sweep_seed, k)`: those streams are keyed by the
//! sweep's own seed and index the samples, not blocks, and are not in this table.)

/// The episode's initial-state spread of a gymnasium environment (`quadsim-gym`).
pub const GYM_EPISODE: u64 = 0;
/// The sensor suite's seed mixed into its IMU's (`quadsim-sensors`).
pub const SUITE_IMU: u64 = 1;
/// The sensor suite's seed mixed into its position sensor's.
pub const SUITE_POSITION: u64 = 2;
/// The sensor suite's seed mixed into its barometer's.
pub const SUITE_BAROMETER: u64 = 3;
/// The sensor suite's seed mixed into its magnetometer's.
pub const SUITE_MAGNETOMETER: u64 = 4;
/// The IMU's white noise, bias walk and turn-on bias.
pub const IMU: u64 = 0x1a0;
/// The magnetometer's noise.
pub const MAGNETOMETER: u64 = 0x3a6;
/// The range finder's noise (`quadsim-sim`).
pub const RANGE_FINDER: u64 = 0x7a9;
/// The EKF's own draws (`quadsim-estimation`).
pub const EKF: u64 = 0xe4f;
/// The lidar's range noise and dropouts.
pub const LIDAR: u64 = 0x11da;
/// The position sensor's noise (motion capture, GNSS).
pub const POSITION: u64 = 0x9a55;
/// The barometer's noise and bias.
pub const BAROMETER: u64 = 0xba80;
/// Dryden turbulence's white noise (`quadsim-sim`).
pub const TURBULENCE: u64 = 0xd7d3;
/// The depth camera's noise and dropouts.
pub const DEPTH_CAMERA: u64 = 0xdea7;

/// Every id above with its name.
pub const ALL: [(&str, u64); 14] = [
    ("GYM_EPISODE", GYM_EPISODE),
    ("SUITE_IMU", SUITE_IMU),
    ("SUITE_POSITION", SUITE_POSITION),
    ("SUITE_BAROMETER", SUITE_BAROMETER),
    ("SUITE_MAGNETOMETER", SUITE_MAGNETOMETER),
    ("IMU", IMU),
    ("MAGNETOMETER", MAGNETOMETER),
    ("RANGE_FINDER", RANGE_FINDER),
    ("EKF", EKF),
    ("LIDAR", LIDAR),
    ("POSITION", POSITION),
    ("BAROMETER", BAROMETER),
    ("TURBULENCE", TURBULENCE),
    ("DEPTH_CAMERA", DEPTH_CAMERA),
];

#[cfg(test)]
mod tests {
    use super::ALL;

    #[test]
    fn every_stream_id_is_distinct() {
        for (i, (name_a, a)) in ALL.iter().enumerate() {
            for (name_b, b) in &ALL[i + 1..] {
                assert_ne!(a, b, "{name_a} and {name_b} share the stream id {a:#x}");
            }
        }
    }

    #[test]
    fn every_stream_id_is_in_the_table() {
        // The file's `pub const NAME: u64` lines, against the table.
        let source = include_str!("stream_ids.rs");
        let declared = source
            .lines()
            .filter(|l| l.starts_with("pub const ") && l.contains(": u64 ="))
            .count();
        assert_eq!(declared, ALL.len(), "an id is missing from ALL");
    }
}
