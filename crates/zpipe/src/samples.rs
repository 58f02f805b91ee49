//! Where coverage is sampled inside a pixel: the multisample patterns, and the viewport that
//! triangle setup and rasterization work in.
//!
//! With one sample, coverage and depth are decided at the pixel centre. With `n` samples
//! (multisample antialiasing), at `n` fixed points of the pixel: each sample has its own
//! coverage, depth and colour, and the pixel's colour is their mean. A sample position is an
//! offset from the pixel centre in sub-pixel units (raster space, y down), so every sample
//! point is still a fixed-point position and coverage stays exact.
//!
//! The rasterizer decides a sample `o` of triangle `T` as the pixel centre of `T − o`
//! ([`sample_triangle`]): edge functions are translation-invariant integers, so this gives
//! exactly the coverage and depth at the sample point, with the same fill rule. The scalar
//! rasterizer runs unchanged on `T − o`; the lane rasterizer adds `o` through the edges'
//! slopes to the pixel centre's values, which is the same integer.

use crate::fixed::{HALF_PIXEL, SUBPIXEL_ONE};
use crate::framebuffer::PixelRect;
use crate::setup::{TriangleSetup, pixel_bounds};

/// One sixteenth of a pixel in sub-pixel units: the grid the standard patterns are on.
const SIXTEENTH: i32 = (SUBPIXEL_ONE / 16) as i32;

/// Sample offsets from the pixel centre in sixteenths of a pixel, `[x, y]` with y down.
///
/// 4 samples: llvmpipe's positions (0.375, 0.125), (0.875, 0.375), (0.125, 0.625),
/// (0.625, 0.875) from the lower-left corner in window space (y up), so that zpipe's 4× MSAA
/// matches it. 2, 8 and 16: the Direct3D standard patterns (y down as there).
const PATTERN_1: [[i32; 2]; 1] = [[0, 0]];
const PATTERN_2: [[i32; 2]; 2] = [[4, 4], [-4, -4]];
const PATTERN_4: [[i32; 2]; 4] = [[-2, 6], [6, 2], [-6, -2], [2, -6]];
const PATTERN_8: [[i32; 2]; 8] = [[1, -3], [-1, 3], [5, 1], [-3, -5], [-5, 5], [-7, -1], [3, 7], [7, -7]];
const PATTERN_16: [[i32; 2]; 16] = [
    [1, 1],
    [-1, -3],
    [-3, 2],
    [4, -1],
    [-5, -2],
    [2, 5],
    [5, 3],
    [3, -5],
    [-2, 6],
    [0, -7],
    [-4, -6],
    [-6, 4],
    [-8, 0],
    [7, -4],
    [6, 7],
    [-7, -8],
];

/// The most samples per pixel.
pub const MAX_SAMPLES: usize = 16;

/// The sample counts there are patterns for.
pub const SAMPLE_COUNTS: [u32; 5] = [1, 2, 4, 8, 16];

/// A multisample pattern: where in each pixel coverage and depth are sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SamplePattern {
    sixteenths: &'static [[i32; 2]],
}

impl SamplePattern {
    /// One sample, at the pixel centre.
    pub const SINGLE: Self = Self { sixteenths: &PATTERN_1 };

    /// The pattern with `count` samples, if there is one (see [`SAMPLE_COUNTS`]).
    #[must_use]
    pub fn with_count(count: u32) -> Option<Self> {
        let sixteenths: &'static [[i32; 2]] = match count {
            1 => &PATTERN_1,
            2 => &PATTERN_2,
            4 => &PATTERN_4,
            8 => &PATTERN_8,
            16 => &PATTERN_16,
            _ => return None,
        };
        Some(Self { sixteenths })
    }

    /// Samples per pixel.
    #[must_use]
    pub fn count(self) -> usize {
        self.sixteenths.len()
    }

    /// Sample `s`'s offset from the pixel centre in sub-pixels, y down.
    #[inline]
    #[must_use]
    pub fn offset(self, s: usize) -> [i32; 2] {
        self.sixteenths[s].map(|c| c * SIXTEENTH)
    }

    /// Every sample's offset from the pixel centre in sub-pixels.
    pub fn offsets(self) -> impl ExactSizeIterator<Item = [i32; 2]> {
        (0..self.count()).map(move |s| self.offset(s))
    }

    /// The range the samples span inside a pixel, per axis, from its top-left corner.
    #[must_use]
    pub fn span(self) -> SampleSpan {
        let corner = |o: [i32; 2], axis: usize| HALF_PIXEL + i64::from(o[axis]);
        let (mut lo, mut hi) = ([i64::MAX; 2], [i64::MIN; 2]);
        for o in self.offsets() {
            for axis in 0..2 {
                lo[axis] = lo[axis].min(corner(o, axis));
                hi[axis] = hi[axis].max(corner(o, axis));
            }
        }
        SampleSpan { lo, hi }
    }
}

/// The sub-pixel range `[lo, hi]` that the samples of a pixel cover on each axis, measured
/// from the pixel's top-left corner: `[128, 128]` for the single centre sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleSpan {
    /// Smallest sample coordinate, x then y.
    pub lo: [i64; 2],
    /// Largest sample coordinate, x then y.
    pub hi: [i64; 2],
}

/// What triangles are set up for: the image's pixels and where they are sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Viewport {
    /// The image, `(0, 0)` to `(width, height)`.
    pub rect: PixelRect,
    /// Where each pixel's samples lie; a set-up triangle's bounding box holds every pixel
    /// with a sample it may cover.
    pub span: SampleSpan,
}

impl Viewport {
    /// The viewport of an image sampled with `pattern`.
    #[must_use]
    pub fn new(rect: PixelRect, pattern: SamplePattern) -> Self {
        Self { rect, span: pattern.span() }
    }
}

impl From<PixelRect> for Viewport {
    /// One sample per pixel, at the centre.
    fn from(rect: PixelRect) -> Self {
        Self::new(rect, SamplePattern::SINGLE)
    }
}

/// The triangle whose pixel-centre coverage and depth are `tri`'s at sample offset
/// `offset`, with its bounding box, or `None` if that sample of no pixel is covered.
#[inline]
#[must_use]
pub fn sample_triangle(tri: &TriangleSetup, offset: [i32; 2]) -> Option<TriangleSetup> {
    let vertices = tri.vertices.map(|v| [v[0] - offset[0], v[1] - offset[1]]);
    let positions = vertices.map(|v| v.map(i64::from));
    // The shifted centres lie inside the sample-inclusive box, which is already clamped.
    let bbox = pixel_bounds(&positions, Viewport::from(tri.bbox))?;
    Some(TriangleSetup { vertices, bbox, ..*tri })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns_lie_inside_the_pixel_and_are_distinct() {
        for count in SAMPLE_COUNTS {
            let pattern = SamplePattern::with_count(count).unwrap();
            assert_eq!(pattern.count(), count as usize);
            let offsets: Vec<_> = pattern.offsets().collect();
            for (i, o) in offsets.iter().enumerate() {
                assert!(o.iter().all(|&c| (-(HALF_PIXEL as i32)..HALF_PIXEL as i32).contains(&c)), "{o:?}");
                assert!(!offsets[..i].contains(o), "{count} samples: {o:?} twice");
            }
        }
        assert_eq!(SamplePattern::with_count(3), None);
    }

    #[test]
    fn four_samples_are_llvmpipes_positions_in_raster_space() {
        // (0.375, 0.125) … from the lower-left corner, y up: in raster space (y down) from
        // the top-left corner, (0.375, 0.875) …
        let from_corner: Vec<[f64; 2]> = SamplePattern::with_count(4)
            .unwrap()
            .offsets()
            .map(|o| o.map(|c| (f64::from(c) + HALF_PIXEL as f64) / SUBPIXEL_ONE as f64))
            .collect();
        assert_eq!(from_corner, [[0.375, 0.875], [0.875, 0.625], [0.125, 0.375], [0.625, 0.125]]);
    }

    #[test]
    fn the_single_sample_spans_the_centre() {
        let span = SamplePattern::SINGLE.span();
        assert_eq!((span.lo, span.hi), ([HALF_PIXEL; 2], [HALF_PIXEL; 2]));
    }
}
