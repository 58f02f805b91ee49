//! Stage 4, rasterization: which pixel centres of a tile each triangle covers.
//!
//! In: a set-up triangle and the rectangle of a tile. Out: one call of `covered(x, y, e)` per
//! covered pixel centre, row by row, with the three edge-function values `e` there — what
//! the fragment stage turns into depth and interpolation weights.
//!
//! Edge functions are stepped incrementally in exact integers (`E += dx · 256` per pixel), so
//! every value equals the one [`crate::raster_ref`] computes from scratch. A sample of a
//! multisampled pixel is decided as the pixel centre of the triangle moved by the sample's
//! offset ([`crate::samples`]), or, a lane group of samples at a time (`lanes`), from the
//! centre's edge values plus the offset through the edge's slopes: the same integers.

use crate::fixed::{SUBPIXEL_BITS, SUBPIXEL_ONE, pixel_centre};
use crate::fragment;
use crate::framebuffer::{PixelMut, PixelRect, Tile};
use crate::samples::{MAX_SAMPLES, SamplePattern, sample_triangle};
use crate::setup::{Edge, TriangleSetup};
use crate::state::{DepthMode, DepthTest};
use group::{LaneDepth, resolve_group};
use lanes::EdgeLanes;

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
/// group (eight pixels) on each side, an edge value is then below `2 · S · (S + 9 px) <
/// 2^30` in magnitude, so it fits `i32`, and `i32 → f32` rounds it exactly as `i64 → f32`
/// does.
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

/// Samples per lane group in the narrowest lanes, SSE2's: what the lane loop runs in where
/// the CPU has no wider ones ([`lanes::dispatch`]).
const LANES: usize = 4;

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
/// `id` must be in [`MIN_TRIANGLE_ID`]`..=`[`MAX_TRIANGLE_ID`] and above every id already
/// in the tile, as a pass numbers its triangles: the lanes keep the larger id, so a smaller
/// one would be ignored (checked only by `debug_assert!`). The same result as
/// [`rasterize_samples`] feeding [`fragment::resolve_visibility`], which it does itself for
/// triangles too large for `i32` lanes and too small to fill them; the others go a lane
/// group of samples at a time (`resolve_lanes`).
///
/// [`MIN_TRIANGLE_ID`]: crate::framebuffer::MIN_TRIANGLE_ID
/// [`MAX_TRIANGLE_ID`]: crate::framebuffer::MAX_TRIANGLE_ID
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
        let args = (tri, rect, id, depth_mode);
        let done = if depth_mode == DepthMode::LESS_WRITE {
            resolve_lanes_for::<true>(args, tile)
        } else {
            resolve_lanes_for::<false>(args, tile)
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
/// instructions a group). With one sample a pixel the loop stays in the baseline lanes, a
/// group of four pixels of a row: eight along a row left more lanes idle past small
/// triangles' ends (default scene, one thread: 2 % fewer instructions, 1.6 % more time),
/// and eight as two rows of four saved 3 % of the instructions and no time (BENCHMARKS.md).
#[inline(always)]
fn resolve_lanes_for<const Z_BUFFER: bool>(args: LaneArgs<'_>, tile: &mut Tile<'_>) -> bool {
    match tile.samples {
        1 => lanes::with_baseline(ResolveLanes::<1, Z_BUFFER, true> { args, tile }),
        2 => lanes::dispatch(ResolveLanes::<2, Z_BUFFER, true> { args, tile }),
        4 => resolve_multisampled::<4, Z_BUFFER>(args, tile),
        8 => resolve_multisampled::<8, Z_BUFFER>(args, tile),
        16 => resolve_multisampled::<16, Z_BUFFER>(args, tile),
        _ => return false,
    }
    true
}

/// The lane loop for `N ≥ 4` samples: without the depth clamp in a z-buffer pass when the
/// plane stays in [0, 1] ([`TriangleSetup::depth_may_leave_range`]): two of a group's 27
/// instructions, and the end of its longest chain (4× MSAA frames −3.5 %, one thread). With
/// fewer samples a box has too few groups to pay for the test (one sample, bunny 1080p:
/// +1 M instructions a frame).
#[inline(always)]
fn resolve_multisampled<const N: usize, const Z_BUFFER: bool>(args: LaneArgs<'_>, tile: &mut Tile<'_>) {
    if Z_BUFFER && !args.0.depth_may_leave_range() {
        lanes::dispatch(ResolveLanes::<N, true, false> { args, tile });
    } else {
        lanes::dispatch(ResolveLanes::<N, Z_BUFFER, true> { args, tile });
    }
}

/// [`resolve_sample_visibility`]'s lane loop for `N` samples a pixel, run in the lanes
/// [`lanes::dispatch`] picks: from two groups a pixel the one that visits only each row's
/// span ([`spans`]), else [`resolve_lanes`]. `Z_BUFFER` and `CLAMP` as there.
struct ResolveLanes<'a, 't, const N: usize, const Z_BUFFER: bool, const CLAMP: bool> {
    args: LaneArgs<'a>,
    tile: &'a mut Tile<'t>,
}

impl<const N: usize, const Z_BUFFER: bool, const CLAMP: bool> lanes::LaneLoop
    for ResolveLanes<'_, '_, N, Z_BUFFER, CLAMP>
{
    #[inline(always)]
    fn run<E: EdgeLanes<W>, const W: usize>(self) {
        let Self { args, tile } = self;
        if spans::pays(W, N) {
            return spans::resolve_spans::<E, W, N, Z_BUFFER, CLAMP>(args, tile);
        }
        // A lane group of a border tile whose width is not a multiple of a group's pixels
        // can reach past the tile's pixels.
        if (tile.rect.x1 - tile.rect.x0).is_multiple_of(pixels_per_group(W, N) as u32) {
            resolve_lanes::<E, W, N, false, Z_BUFFER, CLAMP>(args, tile);
        } else {
            resolve_lanes::<E, W, N, true, Z_BUFFER, CLAMP>(args, tile);
        }
    }
}

/// The pixels of a group of `w` lanes with `n` samples a pixel (a group holds whole pixels,
/// or part of one).
const fn pixels_per_group(w: usize, n: usize) -> usize {
    if w > n { w / n } else { 1 }
}

/// The groups of `w` lanes a pixel of `n` samples takes (one, or a power of two).
const fn groups_per_pixel(w: usize, n: usize) -> usize {
    if n > w { n / w } else { 1 }
}

/// [`resolve_sample_visibility`] over `rect` in lane groups of `W` lanes `E`, for a triangle
/// small enough, with `N` samples per pixel.
///
/// A lane group is `W` consecutive samples of a row of the tile (they are stored side by
/// side): with four lanes, four pixels with one sample, two with two, one with four, a
/// quarter of a pixel with sixteen. Each lane's edge values are the row's edge values at a
/// pixel centre plus a constant — the lane's pixel step and sample offset, through the
/// edge's slopes — so one loop serves every sample count and lane width, with every lane
/// busy when `N ≥ W`.
///
/// A lane left of the triangle's box, or right of it inside the tile, is outside the
/// triangle, and its edge values say so. `PAST_TILE` masks the lanes right of the tile's
/// pixels, which a group reaches in a border tile whose width is not a multiple of a group:
/// there the triangle may go on beyond the image, and the padding must stay untouched.
/// `CLAMP` false leaves the depths unclamped, for a plane that stays in [0, 1]
/// ([`resolve_multisampled`]).
#[inline(always)]
fn resolve_lanes<E, const W: usize, const N: usize, const PAST_TILE: bool, const Z_BUFFER: bool, const CLAMP: bool>(
    (tri, rect, id, depth_mode): LaneArgs<'_>,
    tile: &mut Tile<'_>,
) where
    E: EdgeLanes<W>,
{
    let depth_mode = if Z_BUFFER { DepthMode::LESS_WRITE } else { depth_mode };
    let (group_pixels, pixel_groups) = (pixels_per_group(W, N), groups_per_pixel(W, N));
    debug_assert!(tile.size.is_multiple_of(group_pixels as u32), "a row holds whole groups");
    let edges = tri.edges();
    let (lane_x, lane_edge) = lane_constants::<E, W, N>(&edges);
    // Groups start at multiples of a group's pixels from the tile's left edge, so they never
    // leave a row.
    let x_start = rect.x0 - (rect.x0 - tile.rect.x0) % group_pixels as u32;
    let group_step = per_edge(|i| E::splat((edges[i].dx * SUBPIXEL_ONE) as i32 * group_pixels as i32));
    // Edge values are kept less the fill rule's minimum, so that a lane is inside all three
    // edges iff none of them has its sign bit set; the depth plane takes them so too.
    let x1 = E::splat(tile.rect.x1 as i32 - 1);
    let depth = LaneDepth::of(tri);
    // A row's groups step its lanes right `steps` times; one step back by as much and down a
    // row starts the next row's lanes (exact integers, wrapping as the lanes do).
    let steps = (rect.x1 - x_start).div_ceil(group_pixels as u32);
    let next_row = per_edge(|i| {
        let e = edges[i];
        let back = e.dx * SUBPIXEL_ONE * group_pixels as i64 * i64::from(steps);
        E::splat((e.dy * SUBPIXEL_ONE - back) as i32)
    });
    let (cx, cy) = (pixel_centre(i64::from(x_start)), pixel_centre(i64::from(rect.y0)));
    let first_row = per_edge(|i| E::splat((edges[i].at(cx, cy) - edges[i].min) as i32));
    let mut lanes = lane_edge;
    for lane in &mut lanes[..pixel_groups] {
        *lane = per_edge(|i| first_row[i] + lane[i]);
    }
    let mut row_offset = tile.offset(x_start, rect.y0) * N;
    let row_len = steps as usize * pixel_groups * W;
    for _ in rect.y0..rect.y1 {
        let mut xs = E::splat(x_start as i32) + lane_x;
        // The row's groups of depths and ids, sliced once: no bounds check per group.
        let row = row_offset..row_offset + row_len;
        let (depths, ids) = (tile.depth[row.clone()].as_chunks_mut().0, tile.visibility[row].as_chunks_mut().0);
        for (k, group) in depths.iter_mut().zip(ids).enumerate() {
            // Group `k` is group `k mod pixel_groups` of its pixel (a power of two).
            let e = &mut lanes[k % pixel_groups];
            let mut outside = e[0] | e[1] | e[2];
            // A lane right of the tile's last pixel has a negative difference (and a group
            // holds whole pixels: only `N < W` comes here).
            if PAST_TILE {
                outside = outside | (x1 - xs);
                xs = xs + E::splat(group_pixels as i32);
            }
            // No branch on coverage: along a small triangle's edges it is a coin toss,
            // and a lane group that misses costs less than a mispredicted jump
            // (measured: −3 % per 1-sample frame, −4 % per 4× frame).
            resolve_group::<E, W, CLAMP>(e, outside, depth, group, (id, depth_mode));
            *e = per_edge(|i| e[i] + group_step[i]);
        }
        for lane in &mut lanes[..pixel_groups] {
            *lane = per_edge(|i| lane[i] + next_row[i]);
        }
        row_offset += tile.size as usize * N;
    }
}

/// The constants of [`resolve_lanes`]'s `W` lanes: the pixel (right of the group's first) of
/// each lane, and per group of a pixel each edge's value at each lane's sample less its value
/// at the first pixel's centre. Lane `k` of group `j` is sample `(j · W + k) mod N` of the
/// pixel `(j · W + k) / N` to the right. The pattern is the one of `N` samples (the only one
/// there is), found by `N`, so that the compiler sees its offsets as constants.
#[inline(always)]
fn lane_constants<E: EdgeLanes<W>, const W: usize, const N: usize>(edges: &[Edge; 3]) -> LaneConstants<E> {
    let pattern = SamplePattern::with_count(N as u32).expect("a pattern for every lane loop's sample count");
    let lane = |j: usize, k: usize| ((j * W + k) / N, (j * W + k) % N);
    let mut lane_x = [0; W];
    for (k, x) in lane_x.iter_mut().enumerate() {
        *x = lane(0, k).0 as i32;
    }
    let lane_x = E::from_array(lane_x);
    let mut lane_edge = [[E::splat(0); 3]; MAX_GROUPS_PER_PIXEL];
    for (j, lane_edge) in lane_edge.iter_mut().enumerate().take(groups_per_pixel(W, N)) {
        // The sub-pixel offset of each lane's sample from the first pixel's centre.
        let (mut xs, mut ys) = ([0; W], [0; W]);
        for k in 0..W {
            let (pixel, s) = lane(j, k);
            let [x, y] = pattern.offset(s);
            (xs[k], ys[k]) = (pixel as i32 * SUBPIXEL_ONE as i32 + x, y);
        }
        let (xs, ys) = (E::from_array(xs), E::from_array(ys));
        *lane_edge = per_edge(|i| xs * E::splat(edges[i].dx as i32) + ys * E::splat(edges[i].dy as i32));
    }
    (lane_x, lane_edge)
}

/// `[f(0), f(1), f(2)]`, a value per edge. Lane values are made so, not by `array::map`,
/// whose loop the compiler left out of line in the AVX2 lane loops (compiled without the
/// lanes' target features, a call per use); three calls of a small closure it inlines.
#[inline(always)]
fn per_edge<T>(f: impl Fn(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}

/// Per lane, its pixel to the right of the group's first; per group of a pixel and edge, the
/// lanes' edge values less the value at the first pixel's centre.
type LaneConstants<E> = (E, [[E; 3]; MAX_GROUPS_PER_PIXEL]);

mod group;
mod lanes;
mod pixels;
mod spans;
#[cfg(test)]
mod tests;

pub use pixels::{PixelCoverage, rasterize_pixels};
