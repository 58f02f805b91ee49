//! Fuzz regressions for the loaders: every file in `tests/regression/obj/`,
//! `tests/regression/gltf/` and `tests/regression/scene/` (found by the `obj`, `gltf` and `scene` fuzz targets in `fuzz/`, or
//! written by hand) goes through the same checks as in the fuzzer (`tests/load_case/mod.rs`):
//! errors are fine, panics are not, and small scenes are rendered once.

mod load_case;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// The files of `tests/regression/<target>/`, by name, sorted.
fn inputs(target: &str) -> Vec<(String, Vec<u8>)> {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/regression").join(target);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&folder)
        .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
        .map(|entry| entry.expect("a readable folder entry").path())
        .filter(|path| path.is_file())
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "no inputs in {}", folder.display());
    paths
        .into_iter()
        .map(|path| {
            let name = path.file_name().expect("a file name").to_string_lossy().into_owned();
            (name, std::fs::read(&path).expect("a readable input"))
        })
        .collect()
}

/// Runs `check` on every input of `target`; fails naming every input that panicked.
fn check_all(target: &str, check: impl Fn(&[u8])) {
    let failed: Vec<String> = inputs(target)
        .into_iter()
        .filter_map(|(name, bytes)| catch_unwind(AssertUnwindSafe(|| check(&bytes))).err().map(|_| name))
        .collect();
    assert!(failed.is_empty(), "{target}: failing inputs (their panics are printed above): {failed:?}");
}

#[test]
fn no_saved_obj_input_panics() {
    check_all("obj", load_case::check_obj);
}

#[test]
fn no_saved_gltf_input_panics() {
    check_all("gltf", load_case::check_gltf);
}

#[test]
fn no_saved_scene_input_panics() {
    check_all("scene", |bytes| {
        let text = std::str::from_utf8(bytes).expect("scene inputs are UTF-8, as the fuzz target requires");
        load_case::check_scene(text);
    });
}
