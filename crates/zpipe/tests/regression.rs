//! Fuzz regressions for the rasterizers: every case in `tests/regression/raster/` (found by
//! the `raster` fuzz target in `fuzz/`, or written by hand) is drawn by the tiled and the
//! reference rasterizer, which must not panic and must agree on every pixel's depth and
//! colour bit for bit. The text form of a case is described in `tests/raster_case/mod.rs`;
//! `cargo fuzz fmt raster ARTIFACT` prints a fuzz input in it.

mod raster_case;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

use raster_case::RasterCase;

/// Every case in `tests/regression/raster/`.
fn cases() -> Vec<(String, RasterCase)> {
    RasterCase::saved(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/regression/raster"))
}

#[test]
fn every_saved_raster_case_draws_the_same_with_both_rasterizers() {
    let cases = cases();
    let failed: Vec<String> = cases
        .iter()
        .filter_map(|(name, case)| catch_unwind(AssertUnwindSafe(|| case.check())).err().map(|_| name.clone()))
        .collect();
    assert!(failed.is_empty(), "failing cases (their panics are printed above): {failed:?}");
}

#[test]
fn the_text_form_reads_back_to_the_same_case() {
    for (name, case) in cases() {
        assert_eq!(RasterCase::parse(&case.to_text()).as_ref(), Ok(&case), "{name}");
    }
    let bad = ["size 0 4", "tile 12", "cull sideways", "triangle 0 1 2", "triangle xyz 0 0 0 0 0 0 0 0 0 0 0"];
    for text in bad {
        assert!(RasterCase::parse(text).is_err(), "{text:?} should be refused");
    }
}
