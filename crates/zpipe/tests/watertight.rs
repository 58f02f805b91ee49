//! Watertightness: triangulated rectangles cover every pixel centre inside exactly once, and
//! with multisampling every sample point inside exactly once, whatever the rasterizer, the
//! tile size and the triangles' order and winding.

mod common;

use common::{ClipTriangle, RASTERIZERS, TILE_SIZES, at_raster, coverage_counts, mask_text, sample_coverage_counts};
use glam::Vec4;
use proptest::prelude::*;
use proptest::{array, collection};
use zpipe::CullMode;
use zpipe::samples::SamplePattern;

/// Sub-pixel units per pixel (8 sub-pixel bits), written out rather than taken from the
/// crate: the test states the format it expects.
const SUBPIXEL: i64 = 256;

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
    rectangle_owns_sample(rect, x, y, [0, 0])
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
