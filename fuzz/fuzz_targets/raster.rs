//! Arbitrary clip-space triangles (raw `f32` bits: NaN, infinities, denormals and huge values
//! all occur) in a small image, drawn by the tiled and the reference rasterizer: no panic,
//! and every pixel's depth and colour the same bit for bit.
//!
//! `cargo fuzz fmt raster INPUT` prints an input in the text form of
//! `crates/zpipe/tests/regression/raster/`.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use zpipe::CullMode;

// Shared with the regression tests; not every item is used here.
#[allow(dead_code)]
#[path = "../../crates/zpipe/tests/raster_case/mod.rs"]
mod raster_case;

use raster_case::{MAX_SIDE, MAX_TRIANGLES, RasterCase, TILE_SIZES};

/// The fuzzer's bytes, decoded.
#[derive(Arbitrary)]
struct Input {
    width: u8,
    height: u8,
    tile: u8,
    cull: u8,
    triangles: Vec<[[u32; 4]; 3]>,
}

impl Input {
    fn case(&self) -> RasterCase {
        let mut triangles = self.triangles.clone();
        triangles.truncate(MAX_TRIANGLES);
        RasterCase {
            width: 1 + u32::from(self.width) % MAX_SIDE,
            height: 1 + u32::from(self.height) % MAX_SIDE,
            tile_size: TILE_SIZES[usize::from(self.tile) % TILE_SIZES.len()],
            cull: [CullMode::None, CullMode::Back, CullMode::Front][usize::from(self.cull) % 3],
            triangles,
        }
    }
}

/// The regression file's text form, so that `cargo fuzz fmt` prints it.
impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.case().to_text())
    }
}

fuzz_target!(|input: Input| input.case().check());
