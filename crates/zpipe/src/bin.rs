//! Stage 3, binning: sort triangles into the screen tiles their bounding boxes touch.
//!
//! In: set-up triangles in drawing order. Out: for every tile, the indices of the triangles
//! that may cover it, still in drawing order, so each tile can be rasterized on its own
//! thread and still see its triangles in the order the application drew them.
//!
//! Bins are stored compressed (one offset per tile into one entry array, filled by a
//! counting pass and a placing pass), and keep their allocations from frame to frame.

use crate::framebuffer::{Framebuffer, PixelRect};
use crate::setup::TriangleSetup;

/// How the framebuffer is cut into tiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TileGrid {
    /// Tile side in pixels (a power of two).
    pub tile_size: u32,
    /// Number of tile columns.
    pub tiles_x: u32,
    /// Number of tiles.
    pub tiles: usize,
}

impl TileGrid {
    /// The tiling of a framebuffer.
    #[must_use]
    pub fn of(framebuffer: &Framebuffer) -> Self {
        Self { tile_size: framebuffer.tile_size(), tiles_x: framebuffer.tiles_x(), tiles: framebuffer.tile_count() }
    }

    /// Calls `f` with the index of every tile that `rect` touches.
    #[inline]
    fn for_each_tile(&self, rect: PixelRect, mut f: impl FnMut(usize)) {
        // The tile size is a power of two: shifts, not divisions, in this per-triangle loop.
        debug_assert!(self.tile_size.is_power_of_two());
        let shift = self.tile_size.trailing_zeros();
        let (tx0, tx1, ty0, ty1) = (rect.x0 >> shift, (rect.x1 - 1) >> shift, rect.y0 >> shift, (rect.y1 - 1) >> shift);
        if tx0 == tx1 && ty0 == ty1 {
            // Most triangles of a real mesh lie in one tile.
            f((ty0 * self.tiles_x + tx0) as usize);
            return;
        }
        for ty in ty0..=ty1 {
            for tx in tx0..=tx1 {
                f((ty * self.tiles_x + tx) as usize);
            }
        }
    }
}

/// Triangle indices per tile, in drawing order.
#[derive(Clone, Debug, Default)]
pub struct Bins {
    /// `entries[offsets[t]..offsets[t + 1]]` are tile `t`'s triangles.
    offsets: Vec<u32>,
    entries: Vec<u32>,
    cursor: Vec<u32>,
}

impl Bins {
    /// Rebuilds the bins for `triangles`, reusing the allocations.
    pub fn fill(&mut self, grid: TileGrid, triangles: &[TriangleSetup]) {
        self.offsets.clear();
        self.offsets.resize(grid.tiles + 1, 0);
        for tri in triangles {
            grid.for_each_tile(tri.bbox, |t| self.offsets[t + 1] += 1);
        }
        for t in 0..grid.tiles {
            self.offsets[t + 1] += self.offsets[t];
        }
        self.cursor.clear();
        self.cursor.extend_from_slice(&self.offsets[..grid.tiles]);
        self.entries.resize(self.offsets[grid.tiles] as usize, 0);
        for (index, tri) in triangles.iter().enumerate() {
            grid.for_each_tile(tri.bbox, |t| {
                self.entries[self.cursor[t] as usize] = index as u32;
                self.cursor[t] += 1;
            });
        }
    }

    /// The number of (triangle, tile) entries.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no triangle touches any tile.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The triangles binned to tile `tile`, in drawing order.
    #[inline]
    #[must_use]
    pub fn tile(&self, tile: usize) -> &[u32] {
        &self.entries[self.offsets[tile] as usize..self.offsets[tile + 1] as usize]
    }
}
