//! Stage 5, fragment processing: depth test, fragment shader, framebuffer write.
//!
//! In: one covered pixel (its three edge-function values) of a set-up triangle, and that
//! pixel's colour and depth. Out: the pixel updated, or left alone when the fragment is
//! hidden or discarded. Both rasterizers call this one function, so they can differ only in
//! coverage — which the tests compare bit for bit.

use glam::Vec3;

use crate::setup::TriangleSetup;
use crate::shader::{Fragment, Shader, Varyings};
use crate::state::DepthMode;

/// One pixel's colour and depth, borrowed from the framebuffer.
#[derive(Debug)]
pub struct PixelMut<'a> {
    /// Linear RGB colour.
    pub color: &'a mut Vec3,
    /// Window depth.
    pub depth: &'a mut f32,
}

/// Processes the fragment of `tri` at pixel `(x, y)`, whose edge values are `e`; returns
/// whether the fragment shader ran.
#[inline]
pub fn shade<S: Shader>(
    shader: &S,
    tri: &TriangleSetup<S::Varyings>,
    e: [i64; 3],
    (x, y): (u32, u32),
    depth_mode: DepthMode,
    pixel: PixelMut<'_>,
) -> bool {
    let b = tri.barycentrics(e);
    let depth = tri.depth_at(b);
    // Early depth test: shaders cannot write depth, so testing before shading gives the same
    // image as testing after, and hidden fragments are never shaded.
    let passes = depth < *pixel.depth; // false for NaN: such a fragment never passes
    if depth_mode.test_less && !passes {
        return false;
    }
    let varyings = S::Varyings::interpolate(&tri.varyings, tri.perspective_weights(b));
    let fragment = Fragment { x, y, depth, front_facing: tri.front_facing, varyings };
    if let Some(color) = shader.fragment(&fragment) {
        *pixel.color = color;
        if depth_mode.write {
            *pixel.depth = depth;
        }
    }
    true
}
