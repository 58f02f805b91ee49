//! The lanes the visibility pass decides samples in, and the choice between them at run time.
//!
//! A lane group is `W` samples side by side in a tile row: their edge values in `i32`
//! lanes ([`EdgeLanes`]), their depths and ids in `f32` lanes ([`DepthLanes`]; an id is
//! kept as the bits of a float). The default build targets the x86-64 baseline, SSE2:
//! four lanes, `wide::i32x4` and `f32x4`. On a CPU with AVX2, [`dispatch`] runs the lane
//! loop in eight lanes of one 256-bit register instead, inside a function compiled for
//! AVX2: half the groups for the same samples. Either way each sample's depth is the same
//! exactly rounded `f32` sum and its coverage the same integers, so that the visibility
//! does not depend on the CPU.

use std::ops::{Add, BitAnd, BitOr, Mul, Not, Sub};

use wide::bytemuck::cast;
use wide::{f32x4, i32x4};

/// `W` edge values (or pixel columns) in `i32` lanes, with wrapping arithmetic.
pub(super) trait EdgeLanes<const W: usize>:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + BitOr<Output = Self>
{
    /// The depth and id lanes of the same samples.
    type Depths: DepthLanes<W>;
    /// Every lane `v`.
    fn splat(v: i32) -> Self;
    /// The lanes from an array.
    fn from_array(values: [i32; W]) -> Self;
    /// All bits set in the lanes whose sign bit is set, none elsewhere, as float lanes.
    fn sign_mask(self) -> Self::Depths;
    /// Each lane's value as the nearest `f32` (as `i64 → f32` rounds it).
    fn to_float(self) -> Self::Depths;
}

/// `W` depths, or the bits of `W` ids, in `f32` lanes. A mask has all bits set in its
/// true lanes and none elsewhere.
pub(super) trait DepthLanes<const W: usize>:
    Copy + Add<Output = Self> + Mul<Output = Self> + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Every lane `v`.
    fn splat(v: f32) -> Self;
    /// The lanes from an array.
    fn from_array(values: [f32; W]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f32; W];
    /// The lanes with the bits of `bits`.
    fn from_bits(bits: [u32; W]) -> Self;
    /// The lanes' bits.
    fn to_bits(self) -> [u32; W];
    /// The mask of the lanes where `self < other` (false where either is NaN).
    fn lt(self, other: Self) -> Self;
    /// `then` in the lanes of mask `self`, `otherwise` elsewhere.
    fn select(self, then: Self, otherwise: Self) -> Self;
    /// x86's `maxps`: `self` where it is greater, else `other` (NaNs and equal zeros
    /// included).
    fn max(self, other: Self) -> Self;
    /// x86's `minps`: `self` where it is less, else `other`.
    fn min(self, other: Self) -> Self;
}

impl EdgeLanes<4> for i32x4 {
    type Depths = f32x4;
    #[inline(always)]
    fn splat(v: i32) -> Self {
        i32x4::splat(v)
    }
    #[inline(always)]
    fn from_array(values: [i32; 4]) -> Self {
        i32x4::from(values)
    }
    /// An arithmetic shift, not a compare with a constant, which would hold one more
    /// register through the loop.
    #[inline(always)]
    fn sign_mask(self) -> f32x4 {
        cast(self >> SIGN_SHIFT)
    }
    #[inline(always)]
    fn to_float(self) -> f32x4 {
        self.round_float()
    }
}

impl DepthLanes<4> for f32x4 {
    #[inline(always)]
    fn splat(v: f32) -> Self {
        f32x4::splat(v)
    }
    #[inline(always)]
    fn from_array(values: [f32; 4]) -> Self {
        f32x4::from(values)
    }
    #[inline(always)]
    fn to_array(self) -> [f32; 4] {
        f32x4::to_array(self)
    }
    #[inline(always)]
    fn from_bits(bits: [u32; 4]) -> Self {
        cast(bits)
    }
    #[inline(always)]
    fn to_bits(self) -> [u32; 4] {
        cast(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> Self {
        self.simd_lt(other)
    }
    #[inline(always)]
    fn select(self, then: Self, otherwise: Self) -> Self {
        f32x4::select(self, then, otherwise)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.fast_max(other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.fast_min(other)
    }
}

/// The shift of an `i32` lane that spreads its sign bit over it.
const SIGN_SHIFT: u32 = 31;

/// A lane loop generic over its lanes, run by [`dispatch`].
pub(super) trait LaneLoop {
    /// Runs it in `W` lanes `E`. Implementations are `#[inline(always)]` down to the
    /// lanes' operations, so that the whole loop is compiled for the target features
    /// `dispatch` chose.
    fn run<E: EdgeLanes<W>, const W: usize>(self);
}

/// The narrowest lanes: what [`dispatch`] runs where the CPU has no wider ones.
pub(super) const BASELINE_LANES: usize = 4;

/// Runs `lane_loop` in the widest lanes the CPU has: eight in one register compiled for
/// AVX2 where it has AVX2, else [`BASELINE_LANES`] of SSE2. The same visibility either way.
#[inline(always)]
pub(super) fn dispatch<K: LaneLoop>(lane_loop: K) {
    #[cfg(target_arch = "x86_64")]
    return avx2::dispatch(lane_loop);
    #[cfg(not(target_arch = "x86_64"))]
    with_baseline(lane_loop)
}

/// `lane_loop` in [`BASELINE_LANES`] lanes, out of line as each lane loop always was (one
/// copy of it per variant, not one per caller).
#[inline(never)]
pub(super) fn with_baseline<K: LaneLoop>(lane_loop: K) {
    lane_loop.run::<i32x4, BASELINE_LANES>();
}

#[cfg(target_arch = "x86_64")]
mod avx2;
