//! The draw call: a render pass, run through the stages in pipeline order.
//!
//! ```text
//! vertex::process    Draw.vertices            → ShadedVertices  (per vertex, parallel)
//! assemble           [u32; 3] indices         → [ScreenVertex; 3], or [ClipVertex; 3]
//! clip               [ClipVertex; 3]          → Polygon          (only where a vertex is outside)
//! setup              screen vertices, Polygon → SetUp            (cull, snap, edges, Source)
//! bin                TriangleSetup            → Bins             (per chunk)
//! raster + fragment  Bins                     → Framebuffer tiles (per tile, parallel)
//! ```
//!
//! Work is split into chunks of triangles and tiles of pixels; chunks are concatenated in
//! order and each tile walks them in order, so every pixel sees its fragments in drawing
//! order whatever the thread count or tile size.

use std::time::Instant;

use prefetch_index::prefetch_index;
use rayon::prelude::*;

use crate::Error;
use crate::bin::{Bins, TileGrid};
use crate::clip::{Classification, ClipVolume, classify, clip_triangle};
use crate::framebuffer::{Framebuffer, MAX_TRIANGLE_ID, MIN_TRIANGLE_ID, NO_TRIANGLE, Tile};
pub use crate::pass::{Draw, Order, Pass, PassStats, SharedPositions, TriangleRef, VertexBuffer};
use crate::samples::Viewport;
use crate::setup::{SetUp, setup_mesh_triangle, setup_polygon};
use crate::shader::{ClipVertex, Shader, Varyings};
use crate::state::{Antialias, Clear, CullMode};
use crate::vertex::{Screen, ShadedVertices};
use crate::{fragment, raster, raster_ref, vertex};

mod interpolants;

use interpolants::{PREFETCH_MIN_TRIANGLES, gather_interpolants, prefetch_interpolants, shaded};

/// Most triangles per unit of parallel triangle processing. Every tile walks every chunk's
/// bins, so big meshes want few chunks.
const TRIANGLES_PER_CHUNK: usize = 2048;

/// Fewest triangles per chunk, and the number of chunks a smaller draw is cut into so that
/// it still spreads over the threads. (Chunking never changes the image: chunks are
/// concatenated in order.)
const MIN_TRIANGLES_PER_CHUNK: usize = 256;
const MIN_CHUNKS_PER_DRAW: usize = 8;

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

/// The chunks of a draw (or an explicit order) of `len` triangles, as ranges.
fn split(len: usize) -> impl Iterator<Item = (usize, usize)> {
    let size = len.div_ceil(MIN_CHUNKS_PER_DRAW).clamp(MIN_TRIANGLES_PER_CHUNK, TRIANGLES_PER_CHUNK);
    (0..len).step_by(size).map(move |s| (s, (s + size).min(len)))
}

/// The spans [`Pipeline::run`] cuts `pass`'s triangle stream into, in order.
fn spans<'p, S: Shader>(pass: &'p Pass<'_, S>) -> impl Iterator<Item = Span> + 'p {
    let (draws, refs) = match pass.order {
        Order::Submission => (pass.draws, 0),
        Order::Explicit(refs) => (&[][..], refs.len()),
    };
    let draws = draws.iter().enumerate().flat_map(|(draw, d)| {
        split(d.triangles.len()).map(move |(start, end)| Span::Draw { draw: draw as u32, start, end })
    });
    draws.chain(split(refs).map(|(start, end)| Span::Refs { start, end }))
}

/// The chunks [`Pipeline::run`] cuts `pass` into.
pub(crate) fn chunk_count<S: Shader>(pass: &Pass<'_, S>) -> usize {
    spans(pass).count()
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
    shaded: Vec<ShadedVertices<V>>,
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
    /// [`Error::TriangleRef`] if an explicit order names a triangle the draws do not have,
    /// [`Error::PassTooLarge`] if it resolves visibility (its shader does not discard and its
    /// depth test is not `EQUAL`) and its triangles take more than [`MAX_CHUNKS`] chunks.
    pub fn run<S: Shader<Varyings = V>>(
        &mut self,
        target: &mut Framebuffer,
        pass: &Pass<'_, S>,
    ) -> Result<PassStats, Error> {
        pass.validate()?;
        let mut stats = PassStats::default();
        let start = Instant::now();
        let viewport = Viewport::new(target.rect(), target.sample_pattern());
        let screen = (&ClipVolume::new(target.width(), target.height()), viewport);
        self.process_vertices(pass, screen);
        let vertices_done = Instant::now();
        self.plan_chunks(pass);
        self.process_triangles(pass, screen, TileGrid::of(target));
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
        stats.set_up = self.set_up_count();
        stats.binned = self.chunks[..self.active_chunks].iter().map(|c| c.bins.len()).sum();
    }

    /// Triangles set up in the pass just run, over all chunks.
    fn set_up_count(&self) -> usize {
        self.chunks[..self.active_chunks].iter().map(|c| c.set_up.len()).sum()
    }

    /// Stage 1: shade and project every vertex of every draw once.
    fn process_vertices<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>, screen: Screen<'_>) {
        if self.shaded.len() < pass.draws.len() {
            self.shaded.resize_with(pass.draws.len(), ShadedVertices::default);
        }
        for (draw, out) in pass.draws.iter().zip(&mut self.shaded) {
            if vertex::worth_storing(draw.vertices.len(), draw.triangles.len()) {
                vertex::process(draw.shader, draw.vertices, screen, out);
            }
            if let Some(shared) = draw.shared {
                vertex::process_shared(draw.shader, draw.vertices, shared, screen, out);
            }
        }
    }

    /// Cuts the pass's triangle stream into chunks, in order.
    fn plan_chunks<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>) {
        let mut used = 0;
        for span in spans(pass) {
            if self.chunks.len() == used {
                self.chunks.push(Chunk::default());
            }
            self.chunks[used].span = span;
            used += 1;
        }
        self.active_chunks = used;
    }

    /// Stages 2 and 3: assemble, clip, set up and bin every triangle, chunks in parallel.
    fn process_triangles<S: Shader<Varyings = V>>(&mut self, pass: &Pass<'_, S>, screen: Screen<'_>, grid: TileGrid) {
        let cull = pass.state.cull;
        let stored = &self.shaded;
        let shaded = |draw: u32| shaded(pass, stored, draw);
        self.chunks[..self.active_chunks].par_iter_mut().for_each(|chunk| {
            chunk.set_up.clear();
            let mut emit = |draw: u32, triangle: usize| {
                // Explicit triples rather than `array::map`, which does not always inline.
                let [a, b, c] = pass.draws[draw as usize].triangles[triangle].map(|i| i as usize);
                let vertices = shaded(draw);
                let s = vertices.screen_triangle(triangle, [a, b, c], screen);
                if s[0].code | s[1].code | s[2].code == 0 {
                    setup_mesh_triangle(s, screen.1, cull, (draw, triangle as u32), &mut chunk.set_up);
                } else {
                    let tri = [vertices.clip(a), vertices.clip(b), vertices.clip(c)];
                    clip_and_set_up(tri, screen, cull, draw, &mut chunk.set_up);
                }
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
        let interpolants =
            |set_up: &SetUp<V>, t: usize| gather_interpolants(pass, |d| shaded(pass, &self.shaded, d), set_up, t);
        let triangle = |id: u32| {
            let (c, i) = chunk_and_index(id);
            let set_up = &chunks[c].set_up;
            (&set_up.triangles[i], interpolants(set_up, i))
        };
        let prefetching = self.set_up_count() >= PREFETCH_MIN_TRIANGLES;
        let prefetch = |id: u32, stage| {
            let (c, t) = chunk_and_index(id);
            if let Some(chunk) = chunks.get(c) {
                prefetch_interpolants(pass, |d| shaded(pass, &self.shaded, d), &chunk.set_up, (t, stage));
            }
        };
        let prefetch = prefetching.then_some(prefetch);
        // A forward pass needs each triangle's interpolants as it is drawn; the others only
        // record visibility, and gather them for the triangles a pixel shows.
        let forward_shading = pass.shades_forward();
        let forward = |set_up: &SetUp<V>, t: usize| forward_shading.then(|| interpolants(set_up, t));
        let background = pass.clear.map(|c| c.color);
        let sampling = (target.sample_pattern(), pass.state.antialias);
        let pattern = sampling.0;
        match self.rasterizer {
            Rasterizer::Tiled => target
                .tiles_mut()
                .with_max_len(TILES_PER_TASK)
                .map(|mut tile| {
                    let index = tile.index;
                    if chunks.iter().all(|c| c.bins.tile(index).is_empty()) {
                        // Nothing to draw: at most a clear, which costs nothing until read.
                        if let Some(clear) = pass.clear {
                            tile.clear_lazily(clear);
                        }
                        return 0;
                    }
                    prepare_tile(&mut tile, pass.clear, pass.state.antialias, forward_shading);
                    let mut shaded = 0;
                    for (c, chunk) in chunks.iter().enumerate() {
                        let bin = chunk.bins.tile(index);
                        for (k, &t) in bin.iter().enumerate() {
                            // A tile's triangles are scattered through its chunk's set-up:
                            // ask for the next ones' while this one is drawn.
                            if let Some(&ahead) = bin.get(k + PREFETCH_AHEAD) {
                                prefetch_index(&chunk.set_up.triangles, ahead as usize);
                            }
                            let t = t as usize;
                            let tri = &chunk.set_up.triangles[t];
                            let Some(attrs) = forward(&chunk.set_up, t) else {
                                raster::resolve_sample_visibility(tri, triangle_id(c, t), depth, pattern, &mut tile);
                                continue;
                            };
                            shaded +=
                                fragment::shade_triangle(shader(attrs.draw), (tri, &attrs), sampling, depth, &mut tile);
                        }
                    }
                    if forward_shading {
                        return shaded;
                    }
                    fragment::shade_tile(&mut tile, (triangle, prefetch), shader, background, sampling)
                })
                .sum(),
            Rasterizer::Reference => {
                let antialias = pass.state.antialias;
                // The oracle shades sample by sample; with MSAA at the pixel centre, which
                // gives each sample the colour of the pixel's one shader run.
                let centred = target.samples() > 1 && antialias == Antialias::Msaa;
                target.tiles_mut().for_each(|mut tile| prepare_tile(&mut tile, pass.clear, antialias, forward_shading));
                let (mut shaded, image) = (0, target.rect());
                for (c, chunk) in chunks.iter().enumerate() {
                    for (t, tri) in chunk.set_up.triangles.iter().enumerate() {
                        let attrs = forward(&chunk.set_up, t);
                        // A forward pass numbers no triangles (it may have more chunks than ids).
                        let id = if attrs.is_some() { NO_TRIANGLE } else { triangle_id(c, t) };
                        let forward = attrs.as_ref().map(|a| (shader(a.draw), a));
                        for (s, offset) in pattern.offsets().enumerate() {
                            raster_ref::rasterize_sample(tri, offset, image, |x, y, e| {
                                let sample = target.sample_mut(x, y, s);
                                shaded +=
                                    fragment::fragment_op(forward, tri, id, ((x, y), e, s), (depth, centred), sample);
                            });
                        }
                    }
                }
                if forward_shading {
                    return shaded;
                }
                target
                    .tiles_mut()
                    .map(|mut tile| fragment::shade_tile(&mut tile, (triangle, prefetch), shader, background, sampling))
                    .sum()
            }
        }
    }
}

/// Tiles per parallel task: one. A tile's cost ranges from nothing (empty) to a few hundred
/// microseconds (covered, multisampled), and a task costs about a microsecond, so the
/// threads split the work at the finest grain and none is left alone with a run of
/// expensive tiles at the end (measured at 2 threads: cow −5 %, bunny 1080p −10 %).
const TILES_PER_TASK: usize = 1;

/// How many triangles of a bin ahead the rasterizer prefetches.
const PREFETCH_AHEAD: usize = 4;

/// Bits of a triangle id that index into its chunk; the rest number the chunk.
const ID_INDEX_BITS: u32 = 16;
const ID_INDEX_MASK: u32 = (1 << ID_INDEX_BITS) - 1;

/// The most chunks a pass that resolves visibility can have, so that ids stay at most
/// [`MAX_TRIANGLE_ID`]: 32,512 draws of up to 256 triangles (a draw takes 1 chunk, up to 8
/// below 16,384 triangles, then one per 2,048), or 66 million triangles in large draws. A pass
/// shaded forward (a shader that may discard, an `EQUAL` depth test) numbers no triangles and
/// may have more.
pub const MAX_CHUNKS: usize = ((MAX_TRIANGLE_ID - MIN_TRIANGLE_ID) >> ID_INDEX_BITS) as usize + 1;

/// The visibility id of triangle `index` of chunk `chunk`, growing in drawing order from
/// [`MIN_TRIANGLE_ID`] (whose index bits are 0). A chunk of [`TRIANGLES_PER_CHUNK`] triangles
/// sets up at most `(MAX_POLYGON − 2)` times as many, well below `2^16`.
fn triangle_id(chunk: usize, index: usize) -> u32 {
    debug_assert!(index <= ID_INDEX_MASK as usize && chunk < MAX_CHUNKS);
    MIN_TRIANGLE_ID + ((chunk as u32) << ID_INDEX_BITS | index as u32)
}

/// The chunk and the index in it of the triangle with visibility id `id`.
fn chunk_and_index(id: u32) -> (usize, usize) {
    debug_assert_ne!(id, NO_TRIANGLE);
    let n = id.wrapping_sub(MIN_TRIANGLE_ID);
    ((n >> ID_INDEX_BITS) as usize, (n & ID_INDEX_MASK) as usize)
}

/// A tile before its triangles: the clear, and no visibility from an earlier pass; `forward`
/// when fragments are shaded as they arrive.
fn prepare_tile(tile: &mut Tile<'_>, clear: Option<Clear>, antialias: Antialias, forward: bool) {
    match clear {
        // Deferred shading writes every pixel's colour, so only depth needs clearing.
        Some(clear) if forward => tile.clear(clear),
        clear => tile.clear_visibility(clear.map(|c| c.depth)),
    }
    // Only multisampled deferred shading over a clear writes every sample of every pixel;
    // otherwise samples that keep their colour, or get one of their own, need it stored.
    if forward || antialias == Antialias::Ssaa || clear.is_none() {
        tile.expand();
    }
}

/// Triangle processing for a triangle with a vertex outside the clip volume (or without a
/// window position): clip, then set up what survives. Public so that tests check the
/// pipeline's own sequence of the two stages.
pub fn clip_and_set_up<V: Varyings>(
    tri: [ClipVertex<V>; 3],
    (volume, viewport): Screen<'_>,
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
