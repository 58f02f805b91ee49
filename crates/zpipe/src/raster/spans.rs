//! The lane loop for many samples per pixel, visiting only the pixels of each row of a
//! triangle's box where some sample may be inside it.
//!
//! Most lane groups of a multisampled frame's boxes lie wholly outside their triangle
//! (callgrind count on the default scene at 4×: 56 %). Where a row enters and leaves the
//! triangle is a division per edge, done in `f32` with a margin far above its rounding
//! error, so a span only ever errs towards visiting a group: the lanes' exact integers still
//! decide every sample, and the result is [`super::resolve_lanes`]'s bit for bit.
//!
//! It pays where a pixel is two lane groups or more: in four lanes 8× frames −9 % in time,
//! 16× −16 % (interleaved runs, two threads; BENCHMARKS.md). At 4× it cuts 5 % of a frame's
//! instructions (47.8 → 45.4 M) but no time: a row's loop now ends after a different count
//! each row, a mispredicted jump per row where the box's rows all had the same count, and
//! a row with a span costs about 70 instructions more.

use wide::{f32x4, i32x4};

use super::group::{LaneDepth, resolve_group};
use super::lanes::EdgeLanes;
use super::{LaneArgs, lane_constants, per_edge};
use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::framebuffer::Tile;
use crate::samples::SamplePattern;
use crate::setup::Edge;
use crate::state::DepthMode;

/// Whether [`resolve_spans`] is the lane loop for `n` samples a pixel in groups of `w` lanes:
/// from two groups a pixel. With one, a row's groups are its pixels and the spans cost more
/// than they skip: 4× in four lanes (above), 8× in eight AVX2 lanes ×1.05 (one thread,
/// 15 paired rounds; 46.26 M instructions a frame with spans, 48.57 M without).
pub(super) const fn pays(w: usize, n: usize) -> bool {
    n >= 2 * w
}

/// [`super::resolve_lanes`] for `N ≥ 2 W` samples (two groups of `W` lanes `E` or more a
/// pixel; see [`pays`]), visiting in each row only the pixels of its [`RowSpans`]: the
/// lanes of a row's span start from the box's first pixel's values plus the span's start
/// through the edges' slopes, the same integers as the steps to it.
#[inline(always)]
pub(super) fn resolve_spans<
    E: EdgeLanes<W>,
    const W: usize,
    const N: usize,
    const Z_BUFFER: bool,
    const CLAMP: bool,
>(
    (tri, rect, id, depth_mode): LaneArgs<'_>,
    tile: &mut Tile<'_>,
) {
    let depth_mode = if Z_BUFFER { DepthMode::LESS_WRITE } else { depth_mode };
    let groups_per_pixel = super::groups_per_pixel(W, N);
    let edges = tri.edges();
    let (_, lane_edge) = lane_constants::<E, W, N>(&edges);
    let pixel_step = edges.map(|e| (e.dx * SUBPIXEL_ONE) as i32);
    let group_step = per_edge(|i| E::splat(pixel_step[i]));
    let row_step = per_edge(|i| E::splat((edges[i].dy * SUBPIXEL_ONE) as i32));
    let depth = LaneDepth::of(tri);
    let (cx, cy) = (pixel_centre(i64::from(rect.x0)), pixel_centre(i64::from(rect.y0)));
    let first = edges.map(|e| (e.at(cx, cy) - e.min) as i32);
    let pattern = SamplePattern::with_count(N as u32).expect("a pattern for every lane loop's sample count");
    let mut spans = RowSpans::new(&edges, first, pattern.offsets(), rect.x1 - rect.x0);
    let mut row_lanes = lane_edge;
    for lane in &mut row_lanes[..groups_per_pixel] {
        *lane = per_edge(|i| E::splat(first[i]) + lane[i]);
    }
    let mut row_offset = tile.offset(rect.x0, rect.y0) * N;
    // Each row's span is found during the row before: after the mispredicted end of that
    // row's loop, its columns are known.
    let mut span = spans.next_row();
    for _ in rect.y0..rect.y1 {
        let (start, end) = span;
        span = spans.next_row();
        let skipped = per_edge(|i| E::splat(pixel_step[i] * start as i32));
        let mut lanes = row_lanes;
        for lane in &mut lanes[..groups_per_pixel] {
            *lane = per_edge(|i| lane[i] + skipped[i]);
        }
        let row = row_offset + start * N..row_offset + end * N;
        let (depths, ids) = (tile.depth[row.clone()].as_chunks_mut().0, tile.visibility[row].as_chunks_mut().0);
        for (k, group) in depths.iter_mut().zip(ids).enumerate() {
            let e = &mut lanes[k % groups_per_pixel];
            resolve_group::<E, W, CLAMP>(e, e[0] | e[1] | e[2], depth, group, (id, depth_mode));
            *e = per_edge(|i| e[i] + group_step[i]);
        }
        for lane in &mut row_lanes[..groups_per_pixel] {
            *lane = per_edge(|i| lane[i] + row_step[i]);
        }
        row_offset += tile.size as usize * N;
    }
}

/// Margin, in pixels, on each end of a span. An edge's crossing `−v / |d|` (`d` its change
/// per pixel) is `f32(v)` times `f32(−1 / |d|)`, three roundings of at most 2⁻²⁴ of it, and
/// adding 1 one more: within a box's 65 pixels that is at most 2⁻¹⁵ of a pixel. A crossing
/// farther out keeps its sign and clamps to the same end of the box.
const SPAN_MARGIN: f32 = 1.0 / 1024.0;

/// The sign bit in the lane of a span's bounds that holds minus its end: flipped, the end.
const NEGATE_END: [f32; 4] = [0.0, -0.0, 0.0, 0.0];

/// The columns, from the box's first, where some sample of the pixel may be inside all
/// three edges, row after row.
pub(super) struct RowSpans {
    /// Per edge (lanes 0–2; lane 3 is 0), its value less its fill-rule minimum at the first
    /// pixel centre of the row, plus the most a sample's offset adds to it.
    values: i32x4,
    /// The change of `values` from one row to the next.
    row_step: i32x4,
    /// Per edge, `−1 / |change per pixel|`, or 0 for an edge parallel to the rows: times
    /// `values`, how far right of the row's first pixel an edge whose values grow along the
    /// row crosses 0, or how far left of it one whose values fall does.
    scale: f32x4,
    /// +∞ in the lanes of edges whose values grow along a row, −∞ elsewhere: as the minimum
    /// with it, the crossings that bound a span's start.
    entering: f32x4,
    /// +∞ in the lanes of edges whose values fall along a row, −∞ elsewhere: the crossings
    /// that bound its end.
    leaving: f32x4,
    /// 1 less the margin, 1 plus it: what makes [`RowSpans::next_row`]'s bounds columns.
    round: f32x4,
    /// The box's width in pixels.
    width: f32x4,
}

impl RowSpans {
    /// The spans of a box `width` pixels wide whose first row's first pixel centre has the
    /// edge values (less their minimums) `first`, for samples at `offsets` (sub-pixels).
    #[inline(always)]
    pub(super) fn new(edges: &[Edge; 3], first: [i32; 3], offsets: impl Iterator<Item = [i32; 2]>, width: u32) -> Self {
        let lanes =
            |f: &dyn Fn(&Edge) -> i64| i32x4::from([f(&edges[0]) as i32, f(&edges[1]) as i32, f(&edges[2]) as i32, 0]);
        let (dx, dy) = (lanes(&|e| e.dx).round_float(), lanes(&|e| e.dy).round_float());
        // The most an offset adds to an edge's value: exact in `f32`, as offsets are at most
        // 2⁷ sub-pixels and the lanes' slopes at most 2¹⁴ (`MAX_EXTENT_X8`).
        let reach = offsets
            .fold(f32x4::splat(f32::NEG_INFINITY), |most, [ox, oy]| most.fast_max(dx * ox as f32 + dy * oy as f32));
        let per_pixel = dx * SUBPIXEL_ONE as f32;
        let flat = per_pixel.simd_eq(f32x4::ZERO);
        let [infinity, neg_infinity] = [f32::INFINITY, f32::NEG_INFINITY].map(f32x4::splat);
        Self {
            values: i32x4::from([first[0], first[1], first[2], 0]) + reach.fast_trunc_int(),
            row_step: lanes(&|e| e.dy * SUBPIXEL_ONE),
            scale: !flat & (f32x4::splat(-1.0) / per_pixel.abs()),
            entering: per_pixel.simd_gt(f32x4::ZERO).select(infinity, neg_infinity),
            leaving: per_pixel.simd_lt(f32x4::ZERO).select(infinity, neg_infinity),
            round: f32x4::from([1.0 - SPAN_MARGIN, 1.0 + SPAN_MARGIN, 0.0, 0.0]),
            width: f32x4::splat(width as f32),
        }
    }

    /// The columns of the next row, from the box's first: `start..end`, empty if the row
    /// misses the triangle, within `0..width`.
    #[inline(always)]
    pub(super) fn next_row(&mut self) -> (usize, usize) {
        let crossing = self.values.round_float() * self.scale;
        self.values += self.row_step;
        // The span starts at the largest entering crossing `s` and ends at the smallest
        // leaving one `e`; a leaving edge's lane holds `−e`, so both are maximums, found
        // for the two at once. Lane 3 is −∞ in both.
        let (starts, ends) = (crossing.fast_min(self.entering), crossing.fast_min(self.leaving));
        let pairs = starts.unpack_lo(ends).fast_max(starts.unpack_hi(ends));
        let [s0, e0, s1, e1] = pairs.to_array();
        let bounds = pairs.fast_max(f32x4::from([s1, e1, s0, e0]));
        // Column `c` may be inside when `s ≤ c ≤ e`: from `⌈s⌉` to `⌊e⌋ + 1`, which are
        // `⌊s − margin⌋ + 1` and `⌊e + margin⌋ + 1` or wider; truncating `x + 1` is
        // `⌊x⌋ + 1` for `x > −1`, hence the clamp to [0, width] after adding 1.
        let bounds = (bounds ^ f32x4::from(NEGATE_END)) + self.round;
        let [start, end, ..] = bounds.fast_max(f32x4::ZERO).fast_min(self.width).fast_trunc_int().to_array();
        (start as usize, end.max(start) as usize)
    }
}
