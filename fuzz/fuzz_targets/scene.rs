//! Arbitrary UTF-8 as a scene file, its mesh paths relative to a folder that does not exist
//! (so only `builtin:NAME` meshes load); scenes that parse and are small are rendered once.
//! Nothing may panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

// Shared with the regression tests; not every item is used here.
#[allow(dead_code)]
#[path = "../../crates/zpipe-io/tests/load_case/mod.rs"]
mod load_case;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    // No path separators (nor escapes that could spell one): a mesh path then always stays
    // inside the missing folder, so the fuzzer never reads a real file such as /dev/zero.
    if text.contains(['/', '\\']) {
        return;
    }
    load_case::check_scene(text);
});
