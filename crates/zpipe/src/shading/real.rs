//! Numbers that are one value or many at once.
//!
//! A shading function is written once, generic over [`Real`], and runs on one `f32` (per
//! vertex, per triangle) or on many pixels at a time in [`Lanes`] (eight in `wide::f32x8` or
//! an AVX2 register, sixteen in an AVX-512 register, the best the CPU has: [`dispatch`]).
//! All use the same
//! operations in the same order, each exactly rounded (IEEE add, multiply, divide, square
//! root, compare), so a lane of the SIMD result has the same bits as the scalar result. That
//! includes [`pow`]: the C library's `powf` is neither vectorised nor cheap, and its slow path
//! for results that underflow (most of a specular lobe) costs more than the whole shader.

mod lanes;
mod v3;

use std::ops::{Add, Mul, Sub};

use wide::{f32x8, i32x8};

pub use lanes::{LaneKernel, Lanes, MAX_QUADS, dispatch, dispatched_lanes};
pub use v3::V3;

/// The most lanes any [`Lanes`] type has (AVX-512's sixteen), and so the most fragments the
/// pipeline hands a shader at once: a multiple of every lane type's width.
pub const MAX_LANES: usize = 16;

/// A number, or several processed in lock step.
pub trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + std::ops::Div<Output = Self>
{
    /// Every lane `x`.
    fn splat(x: f32) -> Self;
    /// The square root, exactly rounded.
    fn sqrt(self) -> Self;
    /// Lane by lane: `then` where `self < other`, else `otherwise` (NaN compares false).
    fn select_lt(self, other: Self, then: Self, otherwise: Self) -> Self;
    /// For positive normal numbers: the mantissa in [1, 2) and the unbiased exponent.
    fn mantissa_exponent(self) -> (Self, Self);
    /// `2^e` for an integer-valued `e` in [−126, 127].
    fn exp2_integer(e: Self) -> Self;
    /// Whether every lane is below `bound` (false where NaN).
    fn all_lt(self, bound: f32) -> bool;

    /// The larger of two values (`other` when either is NaN).
    #[inline(always)]
    #[must_use]
    fn max(self, other: Self) -> Self {
        other.select_lt(self, self, other)
    }

    /// The smaller of two values (`other` when either is NaN).
    #[inline(always)]
    #[must_use]
    fn min(self, other: Self) -> Self {
        self.select_lt(other, self, other)
    }

    /// Clamped to [`lo`, `hi`].
    #[inline(always)]
    #[must_use]
    fn clamp(self, lo: f32, hi: f32) -> Self {
        self.max(Self::splat(lo)).min(Self::splat(hi))
    }
}

impl Real for f32 {
    #[inline]
    fn splat(x: f32) -> Self {
        x
    }
    #[inline]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline]
    fn select_lt(self, other: Self, then: Self, otherwise: Self) -> Self {
        if self < other { then } else { otherwise }
    }
    #[inline]
    fn mantissa_exponent(self) -> (Self, Self) {
        let bits = self.to_bits();
        let exponent = ((bits >> MANTISSA_BITS) & 0xff) as i32 - EXPONENT_BIAS;
        (f32::from_bits((bits & MANTISSA_MASK) | ONE_BITS), exponent as f32)
    }
    #[inline]
    fn exp2_integer(e: Self) -> Self {
        f32::from_bits(((e as i32 + EXPONENT_BIAS) as u32) << MANTISSA_BITS)
    }
    #[inline]
    fn all_lt(self, bound: f32) -> bool {
        self < bound
    }
}

impl Real for f32x8 {
    #[inline]
    fn splat(x: f32) -> Self {
        f32x8::splat(x)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f32x8::sqrt(self)
    }
    #[inline]
    fn select_lt(self, other: Self, then: Self, otherwise: Self) -> Self {
        self.simd_lt(other).select(then, otherwise)
    }
    #[inline]
    fn mantissa_exponent(self) -> (Self, Self) {
        let bits: i32x8 = wide::bytemuck::cast(self);
        let exponent = ((bits >> MANTISSA_BITS as i32) & i32x8::splat(0xff)) - i32x8::splat(EXPONENT_BIAS);
        let mantissa = (bits & i32x8::splat(MANTISSA_MASK as i32)) | i32x8::splat(ONE_BITS as i32);
        (wide::bytemuck::cast(mantissa), f32x8::from_i32x8(exponent))
    }
    #[inline]
    fn exp2_integer(e: Self) -> Self {
        let biased = e.trunc_int() + i32x8::splat(EXPONENT_BIAS);
        wide::bytemuck::cast(biased << MANTISSA_BITS as i32)
    }
    #[inline]
    fn all_lt(self, bound: f32) -> bool {
        self.simd_lt(f32x8::splat(bound)).all()
    }
    /// SSE's `maxps` is this `max` exactly (the second operand where either is NaN or both
    /// are zero): one instruction where the compare and select take four.
    #[cfg(target_feature = "sse")]
    #[inline]
    fn max(self, other: Self) -> Self {
        self.fast_max(other)
    }
    /// SSE's `minps`, likewise. (Without SSE, `fast_min` and `fast_max` may differ on NaN.)
    #[cfg(target_feature = "sse")]
    #[inline]
    fn min(self, other: Self) -> Self {
        self.fast_min(other)
    }
}

/// Mantissa bits of an `f32`.
const MANTISSA_BITS: u32 = 23;
/// The exponent bias of an `f32`.
const EXPONENT_BIAS: i32 = 127;
/// The mantissa field of an `f32`.
const MANTISSA_MASK: u32 = (1 << MANTISSA_BITS) - 1;
/// The bits of 1.0: exponent field at the bias, mantissa zero.
const ONE_BITS: u32 = (EXPONENT_BIAS as u32) << MANTISSA_BITS;
/// `1.5 · 2^23`: adding it to a value below `2^22` in magnitude rounds it to an integer.
const ROUND_MAGIC: f32 = 12_582_912.0;
/// The smallest positive normal `f32`; below it, `pow` returns 0 (as do results below it).
const MIN_NORMAL: f32 = f32::MIN_POSITIVE;

/// `log2(m)` for `m` in [√½, √2), from `atanh`: with `t = (m − 1)/(m + 1)`, `|t| ≤ 0.172`,
/// `log2 m = (2/ln 2)(t + t³/3 + t⁵/5 + t⁷/7 + t⁹/9)`, good to about 1e-9.
#[inline(always)]
fn log2_near_one<R: Real>(m: R) -> R {
    let one = R::splat(1.0);
    let t = (m - one) / (m + one);
    let t2 = t * t;
    let series = R::splat(1.0 / 9.0) * t2 + R::splat(1.0 / 7.0);
    let series = series * t2 + R::splat(1.0 / 5.0);
    let series = series * t2 + R::splat(1.0 / 3.0);
    let series = series * t2 + one;
    R::splat(2.0 * std::f32::consts::LOG2_E) * t * series
}

/// `log2(x)` for positive normal `x`.
#[inline(always)]
pub fn log2<R: Real>(x: R) -> R {
    let (m, e) = x.mantissa_exponent();
    // Move the mantissa into [√½, √2) so that the series converges fast on both sides of 1.
    let high = R::splat(std::f32::consts::SQRT_2).select_lt(m, R::splat(1.0), R::splat(0.0));
    let m = m * (R::splat(1.0) - high * R::splat(0.5));
    e + high + log2_near_one(m)
}

/// `2^f` for `f` in [−½, ½], Taylor to degree 7 (error below 3e-10).
#[inline(always)]
fn exp2_near_zero<R: Real>(f: R) -> R {
    let x = f * R::splat(std::f32::consts::LN_2);
    let mut sum = R::splat(1.0 / 5040.0);
    for k in [720.0, 120.0, 24.0, 6.0, 2.0, 1.0, 1.0] {
        sum = sum * x + R::splat(1.0 / k);
    }
    sum
}

/// `2^y`; 0 below the normal range, `2^127` at most.
#[inline(always)]
pub fn exp2<R: Real>(y: R) -> R {
    let y = y.clamp(-(EXPONENT_BIAS as f32), EXPONENT_BIAS as f32);
    let whole = (y + R::splat(ROUND_MAGIC)) - R::splat(ROUND_MAGIC);
    let value = exp2_near_zero(y - whole) * R::exp2_integer(whole.max(R::splat(MIN_NORMAL_EXPONENT)));
    y.select_lt(R::splat(MIN_NORMAL_EXPONENT), R::splat(0.0), value)
}

/// `x^p` for `x ≥ 0` and `p > 0`: `2^(p · log2 x)`, 0 where `x` or the result is below the
/// normal range.
#[inline(always)]
pub fn pow<R: Real>(x: R, p: R) -> R {
    let safe = x.max(R::splat(MIN_NORMAL));
    let value = exp2(p * log2(safe));
    x.select_lt(R::splat(MIN_NORMAL), R::splat(0.0), value)
}

/// `x ↦ x^p` as [`pow`] for one exponent `p` in every lane, without evaluating it when every
/// lane underflows to 0 (as `pow` would give): a sharp highlight (`p = 150`) is 0 wherever
/// `x < 0.556`, over much of a surface, so many batches (all lanes below a bound of 0.543)
/// skip `log2` and `exp2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PowUniform {
    p: f32,
    /// Every lane below this gives 0; −∞ (never) unless `p > 0`.
    underflow: f32,
}

impl PowUniform {
    /// The power `p`, with its underflow bound worked out once.
    #[must_use]
    pub fn new(p: f32) -> Self {
        // Below 2^(−127/p), p · log2 x < −127 exactly and below −126 as computed (its error
        // is far under 1): `exp2` flushes it to 0. The factor keeps the bound below the true
        // one despite the roundings of `−127 / p` and in `exp2_below`, for any `p`.
        let underflow =
            if p > 0.0 { exp2_below(UNDERFLOW_EXPONENT / p) * (1.0 - UNDERFLOW_MARGIN) } else { f32::NEG_INFINITY };
        Self { p, underflow }
    }

    /// `x^p`, for `x ≥ 0`.
    #[inline(always)]
    pub fn of<R: Real>(self, x: R) -> R {
        if x.all_lt(self.underflow) { R::splat(0.0) } else { pow(x, R::splat(self.p)) }
    }
}

/// A lower bound of `2^y` for `y ≤ 0`, within 6.2 % of it, in a few instructions (it is
/// worked out per batch): the float whose bits are `(y + 127) · 2²³` is `2^⌊y⌋ · (1 + f)` for
/// `f = y − ⌊y⌋`, at most [`BITS_OVER_EXP2`] times `2^f · 2^⌊y⌋`. 0 below the normal range.
fn exp2_below(y: f32) -> f32 {
    if y < MIN_NORMAL_EXPONENT {
        return 0.0;
    }
    f32::from_bits(((y + EXPONENT_BIAS as f32) * MANTISSA_SCALE) as u32) / BITS_OVER_EXP2
}

/// The exponent of the smallest normal `f32`.
const MIN_NORMAL_EXPONENT: f32 = (1 - EXPONENT_BIAS) as f32;
/// `2²³`: one unit of an `f32` exponent field, in mantissa steps.
const MANTISSA_SCALE: f32 = (1 << MANTISSA_BITS) as f32;
/// The largest `(1 + f) / 2^f` for `f` in [0, 1), at `f = 1 / ln 2 − 1` (1.061475), rounded up.
const BITS_OVER_EXP2: f32 = 1.0615;

/// A result `2^y` with `y` below this is surely below the normal range.
const UNDERFLOW_EXPONENT: f32 = -127.0;
/// The relative safety margin of [`PowUniform`]'s underflow bound: above the 1.0e-5 that
/// rounding `−127 / p` and `y + 127` can move `2^y` by.
const UNDERFLOW_MARGIN: f32 = 1.0 / 65536.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative accuracy where a value can reach an 8-bit output (above 2^-8 it errs by less
    /// than 2e-6 of itself); below that only the absolute error matters.
    #[test]
    fn pow_is_accurate_where_shading_needs_it() {
        for &p in &[1.0f32, 5.0, 30.0, 150.0, 1000.0] {
            for i in 0..=1000 {
                let x = i as f32 / 1000.0;
                let (got, want) = (pow(x, p), f64::from(x).powf(f64::from(p)));
                assert!((f64::from(got) - want).abs() <= 2e-6 * want + 1e-9, "{x}^{p} = {got}, want {want}");
            }
        }
        assert_eq!(pow(0.0f32, 150.0), 0.0);
        assert_eq!(pow(1.0f32, 150.0), 1.0);
    }

    #[test]
    fn every_lane_has_the_bits_of_the_scalar_result() {
        let xs: [f32; 8] = [0.0, 1e-30, 0.3, 0.55, 0.7, 0.9, 0.999_99, 1.0];
        let wide_pow = pow(f32x8::from(xs), f32x8::splat(150.0));
        let wide_log = log2(f32x8::from(xs.map(|x| x + 0.5)));
        let wide_exp = exp2(f32x8::from(xs.map(|x| x * 40.0 - 30.0)));
        for (i, &x) in xs.iter().enumerate() {
            assert_eq!(wide_pow.as_array()[i].to_bits(), pow(x, 150.0).to_bits(), "pow lane {i}");
            assert_eq!(wide_log.as_array()[i].to_bits(), log2(x + 0.5).to_bits(), "log2 lane {i}");
            assert_eq!(wide_exp.as_array()[i].to_bits(), exp2(x * 40.0 - 30.0).to_bits(), "exp2 lane {i}");
        }
    }

    /// Below `2^y` and within [`BITS_OVER_EXP2`] of it (less 10⁻⁵ for the rounding of
    /// `y + 127`, at most 2⁻¹⁸ in `y`), over the range: at every integer, an ulp to either
    /// side, and at fractions between, the worst among them.
    #[test]
    fn exp2_below_is_a_close_lower_bound() {
        let worst = 1.0 / std::f64::consts::LN_2 - 1.0;
        let ulp = |y: f32, k: i32| f32::from_bits(y.to_bits().wrapping_add_signed(k));
        let near = |k: i32| {
            let y = k as f32;
            [ulp(y, -1), y, ulp(y, 1)].into_iter().chain([0.25, worst, 0.5, 0.75].map(|f| (f64::from(k) - f) as f32))
        };
        for y in (-127..=0).flat_map(near).filter(|&y| y <= 0.0) {
            let (got, exact) = (f64::from(exp2_below(y)), 2f64.powf(f64::from(y)));
            if y < -126.0 {
                assert_eq!(got, 0.0, "2^{y}");
            } else {
                assert!(got <= exact && got * f64::from(BITS_OVER_EXP2) >= exact * (1.0 - 1e-5), "2^{y}: {got}");
            }
        }
    }

    /// Around the point where `x^p` leaves the normal range and around the skip's bound
    /// (6 % below it), in steps of a few ulps, with every lane alike so that a skip would
    /// show; below the bound, `pow` itself gives 0.
    #[test]
    fn pow_uniform_has_the_bits_of_pow_even_where_it_skips() {
        for &p in &[0.5f32, 1.0, 5.0, 30.0, 150.0, 1000.0, 1e5] {
            let pow_uniform = PowUniform::new(p);
            let edge = 2f64.powf(-126.0 / f64::from(p)) as f32;
            for around in [edge, pow_uniform.underflow.max(0.0)] {
                for k in -2000..=2000 {
                    let x = f32::from_bits(around.to_bits().wrapping_add_signed(k * 16)).max(0.0);
                    let want = pow(x, p).to_bits();
                    assert_eq!(pow_uniform.of(x).to_bits(), want, "{x}^{p}");
                    let lanes = pow_uniform.of(f32x8::splat(x)).to_array();
                    assert!(lanes.iter().all(|l| l.to_bits() == want), "{x}^{p} in lanes");
                    assert!(x >= pow_uniform.underflow || want == 0, "{x}^{p} is skipped but not 0");
                }
            }
        }
        let mixed = f32x8::from([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.9, 1.0]);
        let got = PowUniform::new(150.0).of(mixed).to_array();
        for (i, x) in mixed.to_array().into_iter().enumerate() {
            assert_eq!(got[i].to_bits(), pow(x, 150.0).to_bits(), "lane {i}");
        }
        assert_eq!(PowUniform::new(-1.0).of(0.5f32), pow(0.5, -1.0), "no skip for p ≤ 0");
    }

    /// NaN on either side and zeros of both signs: where a `max` or `min` could pick the
    /// other operand.
    #[test]
    fn lane_max_and_min_pick_what_the_scalar_ones_pick() {
        let values = [f32::NAN, -f32::NAN, 0.0, -0.0, 1.0, -1.0, f32::INFINITY, f32::MIN_POSITIVE];
        for &a in &values {
            let (lanes_a, lanes_b) = std::hint::black_box((f32x8::splat(a), f32x8::from(values)));
            let (max, min) = (Real::max(lanes_a, lanes_b).to_array(), Real::min(lanes_a, lanes_b).to_array());
            for (i, &b) in values.iter().enumerate() {
                assert_eq!(max[i].to_bits(), Real::max(a, b).to_bits(), "max({a}, {b})");
                assert_eq!(min[i].to_bits(), Real::min(a, b).to_bits(), "min({a}, {b})");
            }
        }
    }

    #[test]
    fn exp2_and_log2_invert_each_other() {
        for i in -1260..1270 {
            let y = i as f32 / 10.0;
            let want = 2f64.powf(f64::from(y));
            assert!((f64::from(exp2(y)) - want).abs() <= 1e-6 * want, "2^{y}");
        }
        assert_eq!(exp2(-200.0f32), 0.0);
        for x in [1e-37f32, 0.001, 0.5, 1.0, 1.41, 3.0, 1e30] {
            assert!((f64::from(log2(x)) - f64::from(x).log2()).abs() < 1e-5, "log2 {x}");
        }
    }
}
