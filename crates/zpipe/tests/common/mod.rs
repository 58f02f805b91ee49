//! Helpers shared by the integration tests: test shaders, passes built from clip-space
//! triangles, coordinate conversions, framebuffer comparisons and a seeded random generator.

// Every test crate compiles this module but uses only some of its helpers.
#![allow(dead_code)]

use std::sync::atomic::{AtomicU32, Ordering};

use glam::{Vec2, Vec3, Vec4};
use proptest::prelude::*;
use zpipe::{
    Clear, ClipVertex, CullMode, Draw, Flat, Fragment, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer,
    Shader, VertexBuffer,
};

/// Every tile size the tests try.
pub const TILE_SIZES: [u32; 5] = [8, 16, 32, 64, 128];

/// Every cull mode.
pub const CULL_MODES: [CullMode; 3] = [CullMode::None, CullMode::Back, CullMode::Front];

/// Both rasterizers.
pub const RASTERIZERS: [Rasterizer; 2] = [Rasterizer::Tiled, Rasterizer::Reference];

/// A triangle in homogeneous clip space, vertices in drawing order.
pub type ClipTriangle = [Vec4; 3];

/// The clip-space position (z = 0, w = 1) of raster point `(x, y)` in pixels (y down) of a
/// `width × height` viewport: the inverse of the viewport transform.
pub fn at_raster(x: f32, y: f32, width: u32, height: u32) -> Vec4 {
    Vec4::new(2.0 * x / width as f32 - 1.0, 1.0 - 2.0 * y / height as f32, 0.0, 1.0)
}

/// The clip-space triangle whose vertices sit at the given raster points.
pub fn raster_triangle(points: [[f32; 2]; 3], width: u32, height: u32) -> ClipTriangle {
    points.map(|[x, y]| at_raster(x, y, width, height))
}

/// Values of every magnitude `10^e` for `e` in `exponents`, of either sign.
pub fn any_magnitude(exponents: std::ops::Range<f32>) -> impl Strategy<Value = f32> {
    (any::<bool>(), exponents).prop_map(|(negative, e)| if negative { -10f32.powf(e) } else { 10f32.powf(e) })
}

/// Varyings that make every fragment tell which triangle it came from and where in it it lies:
/// the triangle's id, and the perspective-correct barycentrics of vertices 0 and 1.
pub type Tag = (Flat<f32>, Vec2);

/// Passes clip-space vertices through and colours each fragment `(±id, b0, b1)`, the id
/// negated on back faces, so any difference in coverage, facing or interpolation shows in
/// the colour.
#[derive(Clone, Copy, Debug, Default)]
pub struct TagShader;

impl Shader for TagShader {
    type Vertex = ClipVertex<Tag>;
    type Varyings = Tag;

    fn vertex(&self, vertex: &ClipVertex<Tag>) -> ClipVertex<Tag> {
        *vertex
    }

    fn fragment(&self, fragment: &Fragment<Tag>) -> Option<Vec3> {
        let (Flat(id), b) = fragment.varyings;
        let id = if fragment.front_facing { id } else { -id };
        Some(Vec3::new(id, b.x, b.y))
    }
}

/// Background of [`render_tagged`]: no fragment of [`TagShader`] has id 0.
pub const TAG_CLEAR: Clear = Clear { color: Vec3::new(0.0, -1.0, -1.0), depth: 1.0 };

/// One vertex per triangle corner, triangle `i` tagged with id `i + 1`.
pub fn tagged_buffer(triangles: &[ClipTriangle]) -> VertexBuffer<ClipVertex<Tag>> {
    const CORNERS: [Vec2; 3] = [Vec2::X, Vec2::Y, Vec2::ZERO];
    let vertices = triangles
        .iter()
        .enumerate()
        .flat_map(|(i, tri)| {
            let id = (i + 1) as f32;
            (0..3).map(move |k| ClipVertex { position: tri[k], varyings: (Flat(id), CORNERS[k]) })
        })
        .collect();
    let indices = (0..triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    VertexBuffer::new(vertices, indices).expect("indices are built from the vertex count")
}

/// Draws `triangles` with [`TagShader`] into a fresh `width × height` framebuffer cleared to
/// [`TAG_CLEAR`].
pub fn render_tagged(
    triangles: &[ClipTriangle],
    size: (u32, u32),
    tile_size: u32,
    rasterizer: Rasterizer,
    state: RasterState,
) -> Framebuffer {
    draw_tagged(&mut Pipeline::new(rasterizer), triangles, size, tile_size, state)
}

/// As [`render_tagged`], with `samples` samples per pixel.
pub fn render_tagged_samples(
    triangles: &[ClipTriangle],
    (width, height): (u32, u32),
    (tile_size, samples): (u32, u32),
    rasterizer: Rasterizer,
    state: RasterState,
) -> Framebuffer {
    let mut framebuffer = Framebuffer::multisampled(width, height, tile_size, samples).expect("a valid framebuffer");
    draw_tagged_into(&mut Pipeline::new(rasterizer), triangles, &mut framebuffer, state);
    framebuffer
}

/// Draws `triangles` with [`TagShader`] into `framebuffer`, cleared to [`TAG_CLEAR`] first.
pub fn draw_tagged_into(
    pipeline: &mut Pipeline<Tag>,
    triangles: &[ClipTriangle],
    framebuffer: &mut Framebuffer,
    state: RasterState,
) {
    let buffer = tagged_buffer(triangles);
    let draws = [Draw::new(&TagShader, &buffer)];
    let pass = Pass { draws: &draws, order: Order::Submission, state, clear: Some(TAG_CLEAR) };
    pipeline.run(framebuffer, &pass).expect("submission order names only existing triangles");
}

/// Which samples of a `width × height` image with `samples` samples per pixel each
/// triangle covers, summed: index `(y · width + x) · samples + s`. Each triangle is drawn
/// on its own, so a sample covered twice counts 2.
pub fn sample_coverage_counts(
    triangles: &[ClipTriangle],
    (width, height): (u32, u32),
    (tile_size, samples): (u32, u32),
    rasterizer: Rasterizer,
) -> Vec<u32> {
    let mut counts = vec![0; (width * height * samples) as usize];
    for triangle in triangles {
        let fb = render_tagged_samples(&[*triangle], (width, height), (tile_size, samples), rasterizer, Z_ALWAYS);
        for (i, count) in counts.iter_mut().enumerate() {
            let (pixel, s) = (i as u32 / samples, i % samples as usize);
            *count += u32::from(fb.sample_color(pixel % width, pixel / width, s) != TAG_CLEAR.color);
        }
    }
    counts
}

/// Every fragment kept: no test, no culling.
const Z_ALWAYS: RasterState = RasterState::PAINTER;

/// As [`render_tagged`], with a given pipeline (which may have drawn other passes before).
pub fn draw_tagged(
    pipeline: &mut Pipeline<Tag>,
    triangles: &[ClipTriangle],
    (width, height): (u32, u32),
    tile_size: u32,
    state: RasterState,
) -> Framebuffer {
    let mut framebuffer = Framebuffer::with_tile_size(width, height, tile_size).expect("valid image and tile size");
    draw_tagged_into(pipeline, triangles, &mut framebuffer, state);
    framebuffer
}

/// The bits of every colour channel and the depth of every sample of pixel `(x, y)`.
fn pixel_bits(framebuffer: &Framebuffer, x: u32, y: u32) -> Vec<[u32; 4]> {
    let sample = |s| {
        let c = framebuffer.sample_color(x, y, s);
        [c.x.to_bits(), c.y.to_bits(), c.z.to_bits(), framebuffer.sample_depth(x, y, s).to_bits()]
    };
    (0..framebuffer.samples()).map(sample).collect()
}

/// Where two framebuffers of the same size differ in any bit of colour or depth of any
/// sample: the number of differing pixels and a description of the first one, or `None` if
/// they are identical.
pub fn bit_difference(a: &Framebuffer, b: &Framebuffer) -> Option<String> {
    assert_eq!((a.width(), a.height()), (b.width(), b.height()), "framebuffer sizes differ");
    assert_eq!(a.samples(), b.samples(), "sample counts differ");
    let mut differing = (0..a.height()).flat_map(|y| (0..a.width()).map(move |x| (x, y))).filter(|&(x, y)| {
        let (pa, pb) = (pixel_bits(a, x, y), pixel_bits(b, x, y));
        pa != pb
    });
    let (x, y) = differing.next()?;
    Some(format!(
        "{} pixel(s) differ; first at ({x}, {y}): colour {:?} depth {} vs colour {:?} depth {}",
        1 + differing.count(),
        a.color(x, y),
        a.depth(x, y),
        b.color(x, y),
        b.depth(x, y),
    ))
}

/// Colours every fragment white, deferred or forward (`DISCARDS`).
pub struct White<const DISCARDS: bool>;

impl<const D: bool> Shader for White<D> {
    type Vertex = Vec4;
    type Varyings = ();
    const DISCARDS: bool = D;

    fn vertex(&self, position: &Vec4) -> ClipVertex<()> {
        ClipVertex { position: *position, varyings: () }
    }

    fn fragment(&self, _: &Fragment<()>) -> Option<Vec3> {
        Some(Vec3::ONE)
    }
}

/// Counts the samples shaded at every pixel, each run of the shader counting the samples in
/// its coverage (the depth test must be off for this to count coverage). Fragments outside
/// the image are counted separately: there must be none.
#[derive(Debug)]
pub struct CoverageCounter {
    width: u32,
    height: u32,
    hits: Vec<AtomicU32>,
    outside: AtomicU32,
}

impl CoverageCounter {
    /// A counter for a `width × height` image, all counts zero.
    pub fn new(width: u32, height: u32) -> Self {
        let hits = (0..width * height).map(|_| AtomicU32::new(0)).collect();
        Self { width, height, hits, outside: AtomicU32::new(0) }
    }

    /// The counts, row-major with row 0 at the top.
    pub fn hits(&self) -> Vec<u32> {
        self.hits.iter().map(|h| h.load(Ordering::Relaxed)).collect()
    }

    /// Fragments whose pixel lies outside the image.
    pub fn outside(&self) -> u32 {
        self.outside.load(Ordering::Relaxed)
    }
}

impl Shader for CoverageCounter {
    type Vertex = Vec4;
    type Varyings = ();

    fn vertex(&self, position: &Vec4) -> ClipVertex<()> {
        ClipVertex { position: *position, varyings: () }
    }

    fn fragment(&self, fragment: &Fragment<()>) -> Option<Vec3> {
        if fragment.x < self.width && fragment.y < self.height {
            // One shader run colours the samples in its coverage: count those.
            let samples = fragment.coverage.count_ones();
            self.hits[(fragment.y * self.width + fragment.x) as usize].fetch_add(samples, Ordering::Relaxed);
        } else {
            self.outside.fetch_add(1, Ordering::Relaxed);
        }
        Some(Vec3::ONE)
    }
}

/// How many fragments each pixel of a `width × height` image receives from `triangles`,
/// drawn with the depth test off so that every covered pixel centre is shaded.
///
/// # Panics
/// If any fragment lands outside the image.
pub fn coverage_counts(
    triangles: &[ClipTriangle],
    size: (u32, u32),
    tile_size: u32,
    rasterizer: Rasterizer,
    cull: CullMode,
) -> Vec<u32> {
    sample_counts(triangles, size, (tile_size, 1), rasterizer, cull)
}

/// As [`coverage_counts`] with `samples` samples per pixel: a shader that may discard runs
/// once per covered sample, so each pixel counts the samples its triangles cover.
pub fn sample_counts(
    triangles: &[ClipTriangle],
    (width, height): (u32, u32),
    (tile_size, samples): (u32, u32),
    rasterizer: Rasterizer,
    cull: CullMode,
) -> Vec<u32> {
    let counter = CoverageCounter::new(width, height);
    let vertices = triangles.iter().flatten().copied().collect();
    let indices = (0..triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    let buffer = VertexBuffer::new(vertices, indices).expect("indices are built from the vertex count");
    let draws = [Draw::new(&counter, &buffer)];
    let pass =
        Pass { draws: &draws, order: Order::Submission, state: RasterState::PAINTER.with_cull(cull), clear: None };
    let mut framebuffer = Framebuffer::multisampled(width, height, tile_size, samples).expect("a valid framebuffer");
    Pipeline::new(rasterizer).run(&mut framebuffer, &pass).expect("submission order names only existing triangles");
    assert_eq!(counter.outside(), 0, "fragments outside the {width}×{height} image");
    counter.hits()
}

/// A coverage mask as text, one line per row, `#` for pixels covered once, `.` for none, and
/// the count itself for more — for readable assertion messages.
pub fn mask_text(hits: &[u32], width: u32) -> String {
    hits.chunks(width as usize)
        .map(|row| {
            row.iter()
                .map(|&n| match n {
                    0 => '.',
                    1 => '#',
                    n => char::from_digit(n.min(9), 10).expect("a digit"),
                })
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// SplitMix64: a tiny seeded generator, so scene-building tests are reproducible without
/// depending on a particular version of a random-number crate.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform value in `[lo, hi)`.
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let unit = (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32;
        lo + (hi - lo) * unit
    }

    /// A point uniform in the box `[lo, hi)³`.
    pub fn point(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
}
