//! Deferred shading: every pixel's visible triangles shaded once, in SIMD batches.
//!
//! In: a tile whose visibility pass is done (each sample holds the id of the triangle it
//! shows). Out: the tile's colours. MSAA shades each pixel once per triangle its samples
//! show, at the centre, and gives the colour to those samples; SSAA shades every sample.

mod queue;

use glam::Vec3;
use wide::bytemuck::cast;
use wide::i32x4;

use self::queue::{Colors, Kind, Queue, Target};
use super::fragment_at;
use crate::fixed::{SUBPIXEL_ONE, pixel_centre};
use crate::framebuffer::{NO_TRIANGLE, Tile};
use crate::samples::SamplePattern;
use crate::setup::{Edge, Interpolants, TriangleSetup};
use crate::shader::{Shader, Varyings};
use crate::state::Antialias;

/// The mask of the samples whose visibility in `ids` is `id`, four at a time.
#[inline]
fn samples_showing(ids: &[u32], id: u32) -> u32 {
    let mut groups = ids.chunks_exact(ID_LANES);
    let mut mask = 0;
    for (g, group) in groups.by_ref().enumerate() {
        let group = i32x4::from(cast::<[u32; ID_LANES], [i32; ID_LANES]>(group.try_into().expect("a lane group")));
        mask |= (group.simd_eq(i32x4::splat(id as i32)).to_bitmask() as u32) << (ID_LANES * g);
    }
    let done = ids.len() - groups.remainder().len();
    groups.remainder().iter().enumerate().fold(mask, |m, (s, &i)| m | u32::from(i == id) << (done + s))
}

/// Sample ids compared at once: an `i32x4`.
const ID_LANES: usize = 4;

/// Up to this many samples a pixel, a mixed pixel's first two triangles are peeled off the
/// loop over them. With more, pixels showing three or more are common enough that the plain
/// loop measured faster (8×: 1.5 % a frame, one thread).
const PEELED_MAX_SAMPLES: usize = 4;

/// The triangle a run of pixels shows, with what shading each of them needs.
#[derive(Clone, Copy)]
struct Visible<'t, V> {
    id: u32,
    tri: &'t TriangleSetup,
    edges: [Edge; 3],
    attrs: Interpolants<V>,
}

impl<'t, V: Varyings> Visible<'t, V> {
    fn new(id: u32, (tri, attrs): (&'t TriangleSetup, Interpolants<V>)) -> Self {
        Self { id, tri, edges: tri.edges(), attrs }
    }
}

/// Deferred shading of one tile: every sample that shows a triangle gets the colour of that
/// triangle's fragment there; every other sample gets `background`, or keeps its colour when
/// there is none. A multisampled tile shaded per sample (SSAA), or without a background,
/// must be [`Tile::expand`]ed first. `triangle` finds a triangle and its interpolants by visibility id and
/// `shader` a draw's shader. Returns the number of fragments shaded.
pub fn shade_tile<'t, S: Shader + 't>(
    tile: &mut Tile<'_>,
    (triangle, prefetch): (
        impl Fn(u32) -> (&'t TriangleSetup, Interpolants<S::Varyings>),
        Option<impl Fn(u32, Prefetch)>,
    ),
    shader: impl Fn(u32) -> &'t S,
    background: Option<Vec3>,
    (pattern, antialias): (SamplePattern, Antialias),
) -> u64 {
    let queue = Queue::new(shader);
    let mut shading = Shading { triangle, prefetch, recent: [None; RECENT], queue };
    let msaa = antialias == Antialias::Msaa;
    match tile.samples {
        2 if msaa => shading.pixels::<2>(tile, background),
        4 if msaa => shading.pixels::<4>(tile, background),
        8 if msaa => shading.pixels::<8>(tile, background),
        16 if msaa => shading.pixels::<16>(tile, background),
        _ => {
            for (s, offset) in pattern.offsets().enumerate() {
                shading.samples(tile, s, offset.map(i64::from), background);
            }
        }
    }
    shading.queue.shaded
}

/// A link of the chain of loads that finds a triangle's interpolants, to start early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Prefetch {
    /// Where the interpolants are.
    Source,
    /// The mesh triangle's vertex indices.
    Indices,
    /// The vertices.
    Vertices,
}

impl Prefetch {
    /// Nearest first: stage `k` runs `k + 1` rows ahead.
    const STAGES: [Self; 3] = [Self::Vertices, Self::Indices, Self::Source];
}

/// How many looked-up triangles deferred shading keeps (a power of two).
const RECENT: usize = 64;

/// The state of deferred shading across a tile.
struct Shading<'t, V, T, P, D> {
    triangle: T,
    /// Starts the loads of a link of a triangle's chain; `None` when its data stays in cache.
    prefetch: Option<P>,
    /// Triangles shaded lately, each in slot `id mod RECENT`. Neighbouring pixels mostly show
    /// the same triangle, pixels along an edge (with multisampling) the same two, and the
    /// next row the same few as this one: each is looked up about once per tile.
    recent: [Option<Visible<'t, V>>; RECENT],
    queue: Queue<V, D>,
}

impl<'t, S: Shader + 't, T, P, D> Shading<'t, S::Varyings, T, P, D>
where
    T: Fn(u32) -> (&'t TriangleSetup, Interpolants<S::Varyings>),
    P: Fn(u32, Prefetch),
    D: Fn(u32) -> &'t S,
{
    /// Sample `s` of every pixel, shaded at its own position `offset` from the centre.
    fn samples(&mut self, tile: &mut Tile<'_>, s: usize, offset: [i64; 2], background: Option<Vec3>) {
        let (rect, size, samples) = (tile.rect, tile.size as usize, tile.samples);
        let plane = s * tile.plane_len();
        let mut colors = Colors::<1> { color: tile.color, plane: 0, uniform: &mut [] };
        let width = (rect.x1 - rect.x0) as usize;
        for y in rect.y0..rect.y1 {
            let row = (y - rect.y0) as usize * size;
            self.prefetch_rows(&tile.visibility[s..], (row, size, width), samples);
            let ids = &tile.visibility[row * samples + s..][..(width - 1) * samples + 1];
            let mut dx = 0;
            while dx < width {
                let id = ids[dx * samples];
                let run = run_from(dx, width, |i| ids[i * samples] == id);
                let target = ((plane + row + dx) as u32, 1 << s);
                self.shade_run((id, run), ((rect.x0 + dx as u32, y), offset), target, background, &mut colors);
                dx += run;
            }
        }
        self.queue.flush(&mut colors);
    }

    /// Every pixel of a multisampled tile, shaded once at its centre for each triangle its
    /// samples show.
    fn pixels<const N: usize>(&mut self, tile: &mut Tile<'_>, background: Option<Vec3>) {
        debug_assert_eq!(tile.samples, N);
        let (rect, size) = (tile.rect, tile.size as usize);
        let all = Colors::<N>::ALL;
        let plane = tile.plane_len();
        let mut colors = Colors::<N> { color: tile.color, plane, uniform: tile.uniform };
        let visibility = &*tile.visibility;
        let width = (rect.x1 - rect.x0) as usize;
        for y in rect.y0..rect.y1 {
            let row = (y - rect.y0) as usize * size;
            self.prefetch_rows(visibility, (row, size, width), N);
            let (pixels, _) = visibility[row * N..][..width * N].as_chunks::<N>();
            let mut dx = 0;
            while dx < width {
                let (ids, x, offset) = (&pixels[dx], rect.x0 + dx as u32, (row + dx) as u32);
                // Mostly one triangle (or none) in all samples, and in a run of pixels.
                let id = ids[0];
                if samples_showing(ids, id) != all {
                    self.shade_mixed(ids, (x, y), offset, background, &mut colors);
                    dx += 1;
                    continue;
                }
                let run = run_from(dx, width, |i| samples_showing(&pixels[i], id) == all);
                self.shade_run((id, run), ((x, y), [0, 0]), (offset, all), background, &mut colors);
                dx += run;
            }
        }
        self.queue.flush(&mut colors);
    }

    /// Starts loading the triangles that the rows `k + 1` below the pixel row at `row` show,
    /// one more link of their chains for each nearer row `k`, so that a triangle's
    /// interpolants are in cache when its first pixel is shaded: on a big mesh each visible
    /// triangle covers a pixel or two, and its vertices are far apart in memory. `ids` holds
    /// a visibility id every `stride` entries; rows are `size` pixels apart, `width` long.
    #[inline(always)]
    fn prefetch_rows(&self, ids: &[u32], (row, size, width): (usize, usize, usize), stride: usize) {
        let Some(prefetch) = &self.prefetch else { return };
        for (k, stage) in Prefetch::STAGES.into_iter().enumerate() {
            let start = (row + (k + 1) * size) * stride;
            let Some(ahead) = ids.get(start..start + width * stride) else { continue };
            let mut last = NO_TRIANGLE;
            for &id in ahead.iter().step_by(stride) {
                if id != last && id != NO_TRIANGLE {
                    prefetch(id, stage);
                }
                last = id;
            }
        }
    }

    /// Shades the samples `target` of the `len` pixels of a row from `xy` (each sample at
    /// `offset` from its pixel's centre) with triangle `id`, or fills them with `background`.
    #[inline(always)]
    fn shade_run<const N: usize>(
        &mut self,
        (id, len): (u32, usize),
        (xy, offset): ((u32, u32), [i64; 2]),
        target: Target,
        background: Option<Vec3>,
        colors: &mut Colors<'_, N>,
    ) {
        if id != NO_TRIANGLE {
            let at = [pixel_centre(i64::from(xy.0)) + offset[0], pixel_centre(i64::from(xy.1)) + offset[1]];
            self.push(id, (at, len as u32), xy, (target, Kind::Whole), colors);
        } else if let Some(b) = background {
            let first = target.0 as usize;
            colors.fill(first..first + len, b);
        }
    }

    /// Shades the samples `target` of pixel `xy` with triangle `id`, or `background`.
    #[inline(always)]
    fn shade<const N: usize>(
        &mut self,
        (id, xy): (u32, (u32, u32)),
        target: (Target, Kind),
        background: Option<Vec3>,
        colors: &mut Colors<'_, N>,
    ) {
        if id != NO_TRIANGLE {
            let centre = [pixel_centre(i64::from(xy.0)), pixel_centre(i64::from(xy.1))];
            self.push(id, (centre, 1), xy, target, colors);
        } else if let Some(background) = background {
            colors.write(target.0, background, target.1);
        }
    }

    /// A pixel whose samples show several triangles (the background counts as one): each is
    /// shaded once, for the samples that show it. Inlined into the row loop: a call per pixel
    /// on an edge, with the state it saves and restores, cost 2 % of a 4× frame (one thread,
    /// measured).
    #[inline(always)]
    fn shade_mixed<const N: usize>(
        &mut self,
        ids: &[u32; N],
        xy: (u32, u32),
        offset: u32,
        background: Option<Vec3>,
        colors: &mut Colors<'_, N>,
    ) {
        debug_assert_ne!(samples_showing(ids, ids[0]), Colors::<N>::ALL, "a pixel showing one id");
        let mut todo = Colors::<N>::ALL;
        let pixel = (ids, xy, offset);
        if N > PEELED_MAX_SAMPLES {
            while todo != 0 {
                self.shade_next(&mut todo, pixel, background, colors);
            }
            return;
        }
        // Nearly every such pixel shows two triangles (or one and the background), and it
        // shows at least two: those are shaded without a loop, whose exit a predictor
        // misses on about every pixel (cachegrind's branch model: 19 k a 4× frame).
        self.shade_next(&mut todo, pixel, background, colors);
        self.shade_next(&mut todo, pixel, background, colors);
        if todo != 0 {
            self.shade_mixed_rest(todo, pixel, background, colors);
        }
    }

    /// [`Self::shade_mixed`]'s third triangle and on, out of line: a third inlined copy of
    /// the shading code made the compiler put the batches' colour writes out of line (3.0 M
    /// instructions more a 4× frame).
    #[cold]
    #[inline(never)]
    fn shade_mixed_rest<const N: usize>(
        &mut self,
        mut todo: u32,
        pixel: (&[u32; N], (u32, u32), u32),
        background: Option<Vec3>,
        colors: &mut Colors<'_, N>,
    ) {
        while todo != 0 {
            self.shade_next(&mut todo, pixel, background, colors);
        }
    }

    /// Shades the samples of the pixel at `offset` that show the triangle (or background) of
    /// the first sample in `todo`, and takes them out of it.
    #[inline(always)]
    fn shade_next<const N: usize>(
        &mut self,
        todo: &mut u32,
        (ids, xy, offset): (&[u32; N], (u32, u32), u32),
        background: Option<Vec3>,
        colors: &mut Colors<'_, N>,
    ) {
        let id = ids[todo.trailing_zeros() as usize];
        let mask = samples_showing(ids, id);
        *todo &= !mask;
        self.shade((id, xy), ((offset, mask), Kind::Part), background, colors);
    }

    /// Queues the fragments of triangle `id` for the `len` pixels of a row from `xy`, the first
    /// at sub-pixel point `at`, for the samples `target` of each (the offsets follow on).
    /// Edge values step by `dx` from pixel to pixel: exact integers, as if evaluated anew.
    #[inline(always)]
    fn push<const N: usize>(
        &mut self,
        id: u32,
        (at, len): ([i64; 2], u32),
        xy: (u32, u32),
        target: (Target, Kind),
        colors: &mut Colors<'_, N>,
    ) {
        let v = look_up(&mut self.recent, &self.triangle, id);
        let mut e = v.edges.map(|edge| edge.at(at[0], at[1]));
        let step = v.edges.map(|edge| edge.dx * SUBPIXEL_ONE);
        let ((offset, mask), kind) = target;
        let fragment = |e, x| fragment_at::<S>((v.tri, &v.attrs), e, (x, xy.1), mask);
        // The draw, and so the batch, are the run's: worked out once.
        let (batch, shader) = self.queue.batch(v.attrs.draw, kind, || fragment(e, xy.0), colors);
        let mut shaded = 0;
        for i in 0..len {
            shaded += batch.push((fragment(e, xy.0 + i), (offset + i, mask)), shader, colors, kind);
            e = [e[0] + step[0], e[1] + step[1], e[2] + step[2]];
        }
        self.queue.shaded += shaded;
    }
}

/// The length of the run of a row's pixels `start..width` that begins at `start` and goes
/// on while `same(pixel)`.
#[inline(always)]
fn run_from(start: usize, width: usize, same: impl Fn(usize) -> bool) -> usize {
    (start + 1..width).find(|&i| !same(i)).unwrap_or(width) - start
}

/// Triangle `id`, from its slot of the `recent` ones unless that holds another.
#[inline(always)]
fn look_up<'r, 't, V: Varyings>(
    recent: &'r mut [Option<Visible<'t, V>>; RECENT],
    triangle: &impl Fn(u32) -> (&'t TriangleSetup, Interpolants<V>),
    id: u32,
) -> &'r Visible<'t, V> {
    let slot = &mut recent[id as usize % RECENT];
    if slot.as_ref().is_none_or(|v| v.id != id) {
        *slot = Some(Visible::new(id, triangle(id)));
    }
    slot.as_ref().expect("just looked up")
}
