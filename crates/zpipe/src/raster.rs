//! Stage 4, rasterization: which pixel centres of a tile each triangle covers.
//!
//! In: a set-up triangle and the rectangle of a tile. Out: one call of `covered(x, y, e)` per
//! covered pixel centre, row by row, with the three edge-function values `e` there — what
//! the fragment stage turns into depth and interpolation weights.
//!
//! Edge functions are stepped incrementally in exact integers (`E += dx · 256` per pixel), so
//! every value equals the one [`crate::raster_ref`] computes from scratch. A multisampled
//! tile is rasterized sample plane by sample plane, each as a single-sampled tile with the
//! triangle moved by the sample's offset ([`crate::samples`]).

use wide::bytemuck::cast;
use wide::{f32x4, i32x4};

use crate::fixed::{SUBPIXEL_BITS, SUBPIXEL_ONE, pixel_centre};
use crate::fragment;
use crate::framebuffer::{PixelRect, Tile};
use crate::samples::{SamplePattern, sample_triangle};
use crate::setup::TriangleSetup;
use crate::state::DepthMode;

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

/// Largest extent, in sub-pixels, of a triangle's vertices on either axis for the lane
/// path. At every pixel centre of its bounding box, widened by up to a lane group on each
/// side, an edge value is then below `2 · S · (S + 4 px) < 2^30` in magnitude, so it fits
/// `i32`, and `i32 → f32` rounds it exactly as `i64 → f32` does.
const MAX_EXTENT_X8: i32 = 64 << SUBPIXEL_BITS;

/// Triangles that touch at most this many pixels of a tile on each side are tested pixel by
/// pixel: for them, setting up the lanes costs more than it saves (measured with the `raster`
/// bench: −40% for 2-pixel triangles).
const MAX_SCALAR_SIDE: u32 = 2;

/// Pixels per lane group: the width of the baseline x86-64 vector unit (SSE2), and about
/// the width of a small triangle.
const LANES: usize = 4;

/// Pixel offsets of the lanes of a group.
const LANE_OFFSETS: [i32; LANES] = [0, 1, 2, 3];

/// Calls `covered(plane, x, y, e)` for every sample of `tile` that `tri` covers, plane by
/// plane, with the sample's edge values `e`.
#[inline]
pub fn rasterize_samples(
    tri: &TriangleSetup,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
    mut covered: impl FnMut(&mut Tile<'_>, u32, u32, [i64; 3]),
) {
    if tile.samples == 1 {
        return rasterize(tri, tile.rect, |x, y, e| covered(tile, x, y, e));
    }
    for (s, offset) in pattern.offsets().enumerate() {
        if let Some(at_sample) = sample_triangle(tri, offset) {
            let mut plane = tile.plane(s);
            rasterize(&at_sample, plane.rect, |x, y, e| covered(&mut plane, x, y, e));
        }
    }
}

/// [`resolve_visibility`] for every sample of `tile`, plane by plane.
#[inline]
pub fn resolve_sample_visibility(
    tri: &TriangleSetup,
    id: u32,
    depth_mode: DepthMode,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
) {
    if tile.samples == 1 {
        return resolve_visibility(tri, id, depth_mode, tile);
    }
    for (s, offset) in pattern.offsets().enumerate() {
        if let Some(at_sample) = sample_triangle(tri, offset) {
            resolve_visibility(&at_sample, id, depth_mode, &mut tile.plane(s));
        }
    }
}

/// Rasterization fused with the visibility pass, four pixels at a time: for every pixel
/// centre of `tile` that `tri` covers and whose depth passes `depth_mode`, stores `id` (and
/// the depth, if written). The same result as [`rasterize`] feeding
/// [`fragment::resolve_visibility`] pixel by pixel, which it does itself for triangles too
/// large for `i32` lanes and too small to fill them.
pub fn resolve_visibility(tri: &TriangleSetup, id: u32, depth_mode: DepthMode, tile: &mut Tile<'_>) {
    let Some(rect) = tri.bbox.intersect(tile.rect) else { return };
    let extent = |axis: usize| {
        let c = tri.vertices.map(|v| v[axis]);
        c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
    };
    let tiny = rect.x1 - rect.x0 <= MAX_SCALAR_SIDE && rect.y1 - rect.y0 <= MAX_SCALAR_SIDE;
    if tiny || extent(0) > MAX_EXTENT_X8 || extent(1) > MAX_EXTENT_X8 {
        rasterize(tri, rect, |x, y, e| fragment::resolve_visibility(tri, e, id, depth_mode, tile.pixel_mut(x, y)));
    } else {
        resolve_lanes(tri, rect, id, depth_mode, tile);
    }
}

/// [`resolve_visibility`] over `rect` in `i32x4` lane groups, for a triangle small enough.
#[inline(never)]
fn resolve_lanes(tri: &TriangleSetup, rect: PixelRect, id: u32, depth_mode: DepthMode, tile: &mut Tile<'_>) {
    let edges = tri.edges();
    // Groups start at multiples of LANES from the tile's left edge, so they never leave a row.
    let x_start = rect.x0 - (rect.x0 - tile.rect.x0) % LANES as u32;
    let lanes = i32x4::from(LANE_OFFSETS);
    let step_x = edges.map(|e| e.dx * SUBPIXEL_ONE);
    let lane_step = step_x.map(|s| lanes * i32x4::splat(s as i32));
    let group_step = step_x.map(|s| i32x4::splat(s as i32 * LANES as i32));
    let min = edges.map(|e| i32x4::splat(e.min as i32 - 1));
    let (x0, x1) = (i32x4::splat(rect.x0 as i32 - 1), i32x4::splat(rect.x1 as i32));
    let (inv_area, depth) = (f32x4::splat(tri.inv_area), tri.depth.map(f32x4::splat));
    for y in rect.y0..rect.y1 {
        let (cx, cy) = (pixel_centre(i64::from(x_start)), pixel_centre(i64::from(y)));
        let mut e = [0, 1, 2].map(|i| i32x4::splat(edges[i].at(cx, cy) as i32) + lane_step[i]);
        let mut xs = lanes + i32x4::splat(x_start as i32);
        let mut offset = tile.offset(x_start, y);
        for _ in (x_start..rect.x1).step_by(LANES) {
            let covered = xs.simd_gt(x0)
                & x1.simd_gt(xs)
                & [0, 1, 2].map(|i| e[i].simd_gt(min[i])).iter().fold(i32x4::splat(-1), |m, &c| m & c);
            if covered.to_bitmask() != 0 {
                let b = e.map(|e| e.round_float() * inv_area);
                // Clamped to [0, 1] as `TriangleSetup::depth_at` does (never NaN: vertex depths
                // and barycentrics are finite).
                let z = (depth[0] * b[0] + depth[1] * b[1] + depth[2] * b[2]).max(f32x4::ZERO).min(f32x4::ONE);
                write_visible(tile, offset, cast::<i32x4, f32x4>(covered), z, id, depth_mode);
            }
            e = [0, 1, 2].map(|i| e[i] + group_step[i]);
            xs += i32x4::splat(LANES as i32);
            offset += LANES;
        }
    }
}

/// The depth test and visibility write of one lane group at `offset`, for the lanes of
/// `covered` (all bits set in a covered lane).
#[inline]
fn write_visible(tile: &mut Tile<'_>, offset: usize, covered: f32x4, z: f32x4, id: u32, depth_mode: DepthMode) {
    let group = offset..offset + LANES;
    let stored = f32x4::from(<[f32; LANES]>::try_from(&tile.depth[group.clone()]).expect("a lane group"));
    // `z < stored` is false for NaN, as in the scalar test.
    let kept = if depth_mode.test_less { covered & z.simd_lt(stored) } else { covered };
    if depth_mode.write {
        tile.depth[group.clone()].copy_from_slice(&kept.select(z, stored).to_array());
    }
    let visibility: [u32; LANES] = tile.visibility[group.clone()].try_into().expect("a lane group");
    let visibility = cast::<f32x4, i32x4>(kept).select(i32x4::splat(id as i32), cast(visibility));
    tile.visibility[group].copy_from_slice(&cast::<i32x4, [u32; LANES]>(visibility));
}
