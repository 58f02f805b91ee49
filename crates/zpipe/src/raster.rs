//! Stage 4, rasterization: which pixel centres of a tile each triangle covers.
//!
//! In: a set-up triangle and the rectangle of a tile. Out: one call of `covered(x, y, e)` per
//! covered pixel centre, row by row, with the three edge-function values `e` there — what
//! the fragment stage turns into depth and interpolation weights.
//!
//! Edge functions are stepped incrementally in exact integers (`E += dx · 256` per pixel), so
//! every value equals the one [`crate::raster_ref`] computes from scratch.

use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::framebuffer::PixelRect;
use crate::setup::TriangleSetup;

/// Calls `covered(x, y, e)` for every pixel centre in `rect` that `tri` covers.
#[inline]
pub fn rasterize(tri: &TriangleSetup, rect: PixelRect, mut covered: impl FnMut(u32, u32, [i64; 3])) {
    let Some(rect) = tri.bbox.intersect(rect) else { return };
    let edges = tri.edges();
    let [e0, e1, e2] = edges;
    let step_x = [e0.dx, e1.dx, e2.dx].map(|d| d * SUBPIXEL_ONE);
    let step_y = [e0.dy, e1.dy, e2.dy].map(|d| d * SUBPIXEL_ONE);
    let (cx, cy) = (pixel_centre(i64::from(rect.x0)), pixel_centre(i64::from(rect.y0)));
    let mut row = edges.map(|e| e.at(cx, cy));
    for y in rect.y0..rect.y1 {
        let mut e = row;
        for x in rect.x0..rect.x1 {
            if e0.covers(e[0]) && e1.covers(e[1]) && e2.covers(e[2]) {
                covered(x, y, e);
            }
            e = [e[0] + step_x[0], e[1] + step_x[1], e[2] + step_x[2]];
        }
        row = [row[0] + step_y[0], row[1] + step_y[1], row[2] + step_y[2]];
    }
}
