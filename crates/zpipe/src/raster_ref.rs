//! The reference rasterizer: the oracle every faster path must match bit for bit.
//!
//! Deliberately simple: for every pixel of a triangle's bounding box, evaluate the three edge
//! functions from scratch and decide the fill rule by symbolic perturbation instead of by
//! the edge classification the fast path uses. No tiles, no incremental stepping, one
//! thread. Its coverage feeds the same fragment stage as the fast path's, so images from the
//! two must be identical, byte for byte.
//!
//! With multisampling, each sample point is tested directly — the pixel centre plus the
//! sample's offset — over every pixel within one pixel of the triangle's box.

use crate::fixed::pixel_centre;
use crate::framebuffer::PixelRect;
use crate::setup::{FixedPoint, TriangleSetup, orient2d};

/// `1/ε` of the perturbation. `K² · |E| ≥ 2^60` outweighs `K · |dx| + |dy| < 2^56` whenever
/// `E ≠ 0`, and `K² · |E| < 2^111` fits `i128`.
const INV_EPSILON: i128 = 1 << 30;

/// The edge function of `a → b` at `p + (ε, −ε²)`, scaled by `1/ε²`: the sample point nudged
/// right, then up as displayed. A centre exactly on an edge is covered iff the nudge moves it
/// inside, which makes left and bottom edges own their centres, and no centre is claimed by
/// two triangles that share an edge.
fn nudged_orient2d(a: FixedPoint, b: FixedPoint, p: FixedPoint) -> i128 {
    let (de_dx, de_dy) = (i128::from(a[1] - b[1]), i128::from(b[0] - a[0]));
    INV_EPSILON * INV_EPSILON * i128::from(orient2d(a, b, p)) + INV_EPSILON * de_dx - de_dy
}

/// The edge values at the centre of pixel `(x, y)` if `tri` covers it.
#[must_use]
pub fn coverage(tri: &TriangleSetup, x: u32, y: u32) -> Option<[i64; 3]> {
    sample_coverage(tri, x, y, [0, 0])
}

/// The edge values at the sample `offset` sub-pixels from the centre of pixel `(x, y)` if
/// `tri` covers it.
#[must_use]
pub fn sample_coverage(tri: &TriangleSetup, x: u32, y: u32, offset: [i32; 2]) -> Option<[i64; 3]> {
    let p = [pixel_centre(i64::from(x)) + i64::from(offset[0]), pixel_centre(i64::from(y)) + i64::from(offset[1])];
    let edge = |i: usize| (tri.vertex((i + 1) % 3), tri.vertex((i + 2) % 3));
    let inside = (0..3).all(|i| {
        let (a, b) = edge(i);
        nudged_orient2d(a, b, p) > 0
    });
    inside.then(|| [0, 1, 2].map(|i| orient2d(edge(i).0, edge(i).1, p)))
}

/// Calls `covered(x, y, e)` for every pixel centre of the image that `tri` covers, testing
/// every pixel of its bounding box.
pub fn rasterize(tri: &TriangleSetup, mut covered: impl FnMut(u32, u32, [i64; 3])) {
    for y in tri.bbox.y0..tri.bbox.y1 {
        for x in tri.bbox.x0..tri.bbox.x1 {
            if let Some(e) = coverage(tri, x, y) {
                covered(x, y, e);
            }
        }
    }
}

/// Calls `covered(x, y, e)` for every pixel of `image` whose sample at `offset` `tri`
/// covers, testing every pixel within one pixel of its bounding box: a sample is less than
/// half a pixel from its centre.
pub fn rasterize_sample(
    tri: &TriangleSetup,
    offset: [i32; 2],
    image: PixelRect,
    mut covered: impl FnMut(u32, u32, [i64; 3]),
) {
    let b = tri.bbox;
    let (x0, y0) = (b.x0.saturating_sub(1).max(image.x0), b.y0.saturating_sub(1).max(image.y0));
    let (x1, y1) = ((b.x1 + 1).min(image.x1), (b.y1 + 1).min(image.y1));
    for y in y0..y1 {
        for x in x0..x1 {
            if let Some(e) = sample_coverage(tri, x, y, offset) {
                covered(x, y, e);
            }
        }
    }
}
