//! Eight visibility lanes in one AVX2 register, for CPUs that have it.
//!
//! [`Avx2Edges`] and [`Avx2Depths`] are private to this module and made only inside
//! [`with_avx2`], which runs only once the CPU is known to have AVX2: that is what makes
//! each intrinsic call sound. Every operation is the one the SSE2 lanes do, eight lanes at a
//! time, so that a sample's depth and id have the same bits either way.
#![allow(unsafe_code)]

use std::arch::x86_64::{
    __m256, __m256i, _CMP_LT_OQ, _mm256_add_epi32, _mm256_add_ps, _mm256_and_ps, _mm256_blendv_ps, _mm256_castsi256_ps,
    _mm256_cmp_ps, _mm256_cvtepi32_ps, _mm256_max_ps, _mm256_min_ps, _mm256_mul_ps, _mm256_mullo_epi32, _mm256_or_ps,
    _mm256_or_si256, _mm256_set1_epi32, _mm256_set1_ps, _mm256_srai_epi32, _mm256_sub_epi32, _mm256_xor_ps,
};
use std::ops::{Add, BitAnd, BitOr, Mul, Not, Sub};

use wide::bytemuck::cast;

use super::{DepthLanes, EdgeLanes, LaneLoop, SIGN_SHIFT, with_baseline};
use crate::simd::{binary, has_avx2, intrinsic};

/// The lanes of a group.
const WIDTH: usize = 8;

/// Runs `lane_loop` in AVX2 lanes if the CPU has them, else in the baseline lanes.
#[inline(always)]
pub(super) fn dispatch<K: LaneLoop>(lane_loop: K) {
    if has_avx2() {
        // SAFETY: the CPU has AVX2, the only target feature `with_avx2` enables.
        unsafe { with_avx2(lane_loop) }
    } else {
        with_baseline(lane_loop);
    }
}

/// The only place the AVX2 lanes come to exist: the lane loop is inlined here
/// (`#[inline(always)]` throughout), and nothing it makes leaves it.
#[target_feature(enable = "avx2")]
fn with_avx2<K: LaneLoop>(lane_loop: K) {
    lane_loop.run::<Avx2Edges, WIDTH>();
}

/// Eight `i32` edge values in a 256-bit register.
#[derive(Clone, Copy)]
struct Avx2Edges(__m256i);

/// Eight depths, or the bits of eight ids, in a 256-bit register.
#[derive(Clone, Copy)]
struct Avx2Depths(__m256);

binary!(Avx2Edges, Add, add, _mm256_add_epi32);
binary!(Avx2Edges, Sub, sub, _mm256_sub_epi32);
binary!(Avx2Edges, Mul, mul, _mm256_mullo_epi32);
binary!(Avx2Edges, BitOr, bitor, _mm256_or_si256);
binary!(Avx2Depths, Add, add, _mm256_add_ps);
binary!(Avx2Depths, Mul, mul, _mm256_mul_ps);
binary!(Avx2Depths, BitAnd, bitand, _mm256_and_ps);
binary!(Avx2Depths, BitOr, bitor, _mm256_or_ps);

impl Not for Avx2Depths {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Self(intrinsic!(_mm256_xor_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))))
    }
}

impl EdgeLanes<WIDTH> for Avx2Edges {
    type Depths = Avx2Depths;
    #[inline(always)]
    fn splat(v: i32) -> Self {
        Self(intrinsic!(_mm256_set1_epi32(v)))
    }
    #[inline(always)]
    fn from_array(values: [i32; WIDTH]) -> Self {
        Self(cast(values))
    }
    #[inline(always)]
    fn sign_mask(self) -> Avx2Depths {
        Avx2Depths(intrinsic!(_mm256_castsi256_ps(_mm256_srai_epi32::<{ SIGN_SHIFT as i32 }>(self.0))))
    }
    #[inline(always)]
    fn to_float(self) -> Avx2Depths {
        Avx2Depths(intrinsic!(_mm256_cvtepi32_ps(self.0)))
    }
}

impl DepthLanes<WIDTH> for Avx2Depths {
    #[inline(always)]
    fn splat(v: f32) -> Self {
        Self(intrinsic!(_mm256_set1_ps(v)))
    }
    #[inline(always)]
    fn from_array(values: [f32; WIDTH]) -> Self {
        Self(cast(values))
    }
    #[inline(always)]
    fn to_array(self) -> [f32; WIDTH] {
        cast(self.0)
    }
    #[inline(always)]
    fn from_bits(bits: [u32; WIDTH]) -> Self {
        Self(cast(bits))
    }
    #[inline(always)]
    fn to_bits(self) -> [u32; WIDTH] {
        cast(self.0)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> Self {
        Self(intrinsic!(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, other.0)))
    }
    /// `blendv` takes a lane's sign bit only: the same as SSE2's bitwise select for masks.
    #[inline(always)]
    fn select(self, then: Self, otherwise: Self) -> Self {
        Self(intrinsic!(_mm256_blendv_ps(otherwise.0, then.0, self.0)))
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(intrinsic!(_mm256_max_ps(self.0, other.0)))
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(intrinsic!(_mm256_min_ps(self.0, other.0)))
    }
}
