//! Stage 4, rasterization: which pixel centres of a tile each triangle covers.
//!
//! In: a set-up triangle and the rectangle of a tile. Out: one call of `covered(x, y, e)` per
//! covered pixel centre, row by row, with the three edge-function values `e` there — what
//! the fragment stage turns into depth and interpolation weights.
//!
//! Edge functions are stepped incrementally in exact integers (`E += dx · 256` per pixel), so
//! every value equals the one [`crate::raster_ref`] computes from scratch. A sample of a
//! multisampled pixel is decided as the pixel centre of the triangle moved by the sample's
//! offset ([`crate::samples`]), or, four samples at a time, from the centre's edge values
//! plus the offset through the edge's slopes: the same integers.

use wide::bytemuck::cast;
use wide::{f32x4, i32x4, u32x4};

use crate::fixed::{SUBPIXEL_BITS, SUBPIXEL_ONE, pixel_centre};
use crate::fragment;
use crate::framebuffer::{MAX_TRIANGLE_ID, MIN_TRIANGLE_ID, PixelMut, PixelRect, Tile};
use crate::samples::{MAX_SAMPLES, SamplePattern, sample_triangle};
use crate::setup::{Edge, TriangleSetup};
use crate::state::{DepthMode, DepthTest};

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
/// path. At every sample point of the pixels of its bounding box, widened by up to a lane
/// group on each side, an edge value is then below `2 · S · (S + 5 px) < 2^30` in magnitude,
/// so it fits `i32`, and `i32 → f32` rounds it exactly as `i64 → f32` does.
const MAX_EXTENT_X8: i32 = 64 << SUBPIXEL_BITS;

/// Whether `tri`'s edge values fit `i32` lanes ([`MAX_EXTENT_X8`]).
fn fits_lanes(tri: &TriangleSetup) -> bool {
    let extent = |axis: usize| {
        let c = tri.vertices.map(|v| v[axis]);
        c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
    };
    extent(0) <= MAX_EXTENT_X8 && extent(1) <= MAX_EXTENT_X8
}

/// Triangles that touch at most this many pixels of a tile on each side are tested pixel by
/// pixel: for them, setting up the lanes costs more than it saves (measured with the `raster`
/// bench: −40% for 2-pixel triangles).
const MAX_SCALAR_SIDE: u32 = 2;

/// Samples per lane group: the width of the baseline x86-64 vector unit (SSE2), and about
/// the width of a small triangle.
const LANES: usize = 4;

/// The lanes of a group, in order.
const LANE_INDEX: [usize; LANES] = [0, 1, 2, 3];

/// Lane groups per pixel at most: [`MAX_SAMPLES`] samples, [`LANES`] at a time.
const MAX_GROUPS_PER_PIXEL: usize = MAX_SAMPLES / LANES;

/// Calls `covered((x, y), e, s, sample)` for every sample `s` of `tile` that `tri` covers,
/// sample by sample, with the sample's edge values `e`.
#[inline]
pub fn rasterize_samples(
    tri: &TriangleSetup,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
    mut covered: impl FnMut((u32, u32), [i64; 3], usize, PixelMut<'_>),
) {
    if tile.samples == 1 {
        return rasterize(tri, tile.rect, |x, y, e| covered((x, y), e, 0, tile.sample_mut(x, y, 0)));
    }
    for (s, offset) in pattern.offsets().enumerate() {
        if let Some(at_sample) = sample_triangle(tri, offset) {
            rasterize(&at_sample, tile.rect, |x, y, e| covered((x, y), e, s, tile.sample_mut(x, y, s)));
        }
    }
}

/// Rasterization fused with the visibility pass: for every sample of `tile` that `tri`
/// covers and whose depth passes `depth_mode`, stores `id` (and the depth, if written).
/// `id` must be in [`MIN_TRIANGLE_ID`]`..=`[`MAX_TRIANGLE_ID`] and above every id already in
/// the tile, as a pass numbers its triangles: the lanes keep the larger id, so a smaller one
/// would be ignored (checked only by `debug_assert!`). The same result as
/// [`rasterize_samples`] feeding [`fragment::resolve_visibility`], which it does itself for
/// triangles too large for `i32` lanes and too small to fill them; the others go four samples
/// at a time (`resolve_lanes`).
pub fn resolve_sample_visibility(
    tri: &TriangleSetup,
    id: u32,
    depth_mode: DepthMode,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
) {
    debug_assert_eq!(tile.samples, pattern.count());
    let Some(rect) = tri.bbox.intersect(tile.rect) else { return };
    let tiny = rect.x1 - rect.x0 <= MAX_SCALAR_SIDE && rect.y1 - rect.y0 <= MAX_SCALAR_SIDE;
    // `EQUAL` (only the wireframe overlay's, which is shaded forward anyway) goes sample by
    // sample: a third depth test in the lane loop costs 2 % of a 4× frame (callgrind).
    let lanes = depth_mode.test != DepthTest::Equal && !tiny;
    if lanes && fits_lanes(tri) {
        // A lane group of a border tile whose width is not a multiple of a group's pixels
        // (four with one sample, two with two) can reach past the tile's pixels.
        let width = tile.rect.x1 - tile.rect.x0;
        let args = (tri, rect, id, depth_mode);
        let done = if depth_mode == DepthMode::LESS_WRITE {
            resolve_lanes_for::<true>(args, width, tile)
        } else {
            resolve_lanes_for::<false>(args, width, tile)
        };
        if done {
            return;
        }
    }
    resolve_samples_one_by_one(tri, id, depth_mode, pattern, tile);
}

/// [`resolve_sample_visibility`] sample by sample: [`rasterize_samples`] feeding
/// [`fragment::resolve_visibility`]. Always inlined, as it was written in its caller.
#[inline(always)]
fn resolve_samples_one_by_one(
    tri: &TriangleSetup,
    id: u32,
    depth_mode: DepthMode,
    pattern: SamplePattern,
    tile: &mut Tile<'_>,
) {
    // A sample's triangle differs from `tri` only in its vertices and box (not in its edges'
    // slopes and minimums), so `tri`'s depth turns the sample's edge values into its depth.
    let depth = tri.edge_depth();
    rasterize_samples(tri, pattern, tile, |_, e, _, sample| {
        fragment::resolve_visibility(depth.at(e), id, depth_mode, sample)
    });
}

/// The arguments of [`resolve_lanes`].
type LaneArgs<'a> = (&'a TriangleSetup, PixelRect, u32, DepthMode);

/// [`resolve_lanes`] for the tile's sample count, if it has a lane loop; `Z_BUFFER` says the
/// depth mode is [`DepthMode::LESS_WRITE`], so that the loop has no test of it (5 of 38
/// instructions a group). A tile `width` pixels wide.
#[inline(always)]
fn resolve_lanes_for<const Z_BUFFER: bool>(args: LaneArgs<'_>, width: u32, tile: &mut Tile<'_>) -> bool {
    match tile.samples {
        1 if width.is_multiple_of(4) => resolve_lanes::<1, false, Z_BUFFER, true>(args, tile),
        1 => resolve_lanes::<1, true, Z_BUFFER, true>(args, tile),
        2 if width.is_multiple_of(2) => resolve_lanes::<2, false, Z_BUFFER, true>(args, tile),
        2 => resolve_lanes::<2, true, Z_BUFFER, true>(args, tile),
        4 => resolve_multisampled::<4, Z_BUFFER>(args, tile),
        8 => resolve_multisampled::<8, Z_BUFFER>(args, tile),
        16 => resolve_multisampled::<16, Z_BUFFER>(args, tile),
        _ => return false,
    }
    true
}

/// The lane loop for `N ≥ 4` samples, a lane group or more per pixel: with `N ≥ 8` the one
/// that visits only each row's span ([`spans`]), and without the depth clamp in a z-buffer
/// pass when the plane stays in [0, 1] ([`TriangleSetup::depth_may_leave_range`]): two of a
/// group's 27 instructions, and the end of its longest chain (4× MSAA frames −3.5 %, one
/// thread). With fewer samples a box has too few groups to pay for the test (one sample,
/// bunny 1080p: +1 M instructions a frame).
#[inline(always)]
fn resolve_multisampled<const N: usize, const Z_BUFFER: bool>(args: LaneArgs<'_>, tile: &mut Tile<'_>) {
    let unclamped = Z_BUFFER && !args.0.depth_may_leave_range();
    match (N >= spans::MIN_SAMPLES, unclamped) {
        (true, true) => spans::resolve_spans::<N, true, false>(args, tile),
        (true, false) => spans::resolve_spans::<N, Z_BUFFER, true>(args, tile),
        (false, true) => resolve_lanes::<N, false, true, false>(args, tile),
        (false, false) => resolve_lanes::<N, false, Z_BUFFER, true>(args, tile),
    }
}

/// [`resolve_sample_visibility`] over `rect` in `i32x4` lane groups, for a triangle small
/// enough, with `N` samples per pixel.
///
/// A lane group is four consecutive samples of a row of the tile (they are stored side by
/// side): four pixels with one sample, two with two, one with four, a quarter of a pixel with
/// sixteen. Each lane's edge values are the row's edge values at a pixel centre plus a
/// constant — the lane's pixel step and sample offset, through the edge's slopes — so one
/// loop serves every sample count, with every lane busy when `N > 1`.
///
/// A lane left of the triangle's box, or right of it inside the tile, is outside the
/// triangle, and its edge values say so. `PAST_TILE` masks the lanes right of the tile's
/// pixels, which a group reaches in a border tile whose width is not a multiple of a group:
/// there the triangle may go on beyond the image, and the padding must stay untouched.
/// `CLAMP` false leaves the depths unclamped, for a plane that stays in [0, 1]
/// ([`resolve_multisampled`]).
#[inline(never)]
fn resolve_lanes<const N: usize, const PAST_TILE: bool, const Z_BUFFER: bool, const CLAMP: bool>(
    (tri, rect, id, depth_mode): LaneArgs<'_>,
    tile: &mut Tile<'_>,
) {
    let depth_mode = if Z_BUFFER { DepthMode::LESS_WRITE } else { depth_mode };
    let (pixels_per_group, groups_per_pixel) = ((LANES / N).max(1), (N / LANES).max(1));
    let edges = tri.edges();
    let (lane_x, lane_edge) = lane_constants::<N>(&edges);
    // Groups start at multiples of a group's pixels from the tile's left edge, so they never
    // leave a row.
    let x_start = rect.x0 - (rect.x0 - tile.rect.x0) % pixels_per_group as u32;
    let group_step = edges.map(|e| i32x4::splat((e.dx * SUBPIXEL_ONE) as i32 * pixels_per_group as i32));
    // Edge values are kept less the fill rule's minimum, so that a lane is inside all three
    // edges iff none of them has its sign bit set; the depth plane takes them so too.
    let x1 = i32x4::splat(tile.rect.x1 as i32 - 1);
    let depth = LaneDepth::of(tri);
    // A row's groups step its lanes right `steps` times; one step back by as much and down a
    // row starts the next row's lanes (exact integers, wrapping as the lanes do).
    let steps = (rect.x1 - x_start).div_ceil(pixels_per_group as u32);
    let next_row = edges.map(|e| {
        let back = e.dx * SUBPIXEL_ONE * pixels_per_group as i64 * i64::from(steps);
        i32x4::splat((e.dy * SUBPIXEL_ONE - back) as i32)
    });
    let (cx, cy) = (pixel_centre(i64::from(x_start)), pixel_centre(i64::from(rect.y0)));
    let first_row = edges.map(|e| i32x4::splat((e.at(cx, cy) - e.min) as i32));
    let mut lanes = lane_edge.map(|lane| [0, 1, 2].map(|i| first_row[i] + lane[i]));
    let mut row_offset = tile.offset(x_start, rect.y0) * N;
    let row_len = steps as usize * groups_per_pixel * LANES;
    for _ in rect.y0..rect.y1 {
        let mut xs = i32x4::splat(x_start as i32) + lane_x;
        // The row's groups of depths and ids, sliced once: no bounds check per group.
        let row = row_offset..row_offset + row_len;
        let (depths, ids) = (tile.depth[row.clone()].as_chunks_mut().0, tile.visibility[row].as_chunks_mut().0);
        for (k, group) in depths.iter_mut().zip(ids).enumerate() {
            // Group `k` is group `k mod groups_per_pixel` of its pixel (a power of two).
            let e = &mut lanes[k % groups_per_pixel];
            let mut outside = e[0] | e[1] | e[2];
            // A lane right of the tile's last pixel has a negative difference (and a group
            // holds whole pixels: only `N ≤ 2` comes here).
            if PAST_TILE {
                outside |= x1 - xs;
                xs += i32x4::splat(pixels_per_group as i32);
            }
            // No branch on coverage: along a small triangle's edges it is a coin toss,
            // and a lane group that misses costs less than a mispredicted jump
            // (measured: −3 % per 1-sample frame, −4 % per 4× frame).
            resolve_group::<CLAMP>(e, outside, depth, group, (id, depth_mode));
            *e = [0, 1, 2].map(|i| e[i] + group_step[i]);
        }
        for lane in &mut lanes[..groups_per_pixel] {
            *lane = [0, 1, 2].map(|i| lane[i] + next_row[i]);
        }
        row_offset += tile.size as usize * N;
    }
}

/// The depth plane of a triangle in lanes: base and the slopes of edges 0 and 1.
#[derive(Clone, Copy)]
struct LaneDepth(f32x4, [f32x4; 2]);

impl LaneDepth {
    fn of(tri: &TriangleSetup) -> Self {
        Self(f32x4::splat(tri.depth.base), tri.depth.slopes.map(f32x4::splat))
    }
}

/// The visibility of one lane group with edge values `e`, of which `outside` has the sign
/// bit set in the lanes outside the triangle.
#[inline(always)]
fn resolve_group<const CLAMP: bool>(
    e: &[i32x4; 3],
    outside: i32x4,
    depth: LaneDepth,
    group: (&mut [f32; LANES], &mut [u32; LANES]),
    (id, depth_mode): (u32, DepthMode),
) {
    // All bits set in a lane outside: a shift, not a compare with a constant, which would
    // hold one more register through the loop.
    let outside = cast::<i32x4, f32x4>(outside >> SIGN_SHIFT);
    let [e0, e1] = [0, 1].map(|i| e[i].round_float());
    let z = depth.0 + depth.1[0] * e0 + depth.1[1] * e1;
    let z = if CLAMP { clamp_depth(z) } else { z };
    write_visible(group, outside, z, id, depth_mode);
}

/// The constants of [`resolve_lanes`]'s lanes: the pixel (right of the group's first) of each
/// lane, and per group of a pixel each edge's value at each lane's sample less its value at
/// the first pixel's centre. Lane `k` of group `j` is sample `(j · LANES + k) mod N` of the
/// pixel `(j · LANES + k) / N` to the right. The pattern is the one of `N` samples (the only
/// one there is), found by `N`, so that the compiler sees its offsets as constants.
#[inline]
fn lane_constants<const N: usize>(edges: &[Edge; 3]) -> LaneConstants {
    let pattern = SamplePattern::with_count(N as u32).expect("a pattern for every lane loop's sample count");
    let lane = |j: usize, k: usize| ((j * LANES + k) / N, (j * LANES + k) % N);
    let lane_x = i32x4::from(LANE_INDEX.map(|k| lane(0, k).0 as i32));
    let mut lane_edge = [[i32x4::ZERO; 3]; MAX_GROUPS_PER_PIXEL];
    for (j, lane_edge) in lane_edge.iter_mut().enumerate().take((N / LANES).max(1)) {
        let lanes = LANE_INDEX.map(|k| lane(j, k));
        // The sub-pixel offset of each lane's sample from the first pixel's centre.
        let offsets = lanes.map(|(_, s)| pattern.offset(s));
        let x = LANE_INDEX.map(|k| lanes[k].0 as i32 * SUBPIXEL_ONE as i32 + offsets[k][0]);
        let y = offsets.map(|o| o[1]);
        *lane_edge = edges.map(|e| {
            let (dx, dy) = (e.dx as i32, e.dy as i32);
            i32x4::from(LANE_INDEX.map(|k| x[k] * dx + y[k] * dy))
        });
    }
    (lane_x, lane_edge)
}

/// Per lane, its pixel to the right of the group's first; per group of a pixel and edge, the
/// lanes' edge values less the value at the first pixel's centre.
type LaneConstants = (i32x4, [[i32x4; 3]; MAX_GROUPS_PER_PIXEL]);

/// `z` clamped to [0, 1] as [`crate::setup::clamp_depth`] does it: `maxps` then `minps`
/// with `z` first give its `if` tests exactly (0 for NaN or −0). With the bound first, as
/// `f32::clamp` needs for the sign of zero, the compiler copies the constants around the
/// loop (4× MSAA: 58 instructions a lane group instead of 39).
#[inline]
fn clamp_depth(z: f32x4) -> f32x4 {
    z.fast_max(f32x4::ZERO).fast_min(f32x4::ONE)
}

/// The shift of an `i32` lane that spreads its sign bit over it.
const SIGN_SHIFT: u32 = 31;

/// The depth test and visibility write of a lane group, for the lanes not in `outside` (all
/// bits set in a lane outside the triangle).
#[inline]
fn write_visible(
    (depths, ids): (&mut [f32; LANES], &mut [u32; LANES]),
    outside: f32x4,
    z: f32x4,
    id: u32,
    depth_mode: DepthMode,
) {
    let stored = f32x4::from(*depths);
    debug_assert_ne!(depth_mode.test, DepthTest::Equal, "EQUAL goes sample by sample");
    if depth_mode == DepthMode::LESS_WRITE {
        // A lane outside gets a NaN depth (all bits set), which fails `z < stored` as in
        // the scalar test: the coverage mask is folded into the depth test.
        let (nearer, kept) = depth_less(z | outside, stored);
        *depths = nearer.to_array();
        return write_ids(ids, kept, id);
    }
    let kept = if depth_mode.test == DepthTest::Less { z.simd_lt(stored) & !outside } else { !outside };
    if depth_mode.write {
        *depths = kept.select(z, stored).to_array();
    }
    write_ids(ids, kept, id);
}

/// The depth test `z < stored` and the depths it leaves, `kept ? z : stored`. On x86 the
/// depths are `minps(z, stored)`, which returns its second operand unless the first is less
/// (NaN and equal depths included): exactly the select, one instruction for three. The test
/// is then `nearer < stored`, true just where `z` was taken, so that `z` is not needed after
/// the minimum and need not be copied first (SSE instructions overwrite an operand). NEON's
/// and WebAssembly's minimum return a NaN, so elsewhere it is the select.
#[inline(always)]
fn depth_less(z: f32x4, stored: f32x4) -> (f32x4, f32x4) {
    if cfg!(target_feature = "sse") {
        let nearer = z.fast_min(stored);
        (nearer, nearer.simd_lt(stored))
    } else {
        let kept = z.simd_lt(stored);
        (kept.select(z, stored), kept)
    }
}

/// Stores `id` in the lanes of `ids` that `kept` has all bits set in. `id` is above every id
/// already in the tile (a pass numbers its triangles in drawing order, above
/// [`NO_TRIANGLE`](crate::framebuffer::NO_TRIANGLE)), so on x86 the select is the maximum of
/// the ids and `kept & id`: as bits of normal floats ([`MIN_TRIANGLE_ID`]) ids are ordered as
/// integers, and `maxps` takes it in one instruction where SSE2's integer select takes three
/// and a copy (30 → 28 instructions a lane group).
#[inline(always)]
fn write_ids(ids: &mut [u32; LANES], kept: f32x4, id: u32) {
    debug_assert!((MIN_TRIANGLE_ID..=MAX_TRIANGLE_ID).contains(&id) && ids.iter().all(|&i| i < id));
    let (id, stored) = (cast::<u32x4, f32x4>(u32x4::splat(id)), cast::<[u32; LANES], f32x4>(*ids));
    let newest = if cfg!(target_feature = "sse") { (kept & id).fast_max(stored) } else { kept.select(id, stored) };
    *ids = cast::<f32x4, [u32; LANES]>(newest);
}

mod pixels;
mod spans;
#[cfg(test)]
mod tests;

pub use pixels::{PixelCoverage, rasterize_pixels};
