//! Stage 4, rasterization: which pixel centres of a tile each triangle covers.
//!
//! In: one tile of the framebuffer and the triangles binned to it, in drawing order. Out:
//! one call of the fragment stage per covered pixel centre, in drawing order per pixel.
//!
//! Edge functions are stepped incrementally in exact integers (`E += dx · 256` per pixel), so
//! every value equals the one [`crate::raster_ref`] computes from scratch.

use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::fragment::{self, PixelMut};
use crate::framebuffer::Tile;
use crate::setup::TriangleSetup;
use crate::shader::Shader;
use crate::state::DepthMode;

/// Rasterizes one triangle into the part of it that lies in `tile`; returns the number of
/// fragments shaded.
pub fn rasterize<S: Shader>(
    tile: &mut Tile<'_>,
    tri: &TriangleSetup<S::Varyings>,
    shader: &S,
    depth: DepthMode,
) -> u64 {
    let Some(rect) = tri.bbox.intersect(tile.rect) else { return 0 };
    let mut shaded = 0;
    let edges = tri.edges();
    let [e0, e1, e2] = edges;
    let (step_x, step_y) =
        ([e0.dx, e1.dx, e2.dx].map(|d| d * SUBPIXEL_ONE), [e0.dy, e1.dy, e2.dy].map(|d| d * SUBPIXEL_ONE));
    let (cx, cy) = (pixel_centre(i64::from(rect.x0)), pixel_centre(i64::from(rect.y0)));
    let mut row = edges.map(|e| e.at(cx, cy));
    for y in rect.y0..rect.y1 {
        let mut e = row;
        let start = tile.offset(rect.x0, y);
        for x in rect.x0..rect.x1 {
            if e0.covers(e[0]) && e1.covers(e[1]) && e2.covers(e[2]) {
                let i = start + (x - rect.x0) as usize;
                let pixel = PixelMut { color: &mut tile.color[i], depth: &mut tile.depth[i] };
                shaded += u64::from(fragment::shade(shader, tri, e, (x, y), depth, pixel));
            }
            e = [e[0] + step_x[0], e[1] + step_x[1], e[2] + step_x[2]];
        }
        row = [row[0] + step_y[0], row[1] + step_y[1], row[2] + step_y[2]];
    }
    shaded
}
