//! World-file parser and validator: `quadsim::fuzzing::world_file` on arbitrary bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| quadsim::fuzzing::world_file(data));
