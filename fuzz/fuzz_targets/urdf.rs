//! URDF vehicle loader: `harness::urdf` (`fuzz/harness.rs`) on arbitrary bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../harness.rs"]
mod harness;

fuzz_target!(|data: &[u8]| harness::urdf(
    data,
    std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
));
