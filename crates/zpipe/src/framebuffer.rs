//! The framebuffer: colour, depth and visibility, stored tile by tile.
//!
//! Visibility is the id of the triangle that covers each pixel (written by the raster stage,
//! read by deferred fragment shading); [`NO_TRIANGLE`] where none does.
//!
//! Clears are lazy ("fast clear"): a tile that no triangle touches is only marked as cleared,
//! and every reader of the framebuffer sees the clear values there. A frame therefore never
//! writes the pixels of empty tiles.
//!
//! With several samples per pixel (multisampling), every pixel has a colour, depth and
//! visibility per sample. Depth and visibility are stored side by side: sample `s` of the
//! pixel at offset `i` in its tile is at `i · samples + s`, so a row of samples is as
//! contiguous as a row of pixels and the rasterizer's vector lanes can be samples
//! ([`crate::raster`]). Colour is stored plane by plane, sample `s` at `s · size² + i`: a
//! pixel's colour is the mean of its samples' ([`crate::resolve`]), and most pixels show one
//! triangle in all their samples, so their samples have one colour. Such a pixel is marked
//! *uniform* and only its first plane holds the colour ("colour compression", as GPUs do),
//! which keeps the colour that is written and read as dense as with one sample. Every reader
//! goes through the mark.
//!
//! Each tile of `tile_size × tile_size` pixels is one contiguous block of every buffer, so
//! the raster stage hands every worker thread a disjoint `&mut` tile ([`Framebuffer::tiles_mut`])
//! that stays in its cache, and no two threads ever share a pixel. Tiles on the right and
//! bottom border are padded to full size; their padding is never covered, because triangle
//! bounding boxes are clamped to the image.

use aligned_vec::{AVec, avec};
use glam::Vec3;
use rayon::prelude::*;

use crate::Error;
use crate::fixed::MAX_IMAGE_SIZE;
use crate::resolve::mean;
use crate::samples::SamplePattern;
use crate::state::Clear;

mod tile;

pub use tile::{PixelMut, Tile};

/// The default tile side in pixels (llvmpipe uses 64 too).
pub const DEFAULT_TILE_SIZE: u32 = 64;

/// A half-open rectangle of pixels `[x0, x1) × [y0, y1)`, row 0 at the top.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// The overlap of two rectangles, or `None` when they do not overlap.
    #[must_use]
    pub fn intersect(self, other: Self) -> Option<Self> {
        let r = Self {
            x0: self.x0.max(other.x0),
            y0: self.y0.max(other.y0),
            x1: self.x1.min(other.x1),
            y1: self.y1.min(other.y1),
        };
        (r.x0 < r.x1 && r.y0 < r.y1).then_some(r)
    }
}

/// The visibility of a pixel that no triangle of the current pass covers.
///
/// Below every triangle's id: a pass numbers its triangles up from [`MIN_TRIANGLE_ID`] in
/// drawing order, so that a sample's newest triangle is its largest id (the raster stage's
/// lanes keep it with a maximum, [`crate::raster`]).
pub const NO_TRIANGLE: u32 = 0;

/// The smallest and largest visibility ids of a triangle: the bits of the smallest normal
/// and the largest finite `f32`. Between them ids compare as floats the way they compare as
/// integers, which `maxps` needs, and none is a subnormal that a denormals-are-zero mode
/// (DAZ) of the host program would read as zero.
pub const MIN_TRIANGLE_ID: u32 = f32::MIN_POSITIVE.to_bits();
/// See [`MIN_TRIANGLE_ID`].
pub const MAX_TRIANGLE_ID: u32 = f32::MAX.to_bits();

/// Colour (linear RGB, `f32`), window depth and visibility for every pixel of an image.
#[derive(Clone, Debug)]
pub struct Framebuffer {
    width: u32,
    height: u32,
    tile_size: u32,
    tiles_x: u32,
    pattern: SamplePattern,
    color: Vec<Vec3>,
    /// Cache-line aligned, as the visibility: a lane group of samples is 16 or 32 bytes at
    /// a multiple of its size from a tile's start (a tile is at least 8 × 8 samples, a
    /// multiple of 64 bytes), so that none straddles two lines.
    depth: AVec<f32>,
    visibility: AVec<u32>,
    /// Per pixel, whether every sample has the first plane's colour (with one sample, one
    /// unused mark per tile).
    uniform: Vec<bool>,
    /// Per tile, a clear that its pixels do not show yet.
    pending: Vec<Option<Clear>>,
}

/// The colours of one tile, as [`Framebuffer::tile_colors`] reads them.
#[derive(Clone, Copy, Debug)]
pub enum TileColors<'a> {
    /// Every pixel has this colour (a pending clear).
    Uniform(Vec3),
    /// `size²` colours per sample, row-major inside the tile, plane after plane, and per
    /// pixel whether all its samples have the first plane's colour (with one sample, unused).
    Stored(&'a [Vec3], &'a [bool]),
}

impl Framebuffer {
    /// A framebuffer of `width × height` pixels in tiles of [`DEFAULT_TILE_SIZE`], cleared to
    /// [`Clear::BLACK`].
    ///
    /// # Errors
    /// [`Error::ImageSize`] unless both sides are in `1..=MAX_IMAGE_SIZE`.
    pub fn new(width: u32, height: u32) -> Result<Self, Error> {
        Self::with_tile_size(width, height, DEFAULT_TILE_SIZE)
    }

    /// A framebuffer with tiles of `tile_size × tile_size` pixels.
    ///
    /// The tile size changes how work is split, never the image.
    ///
    /// # Errors
    /// [`Error::ImageSize`] for a side outside `1..=MAX_IMAGE_SIZE`, [`Error::TileSize`] for a
    /// tile size that is not a power of two in `8..=1024`.
    pub fn with_tile_size(width: u32, height: u32, tile_size: u32) -> Result<Self, Error> {
        Self::multisampled(width, height, tile_size, 1)
    }

    /// A framebuffer with `samples` samples per pixel, at the positions of
    /// [`SamplePattern::with_count`], in tiles of `tile_size × tile_size` pixels.
    ///
    /// # Errors
    /// As [`Framebuffer::with_tile_size`], and [`Error::Samples`] for a sample count without
    /// a pattern.
    pub fn multisampled(width: u32, height: u32, tile_size: u32, samples: u32) -> Result<Self, Error> {
        let valid = 1..=MAX_IMAGE_SIZE;
        if !valid.contains(&width) || !valid.contains(&height) {
            return Err(Error::ImageSize { width, height });
        }
        if !tile_size.is_power_of_two() || !(8..=1024).contains(&tile_size) {
            return Err(Error::TileSize(tile_size));
        }
        let pattern = SamplePattern::with_count(samples).ok_or(Error::Samples(samples))?;
        let tiles_x = width.div_ceil(tile_size);
        let tiles_y = height.div_ceil(tile_size);
        let len = (tiles_x * tiles_y) as usize * (tile_size * tile_size) as usize * pattern.count();
        Ok(Self {
            width,
            height,
            tile_size,
            tiles_x,
            pattern,
            color: vec![Clear::BLACK.color; len],
            depth: avec![Clear::BLACK.depth; len],
            visibility: avec![NO_TRIANGLE; len],
            uniform: vec![false; (tiles_x * tiles_y) as usize * marks_per_tile(tile_size, pattern)],
            pending: vec![None; (tiles_x * tiles_y) as usize],
        })
    }

    /// Width in pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Side of a tile in pixels.
    #[must_use]
    pub fn tile_size(&self) -> u32 {
        self.tile_size
    }

    /// Number of tile columns.
    #[must_use]
    pub fn tiles_x(&self) -> u32 {
        self.tiles_x
    }

    /// Total number of tiles.
    #[must_use]
    pub fn tile_count(&self) -> usize {
        self.pending.len()
    }

    /// Where in each pixel coverage is sampled.
    #[must_use]
    pub fn sample_pattern(&self) -> SamplePattern {
        self.pattern
    }

    /// Samples per pixel.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.pattern.count()
    }

    /// Values per tile in each buffer: every sample of every pixel of the tile storage.
    fn tile_len(&self) -> usize {
        (self.tile_size * self.tile_size) as usize * self.samples()
    }

    /// The whole image as a rectangle.
    #[must_use]
    pub fn rect(&self) -> PixelRect {
        PixelRect { x0: 0, y0: 0, x1: self.width, y1: self.height }
    }

    /// Clears every pixel (lazily: see the module documentation).
    pub fn clear(&mut self, clear: Clear) {
        self.pending.fill(Some(clear));
    }

    /// Every tile, as disjoint mutable borrows, in row-major tile order.
    pub fn tiles_mut(&mut self) -> impl IndexedParallelIterator<Item = Tile<'_>> {
        let (size, tiles_x, samples) = (self.tile_size, self.tiles_x, self.samples());
        let image = self.rect();
        let block = self.tile_len();
        let marks = self.marks_per_tile();
        let planes = self.color.par_chunks_mut(block).zip(self.depth.par_chunks_mut(block));
        let planes = planes.zip(self.visibility.par_chunks_mut(block)).zip(self.pending.par_iter_mut());
        planes.zip(self.uniform.par_chunks_mut(marks)).enumerate().map(
            move |(index, ((((color, depth), visibility), pending), uniform))| {
                let rect = tile_rect(index, size, tiles_x, image);
                Tile { index, rect, size, samples, color, depth, visibility, uniform, pending }
            },
        )
    }

    /// The colours of tile `index` and the pixels of the image it holds.
    #[must_use]
    pub fn tile_colors(&self, index: usize) -> (PixelRect, TileColors<'_>) {
        let block = self.tile_len();
        let marks = self.marks_per_tile();
        let colors = match self.pending[index] {
            Some(clear) => TileColors::Uniform(clear.color),
            None => TileColors::Stored(&self.color[index * block..][..block], &self.uniform[index * marks..][..marks]),
        };
        (tile_rect(index, self.tile_size, self.tiles_x, self.rect()), colors)
    }

    /// The colour of pixel `(x, y)`: the mean of its samples' colours.
    ///
    /// # Panics
    /// If the pixel is outside the image.
    #[must_use]
    pub fn color(&self, x: u32, y: u32) -> Vec3 {
        mean((0..self.samples()).map(|s| self.sample_color(x, y, s)))
    }

    /// Whether every sample of pixel `(x, y)` is stored in the first plane.
    fn is_uniform(&self, x: u32, y: u32) -> bool {
        let (tile, pixel) = self.pixel_index(x, y);
        self.samples() > 1 && self.pending[tile].is_none() && self.uniform[tile * self.marks_per_tile() + pixel]
    }

    /// Uniform marks per tile.
    fn marks_per_tile(&self) -> usize {
        marks_per_tile(self.tile_size, self.pattern)
    }

    /// The colour of sample `s` of pixel `(x, y)`.
    ///
    /// # Panics
    /// If the pixel is outside the image or the sample does not exist.
    #[must_use]
    pub fn sample_color(&self, x: u32, y: u32, s: usize) -> Vec3 {
        let s = if self.is_uniform(x, y) { 0 } else { s };
        let (tile, i) = self.color_index(x, y, s);
        self.pending[tile].map_or(self.color[i], |clear| clear.color)
    }

    /// The depth of pixel `(x, y)` (of its first sample).
    ///
    /// # Panics
    /// If the pixel is outside the image.
    #[must_use]
    pub fn depth(&self, x: u32, y: u32) -> f32 {
        self.sample_depth(x, y, 0)
    }

    /// The depth of sample `s` of pixel `(x, y)`.
    ///
    /// # Panics
    /// If the pixel is outside the image or the sample does not exist.
    #[must_use]
    pub fn sample_depth(&self, x: u32, y: u32, s: usize) -> f32 {
        let (tile, i) = self.sample_index(x, y, s);
        self.pending[tile].map_or(self.depth[i], |clear| clear.depth)
    }

    /// Sample `s` of pixel `(x, y)` for writing (the reference rasterizer's access), in a
    /// tile without a pending clear, that is expanded if its colours are written.
    pub(crate) fn sample_mut(&mut self, x: u32, y: u32, s: usize) -> PixelMut<'_> {
        let ((tile, i), (_, c)) = (self.sample_index(x, y, s), self.color_index(x, y, s));
        debug_assert!(self.pending[tile].is_none(), "drawing into a tile with a pending clear");
        PixelMut { color: &mut self.color[c], depth: &mut self.depth[i], visibility: &mut self.visibility[i] }
    }

    /// The tile that holds pixel `(x, y)`, and the pixel's index inside it.
    fn pixel_index(&self, x: u32, y: u32) -> (usize, usize) {
        assert!(x < self.width && y < self.height, "pixel ({x}, {y}) outside {}×{}", self.width, self.height);
        let size = self.tile_size;
        let tile = (y / size * self.tiles_x + x / size) as usize;
        (tile, ((y % size) * size + x % size) as usize)
    }

    /// The tile that holds sample `s` of pixel `(x, y)`, and the index of its depth and
    /// visibility.
    fn sample_index(&self, x: u32, y: u32, s: usize) -> (usize, usize) {
        assert!(s < self.samples(), "sample {s} of {}", self.samples());
        let (tile, pixel) = self.pixel_index(x, y);
        (tile, tile * self.tile_len() + pixel * self.samples() + s)
    }

    /// The tile that holds sample `s` of pixel `(x, y)`, and the index of its colour.
    fn color_index(&self, x: u32, y: u32, s: usize) -> (usize, usize) {
        assert!(s < self.samples(), "sample {s} of {}", self.samples());
        let (tile, pixel) = self.pixel_index(x, y);
        (tile, tile * self.tile_len() + s * (self.tile_size * self.tile_size) as usize + pixel)
    }
}

/// Uniform marks per tile: one per pixel when multisampled, else one unused.
fn marks_per_tile(tile_size: u32, pattern: SamplePattern) -> usize {
    if pattern.count() > 1 { (tile_size * tile_size) as usize } else { 1 }
}

/// The pixels of `image` that tile `index` holds.
fn tile_rect(index: usize, size: u32, tiles_x: u32, image: PixelRect) -> PixelRect {
    let (tx, ty) = (index as u32 % tiles_x, index as u32 / tiles_x);
    let full = PixelRect { x0: tx * size, y0: ty * size, x1: (tx + 1) * size, y1: (ty + 1) * size };
    full.intersect(image).expect("every tile overlaps the image")
}

#[cfg(test)]
mod tests;
