//! Stage 5, fragment processing: depth test, fragment shader, framebuffer write.
//!
//! In: covered pixels (their edge values) of set-up triangles. Out: the framebuffer's depth,
//! visibility and colour. Both rasterizers feed these functions, so they can differ only in
//! coverage — which the tests compare bit for bit.
//!
//! Shaders that never discard ([`Shader::DISCARDS`] is false, as for every built-in one) are
//! shaded *deferred*: rasterization only tests depth and records which triangle each pixel
//! shows ([`resolve_visibility`]); then [`shade_tile`] shades every visible pixel once, in
//! SIMD batches. That gives the same image as shading each fragment as it passes the depth
//! test — the fragment that passes last is the one the pixel shows — for fewer shader calls.
//! Shaders that may discard are shaded as their fragments arrive ([`shade_forward`]), since a
//! discarded fragment must not write depth.
//!
//! Multisampling (MSAA): visibility is per sample; a pixel is shaded once for each triangle
//! its samples show, at the pixel centre, and the colour goes to those samples. Supersampling
//! (SSAA, the simple reference) shades every sample at its own position instead.

use glam::Vec3;

use crate::fixed::pixel_centre;
use crate::framebuffer::{NO_TRIANGLE, PixelMut, Tile};
use crate::samples::{MAX_SAMPLES, SamplePattern};
use crate::setup::{Edge, Interpolants, TriangleSetup};
use crate::shader::{Fragment, Shader, Varyings};
use crate::shading::real::LANES;
use crate::state::{Antialias, DepthMode};

/// A set-up triangle with the data to shade it.
pub type Shadeable<'a, V> = (&'a TriangleSetup, &'a Interpolants<V>);

/// The fragment of a triangle at pixel `(x, y)`, whose edge values are `e`.
#[inline]
fn fragment_at<V: Varyings>((tri, attrs): Shadeable<'_, V>, e: [i64; 3], (x, y): (u32, u32)) -> Fragment<V> {
    let b = tri.barycentrics(e);
    let mut varyings = V::interpolate(&attrs.varyings, attrs.perspective_weights(b));
    if V::DERIVATIVES {
        let dw = attrs.perspective_weight_derivatives(b, tri.barycentric_gradients());
        varyings = varyings.with_derivatives(&attrs.varyings, dw);
    }
    Fragment { x, y, depth: tri.depth_at(b), front_facing: attrs.front_facing, varyings }
}

/// The depth test: whether a fragment at `depth` is kept over `stored` (NaN never is).
#[inline]
fn passes(depth_mode: DepthMode, depth: f32, stored: f32) -> bool {
    !depth_mode.test_less || depth < stored
}

/// Visibility pass: if the fragment of `tri` with edge values `e` passes the depth test,
/// write its depth and record `id` as the triangle the pixel shows.
#[inline]
pub fn resolve_visibility(tri: &TriangleSetup, e: [i64; 3], id: u32, depth_mode: DepthMode, pixel: PixelMut<'_>) {
    let depth = tri.depth_at(tri.barycentrics(e));
    if passes(depth_mode, depth, *pixel.depth) {
        *pixel.visibility = id;
        if depth_mode.write {
            *pixel.depth = depth;
        }
    }
}

/// Forward shading: the fragment of `tri` at `(x, y)` is depth-tested (early: shaders cannot
/// write depth) with the depth at the sample's edge values `e`, and shaded now, at the pixel
/// centre; returns whether the shader ran.
#[inline]
pub fn shade_forward<S: Shader>(
    shader: &S,
    triangle: Shadeable<'_, S::Varyings>,
    e: [i64; 3],
    xy: (u32, u32),
    depth_mode: DepthMode,
    pixel: PixelMut<'_>,
) -> bool {
    let tri = triangle.0;
    let depth = tri.depth_at(tri.barycentrics(e));
    if !passes(depth_mode, depth, *pixel.depth) {
        return false;
    }
    let (cx, cy) = (pixel_centre(i64::from(xy.0)), pixel_centre(i64::from(xy.1)));
    let centre = tri.edges().map(|edge| edge.at(cx, cy));
    if let Some(color) = shader.fragment(&fragment_at(triangle, centre, xy)) {
        *pixel.color = color;
        if depth_mode.write {
            *pixel.depth = depth;
        }
    }
    true
}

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

/// Fragments waiting to be shaded together: same draw, up to [`LANES`] of them, each with the
/// pixel it is for and the samples of that pixel it colours.
struct Batch<V> {
    draw: u32,
    fragments: [Fragment<V>; LANES],
    targets: [Target; LANES],
    len: usize,
}

/// Where a fragment's colour goes: the pixel's offset in the tile and the mask of its
/// samples (in `u32`s, so that a target is as small as a `usize`).
type Target = (u32, u32);

impl<V: Varyings> Batch<V> {
    /// Shades the queued fragments with `shader` and writes their colours; returns how many.
    #[inline]
    fn flush<S: Shader<Varyings = V>>(&mut self, shader: &S, colors: &mut Colors<'_>) -> u64 {
        let mut shaded = [Vec3::ZERO; LANES];
        shader.fragments(&self.fragments[..self.len], &mut shaded[..self.len]);
        self.targets[..self.len].iter().zip(&shaded).for_each(|(&t, &c)| colors.write(t, c));
        std::mem::take(&mut self.len) as u64
    }
}

/// Where the colours of a tile's fragments go.
struct Colors<'a> {
    color: &'a mut [Vec3],
    /// Values per sample plane (0 when writing one plane).
    plane: usize,
    /// The mask of all samples of a pixel (0 when writing one plane): a pixel whose samples
    /// all get one colour is stored once and marked uniform.
    all: u32,
    uniform: &'a mut [bool],
}

impl Colors<'_> {
    /// Colours that go to one sample plane.
    fn single(color: &mut [Vec3]) -> Colors<'_> {
        Colors { color, plane: 0, all: 0, uniform: &mut [] }
    }

    /// Writes `c` to the samples in `mask` of the pixel at `offset`.
    #[inline]
    fn write(&mut self, (offset, mask): Target, c: Vec3) {
        let offset = offset as usize;
        if self.plane == 0 {
            self.color[offset] = c;
            return;
        }
        if mask == self.all {
            (self.color[offset], self.uniform[offset]) = (c, true);
            return;
        }
        self.uniform[offset] = false;
        let mut mask = mask;
        while mask != 0 {
            self.color[mask.trailing_zeros() as usize * self.plane + offset] = c;
            mask &= mask - 1;
        }
    }
}

/// Deferred shading of one tile: every sample that shows a triangle gets the colour of that
/// triangle's fragment there; every other sample gets `background`, or keeps its colour when
/// there is none. A multisampled tile shaded per sample (SSAA), or without a background,
/// must be [`Tile::expand`]ed first. `triangle` finds a triangle and its interpolants by visibility id and
/// `shader` a draw's shader. Returns the number of fragments shaded.
pub fn shade_tile<'t, S: Shader + 't>(
    tile: &mut Tile<'_>,
    triangle: impl Fn(u32) -> (&'t TriangleSetup, Interpolants<S::Varyings>),
    shader: impl Fn(u32) -> &'t S,
    background: Option<Vec3>,
    (pattern, antialias): (SamplePattern, Antialias),
) -> u64 {
    let mut shading = Shading { triangle, shader, batch: None, current: None, shaded: 0 };
    if tile.samples > 1 && antialias == Antialias::Msaa {
        shading.pixels(tile, background);
    } else {
        for (s, offset) in pattern.offsets().enumerate() {
            shading.samples(&mut tile.plane(s), offset.map(i64::from), background);
        }
    }
    shading.shaded
}

/// The state of deferred shading across a tile.
struct Shading<'t, V, T, D> {
    triangle: T,
    shader: D,
    batch: Option<Batch<V>>,
    /// Neighbouring pixels mostly show the same triangle: it is looked up once per run.
    current: Option<Visible<'t, V>>,
    shaded: u64,
}

impl<'t, S: Shader + 't, T, D> Shading<'t, S::Varyings, T, D>
where
    T: Fn(u32) -> (&'t TriangleSetup, Interpolants<S::Varyings>),
    D: Fn(u32) -> &'t S,
{
    /// One sample plane, each sample shaded at its own position `offset` from the centre.
    fn samples(&mut self, plane: &mut Tile<'_>, offset: [i64; 2], background: Option<Vec3>) {
        let (rect, size) = (plane.rect, plane.size as usize);
        let mut colors = Colors::single(plane.color);
        for y in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                let i = (y - rect.y0) as usize * size + (x - rect.x0) as usize;
                match plane.visibility[i] {
                    NO_TRIANGLE => background.into_iter().for_each(|b| colors.color[i] = b),
                    id => {
                        let at = [pixel_centre(i64::from(x)) + offset[0], pixel_centre(i64::from(y)) + offset[1]];
                        self.push(id, at, (x, y), (i as u32, 1), &mut colors);
                    }
                }
            }
        }
        self.flush(&mut colors);
    }

    /// Every pixel of a multisampled tile, shaded once at its centre for each triangle its
    /// samples show.
    fn pixels(&mut self, tile: &mut Tile<'_>, background: Option<Vec3>) {
        let (samples, plane, rect, size) = (tile.samples, tile.plane_len(), tile.rect, tile.size as usize);
        let all = (1u32 << samples) - 1;
        let mut colors = Colors { color: tile.color, plane, all, uniform: tile.uniform };
        let visibility = &*tile.visibility;
        let mut ids = [NO_TRIANGLE; MAX_SAMPLES];
        for y in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                let offset = (y - rect.y0) as usize * size + (x - rect.x0) as usize;
                let mut shade = |id: u32, mask: u32| {
                    if id != NO_TRIANGLE {
                        let centre = [pixel_centre(i64::from(x)), pixel_centre(i64::from(y))];
                        self.push(id, centre, (x, y), (offset as u32, mask), &mut colors);
                    } else if let Some(background) = background {
                        colors.write((offset as u32, mask), background);
                    }
                };
                // Most pixels show one triangle (or none) in every sample.
                let first = visibility[offset];
                if (1..samples).all(|s| visibility[s * plane + offset] == first) {
                    shade(first, all);
                    continue;
                }
                (0..samples).for_each(|s| ids[s] = visibility[s * plane + offset]);
                let mut todo = all;
                while todo != 0 {
                    let id = ids[todo.trailing_zeros() as usize];
                    let mask = (0..samples).filter(|&s| ids[s] == id).fold(0, |m, s| m | 1 << s);
                    todo &= !mask;
                    shade(id, mask);
                }
            }
        }
        self.flush(&mut colors);
    }

    /// Queues the fragment of triangle `id` at sub-pixel point `at` of pixel `xy` for the
    /// samples `target`, shading the batch first when it is full or for another draw.
    #[inline(always)]
    fn push(&mut self, id: u32, at: [i64; 2], xy: (u32, u32), target: Target, colors: &mut Colors<'_>) {
        let v = match self.current {
            Some(v) if v.id == id => v,
            _ => *self.current.insert(Visible::new(id, (self.triangle)(id))),
        };
        let e = v.edges.map(|edge| edge.at(at[0], at[1]));
        let fragment = fragment_at((v.tri, &v.attrs), e, xy);
        let draw = v.attrs.draw;
        // Built only for the first fragment: a batch is several hundred bytes to copy.
        let b = match &mut self.batch {
            Some(b) => b,
            None => self.batch.insert(Batch { draw, fragments: [fragment; LANES], targets: [(0, 0); LANES], len: 0 }),
        };
        if b.draw != draw || b.len == LANES {
            self.shaded += b.flush((self.shader)(b.draw), colors);
            b.draw = draw;
        }
        (b.fragments[b.len], b.targets[b.len]) = (fragment, target);
        b.len += 1;
    }

    /// Shades the queued fragments and writes their colours.
    fn flush(&mut self, colors: &mut Colors<'_>) {
        if let Some(b) = self.batch.as_mut() {
            self.shaded += b.flush((self.shader)(b.draw), colors);
        }
    }
}
