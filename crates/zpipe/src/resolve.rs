//! Stage 6, resolve: the framebuffer's linear float colours become 8-bit output pixels.
//!
//! In: the framebuffer. Out: RGB8 bytes, row 0 at the top. A multisampled pixel's colour is
//! the mean of its samples' colours, in `f32` and before the encoding, as llvmpipe resolves.
//! The conversion is llvmpipe's float → UNORM8 conversion bit for bit, so identical float
//! colours give identical bytes in both renderers.

use glam::Vec3;
use rayon::prelude::*;

use crate::framebuffer::{Framebuffer, TileColors};

/// How linear colours are encoded in the 8-bit output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Encoding {
    /// `round(clamp(c, 0, 1) · 255)`.
    #[default]
    Linear,
    /// The sRGB transfer function first, then as `Linear`.
    Srgb,
}

/// `2^15`: adding it to a value in [0, 256) leaves exactly 8 fractional bits in an `f32`,
/// so the addition itself rounds to the nearest 1/256, ties to even.
const UNORM8_MAGIC: f32 = 32768.0;

/// A linear value in [0, 1] to 8 bits: `round(clamp(x, 0, 1) · 255)`, round to nearest with
/// ties to even on the `f32` product, as llvmpipe converts. NaN gives 0.
#[inline]
#[must_use]
pub fn unorm8(x: f32) -> u8 {
    if x.is_nan() || x <= 0.0 {
        return 0;
    }
    // x · 255/256 lands in [0, 1); + 2^15 puts the multiple of 1/256 nearest to it in the low
    // 8 mantissa bits.
    let t = x.min(1.0) * (255.0 / 256.0) + UNORM8_MAGIC;
    (t.to_bits() & 0xff) as u8
}

/// The sRGB transfer function of a linear value, in `f64` like the reference renderer.
#[must_use]
pub fn srgb_encode(c: f32) -> f32 {
    let c = if c.is_nan() { 0.0 } else { f64::from(c).clamp(0.0, 1.0) };
    let s = if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 };
    s as f32
}

/// One linear colour to 8-bit RGB.
#[inline]
#[must_use]
pub fn encode(color: Vec3, encoding: Encoding) -> [u8; 3] {
    let channel = |c: f32| match encoding {
        Encoding::Linear => unorm8(c),
        Encoding::Srgb => unorm8(srgb_encode(c)),
    };
    [channel(color.x), channel(color.y), channel(color.z)]
}

/// The mean of a pixel's sample colours: summed in sample order, then scaled — or exactly
/// their colour when all are the same (which the sum may miss by rounding), so that a
/// uniform pixel resolves alike whether its samples are stored once or each.
#[inline]
#[must_use]
pub fn mean(mut samples: impl ExactSizeIterator<Item = Vec3> + Clone) -> Vec3 {
    let n = samples.len();
    let first = samples.clone().next().unwrap_or(Vec3::ZERO);
    if samples.clone().all(|c| c == first) {
        return first;
    }
    let sum = samples.by_ref().fold(Vec3::ZERO, |sum, c| sum + c);
    sum * (1.0 / n as f32)
}

/// The whole image as row-major RGB8 (row 0 at the top), into `out` (allocation reused).
///
/// Works band by band (a row of tiles): each band of the output is one contiguous slice, so
/// bands convert in parallel while each tile is read in the order it is stored.
pub fn to_rgb8(framebuffer: &Framebuffer, encoding: Encoding, out: &mut Vec<u8>) {
    let (width, height) = (framebuffer.width() as usize, framebuffer.height() as usize);
    let (size, tiles_x) = (framebuffer.tile_size() as usize, framebuffer.tiles_x() as usize);
    let (samples, plane) = (framebuffer.samples(), size * size);
    out.resize(width * height * 3, 0);
    out.par_chunks_mut(width * 3 * size).enumerate().for_each(|(band, rows)| {
        for tile in band * tiles_x..(band + 1) * tiles_x {
            let (rect, colors) = framebuffer.tile_colors(tile);
            let (x0, w, h) = (rect.x0 as usize, (rect.x1 - rect.x0) as usize, (rect.y1 - rect.y0) as usize);
            let dst_rows = (0..h).map(|ty| (ty * width + x0) * 3).map(|start| start..start + w * 3);
            match colors {
                TileColors::Uniform(color) => {
                    let rgb = encode(color, encoding);
                    dst_rows.for_each(|r| rows[r].chunks_exact_mut(3).for_each(|px| px.copy_from_slice(&rgb)));
                }
                TileColors::Stored(colors, _) if samples == 1 => {
                    for (r, src) in dst_rows.zip(colors.chunks_exact(size)) {
                        for (px, &c) in rows[r].chunks_exact_mut(3).zip(&src[..w]) {
                            px.copy_from_slice(&encode(c, encoding));
                        }
                    }
                }
                TileColors::Stored(colors, uniform) => {
                    for (ty, r) in dst_rows.enumerate() {
                        for (tx, px) in rows[r].chunks_exact_mut(3).enumerate() {
                            let pixel = ty * size + tx;
                            let c = if uniform[pixel] {
                                colors[pixel]
                            } else {
                                mean((0..samples).map(|s| colors[s * plane + pixel]))
                            };
                            px.copy_from_slice(&encode(c, encoding));
                        }
                    }
                }
            }
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unorm8_rounds_to_nearest() {
        assert_eq!(unorm8(0.0), 0);
        assert_eq!(unorm8(1.0), 255);
        assert_eq!(unorm8(2.0), 255);
        assert_eq!(unorm8(-1.0), 0);
        assert_eq!(unorm8(f32::NAN), 0);
        assert_eq!(unorm8(0.5), 128, "127.5 is a tie and goes to even");
        assert_eq!(unorm8(25.5 / 255.0), 26);
        for k in 0..=255u8 {
            assert_eq!(unorm8(f32::from(k) / 255.0), k);
        }
    }

    #[test]
    fn unorm8_matches_llvmpipe_where_round_half_up_does_not() {
        // 0.3 · 255 = 76.500003 in f32 arithmetic, which llvmpipe converts to 76.
        assert_eq!(unorm8(0.3), 76);
    }

    #[test]
    fn srgb_encoding_has_the_right_ends_and_middle() {
        assert_eq!(encode(Vec3::ZERO, Encoding::Srgb), [0, 0, 0]);
        assert_eq!(encode(Vec3::ONE, Encoding::Srgb), [255, 255, 255]);
        assert_eq!(encode(Vec3::splat(0.5), Encoding::Srgb), [188, 188, 188]);
        assert_eq!(encode(Vec3::splat(0.001), Encoding::Srgb), [3, 3, 3]);
    }
}
