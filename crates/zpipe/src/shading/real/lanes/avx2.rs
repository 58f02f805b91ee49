//! Eight lanes in one AVX2 register, for CPUs that have it.
//!
//! [`Avx2Lanes`] is private to this module and made only inside [`with_avx2`], which runs
//! only once the CPU is known to have AVX2: that is what makes each intrinsic call sound.
//! Every operation is the same IEEE operation the SSE2 [`f32x8`] does, so that a lane
//! has the same bits either way.
#![allow(unsafe_code)]

use std::arch::x86_64::{
    __m256, _CMP_LT_OQ, _mm256_add_epi32, _mm256_add_ps, _mm256_and_si256, _mm256_blendv_ps, _mm256_castps_si256,
    _mm256_castsi256_ps, _mm256_cmp_ps, _mm256_cvtepi32_ps, _mm256_cvttps_epi32, _mm256_div_ps, _mm256_max_ps,
    _mm256_min_ps, _mm256_movemask_ps, _mm256_mul_ps, _mm256_or_si256, _mm256_set1_epi32, _mm256_set1_ps,
    _mm256_slli_epi32, _mm256_sqrt_ps, _mm256_srli_epi32, _mm256_sub_epi32, _mm256_sub_ps,
};
use std::ops::{Add, Div, Mul, Sub};

use wide::bytemuck::cast;
use wide::{f32x4, f32x8};

use super::{LaneKernel, Lanes, MAX_QUADS};
use crate::shading::real::{EXPONENT_BIAS, MANTISSA_BITS, MANTISSA_MASK, MAX_LANES, ONE_BITS, Real};
use crate::simd::{binary, has_avx2, intrinsic};

/// Runs `kernel` in [`Avx2Lanes`] compiled for AVX2 if the CPU has it (a load of a flag
/// set at the first call), else in [`f32x8`].
#[inline(always)]
pub(super) fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    if has_avx2() {
        // SAFETY: the CPU has AVX2, the only target feature `with_avx2` enables.
        unsafe { with_avx2(kernel) }
    } else {
        kernel.run::<f32x8>()
    }
}

/// The only place an [`Avx2Lanes`] comes to exist: the kernel's lane values are made and
/// used inside it (its code is inlined here, `#[inline(always)]` throughout).
#[target_feature(enable = "avx2")]
fn with_avx2<K: LaneKernel>(kernel: K) -> K::Output {
    kernel.run::<Avx2Lanes>()
}

/// Eight `f32` lanes in a 256-bit register.
#[derive(Clone, Copy)]
struct Avx2Lanes(__m256);

binary!(Avx2Lanes, Add, add, _mm256_add_ps);
binary!(Avx2Lanes, Sub, sub, _mm256_sub_ps);
binary!(Avx2Lanes, Mul, mul, _mm256_mul_ps);
binary!(Avx2Lanes, Div, div, _mm256_div_ps);

impl Real for Avx2Lanes {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Self(intrinsic!(_mm256_set1_ps(x)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(intrinsic!(_mm256_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn select_lt(self, other: Self, then: Self, otherwise: Self) -> Self {
        let lt = intrinsic!(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, other.0));
        Self(intrinsic!(_mm256_blendv_ps(otherwise.0, then.0, lt)))
    }
    #[inline(always)]
    fn mantissa_exponent(self) -> (Self, Self) {
        let bits = intrinsic!(_mm256_castps_si256(self.0));
        let field =
            intrinsic!(_mm256_and_si256(_mm256_srli_epi32::<{ MANTISSA_BITS as i32 }>(bits), _mm256_set1_epi32(0xff)));
        let exponent = intrinsic!(_mm256_cvtepi32_ps(_mm256_sub_epi32(field, _mm256_set1_epi32(EXPONENT_BIAS))));
        let mantissa = intrinsic!(_mm256_or_si256(
            _mm256_and_si256(bits, _mm256_set1_epi32(MANTISSA_MASK as i32)),
            _mm256_set1_epi32(ONE_BITS as i32)
        ));
        (Self(intrinsic!(_mm256_castsi256_ps(mantissa))), Self(exponent))
    }
    #[inline(always)]
    fn exp2_integer(e: Self) -> Self {
        let biased = intrinsic!(_mm256_add_epi32(_mm256_cvttps_epi32(e.0), _mm256_set1_epi32(EXPONENT_BIAS)));
        Self(intrinsic!(_mm256_castsi256_ps(_mm256_slli_epi32::<{ MANTISSA_BITS as i32 }>(biased))))
    }
    #[inline(always)]
    fn all_lt(self, bound: f32) -> bool {
        intrinsic!(_mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, _mm256_set1_ps(bound)))) == ALL_LANES
    }
    /// `maxps`: the second operand where either is NaN or both are zero, as `Real::max`.
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(intrinsic!(_mm256_max_ps(self.0, other.0)))
    }
    /// `minps`, likewise.
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(intrinsic!(_mm256_min_ps(self.0, other.0)))
    }
}

/// The movemask of eight true lanes.
const ALL_LANES: i32 = (1 << <Avx2Lanes as Lanes>::WIDTH) - 1;

impl Lanes for Avx2Lanes {
    const WIDTH: usize = 8;
    #[inline(always)]
    fn load(values: &[f32; MAX_LANES]) -> Self {
        Self(cast(*values.first_chunk::<8>().expect("eight of sixteen")))
    }
    #[inline(always)]
    fn store(self, out: &mut [f32; MAX_LANES]) {
        *out.first_chunk_mut::<8>().expect("eight of sixteen") = cast(self.0);
    }
    #[inline(always)]
    fn from_quads([a, b, ..]: [f32x4; MAX_QUADS]) -> Self {
        Self(cast([a, b]))
    }
    #[inline(always)]
    fn to_quads(self) -> [f32x4; MAX_QUADS] {
        let [a, b] = cast::<__m256, [f32x4; 2]>(self.0);
        [a, b, f32x4::ZERO, f32x4::ZERO]
    }
}
