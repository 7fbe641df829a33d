//! World-file parser and validator: `harness::world_file` (`fuzz/harness.rs`) on arbitrary bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::world_file(
    data,
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
));
