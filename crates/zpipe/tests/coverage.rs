//! Which pixels a triangle covers.
//!
//! * The tiled rasterizer against the reference rasterizer, bit for bit, on random triangles
//!   of every awkward kind.
//! * Watertightness: triangulated rectangles cover every pixel centre inside exactly once,
//!   and with multisampling every sample point inside exactly once.
//! * The fill rule on centres exactly on vertices and edges, as hand-drawn masks.

mod common;

use common::{
    CULL_MODES, ClipTriangle, RASTERIZERS, TILE_SIZES, any_magnitude, at_raster, bit_difference, coverage_counts,
    mask_text, raster_triangle, render_tagged, render_tagged_samples, sample_coverage_counts,
};
use glam::Vec4;
use proptest::prelude::*;
use proptest::{array, collection, sample};
use zpipe::samples::{SAMPLE_COUNTS, SamplePattern};
use zpipe::{CullMode, RasterState, Rasterizer};

/// Sub-pixel units per pixel (8 sub-pixel bits).
const SUBPIXEL: i64 = 256;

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

/// An axis-aligned rectangle in raster space, in sub-pixel units (y down, so `y0` is the top).
#[derive(Clone, Copy, Debug)]
struct Rect {
    x0: i64,
    y0: i64,
    x1: i64,
    y1: i64,
}

/// Whether the centre of pixel `(x, y)` lies in the rectangle `[x0, x1] × [y0, y1]` (sub-pixel
/// units, raster space) as the fill rule decides it: centres on the left and bottom edges
/// are inside, centres on the right and top edges are not.
fn rectangle_owns_centre(rect: Rect, x: u32, y: u32) -> bool {
    let (cx, cy) = (i64::from(x) * SUBPIXEL + SUBPIXEL / 2, i64::from(y) * SUBPIXEL + SUBPIXEL / 2);
    rect.x0 <= cx && cx < rect.x1 && rect.y0 < cy && cy <= rect.y1
}

/// The clip-space position of a raster point in sub-pixel units. Sub-pixel values are exact in
/// `f32` and survive the round trip through NDC to the same snapped value.
fn subpixel_vertex([x, y]: [i64; 2], (width, height): (u32, u32)) -> Vec4 {
    at_raster(x as f32 / SUBPIXEL as f32, y as f32 / SUBPIXEL as f32, width, height)
}

/// Image size for the watertightness tests: not a multiple of any tile size.
const WATERTIGHT_SIZE: (u32, u32) = (61, 47);

/// A sub-pixel coordinate in `lo..hi`; a third of them exactly on a pixel centre.
fn coordinate(lo: i64, hi: i64) -> impl Strategy<Value = i64> {
    prop_oneof![2 => lo..hi, 1 => (lo / SUBPIXEL..hi / SUBPIXEL).prop_map(|p| p * SUBPIXEL + SUBPIXEL / 2)]
}

/// An interval of at least two pixels within `lo..hi`.
fn interval(lo: i64, hi: i64) -> impl Strategy<Value = (i64, i64)> {
    (coordinate(lo, hi), coordinate(lo, hi))
        .prop_filter("at least two pixels wide", |(a, b)| (a - b).abs() >= 2 * SUBPIXEL)
        .prop_map(|(a, b)| (a.min(b), a.max(b)))
}

/// Rectangles inside the image or reaching up to three pixels past its borders.
fn rectangle() -> impl Strategy<Value = Rect> {
    let (w, h) = (i64::from(WATERTIGHT_SIZE.0), i64::from(WATERTIGHT_SIZE.1));
    let margin = 3 * SUBPIXEL;
    (interval(-margin, w * SUBPIXEL + margin), interval(-margin, h * SUBPIXEL + margin))
        .prop_map(|((x0, x1), (y0, y1))| Rect { x0, y0, x1, y1 })
}

/// `a + (b − a) · t`, rounded to the sub-pixel grid.
fn between(a: i64, b: i64, t: f64) -> i64 {
    a + ((b - a) as f64 * t).round() as i64
}

/// The rectangle's boundary, clockwise as displayed from the top-left corner, with extra
/// vertices at the given fractions along each side.
fn boundary(rect: Rect, extra: &[Vec<f64>; 4]) -> Vec<[i64; 2]> {
    let corners = [[rect.x0, rect.y0], [rect.x1, rect.y0], [rect.x1, rect.y1], [rect.x0, rect.y1]];
    let mut ring = Vec::new();
    for (side, fractions) in extra.iter().enumerate() {
        let (a, b) = (corners[side], corners[(side + 1) % 4]);
        ring.push(a);
        let mut fractions = fractions.clone();
        fractions.sort_by(f64::total_cmp);
        ring.extend(fractions.iter().map(|&t| [between(a[0], b[0], t), between(a[1], b[1], t)]));
    }
    ring
}

/// Whether the sample `offset` sub-pixels from the centre of pixel `(x, y)` lies in the
/// rectangle as the fill rule decides it (as [`rectangle_owns_centre`]).
fn rectangle_owns_sample(rect: Rect, x: u32, y: u32, offset: [i32; 2]) -> bool {
    let (sx, sy) = (
        i64::from(x) * SUBPIXEL + SUBPIXEL / 2 + i64::from(offset[0]),
        i64::from(y) * SUBPIXEL + SUBPIXEL / 2 + i64::from(offset[1]),
    );
    rect.x0 <= sx && sx < rect.x1 && rect.y0 < sy && sy <= rect.y1
}

/// Sample counts the watertightness tests try with multisampling.
const WATERTIGHT_SAMPLES: [u32; 2] = [4, 16];

/// Asserts that `triangles` cover exactly the samples the rectangle owns, each once, with
/// both rasterizers, with 4 and 16 samples per pixel (in the smallest tiles, which the
/// most triangles straddle).
fn assert_covers_samples_once(triangles: &[ClipTriangle], rect: Rect) -> Result<(), TestCaseError> {
    let (w, h) = WATERTIGHT_SIZE;
    for samples in WATERTIGHT_SAMPLES {
        let pattern = SamplePattern::with_count(samples).expect("a pattern");
        let expected: Vec<u32> = (0..h)
            .flat_map(|y| {
                (0..w).flat_map(move |x| pattern.offsets().map(move |o| rectangle_owns_sample(rect, x, y, o)))
            })
            .map(u32::from)
            .collect();
        for rasterizer in RASTERIZERS {
            let hits = sample_coverage_counts(triangles, WATERTIGHT_SIZE, (TILE_SIZES[0], samples), rasterizer);
            let wrong = hits.iter().zip(&expected).position(|(a, b)| a != b);
            prop_assert!(
                wrong.is_none(),
                "{rasterizer:?}, {samples} samples: sample {} of pixel {} covered {} times, expected {}",
                wrong.unwrap_or(0) % samples as usize,
                wrong.unwrap_or(0) / samples as usize,
                hits[wrong.unwrap_or(0)],
                expected[wrong.unwrap_or(0)],
            );
        }
    }
    Ok(())
}

/// Asserts that `triangles` cover exactly the centres the rectangle owns, each once, with both
/// rasterizers and every tile size, and exactly its samples with multisampling.
fn assert_covers_rectangle_once(triangles: &[ClipTriangle], rect: Rect) -> Result<(), TestCaseError> {
    assert_covers_samples_once(triangles, rect)?;
    let (w, h) = WATERTIGHT_SIZE;
    let expected: Vec<u32> =
        (0..h).flat_map(|y| (0..w).map(move |x| u32::from(rectangle_owns_centre(rect, x, y)))).collect();
    for rasterizer in RASTERIZERS {
        for tile_size in TILE_SIZES {
            let hits = coverage_counts(triangles, WATERTIGHT_SIZE, tile_size, rasterizer, CullMode::None);
            prop_assert!(
                hits == expected,
                "{rasterizer:?}, tiles of {tile_size}:\ngot\n{}\nexpected\n{}",
                mask_text(&hits, w),
                mask_text(&expected, w)
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// A fan around an interior point, with extra vertices along the sides (so sides are
    /// split into collinear edges), in either winding.
    #[test]
    fn a_fan_over_a_rectangle_covers_each_centre_inside_exactly_once(
        rect in rectangle(),
        centre in (0.05f64..0.95, 0.05f64..0.95),
        extra in array::uniform4(collection::vec(0.01f64..0.99, 0..3)),
        reversed in any::<bool>(),
    ) {
        let hub = [between(rect.x0, rect.x1, centre.0), between(rect.y0, rect.y1, centre.1)];
        let mut ring = boundary(rect, &extra);
        if reversed {
            ring.reverse();
        }
        let triangles: Vec<ClipTriangle> = (0..ring.len())
            .map(|i| [hub, ring[i], ring[(i + 1) % ring.len()]].map(|p| subpixel_vertex(p, WATERTIGHT_SIZE)))
            .collect();
        assert_covers_rectangle_once(&triangles, rect)?;
    }

    /// A grid of jittered points (boundary points slide only along their side), each cell
    /// split along a random diagonal. Jitter of at most a tenth of a cell keeps every
    /// triangle's winding, so the triangles tile the rectangle.
    #[test]
    fn a_jittered_grid_over_a_rectangle_covers_each_centre_inside_exactly_once(
        rect in rectangle(),
        (columns, rows, jitter, diagonals) in (1usize..=5, 1usize..=5).prop_flat_map(|(c, r)| {
            let jitter = collection::vec((-0.1f64..0.1, -0.1f64..0.1), (c + 1) * (r + 1));
            (Just(c), Just(r), jitter, collection::vec(any::<bool>(), c * r))
        }),
    ) {
        let point = |i: usize, j: usize| {
            let (jx, jy) = jitter[j * (columns + 1) + i];
            // Point k of n along [lo, hi], moved by `offset` cells unless it is a corner or edge.
            let slide = |lo: i64, hi: i64, k: usize, n: usize, offset: f64| {
                let t = k as f64 / n as f64;
                if k == 0 || k == n { between(lo, hi, t) } else { between(lo, hi, t + offset / n as f64) }
            };
            [slide(rect.x0, rect.x1, i, columns, jx), slide(rect.y0, rect.y1, j, rows, jy)]
        };
        let mut triangles = Vec::new();
        for j in 0..rows {
            for i in 0..columns {
                let [a, b, c, d] = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
                let halves = if diagonals[j * columns + i] { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
                triangles.extend(halves.map(|t| t.map(|p| subpixel_vertex(p, WATERTIGHT_SIZE))));
            }
        }
        assert_covers_rectangle_once(&triangles, rect)?;
    }
}

/// The two halves of NDC [−1, 1]² share the diagonal, which passes through pixel centres of
/// square images; every pixel must be covered by exactly one of them.
#[test]
fn two_halves_of_the_screen_cover_every_pixel_exactly_once() {
    let (bl, br, tr, tl) = (
        Vec4::new(-1.0, -1.0, 0.0, 1.0),
        Vec4::new(1.0, -1.0, 0.0, 1.0),
        Vec4::new(1.0, 1.0, 0.0, 1.0),
        Vec4::new(-1.0, 1.0, 0.0, 1.0),
    );
    let counter_clockwise = [[bl, br, tr], [bl, tr, tl]];
    let clockwise = counter_clockwise.map(|[a, b, c]| [a, c, b]);
    for size in [(37, 23), (64, 64)] {
        for triangles in [counter_clockwise, clockwise] {
            for rasterizer in RASTERIZERS {
                for tile_size in TILE_SIZES {
                    let hits = coverage_counts(&triangles, size, tile_size, rasterizer, CullMode::None);
                    assert!(
                        hits.iter().all(|&n| n == 1),
                        "{size:?}, {rasterizer:?}, tiles of {tile_size}:\n{}",
                        mask_text(&hits, size.0)
                    );
                }
            }
        }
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
