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

use glam::Vec3;

use crate::fixed::pixel_centre;
use crate::framebuffer::{NO_TRIANGLE, PixelMut, Tile};
use crate::setup::{Edge, Interpolants, TriangleSetup};
use crate::shader::{Fragment, Shader, Varyings};
use crate::shading::real::LANES;
use crate::state::DepthMode;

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
/// write depth) and shaded now; returns whether the shader ran.
#[inline]
pub fn shade_forward<S: Shader>(
    shader: &S,
    triangle: Shadeable<'_, S::Varyings>,
    e: [i64; 3],
    xy: (u32, u32),
    depth_mode: DepthMode,
    pixel: PixelMut<'_>,
) -> bool {
    let depth = triangle.0.depth_at(triangle.0.barycentrics(e));
    if !passes(depth_mode, depth, *pixel.depth) {
        return false;
    }
    if let Some(color) = shader.fragment(&fragment_at(triangle, e, xy)) {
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

/// Fragments waiting to be shaded together: same draw, up to [`LANES`] of them.
struct Batch<V> {
    draw: u32,
    fragments: [Fragment<V>; LANES],
    offsets: [usize; LANES],
    len: usize,
}

/// Deferred shading of one tile: every pixel that shows a triangle gets the colour of that
/// triangle's fragment there; every other pixel gets `background`, or keeps its colour when
/// there is none. `triangle` finds a triangle and its interpolants by visibility id and
/// `shader` a draw's shader. Returns the number of fragments shaded.
pub fn shade_tile<'t, S: Shader + 't>(
    tile: &mut Tile<'_>,
    triangle: impl Fn(u32) -> (&'t TriangleSetup, Interpolants<S::Varyings>),
    shader: impl Fn(u32) -> &'t S,
    background: Option<Vec3>,
) -> u64 {
    let mut batch: Option<Batch<S::Varyings>> = None;
    let mut shaded = 0;
    let mut colors = [Vec3::ZERO; LANES];
    // Neighbouring pixels mostly show the same triangle: look it up once per run.
    let mut current: Option<Visible<'t, S::Varyings>> = None;
    let mut flush = |batch: &mut Batch<S::Varyings>, color: &mut [Vec3]| {
        shader(batch.draw).fragments(&batch.fragments[..batch.len], &mut colors[..batch.len]);
        batch.offsets[..batch.len].iter().zip(&colors).for_each(|(&i, &c)| color[i] = c);
        shaded += batch.len as u64;
        batch.len = 0;
    };
    for y in tile.rect.y0..tile.rect.y1 {
        for x in tile.rect.x0..tile.rect.x1 {
            let offset = tile.offset(x, y);
            let id = tile.visibility[offset];
            if id == NO_TRIANGLE {
                if let Some(background) = background {
                    tile.color[offset] = background;
                }
                continue;
            }
            let v = match current {
                Some(v) if v.id == id => v,
                _ => *current.insert(Visible::new(id, triangle(id))),
            };
            let e = v.edges.map(|edge| edge.at(pixel_centre(i64::from(x)), pixel_centre(i64::from(y))));
            let fragment = fragment_at((v.tri, &v.attrs), e, (x, y));
            let draw = v.attrs.draw;
            // Built only for the first fragment: a batch is several hundred bytes to copy.
            let b = match &mut batch {
                Some(b) => b,
                None => batch.insert(Batch { draw, fragments: [fragment; LANES], offsets: [0; LANES], len: 0 }),
            };
            if b.draw != draw || b.len == LANES {
                flush(b, tile.color);
                b.draw = draw;
            }
            (b.fragments[b.len], b.offsets[b.len]) = (fragment, offset);
            b.len += 1;
        }
    }
    if let Some(b) = batch.as_mut().filter(|b| b.len > 0) {
        flush(b, tile.color);
    }
    shaded
}
