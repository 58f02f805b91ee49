//! Textures: RGB images with a mip chain, and the fixed-function sampler that reads them.
//!
//! A [`Texture`] stores linear floating-point RGB, row 0 at the top of the image, with a
//! chain of box-filtered mip levels down to 1 × 1. Texture coordinates follow OpenGL: `u`
//! grows to the right, `v` grows *up*, so `(0, 0)` is the bottom-left corner of the image and
//! texel `(i, j)` (row `j` from the top) has its centre at `((i + ½)/w, 1 − (j + ½)/h)`.
//!
//! 8-bit images become `value / 255` by default ([`Encoding::Linear`]), which is what
//! GAMES101 does (`kd = texture_color / 255`); [`Encoding::Srgb`] decodes them instead.
//!
//! Sampling never fails: coordinates outside [0, 1] follow the [`Wrap`] mode, and NaN or
//! infinite coordinates are treated as 0 or as a far-away finite value.

use glam::{Vec2, Vec3};

use crate::resolve::Encoding;

/// The largest texture side accepted, the same as the largest image.
pub const MAX_TEXTURE_SIZE: u32 = crate::fixed::MAX_IMAGE_SIZE;

/// Texel coordinates are clamped to `±COORD_LIMIT` before they are made integers: far past
/// any texture side, and small enough that `i64` arithmetic on them cannot overflow. (An
/// `f32` that large has no fraction bits left, so nothing is lost.)
const COORD_LIMIT: f32 = (1u32 << 30) as f32;

/// How texels are filtered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Filter {
    /// The texel the coordinate falls in, from the full-size image.
    Nearest,
    /// The four nearest texels of the full-size image, weighted by distance.
    Bilinear,
    /// Bilinear in the two mip levels around the level of detail, blended between them.
    #[default]
    Trilinear,
    /// Trilinear probes spread along the pixel's longer axis in the texture, at most
    /// [`MAX_ANISOTROPY`], at the level of detail of the shorter one: sharp at grazing angles,
    /// where trilinear blurs.
    Anisotropic,
}

/// The most trilinear probes an anisotropic sample takes (and the longest ratio between a
/// pixel's two axes in the texture it follows), as common GPUs offer.
pub const MAX_ANISOTROPY: u32 = 16;

/// What happens to coordinates outside [0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Wrap {
    /// The image tiles the plane.
    #[default]
    Repeat,
    /// The edge texels extend forever.
    Clamp,
    /// The image tiles the plane, every other copy mirrored.
    Mirror,
}

impl Wrap {
    /// Texel index `i` of a row or column of `n` texels, brought into `0..n`.
    #[inline]
    fn index(self, i: i64, n: i64) -> usize {
        // Inside the image every mode is the identity; skip the division.
        if (0..n).contains(&i) {
            return i as usize;
        }
        let i = match self {
            Self::Repeat => i.rem_euclid(n),
            Self::Clamp => i.clamp(0, n - 1),
            Self::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        };
        i as usize
    }
}

/// Sampler state: plain data with named presets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Sampler {
    /// Texel filtering.
    pub filter: Filter,
    /// Coordinates outside [0, 1].
    pub wrap: Wrap,
}

impl Sampler {
    /// Nearest texel, repeating.
    pub const NEAREST: Self = Self { filter: Filter::Nearest, wrap: Wrap::Repeat };
    /// Bilinear, repeating.
    pub const BILINEAR: Self = Self { filter: Filter::Bilinear, wrap: Wrap::Repeat };
    /// Trilinear (mipmapped), repeating: the default.
    pub const TRILINEAR: Self = Self { filter: Filter::Trilinear, wrap: Wrap::Repeat };
    /// Anisotropic (mipmapped, up to [`MAX_ANISOTROPY`] probes), repeating.
    pub const ANISOTROPIC: Self = Self { filter: Filter::Anisotropic, wrap: Wrap::Repeat };

    /// The same sampler with another wrap mode.
    #[must_use]
    pub const fn with_wrap(self, wrap: Wrap) -> Self {
        Self { wrap, ..self }
    }
}

/// Why texels cannot make a texture.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TextureError {
    /// A side is 0 or above [`MAX_TEXTURE_SIZE`].
    #[error("texture size {width}×{height} is outside 1..={MAX_TEXTURE_SIZE}")]
    Size {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
    },
    /// The data does not hold `width · height` texels.
    #[error("{got} values for a {width}×{height} texture, expected {expected}")]
    DataLength {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
}

/// One mip level: `width × height` linear RGB texels, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
struct Level {
    width: u32,
    height: u32,
    texels: Vec<Vec3>,
}

impl Level {
    #[inline]
    fn texel(&self, x: usize, y: usize) -> Vec3 {
        self.texels[y * self.width as usize + x]
    }

    /// The next smaller level: each side halved (rounded down, at least 1), each texel the
    /// plain average of the block of texels it covers (2 × 2, or up to 3 × 3 where a side
    /// is odd), so every texel of this level counts.
    fn halved(&self) -> Self {
        let (width, height) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let span = |i: u32, src: u32, dst: u32| (i * src / dst) as usize..((i + 1) * src / dst) as usize;
        let mut texels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            let rows = span(y, self.height, height);
            for x in 0..width {
                let cols = span(x, self.width, width);
                let count = (rows.len() * cols.len()) as f32;
                let sum: Vec3 =
                    rows.clone().flat_map(|r| cols.clone().map(move |c| (c, r))).map(|(c, r)| self.texel(c, r)).sum();
                texels.push(sum / count);
            }
        }
        Self { width, height, texels }
    }

    /// The texel at `(x, y)` in texel units of this level (`y` down), wrapped.
    #[inline]
    fn nearest(&self, wrap: Wrap, x: f32, y: f32) -> Vec3 {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        self.texel(wrap.index(finite(x).floor() as i64, w), wrap.index(finite(y).floor() as i64, h))
    }

    /// The four texels around `(x, y)`, weighted by distance; exact at texel centres.
    #[inline]
    fn bilinear(&self, wrap: Wrap, x: f32, y: f32) -> Vec3 {
        let (x, y) = (finite(x) - 0.5, finite(y) - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let (xi, yi) = (x0 as i64, y0 as i64);
        let (c0, c1) = (wrap.index(xi, w), wrap.index(xi + 1, w));
        let (r0, r1) = (wrap.index(yi, h), wrap.index(yi + 1, h));
        let top = self.texel(c0, r0).lerp(self.texel(c1, r0), fx);
        let bottom = self.texel(c0, r1).lerp(self.texel(c1, r1), fx);
        top.lerp(bottom, fy)
    }
}

/// `x` clamped to `±COORD_LIMIT`, NaN as 0.
#[inline]
fn finite(x: f32) -> f32 {
    if x.is_nan() { 0.0 } else { x.clamp(-COORD_LIMIT, COORD_LIMIT) }
}

/// An RGB texture with its mip chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    levels: Vec<Level>,
}

impl Texture {
    /// A texture of linear RGB texels, row-major with row 0 at the top; the mip chain is
    /// built here.
    ///
    /// # Errors
    /// [`TextureError`] for a side of 0 or above [`MAX_TEXTURE_SIZE`], or a texel count that
    /// is not `width · height`.
    pub fn new(width: u32, height: u32, texels: Vec<Vec3>) -> Result<Self, TextureError> {
        if !(1..=MAX_TEXTURE_SIZE).contains(&width) || !(1..=MAX_TEXTURE_SIZE).contains(&height) {
            return Err(TextureError::Size { width, height });
        }
        let expected = width as usize * height as usize;
        if texels.len() != expected {
            return Err(TextureError::DataLength { width, height, expected, got: texels.len() });
        }
        let mut levels = vec![Level { width, height, texels }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.halved();
            levels.push(next);
        }
        Ok(Self { levels })
    }

    /// A texture from 8-bit RGB bytes (3 per texel, row 0 at the top), decoded as `encoding`
    /// says: [`Encoding::Linear`] is `byte / 255`, [`Encoding::Srgb`] the sRGB transfer curve.
    ///
    /// # Errors
    /// As [`Texture::new`], with the length counted in bytes.
    pub fn from_rgb8(width: u32, height: u32, rgb: &[u8], encoding: Encoding) -> Result<Self, TextureError> {
        let expected = 3 * width as usize * height as usize;
        if rgb.len() != expected && (1..=MAX_TEXTURE_SIZE).contains(&width) && (1..=MAX_TEXTURE_SIZE).contains(&height)
        {
            return Err(TextureError::DataLength { width, height, expected, got: rgb.len() });
        }
        let decode = |b: u8| match encoding {
            Encoding::Linear => f32::from(b) / 255.0,
            Encoding::Srgb => srgb_decode(f32::from(b) / 255.0),
        };
        let texels = rgb.chunks_exact(3).map(|c| Vec3::new(decode(c[0]), decode(c[1]), decode(c[2]))).collect();
        Self::new(width, height, texels)
    }

    /// Width of the full-size image in texels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.levels[0].width
    }

    /// Height of the full-size image in texels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.levels[0].height
    }

    /// The number of mip levels, the full-size image included.
    #[must_use]
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// The size of mip level `level`.
    ///
    /// # Panics
    /// If there is no such level.
    #[must_use]
    pub fn level_size(&self, level: usize) -> (u32, u32) {
        (self.levels[level].width, self.levels[level].height)
    }

    /// Texel `(x, y)` of mip level `level`, row `y` from the top.
    ///
    /// # Panics
    /// If there is no such level or texel.
    #[must_use]
    pub fn texel(&self, level: usize, x: u32, y: u32) -> Vec3 {
        let l = &self.levels[level];
        assert!(x < l.width && y < l.height, "texel ({x}, {y}) outside {}×{}", l.width, l.height);
        l.texel(x as usize, y as usize)
    }

    /// Bytes the texels of every level take.
    #[must_use]
    pub fn bytes(&self) -> u64 {
        self.levels.iter().map(|l| (l.texels.len() * size_of::<Vec3>()) as u64).sum()
    }

    /// The level of detail for the screen-space derivatives `duv = [∂uv/∂x, ∂uv/∂y]`:
    /// `log2 ρ`, where `ρ` is the longer of the two derivatives measured in texels of the
    /// full-size image (OpenGL's scale factor). 0 or less is magnification; NaN counts as 0.
    #[must_use]
    pub fn level_of_detail(&self, duv: [Vec2; 2]) -> f32 {
        let size = Vec2::new(self.width() as f32, self.height() as f32);
        let rho = (duv[0] * size).length().max((duv[1] * size).length());
        let lod = rho.log2();
        if lod.is_nan() { 0.0 } else { lod }
    }

    /// The colour at `uv` as `sampler` filters it; `duv` (the screen-space derivatives of
    /// `uv`) chooses the mip levels for [`Filter::Trilinear`] and [`Filter::Anisotropic`]
    /// and is ignored otherwise.
    #[must_use]
    pub fn sample(&self, sampler: Sampler, uv: Vec2, duv: [Vec2; 2]) -> Vec3 {
        match sampler.filter {
            Filter::Nearest => self.sample_level(0, sampler.wrap, uv, Filter::Nearest),
            Filter::Bilinear => self.sample_level(0, sampler.wrap, uv, Filter::Bilinear),
            Filter::Trilinear => self.sample_trilinear(sampler.wrap, uv, self.level_of_detail(duv)),
            Filter::Anisotropic => self.sample_anisotropic(sampler.wrap, uv, duv),
        }
    }

    /// The pixel's footprint in the texture is a parallelogram with sides `∂uv/∂x` and
    /// `∂uv/∂y`; trilinear filters it as a square as wide as its longer side. This takes
    /// `n = ⌈r⌉` trilinear probes, `r = long / short` (at most [`MAX_ANISOTROPY`]), evenly
    /// along the longer side, each at the level of detail of `long / r` — the shorter side,
    /// unless `r` is capped — and averages them (the scheme of
    /// `EXT_texture_filter_anisotropic`). One probe, trilinear exactly, where the footprint
    /// is square or a derivative is not finite.
    #[must_use]
    pub fn sample_anisotropic(&self, wrap: Wrap, uv: Vec2, duv: [Vec2; 2]) -> Vec3 {
        let size = Vec2::new(self.width() as f32, self.height() as f32);
        let (x, y) = ((duv[0] * size).length(), (duv[1] * size).length());
        let (long, short, axis) = if x >= y { (x, y, duv[0]) } else { (y, x, duv[1]) };
        // Tested before the cap: `f32::min` would turn a NaN ratio into the cap.
        let ratio = long / short;
        if ratio.is_nan() || ratio <= 1.0 || !long.is_finite() {
            return self.sample_trilinear(wrap, uv, self.level_of_detail(duv));
        }
        let ratio = ratio.min(MAX_ANISOTROPY as f32);
        // The level follows the ratio, not the probe count, so it does not jump where the
        // count does (those lines are curves across a plane, and would show as bands).
        let (n, lod) = (ratio.ceil() as u32, (long / ratio).log2());
        let sum = (0..n).fold(Vec3::ZERO, |sum, i| {
            let offset = (i as f32 + 0.5) / n as f32 - 0.5;
            sum + self.sample_trilinear(wrap, uv + axis * offset, lod)
        });
        sum / n as f32
    }

    /// Bilinear samples of the two levels around `lod`, blended linearly; level 0 when
    /// magnifying, the smallest level past the end of the chain.
    #[must_use]
    pub fn sample_trilinear(&self, wrap: Wrap, uv: Vec2, lod: f32) -> Vec3 {
        let last = self.levels.len() - 1;
        let lod = if lod.is_nan() { 0.0 } else { lod.clamp(0.0, last as f32) };
        let level = lod.floor() as usize;
        let t = lod - level as f32;
        let near = self.sample_level(level, wrap, uv, Filter::Bilinear);
        if level == last || t == 0.0 {
            return near;
        }
        near.lerp(self.sample_level(level + 1, wrap, uv, Filter::Bilinear), t)
    }

    /// The colour at `uv` in mip level `level` (clamped to the chain), nearest or bilinear.
    #[must_use]
    pub fn sample_level(&self, level: usize, wrap: Wrap, uv: Vec2, filter: Filter) -> Vec3 {
        let l = &self.levels[level.min(self.levels.len() - 1)];
        let (x, y) = (uv.x * l.width as f32, (1.0 - uv.y) * l.height as f32);
        match filter {
            Filter::Nearest => l.nearest(wrap, x, y),
            Filter::Bilinear | Filter::Trilinear | Filter::Anisotropic => l.bilinear(wrap, x, y),
        }
    }
}

/// The sRGB transfer function's inverse, for one channel in [0, 1].
#[must_use]
pub fn srgb_decode(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

#[cfg(test)]
mod tests;
