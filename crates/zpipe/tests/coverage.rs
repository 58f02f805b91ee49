//! Which pixels a triangle covers.
//!
//! * The tiled rasterizer against the reference rasterizer, bit for bit, on random triangles
//!   of every awkward kind.
//! * The fill rule on centres exactly on vertices and edges, as hand-drawn masks.
//!
//! Watertightness: `watertight.rs`.

mod common;

use common::{
    CULL_MODES, ClipTriangle, RASTERIZERS, TILE_SIZES, any_magnitude, bit_difference, coverage_counts, mask_text,
    raster_triangle, render_tagged, render_tagged_samples,
};
use glam::Vec4;
use proptest::prelude::*;
use proptest::{array, collection, sample};
use zpipe::samples::SAMPLE_COUNTS;
use zpipe::{CullMode, RasterState, Rasterizer};

/// A random scene for the oracle: an image, a tile size, samples per pixel and triangles in
/// clip space.
#[derive(Clone, Debug)]
struct OracleCase {
    size: (u32, u32),
    tile_size: u32,
    samples: u32,
    triangles: Vec<ClipTriangle>,
}

/// A vertex at NDC `(x, y, z)` with clip `w`: `(x·w, y·w, z·w, w)`.
fn from_ndc(x: f32, y: f32, z: f32, w: f32) -> Vec4 {
    Vec4::new(x * w, y * w, z * w, w)
}

/// A vertex in front of the camera with NDC x and y in `xy`.
fn visible_vertex(xy: f32) -> impl Strategy<Value = Vec4> {
    (-xy..xy, -xy..xy, -1.0f32..1.0, 0.1f32..4.0).prop_map(|(x, y, z, w)| from_ndc(x, y, z, w))
}

/// Ordinary triangles around the viewport, with perspective (w varies).
fn ordinary() -> impl Strategy<Value = ClipTriangle> {
    array::uniform3(visible_vertex(1.5))
}

/// Triangles with vertices far outside the viewport (up to ±10⁴ in NDC), which rely on the
/// guard band and on clamping the bounding box.
fn huge() -> impl Strategy<Value = ClipTriangle> {
    array::uniform3(prop_oneof![visible_vertex(1.5), visible_vertex(1e4)])
}

/// Raw clip-space triangles with w of either sign: vertices behind the camera and edges
/// crossing the near plane `z = −w`.
fn crossing_near() -> impl Strategy<Value = ClipTriangle> {
    array::uniform3(
        (-3.0f32..3.0, -3.0f32..3.0, -3.0f32..3.0, -2.0f32..2.0).prop_map(|(x, y, z, w)| Vec4::new(x, y, z, w)),
    )
}

/// Collinear and coincident vertices.
fn degenerate() -> impl Strategy<Value = ClipTriangle> {
    (visible_vertex(1.5), visible_vertex(1.5), -1.0f32..2.0, 0usize..3).prop_map(|(a, b, t, kind)| match kind {
        0 => [a, b, a.lerp(b, t)],
        1 => [a, b, a],
        _ => [a, a, a],
    })
}

/// Coordinates of every magnitude from 10⁻³⁰ to 10³⁰ and either sign, w included.
fn wild() -> impl Strategy<Value = ClipTriangle> {
    array::uniform3(array::uniform4(any_magnitude(-30.0..30.0)).prop_map(Vec4::from_array))
}

/// A triangle given by a raster-space centre and offsets in pixels, at random depth.
fn around(centre: (f32, f32), offsets: [(f32, f32); 3], z: [f32; 3], size: (u32, u32)) -> ClipTriangle {
    let mut tri = raster_triangle(offsets.map(|(dx, dy)| [centre.0 + dx, centre.1 + dy]), size.0, size.1);
    for (v, z) in tri.iter_mut().zip(z) {
        v.z = z;
    }
    tri
}

/// Triangles a few pixels across or smaller than a pixel, anywhere on (or just off) the image.
fn tiny(size: (u32, u32)) -> impl Strategy<Value = ClipTriangle> {
    let (w, h) = (size.0 as f32, size.1 as f32);
    let offset = (-1.5f32..1.5, -1.5f32..1.5);
    ((-2.0..w + 2.0, -2.0..h + 2.0), array::uniform3(offset), array::uniform3(-1.0f32..1.0))
        .prop_map(move |(centre, offsets, z)| around(centre, offsets, z, size))
}

/// Triangles of up to a few dozen pixels centred within two pixels of a tile corner.
fn at_tile_corner(size: (u32, u32), tile_size: u32) -> impl Strategy<Value = ClipTriangle> {
    let corner = (0..=size.0 / tile_size, 0..=size.1 / tile_size, -2.0f32..2.0, -2.0f32..2.0);
    let offset = (-24.0f32..24.0, -24.0f32..24.0);
    (corner, array::uniform3(offset), array::uniform3(-1.0f32..1.0)).prop_map(move |((tx, ty, dx, dy), offsets, z)| {
        let centre = ((tx * tile_size) as f32 + dx, (ty * tile_size) as f32 + dy);
        around(centre, offsets, z, size)
    })
}

/// One triangle of any of the kinds above.
fn triangle(size: (u32, u32), tile_size: u32) -> impl Strategy<Value = ClipTriangle> {
    prop_oneof![
        3 => ordinary(),
        2 => huge(),
        2 => crossing_near(),
        1 => degenerate(),
        1 => wild(),
        2 => tiny(size),
        2 => at_tile_corner(size, tile_size),
    ]
}

/// Images of 1 to 200 pixels a side, every tile size, every sample count (one sample in
/// half the cases), up to a dozen triangles.
fn oracle_case() -> impl Strategy<Value = OracleCase> {
    let samples = prop_oneof![1 => sample::select(SAMPLE_COUNTS.to_vec()), 1 => Just(1)];
    (1u32..=200, 1u32..=200, sample::select(TILE_SIZES.to_vec()), samples)
        .prop_flat_map(|(w, h, tile_size, samples)| {
            let size = (w, h);
            (Just(size), Just(tile_size), Just(samples), collection::vec(triangle(size, tile_size), 1..=12))
        })
        .prop_map(|(size, tile_size, samples, triangles)| OracleCase { size, tile_size, samples, triangles })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The reference rasterizer's framebuffer is laid out in 64-pixel tiles whatever the
    /// tiled one uses, so the comparison also shows that the tile size never changes a bit.
    /// Every sample's colour and depth is compared.
    #[test]
    fn tiled_rasterizer_matches_the_reference_bit_for_bit(case in oracle_case()) {
        let (tiled_layout, reference_layout) = ((case.tile_size, case.samples), (64, case.samples));
        for cull in CULL_MODES {
            for state in [RasterState::Z_BUFFER, RasterState::PAINTER] {
                let state = state.with_cull(cull);
                let render = |layout, rasterizer| render_tagged_samples(&case.triangles, case.size, layout, rasterizer, state);
                let tiled = render(tiled_layout, Rasterizer::Tiled);
                let reference = render(reference_layout, Rasterizer::Reference);
                let difference = bit_difference(&tiled, &reference);
                prop_assert!(difference.is_none(), "{state:?}: {}", difference.unwrap_or_default());
            }
        }
    }
}

/// The oracle's comparison must notice a single pixel whose coverage differs, and a depth
/// that differs while the colour does not.
#[test]
fn the_oracle_comparison_detects_one_pixel_and_depth_alone() {
    let render = |points, z| {
        let mut triangle = raster_triangle(points, 8, 8);
        triangle.iter_mut().for_each(|v| v.z = z);
        render_tagged(&[triangle], (8, 8), 8, Rasterizer::Tiled, RasterState::Z_BUFFER)
    };
    // Covers only the centre (3.5, 3.5); the same shifted right misses it; the same deeper
    // has the same colour.
    let covering = render([[3.3, 3.3], [3.8, 3.3], [3.3, 3.8]], 0.0);
    let missing = render([[3.6, 3.3], [4.1, 3.3], [3.6, 3.8]], 0.0);
    let deeper = render([[3.3, 3.3], [3.8, 3.3], [3.3, 3.8]], 0.5);
    assert_eq!(bit_difference(&covering, &covering.clone()), None);
    for other in [missing, deeper] {
        let difference = bit_difference(&covering, &other).expect("the framebuffers differ");
        assert!(difference.starts_with("1 pixel(s) differ; first at (3, 3)"), "{difference}");
    }
}

/// Rasterizes a triangle given in raster coordinates of an 8 × 8 viewport, in which
/// `x_ndc = x/4 − 1` and `y_ndc = 1 − y/4` are exact, and checks the mask with both
/// rasterizers and both windings.
fn assert_fill_mask(points: [[f32; 2]; 3], expected: [&str; 8]) {
    let expected = expected.join("\n");
    let [a, b, c] = points;
    for points in [[a, b, c], [a, c, b]] {
        let triangle = raster_triangle(points, 8, 8);
        for rasterizer in RASTERIZERS {
            let hits = coverage_counts(&[triangle], (8, 8), 8, rasterizer, CullMode::None);
            assert_eq!(mask_text(&hits, 8), expected, "{points:?} with {rasterizer:?}");
        }
    }
}

#[test]
fn centres_on_a_vertical_left_edge_are_covered() {
    // The edge x = 2.5 runs through the centres of column 2. Its end points, on the centres
    // of pixels (2, 1) and (2, 5), are not covered: the points just right of them are outside.
    assert_fill_mask(
        [[2.5, 1.5], [2.5, 5.5], [5.9, 3.4]],
        ["........", "........", "..##....", "..####..", "..##....", "........", "........", "........"],
    );
}

#[test]
fn centres_on_a_vertical_right_edge_are_not_covered() {
    // The mirror image of the left-edge triangle: column 5 is on the edge and stays empty.
    assert_fill_mask(
        [[5.5, 1.5], [5.5, 5.5], [2.1, 3.4]],
        ["........", "........", "....#...", "..###...", "....#...", "........", "........", "........"],
    );
}

#[test]
fn centres_on_a_horizontal_bottom_edge_are_covered() {
    // The edge y = 5.5 (the bottom as displayed, the triangle above it) runs through the
    // centres of row 5. Its left vertex, on the centre of pixel (1, 5), is covered too (it is on
    // a left edge and a bottom edge); its right vertex, on (6, 5), is not.
    assert_fill_mask(
        [[1.5, 5.5], [6.5, 5.5], [3.6, 2.1]],
        ["........", "........", "...#....", "...##...", "..####..", ".#####..", "........", "........"],
    );
}

#[test]
fn centres_on_a_horizontal_top_edge_are_not_covered() {
    // The edge y = 2.5 (the top as displayed, the triangle below it) runs through the centres
    // of row 2, which stays empty, vertices included.
    assert_fill_mask(
        [[1.5, 2.5], [6.5, 2.5], [3.6, 5.9]],
        ["........", "........", "........", "..####..", "...##...", "...#....", "........", "........"],
    );
}

#[test]
fn a_vertex_on_a_centre_is_covered_when_the_triangle_lies_to_its_right() {
    // The vertex sits on the centre of pixel (3, 3); the triangle opens to the right of it, and
    // a centre on a vertex belongs to the triangle that contains the points just right of it.
    assert_fill_mask(
        [[3.5, 3.5], [6.2, 1.9], [6.7, 4.8]],
        ["........", "........", ".....#..", "...###..", "......#.", "........", "........", "........"],
    );
}

#[test]
fn a_vertex_on_a_centre_is_not_covered_when_the_triangle_lies_to_its_left() {
    // The mirror image about x = 3.5 (the snapped vertices mirror exactly): every centre inside
    // mirrors, but the vertex's own centre (3, 3) is no longer covered.
    assert_fill_mask(
        [[3.5, 3.5], [0.8, 1.9], [0.3, 4.8]],
        ["........", "........", ".#......", ".##.....", "#.......", "........", "........", "........"],
    );
}

/// Front faces are counter-clockwise in window space (y up): culling removes the right ones,
/// and the fragment shader is told the facing (`TagShader` negates the id of back faces).
#[test]
fn counter_clockwise_triangles_are_front_faces() {
    let counter_clockwise = raster_triangle([[1.0, 7.0], [7.0, 7.0], [1.0, 1.0]], 8, 8);
    let [a, b, c] = counter_clockwise;
    let clockwise = [a, c, b];
    for rasterizer in RASTERIZERS {
        for (triangle, front) in [(counter_clockwise, true), (clockwise, false)] {
            let drawn = |cull| coverage_counts(&[triangle], (8, 8), 8, rasterizer, cull).contains(&1);
            assert!(drawn(CullMode::None));
            assert_eq!(drawn(CullMode::Back), front, "{rasterizer:?}, front = {front}, culling back faces");
            assert_eq!(drawn(CullMode::Front), !front, "{rasterizer:?}, front = {front}, culling front faces");
            let image = render_tagged(&[triangle], (8, 8), 8, rasterizer, RasterState::Z_BUFFER);
            assert_eq!(image.color(2, 4).x, if front { 1.0 } else { -1.0 }, "{rasterizer:?}, front = {front}");
        }
    }
}
