//! Clipping at the extremes: coordinates that are not finite draw nothing, degenerate finite
//! ones do not panic, and whatever the clipper emits stays inside the fixed-point budget.

mod common;

use common::{ClipTriangle, RASTERIZERS, any_magnitude, coverage_counts};
use glam::Vec4;
use proptest::array;
use proptest::prelude::*;
use zpipe::clip::ClipVolume;
use zpipe::draw::clip_and_set_up;
use zpipe::fixed::{MAX_COORD_PX, SUBPIXEL_BITS};
use zpipe::framebuffer::PixelRect;
use zpipe::setup::{SetUp, TriangleSetup};
use zpipe::{ClipVertex, CullMode};

#[test]
fn triangles_with_nan_or_infinite_coordinates_draw_nothing() {
    let size = (32, 32);
    // Covers the whole viewport when every coordinate is finite.
    let full = [Vec4::new(-3.0, -3.0, 0.0, 1.0), Vec4::new(3.0, -3.0, 0.0, 1.0), Vec4::new(0.0, 3.0, 0.0, 1.0)];
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for vertex in 0..3 {
            for component in 0..4 {
                let mut triangle = full;
                triangle[vertex][component] = bad;
                for rasterizer in RASTERIZERS {
                    let hits = coverage_counts(&[triangle], size, 16, rasterizer, CullMode::None);
                    assert!(hits.iter().all(|&n| n == 0), "{rasterizer:?} drew {triangle:?}");
                }
            }
        }
    }
}

/// The clipper assumes each plane adds at most one vertex, so that a polygon never needs more
/// than nine. Two kinds of finite input break that and `Polygon::push` indexes past the end:
///
/// * a vertex just behind the eye, next to one far away: `t` rounds to 1 and the intersection
///   cancels to exactly `(0, 0, 0, 0)`, which lies on all six planes (they all pass through the
///   origin of clip space), so every later plane sees two separate runs of outside vertices
///   and adds two vertices;
/// * coordinates near `f32::MAX`: distances and differences overflow to infinity, `∞ · 0`
///   makes NaN vertices, and a NaN vertex counts as outside every plane.
///
/// Such a triangle may draw anything; it must not panic.
#[test]
fn clipping_degenerate_finite_triangles_does_not_panic() {
    let cases = [
        (
            (21, 12),
            [
                Vec4::new(0.0, 0.0, 0.0, 1.0),
                Vec4::new(570_000.0, 1e6, 700.0, 368.0),
                Vec4::new(2e-6, 3e-4, 3e-8, -1e-7),
            ],
        ),
        ((64, 64), [Vec4::new(1e5, -1e5, 0.0, 1e5), Vec4::new(1e5, 3e38, 1.0, -1e36), Vec4::new(0.0, -3e38, 0.0, 1.0)]),
    ];
    for (size, triangle) in cases {
        for rasterizer in RASTERIZERS {
            coverage_counts(&[triangle], size, 64, rasterizer, CullMode::None);
        }
    }
}

/// What triangle processing hands the rasterizer for one triangle: the triangle clipped, the
/// polygon fanned from its first vertex and every part set up, as the draw call does.
fn set_up_triangles(triangle: &ClipTriangle, (width, height): (u32, u32)) -> Vec<TriangleSetup> {
    let vertices = triangle.map(|position| ClipVertex { position, varyings: () });
    let viewport = PixelRect { x0: 0, y0: 0, x1: width, y1: height };
    let mut out = SetUp::default();
    clip_and_set_up(vertices, (&ClipVolume::new(width, height), viewport.into()), CullMode::None, 0, &mut out);
    out.triangles
}

/// The fixed-point overflow budget (`fixed.rs`) rests on every snapped coordinate lying
/// within `±MAX_COORD_PX` pixels; beyond it edge functions can overflow `i64`.
fn assert_inside_fixed_point_budget(triangle: &ClipTriangle, size: (u32, u32)) {
    let limit = MAX_COORD_PX << SUBPIXEL_BITS;
    for setup in set_up_triangles(triangle, size) {
        assert!(
            setup.vertices.iter().flatten().all(|&c| i64::from(c).abs() < limit),
            "{triangle:?} in {size:?} was set up with sub-pixel vertices {:?}",
            setup.vertices
        );
    }
}

/// Clipping keeps vertices inside the guard band only up to `f32` rounding; next to the eye
/// (`w ≈ 0`) the rounding error of `x / w` is unbounded. These clip to vertices 10⁸ pixels
/// (the first) and 10¹⁹ pixels (the second) outside the guard band.
#[test]
fn vertices_next_to_the_eye_stay_inside_the_fixed_point_budget() {
    let cases = [
        (
            (27, 18),
            [
                Vec4::new(793.76044, 4.853_137_6e-8, -0.152_671_11, -14148.542),
                Vec4::new(1.942_967_2e-6, 80.99079, 4_135_575.8, 25.711_353),
                Vec4::new(-0.051_664_554, -180.28743, -0.019_257_642, 36_289_492.0),
            ],
        ),
        (
            (4, 4),
            [
                Vec4::new(1.925_578_2e-29, 1.0, 5.776_127e-25, 1.0),
                Vec4::new(-1.0, -1.475_993_9e23, 2.082_945_5e-26, 1.0),
                Vec4::new(-1.0, 1.0, 1.0, -30_755_052.0),
            ],
        ),
    ];
    for (size, triangle) in cases {
        assert_inside_fixed_point_budget(&triangle, size);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn any_finite_clip_coordinates_stay_inside_the_fixed_point_budget(
        triangle in array::uniform3(array::uniform4(any_magnitude(-8.0..8.0)).prop_map(Vec4::from_array)),
        size in (1u32..=64, 1u32..=64),
    ) {
        assert_inside_fixed_point_budget(&triangle, size);
    }
}
