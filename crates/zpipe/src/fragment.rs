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
//! Shaders that may discard are shaded as their fragments arrive ([`shade_triangle`]), since
//! a discarded fragment must not write depth.
//!
//! Multisampling (MSAA): depth is per sample; a pixel is shaded once for each triangle its
//! samples show (deferred) or that covers one of its samples and passes the depth test there
//! (forward), at the pixel centre, and the colour goes to those samples. Supersampling (SSAA,
//! the simple reference) shades every sample at its own position instead.

mod deferred;

pub use deferred::{Prefetch, shade_tile};

use crate::fixed::pixel_centre;
use crate::framebuffer::{PixelMut, Tile};
use crate::raster::{self, PixelCoverage};
use crate::samples::{MAX_SAMPLES, SamplePattern};
use crate::setup::{EdgeDepth, Interpolants, TriangleSetup};
use crate::shader::{Fragment, Shader, Varyings};
use crate::state::{Antialias, DepthMode};

/// A set-up triangle with the data to shade it.
pub type Shadeable<'a, V> = (&'a TriangleSetup, &'a Interpolants<V>);

/// The fragment of a triangle at pixel `(x, y)`, whose edge values are `e`, for the samples
/// `coverage`, as shader `S` sees it.
#[inline]
fn fragment_at<S: Shader>(
    (tri, attrs): Shadeable<'_, S::Varyings>,
    e: [i64; 3],
    (x, y): (u32, u32),
    coverage: u32,
) -> Fragment<S::Varyings> {
    let b = tri.barycentrics(e);
    let mut varyings = S::Varyings::interpolate(&attrs.varyings, attrs.perspective_weights(b));
    if S::Varyings::DERIVATIVES {
        let dw = attrs.perspective_weight_derivatives(b, tri.barycentric_gradients());
        varyings = varyings.with_derivatives(&attrs.varyings, dw);
    }
    let depth = if S::READS_DEPTH { tri.depth_at(e) } else { f32::NAN };
    Fragment { x, y, depth, front_facing: attrs.front_facing, coverage, varyings }
}

/// The depth test: whether a fragment at `depth` is kept over `stored` (NaN never is).
#[inline]
fn passes(depth_mode: DepthMode, depth: f32, stored: f32) -> bool {
    depth_mode.passes(depth, stored)
}

/// Visibility pass: if a fragment of triangle `id` at `depth` passes the depth test, write
/// its depth and record `id` as the triangle the pixel shows.
#[inline]
pub fn resolve_visibility(depth: f32, id: u32, depth_mode: DepthMode, pixel: PixelMut<'_>) {
    if passes(depth_mode, depth, *pixel.depth) {
        *pixel.visibility = id;
        if depth_mode.write {
            *pixel.depth = depth;
        }
    }
}

/// Forward shading of one sample: the fragment of `tri` at `(x, y)` is depth-tested (early:
/// shaders cannot write depth) with `depth`, the depth at the sample, and shaded now, at the
/// point whose edge values are `at` (the sample itself, or the pixel centre for the
/// reference rasterizer's multisampling), for the samples `coverage`; returns whether the
/// shader ran.
#[inline]
pub fn shade_forward<S: Shader>(
    shader: &S,
    triangle: Shadeable<'_, S::Varyings>,
    (depth, at): (f32, [i64; 3]),
    (xy, coverage): ((u32, u32), u32),
    depth_mode: DepthMode,
    pixel: PixelMut<'_>,
) -> bool {
    if !passes(depth_mode, depth, *pixel.depth) {
        return false;
    }
    if let Some(color) = shader.fragment(&fragment_at::<S>(triangle, at, xy, coverage)) {
        *pixel.color = color;
        if depth_mode.write {
            *pixel.depth = depth;
        }
    }
    true
}

/// Forward shading of a multisampled pixel (MSAA): each sample `pixel` covers is
/// depth-tested with the depth at its own edge values; if any passes, the fragment is shaded
/// once, at the pixel centre, and its colour (and depths) go to the samples that passed —
/// unless it is discarded. Returns whether the shader ran.
#[inline]
pub fn shade_forward_pixel<S: Shader>(
    shader: &S,
    (triangle, depth_of): (Shadeable<'_, S::Varyings>, &EdgeDepth),
    (xy, pixel): ((u32, u32), PixelCoverage<'_>),
    depth_mode: DepthMode,
    tile: &mut Tile<'_>,
) -> bool {
    let PixelCoverage { centre, samples, covered } = pixel;
    let mut depths = [0.0; MAX_SAMPLES];
    let mut passed = 0;
    for s in (0..samples.len()).filter(|&s| covered >> s & 1 == 1) {
        depths[s] = depth_of.at(samples[s]);
        if passes(depth_mode, depths[s], *tile.sample_mut(xy.0, xy.1, s).depth) {
            passed |= 1 << s;
        }
    }
    if passed == 0 {
        return false;
    }
    if let Some(color) = shader.fragment(&fragment_at::<S>(triangle, centre, xy, passed)) {
        for s in (0..samples.len()).filter(|&s| passed >> s & 1 == 1) {
            let pixel = tile.sample_mut(xy.0, xy.1, s);
            *pixel.color = color;
            if depth_mode.write {
                *pixel.depth = depths[s];
            }
        }
    }
    true
}

/// The edge values of `tri` at the centre of pixel `(x, y)`.
#[inline]
pub fn centre_edges(tri: &TriangleSetup, (x, y): (u32, u32)) -> [i64; 3] {
    tri.edges().map(|edge| edge.at(pixel_centre(i64::from(x)), pixel_centre(i64::from(y))))
}

/// Forward shading of one triangle in `tile`: with MSAA once per pixel it covers, for the
/// samples it covers, else (one sample, SSAA) once per sample, at the sample; returns the
/// number of fragments shaded.
pub fn shade_triangle<S: Shader>(
    shader: &S,
    triangle: Shadeable<'_, S::Varyings>,
    (pattern, antialias): (SamplePattern, Antialias),
    depth: DepthMode,
    tile: &mut Tile<'_>,
) -> u64 {
    let (tri, mut shaded) = (triangle.0, 0);
    // The fill-rule minimums the depth plane takes off the edge values, once per triangle
    // and tile rather than per sample.
    let depth_of = tri.edge_depth();
    if tile.samples > 1 && antialias == Antialias::Msaa {
        raster::rasterize_pixels(tri, pattern, tile, |xy, pixel, tile| {
            shaded += u64::from(shade_forward_pixel(shader, (triangle, &depth_of), (xy, pixel), depth, tile));
        });
    } else {
        raster::rasterize_samples(tri, pattern, tile, |xy, e, s, sample| {
            let at = (depth_of.at(e), e);
            shaded += u64::from(shade_forward(shader, triangle, at, (xy, 1 << s), depth, sample));
        });
    }
    shaded
}

/// What a covered sample `s` of pixel `xy`, with edge values `e`, does in the reference
/// rasterizer, which goes sample by sample: shade now (`forward`, for shaders that may
/// discard; at the pixel centre if `centred`, for MSAA, else at the sample) or record
/// visibility; returns the number of fragments shaded.
#[inline]
pub fn fragment_op<S: Shader>(
    forward: Option<(&S, &Interpolants<S::Varyings>)>,
    tri: &TriangleSetup,
    id: u32,
    (xy, e, s): ((u32, u32), [i64; 3], usize),
    (depth, centred): (DepthMode, bool),
    pixel: PixelMut<'_>,
) -> u64 {
    match forward {
        Some((shader, attrs)) => {
            let at = if centred { centre_edges(tri, xy) } else { e };
            u64::from(shade_forward(shader, (tri, attrs), (tri.depth_at(e), at), (xy, 1 << s), depth, pixel))
        }
        None => {
            resolve_visibility(tri.depth_at(e), id, depth, pixel);
            0
        }
    }
}
