//! Sixteen lanes in one AVX-512 register, for CPUs that have it.
//!
//! [`Avx512Lanes`] is private to this module and made only inside [`with_avx512`], which
//! runs only once the CPU is known to have AVX-512 Foundation: that is what makes each
//! intrinsic call sound. Every operation is the same IEEE operation the SSE2 and AVX2 lanes
//! do (the EVEX `vmaxps`/`vminps` pick the second operand on NaN and on two zeros, as
//! `maxps` does), so that a lane has the same bits either way.
#![allow(unsafe_code)]

use std::arch::x86_64::{
    __m128, __m512, _CMP_LT_OQ, _mm512_add_epi32, _mm512_add_ps, _mm512_and_si512, _mm512_castps_si512,
    _mm512_castps128_ps512, _mm512_castsi512_ps, _mm512_cmp_ps_mask, _mm512_cvtepi32_ps, _mm512_cvttps_epi32,
    _mm512_div_ps, _mm512_extractf32x4_ps, _mm512_insertf32x4, _mm512_loadu_ps, _mm512_mask_blend_ps, _mm512_max_ps,
    _mm512_min_ps, _mm512_mul_ps, _mm512_or_si512, _mm512_set1_epi32, _mm512_set1_ps, _mm512_slli_epi32,
    _mm512_sqrt_ps, _mm512_srli_epi32, _mm512_storeu_ps, _mm512_sub_epi32, _mm512_sub_ps,
};
use std::ops::{Add, Div, Mul, Sub};

use wide::bytemuck::cast;
use wide::f32x4;

use super::{LaneKernel, Lanes, MAX_QUADS};
use crate::shading::real::{EXPONENT_BIAS, MANTISSA_BITS, MANTISSA_MASK, MAX_LANES, ONE_BITS, Real};
use crate::simd::{binary, has_avx512, intrinsic};

/// Runs `kernel` in [`Avx512Lanes`] compiled for AVX-512 if the CPU has it (a load of a
/// flag set at the first call), else as the AVX2 module's dispatch does.
#[inline(always)]
pub(super) fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    if has_avx512() {
        // SAFETY: the CPU has AVX-512 Foundation, the only target feature `with_avx512`
        // enables.
        unsafe { with_avx512(kernel) }
    } else {
        super::avx2::dispatch(kernel)
    }
}

/// The only place an [`Avx512Lanes`] comes to exist: the kernel's lane values are made and
/// used inside it (its code is inlined here, `#[inline(always)]` throughout).
#[target_feature(enable = "avx512f")]
fn with_avx512<K: LaneKernel>(kernel: K) -> K::Output {
    kernel.run::<Avx512Lanes>()
}

/// Sixteen `f32` lanes in a 512-bit register.
#[derive(Clone, Copy)]
struct Avx512Lanes(__m512);

binary!(Avx512Lanes, Add, add, _mm512_add_ps);
binary!(Avx512Lanes, Sub, sub, _mm512_sub_ps);
binary!(Avx512Lanes, Mul, mul, _mm512_mul_ps);
binary!(Avx512Lanes, Div, div, _mm512_div_ps);

impl Real for Avx512Lanes {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Self(intrinsic!(_mm512_set1_ps(x)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(intrinsic!(_mm512_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn select_lt(self, other: Self, then: Self, otherwise: Self) -> Self {
        let lt = intrinsic!(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, other.0));
        Self(intrinsic!(_mm512_mask_blend_ps(lt, otherwise.0, then.0)))
    }
    #[inline(always)]
    fn mantissa_exponent(self) -> (Self, Self) {
        let bits = intrinsic!(_mm512_castps_si512(self.0));
        let field = intrinsic!(_mm512_and_si512(_mm512_srli_epi32::<MANTISSA_BITS>(bits), _mm512_set1_epi32(0xff)));
        let exponent = intrinsic!(_mm512_cvtepi32_ps(_mm512_sub_epi32(field, _mm512_set1_epi32(EXPONENT_BIAS))));
        let mantissa = intrinsic!(_mm512_or_si512(
            _mm512_and_si512(bits, _mm512_set1_epi32(MANTISSA_MASK as i32)),
            _mm512_set1_epi32(ONE_BITS as i32)
        ));
        (Self(intrinsic!(_mm512_castsi512_ps(mantissa))), Self(exponent))
    }
    #[inline(always)]
    fn exp2_integer(e: Self) -> Self {
        let biased = intrinsic!(_mm512_add_epi32(_mm512_cvttps_epi32(e.0), _mm512_set1_epi32(EXPONENT_BIAS)));
        Self(intrinsic!(_mm512_castsi512_ps(_mm512_slli_epi32::<MANTISSA_BITS>(biased))))
    }
    #[inline(always)]
    fn all_lt(self, bound: f32) -> bool {
        intrinsic!(_mm512_cmp_ps_mask::<_CMP_LT_OQ>(self.0, _mm512_set1_ps(bound))) == ALL_LANES
    }
    /// `vmaxps`: the second operand where either is NaN or both are zero, as `Real::max`.
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        Self(intrinsic!(_mm512_max_ps(self.0, other.0)))
    }
    /// `vminps`, likewise.
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        Self(intrinsic!(_mm512_min_ps(self.0, other.0)))
    }
}

/// The compare mask of sixteen true lanes.
const ALL_LANES: u16 = u16::MAX;

impl Lanes for Avx512Lanes {
    const WIDTH: usize = 16;
    /// (The pointer is to sixteen floats: the whole array.)
    #[inline(always)]
    fn load(values: &[f32; MAX_LANES]) -> Self {
        Self(intrinsic!(_mm512_loadu_ps(values.as_ptr())))
    }
    #[inline(always)]
    fn store(self, out: &mut [f32; MAX_LANES]) {
        intrinsic!(_mm512_storeu_ps(out.as_mut_ptr(), self.0));
    }
    #[inline(always)]
    fn from_quads(quads: [f32x4; MAX_QUADS]) -> Self {
        let [a, b, c, d] = quads;
        let [a, b, c, d] = [cast::<f32x4, __m128>(a), cast(b), cast(c), cast(d)];
        let low = intrinsic!(_mm512_castps128_ps512(a));
        Self(intrinsic!(_mm512_insertf32x4::<3>(_mm512_insertf32x4::<2>(_mm512_insertf32x4::<1>(low, b), c), d)))
    }
    #[inline(always)]
    fn to_quads(self) -> [f32x4; MAX_QUADS] {
        let quad = |q: __m128| cast::<__m128, f32x4>(q);
        intrinsic!([
            quad(_mm512_extractf32x4_ps::<0>(self.0)),
            quad(_mm512_extractf32x4_ps::<1>(self.0)),
            quad(_mm512_extractf32x4_ps::<2>(self.0)),
            quad(_mm512_extractf32x4_ps::<3>(self.0)),
        ])
    }
}
