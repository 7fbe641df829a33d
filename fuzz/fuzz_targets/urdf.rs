//! URDF vehicle loader: `quadsim::fuzzing::urdf` on arbitrary bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| quadsim::fuzzing::urdf(data));
