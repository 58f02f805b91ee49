//! Rasterization pixel by pixel with every sample's edge values: what forward shading of a
//! multisampled tile needs (the wireframe overlay, shaders that may discard), which tests
//! each covered sample's own depth and shades once per pixel.

use wide::i32x4;

use super::{LANES, MAX_GROUPS_PER_PIXEL, fits_lanes, lane_constants};
use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::framebuffer::Tile;
use crate::samples::{MAX_SAMPLES, SamplePattern};
use crate::setup::{Edge, TriangleSetup};

/// The edge values of a pixel's samples, and which of them a triangle covers.
pub struct PixelCoverage<'a> {
    /// At the pixel centre.
    pub centre: [i64; 3],
    /// At each sample, in pattern order.
    pub samples: &'a [[i64; 3]],
    /// The covered samples, bit `s` for sample `s`.
    pub covered: u32,
}

/// Calls `covered((x, y), coverage, tile)` once for every pixel of `tile` where `tri` covers a
/// sample. The centres' edge values are stepped as in [`super::rasterize`]; a sample's are
/// the centre's plus its offset through the edges' slopes, set up once per triangle: the
/// integers [`super::rasterize_samples`] finds by moving the triangle. Which samples are
/// covered is found four at a time in `i32` lanes when the triangle fits them
/// (`SampleLanes`), and the samples' edge values are worked out only for pixels with one.
pub fn rasterize_pixels(
    tri: &TriangleSetup,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
    mut covered: impl FnMut((u32, u32), PixelCoverage<'_>, &mut Tile<'_>),
) {
    let Some(rect) = tri.bbox.intersect(tile.rect) else { return };
    let edges = tri.edges();
    let mut offsets = [[0; 3]; MAX_SAMPLES];
    for (o, [x, y]) in offsets.iter_mut().zip(pattern.offsets()) {
        *o = edges.map(|e| e.dx * i64::from(x) + e.dy * i64::from(y));
    }
    let offsets = &offsets[..pattern.count()];
    let lanes = SampleLanes::new(tri, pattern);
    let step_x = edges.map(|e| e.dx * SUBPIXEL_ONE);
    let step_y = edges.map(|e| e.dy * SUBPIXEL_ONE);
    let (cx, cy) = (pixel_centre(i64::from(rect.x0)), pixel_centre(i64::from(rect.y0)));
    let mut row = edges.map(|e| e.at(cx, cy));
    let mut at = [[0; 3]; MAX_SAMPLES];
    for y in rect.y0..rect.y1 {
        let mut centre = row;
        for x in rect.x0..rect.x1 {
            let mask = match &lanes {
                Some(lanes) => lanes.covered(centre),
                None => scalar_mask(&edges, centre, offsets),
            };
            if mask != 0 {
                for (at, offset) in at.iter_mut().zip(offsets) {
                    *at = [0, 1, 2].map(|i| centre[i] + offset[i]);
                }
                covered((x, y), PixelCoverage { centre, samples: &at[..offsets.len()], covered: mask }, tile);
            }
            centre = [0, 1, 2].map(|i| centre[i] + step_x[i]);
        }
        row = [0, 1, 2].map(|i| row[i] + step_y[i]);
    }
}

/// The samples at `offsets` from a pixel centre with edge values `centre` that `edges` cover.
#[inline]
fn scalar_mask(edges: &[Edge; 3], centre: [i64; 3], offsets: &[[i64; 3]]) -> u32 {
    offsets.iter().enumerate().fold(0, |mask, (s, offset)| {
        let inside = (0..3).all(|i| edges[i].covers(centre[i] + offset[i]));
        mask | u32::from(inside) << s
    })
}

/// A pixel's samples tested four at a time, as the visibility pass's lanes do: each edge
/// value less the edge's fill-rule minimum, so that a sample is covered iff no edge's value
/// has its sign bit set.
struct SampleLanes {
    /// The fill-rule minimums.
    min: [i64; 3],
    /// Per group of four samples, each edge's values at them less its value at the centre.
    groups: [[i32x4; 3]; MAX_GROUPS_PER_PIXEL],
    /// Groups per pixel.
    count: usize,
}

impl SampleLanes {
    /// The lanes for `tri` with `pattern`, if it has four samples or more and `tri` is small
    /// enough for `i32` edge values.
    fn new(tri: &TriangleSetup, pattern: SamplePattern) -> Option<Self> {
        if !fits_lanes(tri) {
            return None;
        }
        let edges = tri.edges();
        let groups = match pattern.count() {
            4 => lane_constants::<i32x4, LANES, 4>(&edges).1,
            8 => lane_constants::<i32x4, LANES, 8>(&edges).1,
            16 => lane_constants::<i32x4, LANES, 16>(&edges).1,
            _ => return None,
        };
        Some(Self { min: edges.map(|e| e.min), groups, count: pattern.count() / LANES })
    }

    /// The covered samples of the pixel whose centre has edge values `centre`.
    #[inline]
    fn covered(&self, centre: [i64; 3]) -> u32 {
        // Within the triangle's box the values fit `i32` ([`super::MAX_EXTENT_X8`]).
        let c = [0, 1, 2].map(|i| i32x4::splat((centre[i] - self.min[i]) as i32));
        self.groups[..self.count].iter().enumerate().fold(0, |mask, (j, g)| {
            let outside = (c[0] + g[0]) | (c[1] + g[1]) | (c[2] + g[2]);
            mask | (!outside.to_bitmask() & ALL_LANES) << (LANES * j)
        })
    }
}

/// The bits of a group's four lanes.
const ALL_LANES: u32 = (1 << LANES) - 1;
