//! The draw call: a render pass, run through the stages in pipeline order.
//!
//! ```text
//! vertex::process      Draw.vertices  → ClipVertex         (per vertex, parallel)
//! assemble + clip      [ClipVertex; 3] → Clipped            (per triangle, parallel chunks)
//! setup                Clipped        → TriangleSetup       (divide, viewport, snap, cull)
//! bin                  TriangleSetup  → Bins                (per chunk)
//! raster + fragment    Bins           → Framebuffer tiles   (per tile, parallel)
//! ```
//!
//! Work is split into chunks of triangles and tiles of pixels; chunks are concatenated in
//! order and each tile walks them in order, so every pixel sees its fragments in drawing
//! order whatever the thread count or tile size.

use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::Error;
use crate::bin::{Bins, TileGrid};
use crate::clip::{Classification, ClipVolume, classify, clip_triangle};
use crate::fragment::Shadeable;
use crate::framebuffer::{Framebuffer, PixelMut, PixelRect, Tile};
use crate::setup::{SetUp, setup_polygon};
use crate::shader::{ClipVertex, Shader, Varyings};
use crate::state::{Clear, CullMode, DepthMode, RasterState};
use crate::{fragment, raster, raster_ref, vertex};

/// Triangles per unit of parallel triangle processing.
const TRIANGLES_PER_CHUNK: usize = 2048;

/// Vertices and the triangles that index them: the input of vertex processing.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexBuffer<T> {
    vertices: Vec<T>,
    triangles: Vec<[u32; 3]>,
}

impl<T> VertexBuffer<T> {
    /// A vertex buffer of `triangles`, three indices into `vertices` each.
    ///
    /// # Errors
    /// [`Error::VertexIndex`] if a triangle refers past the end of `vertices`.
    pub fn new(vertices: Vec<T>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        let len = vertices.len();
        let bad =
            triangles.iter().enumerate().find_map(|(t, tri)| tri.iter().find(|&&i| i as usize >= len).map(|&i| (t, i)));
        match bad {
            Some((triangle, index)) => Err(Error::VertexIndex { triangle, index, len }),
            None => Ok(Self { vertices, triangles }),
        }
    }

    /// The vertices.
    #[must_use]
    pub fn vertices(&self) -> &[T] {
        &self.vertices
    }

    /// The triangles, as indices into [`VertexBuffer::vertices`].
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
}

/// One vertex buffer drawn with one shader.
pub struct Draw<'a, S: Shader> {
    shader: &'a S,
    vertices: &'a [S::Vertex],
    triangles: &'a [[u32; 3]],
}

impl<S: Shader> Clone for Draw<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Shader> Copy for Draw<'_, S> {}

impl<'a, S: Shader> Draw<'a, S> {
    /// A draw of `buffer`'s triangles with `shader`.
    #[must_use]
    pub fn new(shader: &'a S, buffer: &'a VertexBuffer<S::Vertex>) -> Self {
        Self { shader, vertices: &buffer.vertices, triangles: &buffer.triangles }
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}

/// One triangle of one draw of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleRef {
    /// Index into the pass's draws.
    pub draw: u32,
    /// Index into that draw's triangles.
    pub triangle: u32,
}

/// The order in which a pass submits its triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order<'a> {
    /// Draws in order, each draw's triangles in order.
    Submission,
    /// Exactly these triangles in this order (the painter's algorithm sorts them).
    Explicit(&'a [TriangleRef]),
}

/// A render pass: optionally clear, then draw.
pub struct Pass<'a, S: Shader> {
    /// The draws, all with shaders of one type.
    pub draws: &'a [Draw<'a, S>],
    /// Which of their triangles to submit, in which order.
    pub order: Order<'a>,
    /// Culling and depth.
    pub state: RasterState,
    /// Values written to every pixel first, if any.
    pub clear: Option<Clear>,
}

impl<S: Shader> Pass<'_, S> {
    fn validate(&self) -> Result<(), Error> {
        let Order::Explicit(refs) = self.order else { return Ok(()) };
        let valid = |r: &TriangleRef| {
            self.draws.get(r.draw as usize).is_some_and(|d| (r.triangle as usize) < d.triangles.len())
        };
        match refs.iter().position(|r| !valid(r)) {
            Some(index) => Err(Error::TriangleRef { index }),
            None => Ok(()),
        }
    }
}

/// What one pass did, and how long each group of stages took.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassStats {
    /// Vertices shaded.
    pub vertices: usize,
    /// Triangles submitted.
    pub triangles: usize,
    /// Triangles left after clipping, culling and setup (a clipped triangle can become several).
    pub set_up: usize,
    /// (triangle, tile) pairs binned.
    pub binned: usize,
    /// Fragments that passed the depth test and were shaded.
    pub fragments: u64,
    /// Vertex processing.
    pub vertex: Duration,
    /// Primitive assembly, clipping, setup and binning.
    pub triangle: Duration,
    /// Clearing, rasterization and fragment processing.
    pub raster: Duration,
}

/// Which rasterizer turns triangles into fragments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Rasterizer {
    /// Tiled, parallel, incremental: the fast path.
    #[default]
    Tiled,
    /// [`crate::raster_ref`]: scalar, one thread, the oracle.
    Reference,
}

/// A contiguous run of the pass's triangle stream.
#[derive(Clone, Copy, Debug, Default)]
enum Span {
    /// Nothing (a chunk not used by the current pass).
    #[default]
    Empty,
    /// Triangles `start..end` of one draw.
    Draw { draw: u32, start: usize, end: usize },
    /// Entries `start..end` of an explicit order.
    Refs { start: usize, end: usize },
}

/// One chunk of triangle processing, kept from frame to frame.
#[derive(Debug)]
struct Chunk<V> {
    span: Span,
    set_up: SetUp<V>,
    bins: Bins,
}

impl<V> Default for Chunk<V> {
    fn default() -> Self {
        Self { span: Span::Empty, set_up: SetUp::default(), bins: Bins::default() }
    }
}

/// The pipeline's working memory: everything a pass needs between stages, reused by the
/// next pass so that steady-state frames do not allocate.
#[derive(Debug)]
pub struct Pipeline<V> {
    rasterizer: Rasterizer,
    shaded: Vec<Vec<ClipVertex<V>>>,
    chunks: Vec<Chunk<V>>,
    active_chunks: usize,
}

impl<V: Varyings> Pipeline<V> {
    /// A pipeline that rasterizes with `rasterizer`.
    #[must_use]
    pub fn new(rasterizer: Rasterizer) -> Self {
        Self { rasterizer, shaded: Vec::new(), chunks: Vec::new(), active_chunks: 0 }
    }

    /// Runs `pass` into `target`, and says what it did and where the time went.
    ///
    /// # Errors
    /// [`Error::TriangleRef`] if an explicit order names a triangle the draws do not have.
    pub fn run<S: Shader<Varyings = V>>(
        &mut self,
        target: &mut Framebuffer,
        pass: &Pass<'_, S>,
    ) -> Result<PassStats, Error> {
        pass.validate()?;
        let mut stats = PassStats::default();
        let start = Instant::now();
        self.process_vertices(pass);
        let vertices_done = Instant::now();
        self.plan_chunks(pass);
        self.process_triangles(pass, target.rect(), TileGrid::of(target));
        let triangles_done = Instant::now();
        stats.fragments = self.rasterize(target, pass);
        stats.vertex = vertices_done - start;
        stats.triangle = triangles_done - vertices_done;
        stats.raster = triangles_done.elapsed();
        self.count(pass, &mut stats);
        Ok(stats)
    }

    /// The work counts of the pass just run.
    fn count<S: Shader<Varyings = V>>(&self, pass: &Pass<'_, S>, stats: &mut PassStats) {
        stats.vertices = pass.draws.iter().map(|d| d.vertices.len()).sum();
        stats.triangles = match pass.order {
            Order::Submission => pass.draws.iter().map(|d| d.triangles.len()).sum(),
            Order::Explicit(refs) => refs.len(),
        };
        let chunks = &self.chunks[..self.active_chunks];
        stats.set_up = chunks.iter().map(|c| c.set_up.len()).sum();
        stats.binned = chunks.iter().map(|c| c.bins.len()).sum();
    }

    /// Stage 1: shade every vertex of every draw once.
    fn process_vertices<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>) {
        if self.shaded.len() < pass.draws.len() {
            self.shaded.resize_with(pass.draws.len(), Vec::new);
        }
        for (draw, out) in pass.draws.iter().zip(&mut self.shaded) {
            vertex::process(draw.shader, draw.vertices, out);
        }
    }

    /// Cuts the pass's triangle stream into chunks, in order.
    fn plan_chunks<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>) {
        let chunks = &mut self.chunks;
        let mut used = 0;
        let mut push = |span| {
            if chunks.len() == used {
                chunks.push(Chunk::default());
            }
            chunks[used].span = span;
            used += 1;
        };
        let split =
            |len: usize| (0..len).step_by(TRIANGLES_PER_CHUNK).map(move |s| (s, (s + TRIANGLES_PER_CHUNK).min(len)));
        match pass.order {
            Order::Submission => {
                for (draw, d) in pass.draws.iter().enumerate() {
                    split(d.triangles.len())
                        .for_each(|(start, end)| push(Span::Draw { draw: draw as u32, start, end }));
                }
            }
            Order::Explicit(refs) => split(refs.len()).for_each(|(start, end)| push(Span::Refs { start, end })),
        }
        self.active_chunks = used;
    }

    /// Stages 2 and 3: assemble, clip, set up and bin every triangle, chunks in parallel.
    fn process_triangles<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>, viewport: PixelRect, grid: TileGrid) {
        let volume = ClipVolume::new(viewport.x1, viewport.y1);
        let cull = pass.state.cull;
        let shaded = &self.shaded;
        self.chunks[..self.active_chunks].par_iter_mut().for_each(|chunk| {
            chunk.set_up.clear();
            let mut emit = |draw: u32, triangle: usize| {
                let [a, b, c] = pass.draws[draw as usize].triangles[triangle];
                let vertices = &shaded[draw as usize];
                let tri = [vertices[a as usize], vertices[b as usize], vertices[c as usize]];
                process_triangle(tri, &volume, viewport, cull, draw, &mut chunk.set_up);
            };
            match (chunk.span, pass.order) {
                (Span::Draw { draw, start, end }, _) => (start..end).for_each(|t| emit(draw, t)),
                (Span::Refs { start, end }, Order::Explicit(refs)) => {
                    refs[start..end].iter().for_each(|r| emit(r.draw, r.triangle as usize));
                }
                (Span::Empty, _) | (Span::Refs { .. }, Order::Submission) => {
                    unreachable!("plan_chunks gives every active chunk a span of this pass")
                }
            }
            chunk.bins.fill(grid, &chunk.set_up.triangles);
        });
    }

    /// Stages 4 and 5: rasterize and shade, writing the framebuffer; returns the number of
    /// fragments shaded.
    fn rasterize<S: Shader<Varyings = V>>(&self, target: &mut Framebuffer, pass: &Pass<'_, S>) -> u64 {
        let chunks = &self.chunks[..self.active_chunks];
        let depth = pass.state.depth;
        let shader = |draw: u32| pass.draws[draw as usize].shader;
        let triangle = |id: u32| {
            let (set_up, i) = (&chunks[(id >> ID_INDEX_BITS) as usize].set_up, (id & ID_INDEX_MASK) as usize);
            (&set_up.triangles[i], &set_up.interpolants[i])
        };
        let background = pass.clear.map(|c| c.color);
        match self.rasterizer {
            Rasterizer::Tiled => target
                .tiles_mut()
                .map(|mut tile| {
                    let index = tile.index;
                    if chunks.iter().all(|c| c.bins.tile(index).is_empty()) {
                        // Nothing to draw: at most a clear, which costs nothing until read.
                        if let Some(clear) = pass.clear {
                            tile.clear_lazily(clear);
                        }
                        return 0;
                    }
                    prepare_tile::<S>(&mut tile, pass.clear);
                    let mut shaded = 0;
                    for (c, chunk) in chunks.iter().enumerate() {
                        for &t in chunk.bins.tile(index) {
                            let (t, rect) = (t as usize, tile.rect);
                            let shadeable = (&chunk.set_up.triangles[t], &chunk.set_up.interpolants[t]);
                            raster::rasterize(shadeable.0, rect, |x, y, e| {
                                let pixel = tile.pixel_mut(x, y);
                                shaded += fragment_op(shader, shadeable, e, (x, y), triangle_id(c, t), depth, pixel);
                            });
                        }
                    }
                    if S::DISCARDS { shaded } else { fragment::shade_tile(&mut tile, triangle, shader, background) }
                })
                .sum(),
            Rasterizer::Reference => {
                target.tiles_mut().for_each(|mut tile| prepare_tile::<S>(&mut tile, pass.clear));
                let mut shaded = 0;
                for (c, chunk) in chunks.iter().enumerate() {
                    for (t, shadeable) in chunk.set_up.triangles.iter().zip(&chunk.set_up.interpolants).enumerate() {
                        raster_ref::rasterize(shadeable.0, |x, y, e| {
                            let pixel = target.pixel_mut(x, y);
                            shaded += fragment_op(shader, shadeable, e, (x, y), triangle_id(c, t), depth, pixel);
                        });
                    }
                }
                if S::DISCARDS {
                    return shaded;
                }
                target.tiles_mut().map(|mut tile| fragment::shade_tile(&mut tile, triangle, shader, background)).sum()
            }
        }
    }
}

/// Bits of a triangle id that index into its chunk; the rest number the chunk.
const ID_INDEX_BITS: u32 = 16;
const ID_INDEX_MASK: u32 = (1 << ID_INDEX_BITS) - 1;

/// The visibility id of triangle `index` of chunk `chunk`. A chunk of [`TRIANGLES_PER_CHUNK`]
/// triangles sets up at most `(MAX_POLYGON − 2)` times as many, well below `2^16`.
fn triangle_id(chunk: usize, index: usize) -> u32 {
    debug_assert!(index <= ID_INDEX_MASK as usize && chunk < (1 << (32 - ID_INDEX_BITS)));
    ((chunk as u32) << ID_INDEX_BITS) | index as u32
}

/// A tile before its triangles: the clear, and no visibility from an earlier pass.
fn prepare_tile<S: Shader>(tile: &mut Tile<'_>, clear: Option<Clear>) {
    match clear {
        // Deferred shading writes every pixel's colour, so only depth needs clearing.
        Some(clear) if S::DISCARDS => tile.clear(clear),
        clear => tile.clear_visibility(clear.map(|c| c.depth)),
    }
}

/// What a covered pixel does: shade now (shaders that may discard) or record visibility;
/// returns the number of fragments shaded.
#[inline]
fn fragment_op<'s, S: Shader + 's>(
    shader: impl Fn(u32) -> &'s S,
    triangle: Shadeable<'_, S::Varyings>,
    e: [i64; 3],
    xy: (u32, u32),
    id: u32,
    depth: DepthMode,
    pixel: PixelMut<'_>,
) -> u64 {
    if S::DISCARDS {
        u64::from(fragment::shade_forward(shader(triangle.1.draw), triangle, e, xy, depth, pixel))
    } else {
        fragment::resolve_visibility(triangle.0, e, id, depth, pixel);
        0
    }
}

/// Triangle processing for one assembled triangle: clip, then set up what survives.
fn process_triangle<V: Varyings>(
    tri: [ClipVertex<V>; 3],
    volume: &ClipVolume,
    viewport: PixelRect,
    cull: CullMode,
    draw: u32,
    out: &mut SetUp<V>,
) {
    match classify(volume, &tri) {
        Classification::Outside => {}
        Classification::Inside => setup_polygon(&tri, viewport, cull, draw, out),
        Classification::Crossing(planes) => {
            if let Some(polygon) = clip_triangle(volume, &tri, planes) {
                setup_polygon(polygon.vertices(), viewport, cull, draw, out);
            }
        }
    }
}
