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

use super::LANES;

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
    /// On x86 `maxps`: `self` where it is greater, else `other` (NaNs and equal zeros
    /// included); elsewhere `wide`'s `fast_max`, which may differ there (`depth_less` and
    /// `write_ids` rely on the x86 rule only under `cfg!(target_feature = "sse")`).
    fn max(self, other: Self) -> Self;
    /// On x86 `minps`: `self` where it is less, else `other`; elsewhere `fast_min`.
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

/// Runs `lane_loop` in the widest lanes the CPU has: eight in one register compiled for
/// AVX2 where it has AVX2, else four of SSE2 ([`LANES`]). The same visibility either way.
#[inline(always)]
pub(super) fn dispatch<K: LaneLoop>(lane_loop: K) {
    #[cfg(target_arch = "x86_64")]
    return avx2::dispatch(lane_loop);
    #[cfg(not(target_arch = "x86_64"))]
    with_baseline(lane_loop)
}

/// `lane_loop` in the baseline lanes ([`LANES`] of SSE2), out of line as each lane loop always was (one
/// copy of it per variant, not one per caller).
#[inline(never)]
pub(super) fn with_baseline<K: LaneLoop>(lane_loop: K) {
    lane_loop.run::<i32x4, LANES>();
}

#[cfg(target_arch = "x86_64")]
mod avx2;

#[cfg(test)]
mod tests {
    use super::*;

    /// Lanes in a group of the widest lanes.
    const MAX_WIDTH: usize = 8;

    /// Every operation of both lane traits on edge values `a`, `b` and depths `x`, `y`, eight
    /// of each, taken `W` at a time: the bits of each result, a row of lanes per operation.
    struct EveryOperation<'a> {
        a: [i32; MAX_WIDTH],
        b: [i32; MAX_WIDTH],
        x: [f32; MAX_WIDTH],
        y: [f32; MAX_WIDTH],
        out: &'a mut Vec<[u32; MAX_WIDTH]>,
    }

    impl LaneLoop for EveryOperation<'_> {
        #[inline(always)]
        fn run<E: EdgeLanes<W>, const W: usize>(self) {
            for part in 0..MAX_WIDTH / W {
                let lanes = |v: &[i32; MAX_WIDTH]| E::from_array(std::array::from_fn(|k| v[part * W + k]));
                let depths = |v: &[f32; MAX_WIDTH]| E::Depths::from_array(std::array::from_fn(|k| v[part * W + k]));
                let (a, b, x, y) = (lanes(&self.a), lanes(&self.b), depths(&self.x), depths(&self.y));
                let mask = x.lt(y);
                let results = [
                    (a + b).sign_mask(),
                    (a - b).sign_mask(),
                    (a * b).to_float(),
                    (a | b).to_float(),
                    a.to_float(),
                    a.sign_mask(),
                    x + y,
                    x * y,
                    x & mask,
                    x | mask,
                    !x,
                    mask,
                    mask.select(x, y),
                    x.max(y),
                    x.min(y),
                    E::Depths::from_bits(y.to_bits()) + E::Depths::splat(0.5),
                ];
                self.out.resize(results.len(), [0; MAX_WIDTH]);
                for (row, result) in self.out.iter_mut().zip(results) {
                    row[part * W..][..W].copy_from_slice(&result.to_bits());
                }
            }
        }
    }

    /// Zeros of both signs, NaNs, infinities, subnormals, integers past 2²⁴, and random
    /// values of every size.
    fn inputs() -> Vec<([i32; MAX_WIDTH], [f32; MAX_WIDTH])> {
        let special_ints = [0, -1, 1, i32::MIN, i32::MAX, (1 << 24) + 1, -(1 << 30) - 3, 12345];
        let special = [0.0, -0.0, f32::NAN, -f32::NAN, f32::INFINITY, -1e-40, f32::MIN_POSITIVE, 1.0];
        let mut state = 0x9e37_79b9_u32;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            state
        };
        let random = std::iter::repeat_with(move || {
            let ints = std::array::from_fn(|_| next() as i32 >> (next() % 31));
            let floats = std::array::from_fn(|_| f32::from_bits(next()));
            (ints, floats)
        });
        std::iter::once((special_ints, special)).chain(random.take(2000)).collect()
    }

    /// The lanes `dispatch` picks (eight AVX2 ones on a CPU that has them) give the bits of
    /// SSE2's four, operation by operation, so that no visibility depends on the CPU.
    #[test]
    fn dispatched_lanes_have_the_bits_of_the_baseline_lanes() {
        #[cfg(target_arch = "x86_64")]
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("this CPU runs the baseline lanes only: the AVX2 ones are not tested here");
        }
        let all = inputs();
        for ((a, x), (b, y)) in all.iter().zip(all.iter().rev()) {
            let (mut want, mut got) = (Vec::new(), Vec::new());
            let (a, b, x, y) = (*a, *b, *x, *y);
            with_baseline(EveryOperation { a, b, x, y, out: &mut want });
            dispatch(EveryOperation { a, b, x, y, out: &mut got });
            assert_eq!(want, got, "a = {a:?}, b = {b:?}, x = {x:?}, y = {y:?}");
        }
    }
}
