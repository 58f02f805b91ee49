//! The 1-sample lane loop in wide lanes: a group is two rows of half a group's pixels.
//!
//! With one sample a pixel, eight lanes along one row reach further past a small triangle's
//! ends than four do: on the default scene the eight-pixel groups saved 2 % of a frame's
//! instructions and cost 1.6 % more time. Two rows of four keep the row's reach of the
//! four lanes and halve the groups: the two halves are loaded and stored as two 16-byte
//! pieces (`vinsertf128`, `vextractf128`), the same bits lane by lane.

use super::group::{LaneDepth, resolve_group};
use super::lanes::EdgeLanes;
use super::{LANES, LaneArgs, per_edge, resolve_lanes};
use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::framebuffer::{PixelRect, Tile};
use crate::state::DepthMode;

/// [`super::resolve_lanes`] with one sample a pixel, in groups of `W = 2 · HALF` lanes `E`
/// over two rows: lane `k` is pixel `k mod HALF` of the group's first row for `k < HALF`, of
/// the row below it after. A box's last row, if it has an odd number, goes along one row.
/// `PAST_TILE` masks the lanes right of the tile's pixels, as there.
/// The pixels of a row in a group: as many as the baseline lanes hold.
const HALF: usize = LANES;

#[inline(always)]
pub(super) fn resolve_row_pairs<E, const W: usize, const PAST_TILE: bool, const Z_BUFFER: bool, const CLAMP: bool>(
    (tri, rect, id, depth_mode): LaneArgs<'_>,
    tile: &mut Tile<'_>,
) where
    E: EdgeLanes<W>,
{
    debug_assert_eq!(W, 2 * HALF, "two rows of the baseline lanes' pixels");
    let depth_mode = if Z_BUFFER { DepthMode::LESS_WRITE } else { depth_mode };
    let edges = tri.edges();
    // Each lane's pixel right of the group's first, and its offset from the first pixel's
    // centre in sub-pixels.
    let (mut pixel, mut x, mut y) = ([0; W], [0; W], [0; W]);
    for k in 0..W {
        pixel[k] = (k % HALF) as i32;
        (x[k], y[k]) = (pixel[k] * SUBPIXEL_ONE as i32, (k / HALF) as i32 * SUBPIXEL_ONE as i32);
    }
    let (lane_x, x, y) = (E::from_array(pixel), E::from_array(x), E::from_array(y));
    // Groups start at multiples of their width from the tile's left edge, as a row's do.
    let x_start = rect.x0 - (rect.x0 - tile.rect.x0) % HALF as u32;
    let group_step = per_edge(|i| E::splat((edges[i].dx * SUBPIXEL_ONE) as i32 * HALF as i32));
    let pair_step = per_edge(|i| E::splat((2 * edges[i].dy * SUBPIXEL_ONE) as i32));
    let x1 = E::splat(tile.rect.x1 as i32 - 1);
    let depth = LaneDepth::of(tri);
    let (cx, cy) = (pixel_centre(i64::from(x_start)), pixel_centre(i64::from(rect.y0)));
    // Edge values less the fill rule's minimum, as in every lane loop.
    let first = per_edge(|i| E::splat((edges[i].at(cx, cy) - edges[i].min) as i32));
    let slopes = per_edge(|i| (E::splat(edges[i].dx as i32), E::splat(edges[i].dy as i32)));
    let mut lanes = per_edge(|i| first[i] + x * slopes[i].0 + y * slopes[i].1);
    let size = tile.size as usize;
    let row_len = (rect.x1 - x_start).div_ceil(HALF as u32) as usize * HALF;
    let mut offset = tile.offset(x_start, rect.y0);
    let mut row = rect.y0;
    while row + 1 < rect.y1 {
        // Both rows' depths and ids, sliced once: no bounds check per group.
        let pair = offset..offset + size + row_len;
        let (top, bottom) = tile.depth[pair.clone()].split_at_mut(size);
        let (top_ids, bottom_ids) = tile.visibility[pair].split_at_mut(size);
        let (top, bottom) = (top[..row_len].as_chunks_mut::<HALF>().0, bottom[..row_len].as_chunks_mut::<HALF>().0);
        let (top_ids, bottom_ids) =
            (top_ids[..row_len].as_chunks_mut::<HALF>().0, bottom_ids[..row_len].as_chunks_mut::<HALF>().0);
        let (mut e, mut xs) = (lanes, E::splat(x_start as i32) + lane_x);
        for (((top, bottom), top_ids), bottom_ids) in top.iter_mut().zip(bottom).zip(top_ids).zip(bottom_ids) {
            let mut outside = e[0] | e[1] | e[2];
            if PAST_TILE {
                outside = outside | (x1 - xs);
                xs = xs + E::splat(HALF as i32);
            }
            let (mut depths, mut ids) = (join(top, bottom), join(top_ids, bottom_ids));
            resolve_group::<E, W, CLAMP>(&e, outside, depth, (&mut depths, &mut ids), (id, depth_mode));
            split(&depths, top, bottom);
            split(&ids, top_ids, bottom_ids);
            e = per_edge(|i| e[i] + group_step[i]);
        }
        lanes = per_edge(|i| lanes[i] + pair_step[i]);
        offset += 2 * size;
        row += 2;
    }
    if row < rect.y1 {
        let last = PixelRect { y0: row, ..rect };
        resolve_lanes::<E, W, 1, true, Z_BUFFER, CLAMP>((tri, last, id, depth_mode), tile);
    }
}

/// The two rows' halves of a group as one array of `W` lanes.
#[inline(always)]
fn join<T: Copy + Default, const W: usize>(top: &[T; HALF], bottom: &[T; HALF]) -> [T; W] {
    let mut group = [T::default(); W];
    group[..HALF].copy_from_slice(top);
    group[HALF..].copy_from_slice(bottom);
    group
}

/// A group's lanes back into the two rows' halves.
#[inline(always)]
fn split<T: Copy, const W: usize>(group: &[T; W], top: &mut [T; HALF], bottom: &mut [T; HALF]) {
    top.copy_from_slice(&group[..HALF]);
    bottom.copy_from_slice(&group[HALF..]);
}
