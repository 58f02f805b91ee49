//! One tile of the framebuffer, borrowed mutably: what a raster worker owns while it draws.

use glam::Vec3;

use super::NO_TRIANGLE;
use crate::framebuffer::PixelRect;
use crate::state::Clear;

/// One pixel, borrowed for writing.
#[derive(Debug)]
pub struct PixelMut<'a> {
    /// Linear RGB colour.
    pub color: &'a mut Vec3,
    /// Window depth.
    pub depth: &'a mut f32,
    /// The id of the triangle that covers it, or [`NO_TRIANGLE`].
    pub visibility: &'a mut u32,
}

/// One tile of a framebuffer, borrowed mutably: the unit of parallel work.
#[derive(Debug)]
pub struct Tile<'a> {
    /// The tile's index in row-major tile order.
    pub index: usize,
    /// The pixels of the image this tile holds (smaller than the tile on the borders).
    pub rect: PixelRect,
    /// Side of the square tile storage.
    pub size: u32,
    /// Samples per pixel.
    pub samples: usize,
    /// Colour, `size × size` per sample, row-major inside the tile, plane after plane.
    pub color: &'a mut [Vec3],
    /// Depth of `size × size` pixels, row-major inside the tile, each pixel's samples side by
    /// side.
    pub depth: &'a mut [f32],
    /// Visibility, laid out as the depth.
    pub visibility: &'a mut [u32],
    /// Per pixel (with several samples), whether its samples all have the colour in the
    /// first plane, the other planes being stale; with one sample, one unused mark.
    pub uniform: &'a mut [bool],
    /// A clear that the pixels do not show yet.
    pub(super) pending: &'a mut Option<Clear>,
}

impl Tile<'_> {
    /// The index in the tile of image pixel `(x, y)`, which must lie in [`Tile::rect`]: its
    /// depths and visibilities are stored from `offset · samples` on, its colours at
    /// `offset` in each plane.
    #[inline]
    #[must_use]
    pub fn offset(&self, x: u32, y: u32) -> usize {
        debug_assert!(x >= self.rect.x0 && x < self.rect.x1 && y >= self.rect.y0 && y < self.rect.y1);
        ((y - self.rect.y0) * self.size + (x - self.rect.x0)) as usize
    }

    /// Sample `s` of pixel `(x, y)`, which must lie in [`Tile::rect`]. Writing the colour of
    /// a multisampled pixel needs the tile [`Tile::expand`]ed first.
    #[inline]
    pub fn sample_mut(&mut self, x: u32, y: u32, s: usize) -> PixelMut<'_> {
        debug_assert!(s < self.samples);
        let pixel = self.offset(x, y);
        let (c, i) = (s * self.plane_len() + pixel, pixel * self.samples + s);
        PixelMut { color: &mut self.color[c], depth: &mut self.depth[i], visibility: &mut self.visibility[i] }
    }

    /// Colours per sample plane: the distance between a pixel's sample colours.
    #[inline]
    #[must_use]
    pub fn plane_len(&self) -> usize {
        (self.size * self.size) as usize
    }

    /// Writes the colour of every uniform pixel into all its samples and drops the marks, so
    /// that each plane holds its samples' colours.
    pub fn expand(&mut self) {
        let plane = self.plane_len();
        for (pixel, uniform) in self.uniform.iter_mut().enumerate().filter(|(_, u)| **u) {
            let color = self.color[pixel];
            (1..self.samples).for_each(|s| self.color[s * plane + pixel] = color);
            *uniform = false;
        }
    }

    /// Writes the clear values into every pixel of the tile, and forgets its visibility.
    pub fn clear(&mut self, clear: Clear) {
        *self.pending = None;
        self.color.fill(clear.color);
        self.uniform.fill(false);
        self.clear_visibility(Some(clear.depth));
    }

    /// Clears the tile without touching its pixels: readers see `clear` until the tile is
    /// drawn into.
    pub fn clear_lazily(&mut self, clear: Clear) {
        *self.pending = Some(clear);
    }

    /// Forgets which triangles covered the tile and, if given, clears its depth; the colour is
    /// left to deferred shading, which writes every pixel. A pending clear is dropped when a
    /// depth is given and written out otherwise, so the pixels are ready to draw into.
    pub fn clear_visibility(&mut self, depth: Option<f32>) {
        match (self.pending.take(), depth) {
            (Some(pending), None) => {
                self.color.fill(pending.color);
                self.uniform.fill(false);
                self.depth.fill(pending.depth);
            }
            (_, Some(depth)) => self.depth.fill(depth),
            (None, None) => {}
        }
        self.visibility.fill(NO_TRIANGLE);
    }
}
