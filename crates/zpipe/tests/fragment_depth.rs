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

#[test]
fn a_shader_that_reads_depth_sees_the_depth_the_test_stored() {
    for rasterizer in common::RASTERIZERS {
        for framebuffer in [
            sloped_triangle(&DepthAsColor::<true, false>, rasterizer),
            sloped_triangle(&DepthAsColor::<true, true>, rasterizer),
        ] {
            for (x, y) in covered(&framebuffer) {
                let (seen, stored) = (framebuffer.color(x, y).x, framebuffer.depth(x, y));
                assert_eq!(seen.to_bits(), stored.to_bits(), "({x}, {y}), {rasterizer:?}: saw {seen}, stored {stored}");
            }
        }
    }
}

#[test]
fn a_shader_that_does_not_read_depth_is_given_nan() {
    for rasterizer in common::RASTERIZERS {
        for framebuffer in [
            sloped_triangle(&DepthAsColor::<false, false>, rasterizer),
            sloped_triangle(&DepthAsColor::<false, true>, rasterizer),
        ] {
            for (x, y) in covered(&framebuffer) {
                assert!(framebuffer.color(x, y).x.is_nan(), "({x}, {y}), {rasterizer:?}");
            }
        }
    }
}
