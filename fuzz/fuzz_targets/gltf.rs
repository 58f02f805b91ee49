//! Arbitrary bytes as a glTF or GLB file: `zpipe_io::gltf::parse` must never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

// Shared with the regression tests; not every item is used here.
#[allow(dead_code)]
#[path = "../../crates/zpipe-io/tests/load_case/mod.rs"]
mod load_case;

fuzz_target!(|data: &[u8]| load_case::check_gltf(data));
