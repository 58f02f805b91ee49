//! Clipping: triangles crossing the near plane cover exactly the projection of their part in
//! front of it and interpolate like the unclipped triangle, and triangles behind the camera
//! draw nothing. Coordinates that are not finite or are extreme: `clipping_extremes.rs`.

mod common;

use common::{ClipTriangle, RASTERIZERS, TAG_CLEAR, TILE_SIZES, coverage_counts, mask_text, render_tagged};
use glam::{DMat3, DVec2, DVec3, DVec4, Vec4};
use proptest::prelude::*;
use proptest::sample;
use zpipe::{Camera, CullMode, RasterState, Rasterizer};

/// How far a pixel centre may lie from an edge of the exact projection and still be
/// covered or not either way: 10⁻³ px of arithmetic error plus half the diagonal of a
/// sub-pixel cell, by which snapping vertices to 1/256 px can move an edge.
const EDGE_TOLERANCE_PX: f64 = 1e-3 + std::f64::consts::SQRT_2 / 512.0;

/// The part of a clip-space triangle inside the near (`z ≥ −w`) and far (`z ≤ w`) planes,
/// computed in `f64` by Sutherland–Hodgman. Both planes together imply `w ≥ 0`.
fn clip_near_far(triangle: &ClipTriangle) -> Vec<DVec4> {
    let planes: [fn(DVec4) -> f64; 2] = [|p| p.z + p.w, |p| p.w - p.z];
    let mut polygon: Vec<DVec4> = triangle.iter().map(|v| v.as_dvec4()).collect();
    for distance in planes {
        let mut inside = Vec::new();
        for (i, &a) in polygon.iter().enumerate() {
            let b = polygon[(i + 1) % polygon.len()];
            let (da, db) = (distance(a), distance(b));
            if da >= 0.0 {
                inside.push(a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                inside.push(a + (b - a) * (da / (da - db)));
            }
        }
        polygon = inside;
    }
    polygon
}

/// Perspective divide and viewport transform to raster space (pixels, y down), in `f64`.
fn to_raster(p: DVec4, (width, height): (u32, u32)) -> DVec2 {
    DVec2::new((p.x / p.w + 1.0) * f64::from(width) / 2.0, (1.0 - p.y / p.w) * f64::from(height) / 2.0)
}

/// What the exact clipped projection says about one pixel centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Expected {
    Covered,
    Empty,
    /// Within [`EDGE_TOLERANCE_PX`] of an edge: either answer is right.
    OnEdge,
}

/// Classifies point `p` against the convex polygon `polygon` (raster space, either winding).
fn classify(polygon: &[DVec2], p: DVec2) -> Expected {
    let doubled_area: f64 = (0..polygon.len()).map(|i| polygon[i].perp_dot(polygon[(i + 1) % polygon.len()])).sum();
    if polygon.len() < 3 || doubled_area == 0.0 {
        return Expected::Empty;
    }
    let winding = doubled_area.signum();
    let mut nearest = f64::INFINITY;
    for (i, &a) in polygon.iter().enumerate() {
        let edge = polygon[(i + 1) % polygon.len()] - a;
        if edge.length() > 0.0 {
            // Positive inside, in pixels.
            nearest = nearest.min(winding * edge.perp_dot(p - a) / edge.length());
        }
    }
    match nearest {
        d if d > EDGE_TOLERANCE_PX => Expected::Covered,
        d if d < -EDGE_TOLERANCE_PX => Expected::Empty,
        _ => Expected::OnEdge,
    }
}

/// The expected coverage of every pixel of a `width × height` image by `triangle`.
fn expected_coverage(triangle: &ClipTriangle, size: (u32, u32)) -> Vec<Expected> {
    let polygon: Vec<DVec2> = clip_near_far(triangle).into_iter().map(|p| to_raster(p, size)).collect();
    (0..size.1)
        .flat_map(|y| (0..size.0).map(move |x| DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5)))
        .map(|centre| classify(&polygon, centre))
        .collect()
}

/// Checks the pipeline's coverage of `triangle` against the exact clipped projection with
/// both rasterizers; returns how many pixels are covered and how many lie on an edge.
fn assert_matches_exact_clipping(triangle: &ClipTriangle, size: (u32, u32), tile_size: u32) -> (usize, usize) {
    let expected = expected_coverage(triangle, size);
    let on_edge = expected.iter().filter(|&&e| e == Expected::OnEdge).count();
    let mut covered = 0;
    for rasterizer in RASTERIZERS {
        let hits = coverage_counts(&[*triangle], size, tile_size, rasterizer, CullMode::None);
        let wrong: Vec<(usize, u32, Expected)> = hits
            .iter()
            .zip(&expected)
            .enumerate()
            // Next to an edge either answer is right, and a sliver of the clipped polygon's
            // fan may even cover a centre twice (see
            // `a_clipped_triangle_covers_no_pixel_twice_and_has_one_facing`).
            .filter(|&(_, (&n, &e))| match e {
                Expected::Covered => n != 1,
                Expected::Empty => n != 0,
                Expected::OnEdge => false,
            })
            .map(|(i, (&n, &e))| (i, n, e))
            .collect();
        assert!(
            wrong.is_empty(),
            "{rasterizer:?}: {} pixel(s) wrong, first (index, hits, expected) {:?}\n{}",
            wrong.len(),
            wrong[0],
            mask_text(&hits, size.0)
        );
        covered = hits.iter().filter(|&&n| n == 1).count();
    }
    (covered, on_edge)
}

/// A view-space point through `camera`'s projection, rounded to `f32` clip space.
fn project(camera: &Camera, (width, height): (u32, u32), view: DVec3) -> Vec4 {
    let aspect = f64::from(width) / f64::from(height);
    (camera.projection(aspect) * view.extend(1.0)).as_vec4()
}

#[test]
fn a_large_triangle_through_the_near_plane_covers_its_clipped_projection() {
    let camera = Camera::default();
    let size = (97, 71);
    // Two vertices 4 units ahead, one 2 units behind the eye: the near plane cuts off the tip
    // behind the camera, and what remains spreads far past the viewport.
    let triangle = [DVec3::new(-3.0, -2.0, -4.0), DVec3::new(3.0, -2.0, -4.0), DVec3::new(0.0, 3.0, 2.0)]
        .map(|v| project(&camera, size, v));
    assert!(triangle[2].w < 0.0, "the third vertex is behind the camera");
    for tile_size in TILE_SIZES {
        let (covered, on_edge) = assert_matches_exact_clipping(&triangle, size, tile_size);
        let pixels = (size.0 * size.1) as usize;
        assert!(covered > pixels / 4, "only {covered} of {pixels} pixels covered");
        assert!(on_edge < pixels / 100, "{on_edge} pixels too close to an edge to tell");
    }
}

/// A vertex as proptest draws it; [`Placement::view_position`] puts it in view space once the
/// camera is known.
#[derive(Clone, Copy, Debug)]
enum Placement {
    /// At NDC `(x, y)`, `depth` of the way from the near to the far plane.
    InFrustum { x: f64, y: f64, depth: f64 },
    /// Anywhere from 5 units behind the eye to `reach` of the way to the near plane (`< 1`:
    /// cut off by it) or beyond (`> 1`), at view-space `(x, y)`.
    Free { x: f64, y: f64, reach: f64 },
}

impl Placement {
    fn view_position(self, camera: &Camera, aspect: f64) -> DVec3 {
        let tan = (camera.fov_y_degrees.to_radians() / 2.0).tan();
        match self {
            Placement::InFrustum { x, y, depth } => {
                let distance = camera.near + (camera.far - camera.near) * depth;
                DVec3::new(x * distance * tan * aspect, y * distance * tan, -distance)
            }
            Placement::Free { x, y, reach } => DVec3::new(x, y, 5.0 - (camera.near + 5.0) * reach),
        }
    }
}

/// A vertex in front of the near plane, NDC x and y within `±xy`.
fn in_frustum(xy: f64) -> impl Strategy<Value = Placement> {
    (-xy..xy, -xy..xy, 0.01f64..0.99).prop_map(|(x, y, depth)| Placement::InFrustum { x, y, depth })
}

/// A vertex whose reach along the view axis is in `reach`.
fn free(reach: std::ops::Range<f64>) -> impl Strategy<Value = Placement> {
    (-3.0f64..3.0, -3.0f64..3.0, reach).prop_map(|(x, y, reach)| Placement::Free { x, y, reach })
}

/// One vertex in front of the near plane (possibly far outside the viewport, in the guard
/// band), one behind it (possibly behind the eye), one anywhere, in any order.
fn crossing_the_near_plane() -> impl Strategy<Value = [Placement; 3]> {
    let front = prop_oneof![in_frustum(1.5), in_frustum(1e4)];
    (front, free(0.0..0.99), free(0.0..30.0), 0usize..3).prop_map(|(a, b, c, rotation)| {
        let mut triangle = [a, b, c];
        triangle.rotate_left(rotation);
        triangle
    })
}

/// Perspective cameras at the origin looking down −z, with a wide range of field of view and
/// of near and far distances.
fn camera() -> impl Strategy<Value = Camera> {
    (30.0f64..120.0, 0.05f64..2.0, 2.0f64..100.0).prop_map(|(fov_y_degrees, near, ratio)| Camera {
        eye: DVec3::ZERO,
        target: DVec3::NEG_Z,
        fov_y_degrees,
        near,
        far: near * ratio,
        ..Camera::default()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Cameras of every shape, triangles reaching from the frustum to behind the eye.
    #[test]
    fn triangles_crossing_the_near_plane_cover_their_clipped_projection(
        placements in crossing_the_near_plane(),
        camera in camera(),
        size in (1u32..=120, 1u32..=120),
        tile_size in sample::select(TILE_SIZES.to_vec()),
    ) {
        let aspect = f64::from(size.0) / f64::from(size.1);
        let triangle = placements.map(|p| project(&camera, size, p.view_position(&camera, aspect)));
        assert_matches_exact_clipping(&triangle, size, tile_size);
    }

    /// Clipping makes new vertices and the setup fans the polygon into new triangles, yet
    /// every fragment must get the varyings and depth of the original triangle at its centre.
    #[test]
    fn clipped_triangles_interpolate_like_the_original_triangle(
        placements in crossing_the_near_plane(),
        camera in camera(),
        size in (1u32..=120, 1u32..=120),
    ) {
        let aspect = f64::from(size.0) / f64::from(size.1);
        let triangle = placements.map(|p| project(&camera, size, p.view_position(&camera, aspect)));
        let framebuffer = render_tagged(&[triangle], size, 32, Rasterizer::Tiled, RasterState::Z_BUFFER);
        for y in 0..size.1 {
            for x in 0..size.0 {
                let color = framebuffer.color(x, y);
                let centre = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
                let Some(expected) = expected_fragment(&triangle, size, centre).filter(|_| color != TAG_CLEAR.color)
                else {
                    continue;
                };
                let weights = DVec2::new(f64::from(color.y), f64::from(color.z));
                let error = (weights - expected.weights.truncate()).abs();
                let tolerance = DVec2::splat(1e-4) + 2.0 * expected.weight_error.truncate();
                prop_assert!(
                    error.cmple(tolerance).all(),
                    "pixel ({x}, {y}): weights {weights} vs {}, tolerance {tolerance}", expected.weights
                );
                let depth = f64::from(framebuffer.depth(x, y));
                let tolerance = 1e-5 + 2.0 * expected.depth_error;
                prop_assert!(
                    (depth - expected.depth).abs() <= tolerance,
                    "pixel ({x}, {y}): depth {depth} vs {}, tolerance {tolerance}", expected.depth
                );
            }
        }
    }
}

/// How far snapping to 1/256 px can move a vertex: half the diagonal of a sub-pixel cell.
const SNAP_PX: f64 = std::f64::consts::SQRT_2 / 512.0;

/// What a fragment of a triangle should get at a pixel centre.
#[derive(Clone, Copy, Debug)]
struct ExpectedFragment {
    /// Perspective-correct weights of the triangle's three vertices.
    weights: DVec3,
    /// Window depth.
    depth: f64,
    /// How much snapping the vertices can change each weight, to first order.
    weight_error: DVec3,
    /// How much snapping the vertices can change the depth.
    depth_error: f64,
}

/// The fragment of `triangle` at raster point `centre`, computed in `f64`, with the error
/// that snapping the (clipped) vertices may cause; `None` where that error has no bound.
///
/// Window depth `d`, `W = 1/w` and `Qₖ = bₖ/w` are affine in screen space, so a vertex
/// moved by `δ` changes their interpolated values by at most `|∇|·δ` at a point inside the
/// snapped triangle; the weights `bₖ = Qₖ/W` then change by up to `(|∇Qₖ| + bₖ|∇W|)·δ/W`.
/// Near the near plane `W` varies a lot, and a sliver of the clipped polygon's fan turns
/// tiny moves into visible errors in the weights.
fn expected_fragment(triangle: &ClipTriangle, size: (u32, u32), centre: DVec2) -> Option<ExpectedFragment> {
    let vertices = triangle.map(|v| v.as_dvec4());
    let at = |raster: DVec2| {
        let ndc = DVec2::new(raster.x / f64::from(size.0) * 2.0 - 1.0, 1.0 - raster.y / f64::from(size.1) * 2.0);
        let b = perspective_weights(triangle, ndc)?;
        let point = vertices[0] * b.x + vertices[1] * b.y + vertices[2] * b.z;
        Some((b / point.w, 1.0 / point.w, point.z / point.w * 0.5 + 0.5))
    };
    let (q, inv_w, depth) = at(centre)?;
    let (qx, inv_wx, depth_x) = at(centre + DVec2::X)?;
    let (qy, inv_wy, depth_y) = at(centre + DVec2::Y)?;
    // Differences over one pixel are the gradients of these affine functions.
    let gradient = |dx: f64, dy: f64| DVec2::new(dx, dy).length();
    let inv_w_error = gradient(inv_wx - inv_w, inv_wy - inv_w) * SNAP_PX;
    if inv_w <= 2.0 * inv_w_error {
        // Within a snap of the plane's vanishing line (with the tolerances' factor of 2),
        // where W reaches 0 and the weights grow without bound: no first-order error holds.
        // Coverage there is checked against exact clipping, the snap allowed, by
        // `triangles_crossing_the_near_plane_cover_their_clipped_projection`.
        return None;
    }
    let q_gradient = DVec3::from_array([0, 1, 2].map(|k| gradient(qx[k] - q[k], qy[k] - q[k])));
    let weights = q / inv_w;
    let weight_error = (q_gradient * SNAP_PX + weights.abs() * inv_w_error) / inv_w;
    let depth_error = gradient(depth_x - depth, depth_y - depth) * SNAP_PX;
    Some(ExpectedFragment { weights, depth, weight_error, depth_error })
}

/// The weights `b` (summing to one) of the clip-space vertices whose combination projects to
/// NDC point `p`: the perspective-correct barycentrics of `p`, or `None` on a degenerate
/// triangle.
fn perspective_weights(triangle: &ClipTriangle, p: DVec2) -> Option<DVec3> {
    // Σ bᵢ (xᵢ − p.x wᵢ) = 0, Σ bᵢ (yᵢ − p.y wᵢ) = 0, Σ bᵢ = 1.
    let column = |v: Vec4| {
        let v = v.as_dvec4();
        DVec3::new(v.x - p.x * v.w, v.y - p.y * v.w, 1.0)
    };
    let system = DMat3::from_cols(column(triangle[0]), column(triangle[1]), column(triangle[2]));
    (system.determinant().abs() > 1e-12).then(|| system.inverse() * DVec3::Z)
}

/// A triangle crossing both the near and the far plane, as a perspective camera (fov 106.5°,
/// near 1.624, far 121.7, 104 × 15 pixels) projects it: one vertex just past the near plane,
/// one behind the eye, one beyond the far plane. Clipping leaves a polygon whose edge on the
/// far plane is 0.06 px long, and snapping turns the last triangle of its fan, a sliver
/// along that edge, over: it overlaps its neighbour (pixel (28, 10) gets two fragments) and
/// is back-facing, so culling front faces leaves it standing although the triangle faces
/// the camera.
#[test]
fn a_clipped_triangle_covers_no_pixel_twice_and_has_one_facing() {
    let size = (104, 15);
    let triangle = [
        Vec4::new(-3.043_982_5, -2.759_129_8, -0.390_594_12, 2.825_073_7),
        Vec4::new(-0.239_130_35, -0.346_178_47, -8.4273, -5.0),
        Vec4::new(0.0, 2.117_716, 128.372_36, 128.1973),
    ];
    for rasterizer in RASTERIZERS {
        let hits = coverage_counts(&[triangle], size, 8, rasterizer, CullMode::None);
        assert!(hits.contains(&1), "the triangle is visible");
        assert!(hits.iter().all(|&n| n <= 1), "{rasterizer:?} covers pixels twice:\n{}", mask_text(&hits, size.0));
        let culled = coverage_counts(&[triangle], size, 8, rasterizer, CullMode::Front);
        assert!(culled.iter().all(|&n| n == 0), "{rasterizer:?}, front faces culled:\n{}", mask_text(&culled, size.0));
    }
}

/// Negating all four coordinates keeps the projected position but puts the vertex behind
/// the camera (w < 0): a pipeline that divided before clipping would draw these.
#[test]
fn triangles_entirely_behind_the_camera_draw_nothing() {
    let size = (40, 30);
    let visible: [ClipTriangle; 3] = [
        [Vec4::new(-1.0, -1.0, 0.0, 1.0), Vec4::new(1.0, -1.0, 0.0, 1.0), Vec4::new(0.0, 1.0, 0.0, 1.0)],
        [Vec4::new(-0.5, -0.5, 0.2, 2.0), Vec4::new(1.5, -0.2, 0.9, 1.5), Vec4::new(0.3, 0.8, -0.3, 0.5)],
        [Vec4::new(-30.0, -30.0, 0.0, 1.0), Vec4::new(30.0, -30.0, 0.0, 1.0), Vec4::new(0.0, 30.0, 0.0, 1.0)],
    ];
    let camera = Camera::default();
    let behind_the_eye = [DVec3::new(-3.0, -2.0, 1.0), DVec3::new(3.0, -2.0, 2.0), DVec3::new(0.0, 3.0, 0.5)]
        .map(|v| project(&camera, size, v));
    for rasterizer in RASTERIZERS {
        for triangle in &visible {
            let shown = coverage_counts(&[*triangle], size, 8, rasterizer, CullMode::None);
            assert!(shown.contains(&1), "{triangle:?} is visible");
            let mirrored = triangle.map(|v| -v);
            let hits = coverage_counts(&[mirrored], size, 8, rasterizer, CullMode::None);
            assert!(hits.iter().all(|&n| n == 0), "{rasterizer:?} drew {mirrored:?}:\n{}", mask_text(&hits, size.0));
        }
        let hits = coverage_counts(&[behind_the_eye], size, 8, rasterizer, CullMode::None);
        assert!(hits.iter().all(|&n| n == 0), "{rasterizer:?} drew a triangle behind the eye");
    }
}
