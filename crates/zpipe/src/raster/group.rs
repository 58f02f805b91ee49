//! The visibility of one lane group: its samples' depths from the triangle's plane, the
//! depth test, and the depths and ids it leaves — in lanes of either width. (The
//! instruction counts below are of the four SSE2 lanes, where they were measured.)

use super::lanes::{DepthLanes, EdgeLanes};
use crate::framebuffer::{MAX_TRIANGLE_ID, MIN_TRIANGLE_ID};
use crate::setup::TriangleSetup;
use crate::state::{DepthMode, DepthTest};

/// The depth plane of a triangle in lanes: base and the slopes of edges 0 and 1.
#[derive(Clone, Copy)]
pub(super) struct LaneDepth<D>(D, [D; 2]);

impl<D: Copy> LaneDepth<D> {
    #[inline(always)]
    pub(super) fn of<const W: usize>(tri: &TriangleSetup) -> Self
    where
        D: DepthLanes<W>,
    {
        let [s0, s1] = tri.depth.slopes;
        Self(D::splat(tri.depth.base), [D::splat(s0), D::splat(s1)])
    }
}

/// The visibility of one lane group with edge values `e`, of which `outside` has the sign
/// bit set in the lanes outside the triangle.
#[inline(always)]
pub(super) fn resolve_group<E: EdgeLanes<W>, const W: usize, const CLAMP: bool>(
    e: &[E; 3],
    outside: E,
    depth: LaneDepth<E::Depths>,
    group: (&mut [f32; W], &mut [u32; W]),
    (id, depth_mode): (u32, DepthMode),
) {
    let outside = outside.sign_mask();
    let (e0, e1) = (e[0].to_float(), e[1].to_float());
    let z = depth.0 + depth.1[0] * e0 + depth.1[1] * e1;
    let z = if CLAMP { clamp_depth(z) } else { z };
    write_visible(group, outside, z, id, depth_mode);
}

/// `z` clamped to [0, 1] as [`crate::setup::clamp_depth`] does it: `maxps` then `minps`
/// with `z` first give its `if` tests exactly (0 for NaN or −0). With the bound first, as
/// `f32::clamp` needs for the sign of zero, the compiler copies the constants around the
/// loop (4× MSAA: 58 instructions a lane group instead of 39).
#[inline(always)]
fn clamp_depth<D: DepthLanes<W>, const W: usize>(z: D) -> D {
    z.max(D::splat(0.0)).min(D::splat(1.0))
}

/// The depth test and visibility write of a lane group, for the lanes not in `outside` (all
/// bits set in a lane outside the triangle).
#[inline(always)]
fn write_visible<D: DepthLanes<W>, const W: usize>(
    (depths, ids): (&mut [f32; W], &mut [u32; W]),
    outside: D,
    z: D,
    id: u32,
    depth_mode: DepthMode,
) {
    let stored = D::from_array(*depths);
    debug_assert_ne!(depth_mode.test, DepthTest::Equal, "EQUAL goes sample by sample");
    if depth_mode == DepthMode::LESS_WRITE {
        // A lane outside gets a NaN depth (all bits set), which fails `z < stored` as in
        // the scalar test: the coverage mask is folded into the depth test.
        let (nearer, kept) = depth_less(z | outside, stored);
        *depths = nearer.to_array();
        return write_ids(ids, kept, id);
    }
    let kept = if depth_mode.test == DepthTest::Less { z.lt(stored) & !outside } else { !outside };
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
fn depth_less<D: DepthLanes<W>, const W: usize>(z: D, stored: D) -> (D, D) {
    if cfg!(target_feature = "sse") {
        let nearer = z.min(stored);
        (nearer, nearer.lt(stored))
    } else {
        let kept = z.lt(stored);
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
fn write_ids<D: DepthLanes<W>, const W: usize>(ids: &mut [u32; W], kept: D, id: u32) {
    debug_assert!((MIN_TRIANGLE_ID..=MAX_TRIANGLE_ID).contains(&id) && ids.iter().all(|&i| i < id));
    let (id, stored) = (D::from_bits([id; W]), D::from_bits(*ids));
    let newest = if cfg!(target_feature = "sse") { (kept & id).max(stored) } else { kept.select(id, stored) };
    *ids = newest.to_bits();
}
