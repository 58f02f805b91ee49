//! The depth a fragment shader sees: the fragment's window depth, the very value the depth
//! test stores, for shaders that say they read it (`Shader::READS_DEPTH`); `NaN` for those
//! that say they do not, which skip interpolating it.

mod common;

use common::at_raster;
use glam::{Vec3, Vec4};
use zpipe::{
    ClipVertex, Draw, Fragment, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer, Shader, VertexBuffer,
};

const SIZE: (u32, u32) = (70, 50);

/// Colours every fragment with its depth; shaded deferred, or forward if it `DISCARDS`.
struct DepthAsColor<const READS: bool, const DISCARDS: bool>;

impl<const R: bool, const D: bool> Shader for DepthAsColor<R, D> {
    type Vertex = Vec4;
    type Varyings = ();
    const DISCARDS: bool = D;
    const READS_DEPTH: bool = R;

    fn vertex(&self, position: &Vec4) -> ClipVertex<()> {
        ClipVertex { position: *position, varyings: () }
    }

    fn fragment(&self, fragment: &Fragment<()>) -> Option<Vec3> {
        Some(Vec3::splat(fragment.depth))
    }
}

/// A triangle sloping in depth (NDC z from −0.8 to 0.6) over black, one sample per pixel.
fn sloped_triangle<S: Shader<Vertex = Vec4, Varyings = ()>>(shader: &S, rasterizer: Rasterizer) -> Framebuffer {
    let (w, h) = SIZE;
    let corner = |x, y, z| at_raster(x, y, w, h).with_z(z);
    let corners = vec![corner(3.2, 4.1, -0.8), corner(66.5, 9.7, 0.1), corner(20.4, 47.3, 0.6)];
    let buffer = VertexBuffer::new(corners, vec![[0, 2, 1]]).expect("valid indices");
    let draws = [Draw::new(shader, &buffer)];
    let clear = Some(zpipe::Clear::BLACK);
    let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::Z_BUFFER, clear };
    let mut framebuffer = Framebuffer::multisampled(w, h, 16, 1).expect("a valid framebuffer");
    Pipeline::new(rasterizer).run(&mut framebuffer, &pass).expect("a valid pass");
    framebuffer
}

/// The pixels the triangle covers (depth written below the clear's 1).
fn covered(framebuffer: &Framebuffer) -> Vec<(u32, u32)> {
    let pixels: Vec<_> = (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .filter(|&(x, y)| framebuffer.depth(x, y) < 1.0)
        .collect();
    assert!(pixels.len() > 1000, "the triangle covers {} pixels", pixels.len());
    pixels
}

/// Every pixel the triangle covers, drawn by `DepthAsColor::<READS, _>` deferred and forward,
/// by both rasterizers, with what it shows: the colour's red and the stored depth.
fn seen_and_stored<const READS: bool>() -> Vec<(String, f32, f32)> {
    let mut pixels = Vec::new();
    for rasterizer in common::RASTERIZERS {
        for (way, framebuffer) in [
            ("deferred", sloped_triangle(&DepthAsColor::<READS, false>, rasterizer)),
            ("forward", sloped_triangle(&DepthAsColor::<READS, true>, rasterizer)),
        ] {
            for (x, y) in covered(&framebuffer) {
                let at = format!("({x}, {y}), {rasterizer:?}, {way}");
                pixels.push((at, framebuffer.color(x, y).x, framebuffer.depth(x, y)));
            }
        }
    }
    pixels
}

#[test]
fn a_shader_that_reads_depth_sees_the_depth_the_test_stored() {
    for (at, seen, stored) in seen_and_stored::<true>() {
        assert_eq!(seen.to_bits(), stored.to_bits(), "{at}: saw {seen}, stored {stored}");
    }
}

#[test]
fn a_shader_that_does_not_read_depth_is_given_nan() {
    for (at, seen, _) in seen_and_stored::<false>() {
        assert!(seen.is_nan(), "{at}: saw {seen}");
    }
}
