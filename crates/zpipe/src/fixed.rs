//! Sub-pixel fixed point: the integers that decide coverage.
//!
//! Window coordinates are snapped to signed integers with [`SUBPIXEL_BITS`] fractional bits
//! (24.8 in an `i32`, llvmpipe's `FIXED_ORDER 8`, the DX11 requirement). From there on,
//! coverage is exact integer arithmetic: edge functions are evaluated in `i64`, so the
//! optimised rasterizer and the reference rasterizer agree bit for bit, and a pixel on an edge
//! shared by two triangles is decided by the fill rule alone.
//!
//! # Overflow budget
//! * Clipping keeps every vertex inside the guard band, so a snapped coordinate satisfies
//!   `|X| < MAX_COORD_PX · 2^8 = 2^23` (24-bit signed).
//! * An edge delta `X_b − X_a` needs 25 bits; an edge function value
//!   `(X_b − X_a)(Y − Y_a) − (Y_b − Y_a)(X − X_a)` needs at most 2 · 25 + 1 = 51 bits.
//! * One pixel step changes it by `delta · 2^8`: 33 bits.
//!
//! All of it fits `i64` (63 bits) with 12 bits to spare; nothing is ever narrowed.

/// Fractional bits of a snapped window coordinate.
pub const SUBPIXEL_BITS: u32 = 8;

/// One pixel in sub-pixel units.
pub const SUBPIXEL_ONE: i64 = 1 << SUBPIXEL_BITS;

/// Half a pixel in sub-pixel units: pixel centres sit at `x · 256 + 128`.
pub const HALF_PIXEL: i64 = SUBPIXEL_ONE / 2;

/// The largest image side the pipeline accepts (the scene format's limit too).
pub const MAX_IMAGE_SIZE: u32 = 16384;

/// How far, in pixels, triangles may reach past the viewport before the clipper cuts them.
///
/// Inside this band the rasterizer only clamps its bounding box, which is cheaper and exact;
/// beyond it clipping keeps the coordinates inside the overflow budget.
pub const GUARD_BAND_PX: f32 = 8192.0;

/// Every snapped coordinate lies in `(−MAX_COORD_PX, MAX_COORD_PX)` pixels.
///
/// `MAX_IMAGE_SIZE + GUARD_BAND_PX = 24576 < 2^15`, leaving 8192 pixels of slack for the
/// rounding error of clipping in `f32`.
pub const MAX_COORD_PX: i64 = 1 << 15;

/// `1.5 · 2^52`: added to an `f64` of magnitude below `2^51`, it leaves no fraction bits, so
/// the addition itself rounds to the nearest integer (ties to even, as the hardware rounds).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// Snaps a window coordinate in pixels to sub-pixel fixed point: round to nearest, ties to
/// even (without the library call `f32::round` costs on baseline x86-64).
///
/// The caller guarantees `|v| < MAX_COORD_PX`; `debug_assert!` checks it.
#[inline]
#[must_use]
pub fn snap(v: f32) -> i64 {
    debug_assert!(v.abs() < MAX_COORD_PX as f32, "coordinate {v} outside the guard band");
    ((f64::from(v) * SUBPIXEL_ONE as f64 + ROUND_MAGIC) - ROUND_MAGIC) as i64
}

/// The sub-pixel coordinate of the centre of pixel `p`.
#[inline]
#[must_use]
pub const fn pixel_centre(p: i64) -> i64 {
    p * SUBPIXEL_ONE + HALF_PIXEL
}

/// The first pixel whose point `at` sub-pixels from its top-left corner (its centre, for
/// `at = HALF_PIXEL`) is at or after sub-pixel coordinate `v`.
#[inline]
#[must_use]
pub const fn first_pixel_at_or_after(v: i64, at: i64) -> i64 {
    (v - at + SUBPIXEL_ONE - 1).div_euclid(SUBPIXEL_ONE)
}

/// The last pixel whose point `at` sub-pixels from its top-left corner is at or before
/// sub-pixel coordinate `v`.
#[inline]
#[must_use]
pub const fn last_pixel_at_or_before(v: i64, at: i64) -> i64 {
    (v - at).div_euclid(SUBPIXEL_ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapping_rounds_to_the_nearest_subpixel() {
        assert_eq!(snap(0.0), 0);
        assert_eq!(snap(1.0), 256);
        assert_eq!(snap(0.5), 128);
        assert_eq!(snap(-0.5), -128);
        assert_eq!(snap(2.0 + 1.0 / 512.0 + 1e-4), 513);
        assert_eq!(snap(-3.25), -832);
        assert_eq!(snap(1.5 / 256.0), 2, "ties go to even");
        assert_eq!(snap(2.5 / 256.0), 2, "ties go to even");
        assert_eq!(snap(0.499_999_97 / 256.0), 0, "just below a tie rounds down");
        assert_eq!(snap(-24_575.75), -6_291_392, "the far end of the guard band is exact");
    }

    #[test]
    fn pixel_ranges_cover_exactly_the_centres_inside() {
        for lo in -1000..1000 {
            let first = first_pixel_at_or_after(lo, HALF_PIXEL);
            assert!(pixel_centre(first) >= lo);
            assert!(pixel_centre(first - 1) < lo);
            let last = last_pixel_at_or_before(lo, HALF_PIXEL);
            assert!(pixel_centre(last) <= lo);
            assert!(pixel_centre(last + 1) > lo);
        }
    }
}
