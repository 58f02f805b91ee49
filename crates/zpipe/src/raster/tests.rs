use glam::Vec4;

use super::*;
use crate::framebuffer::{Framebuffer, MIN_TRIANGLE_ID, NO_TRIANGLE};
use crate::raster_ref;
use crate::samples::Viewport;
use crate::setup::{SetUp, setup_polygon};
use crate::shader::ClipVertex;
use crate::state::CullMode;

/// A triangle over the right-hand tiles of `target` and on beyond its right edge, within
/// the lane path's extent: window corners (40, −2), (100, −2), (40, 50).
fn beyond_the_right_edge(target: &Framebuffer) -> TriangleSetup {
    window_triangle(target, [(40.0, -2.0), (100.0, -2.0), (40.0, 50.0)], 0.5)
}

/// The triangle of window corners `corners` at NDC depth `z`.
fn window_triangle(target: &Framebuffer, corners: [(f32, f32); 3], z: f32) -> TriangleSetup {
    window_triangle_at(target, corners, [z; 3]).expect("a triangle that covers a pixel")
}

/// The triangle of window corners `corners` at NDC depths `z`, if it covers a sample.
fn window_triangle_at(target: &Framebuffer, corners: [(f32, f32); 3], z: [f32; 3]) -> Option<TriangleSetup> {
    let (w, h) = (target.width() as f32, target.height() as f32);
    let clip = |((x, y), z): ((f32, f32), f32)| ClipVertex {
        position: Vec4::new(2.0 * x / w - 1.0, 2.0 * y / h - 1.0, z, 1.0),
        varyings: (),
    };
    let mut set_up = SetUp::default();
    let viewport = Viewport::new(target.rect(), target.sample_pattern());
    setup_polygon(&[0, 1, 2].map(|i| clip((corners[i], z[i]))), viewport, CullMode::None, 0, &mut set_up);
    set_up.triangles.first().copied()
}

/// The lanes keep a sample's newest triangle as the largest id (`maxps` on the ids' bits):
/// a nearer triangle drawn later takes over every sample, a farther one none, and one
/// beside leaves the others alone — with one sample per lane and with four.
#[test]
fn the_newest_nearer_triangle_keeps_each_sample() {
    for samples in [1, 4] {
        let mut target = Framebuffer::multisampled(24, 24, 32, samples).expect("a small framebuffer");
        let corners = [(1.0, 1.0), (23.0, 2.0), (3.0, 22.0)];
        let draws = [
            (corners, 0.0, 1),
            (corners, -0.5, 2),
            (corners, 0.5, 3),
            ([(20.0, 20.0), (24.0, 24.0), (20.0, 24.0)], 0.9, 4),
        ];
        let draws = draws.map(|(c, z, id)| (window_triangle(&target, c, z), MIN_TRIANGLE_ID + id));
        let pattern = target.sample_pattern();
        let mut tiles: Vec<_> = rayon::iter::ParallelIterator::collect(target.tiles_mut());
        let tile = &mut tiles[0];
        tile.clear_visibility(Some(1.0));
        for (tri, id) in &draws {
            resolve_sample_visibility(tri, *id, DepthMode::LESS_WRITE, pattern, tile);
        }
        let shown = |id: u32| tile.visibility.iter().filter(|&&i| i == MIN_TRIANGLE_ID + id).count();
        assert!(shown(2) > 200 * samples as usize, "{samples} samples: the nearer triangle shows");
        assert_eq!((shown(1), shown(3)), (0, 0), "{samples} samples: hidden, or drawn behind");
        assert!(
            shown(4) > 0
                && shown(2) + shown(4) + tile.visibility.iter().filter(|&&i| i == NO_TRIANGLE).count()
                    == tile.visibility.len()
        );
    }
}

/// Border tiles 5 pixels wide: lane groups of several pixels reach past them, where the
/// triangle goes on (with one sample four pixels; with two, two, or four in eight lanes;
/// with four, two in eight lanes). Every pixel of the image right of x = 48 is
/// covered, and the padding keeps its clear.
#[test]
fn lane_groups_past_a_border_tile_leave_its_padding_alone() {
    for samples in [1, 2, 4] {
        let mut target = Framebuffer::multisampled(69, 9, 8, samples).expect("a small framebuffer");
        let (tri, pattern) = (beyond_the_right_edge(&target), target.sample_pattern());
        let tiles: Vec<_> = rayon::iter::ParallelIterator::collect(target.tiles_mut());
        for mut tile in tiles {
            resolve_sample_visibility(&tri, MIN_TRIANGLE_ID + 7, DepthMode::LESS_WRITE, pattern, &mut tile);
            let (rect, size, n) = (tile.rect, tile.size, tile.samples);
            for y in 0..size {
                for x in 0..size {
                    let inside = x < rect.x1 - rect.x0 && y < rect.y1 - rect.y0;
                    if rect.x0 < 48 && inside {
                        continue;
                    }
                    let ids = &tile.visibility[(y * size + x) as usize * n..][..n];
                    let want = if inside { MIN_TRIANGLE_ID + 7 } else { NO_TRIANGLE };
                    assert!(
                        ids.iter().all(|&id| id == want),
                        "{samples} samples, tile {}, ({x}, {y}): {ids:?}",
                        tile.index
                    );
                }
            }
        }
    }
}

/// How [`z_buffer`] draws a triangle.
#[derive(Clone, Copy, PartialEq)]
enum Path {
    /// As the z-buffer pass does: lanes (the widest the CPU has), clamped or not as the
    /// plane asks.
    Lanes,
    /// The baseline lanes (SSE2's, whatever the CPU), clamped.
    Baseline,
    /// Lanes without the clamp, whatever the plane: the widest, or the baseline ones.
    Unclamped { baseline: bool },
    /// Sample by sample, always clamped.
    Scalar,
}

/// The lane loop for `tile`'s sample count, in the baseline lanes or the widest the CPU has.
fn lane_loop<const Z_BUFFER: bool, const CLAMP: bool>(args: LaneArgs<'_>, tile: &mut Tile<'_>, baseline: bool) {
    fn run<const N: usize, const Z_BUFFER: bool, const CLAMP: bool>(
        args: LaneArgs<'_>,
        tile: &mut Tile<'_>,
        baseline: bool,
    ) {
        let lane_loop = ResolveLanes::<N, Z_BUFFER, CLAMP> { args, tile };
        if baseline { lanes::with_baseline(lane_loop) } else { lanes::dispatch(lane_loop) }
    }
    match tile.samples {
        1 => run::<1, Z_BUFFER, CLAMP>(args, tile, baseline),
        2 => run::<2, Z_BUFFER, CLAMP>(args, tile, baseline),
        4 => run::<4, Z_BUFFER, CLAMP>(args, tile, baseline),
        8 => run::<8, Z_BUFFER, CLAMP>(args, tile, baseline),
        _ => run::<16, Z_BUFFER, CLAMP>(args, tile, baseline),
    }
}

/// The depths and ids `tri` leaves in the one tile of `target` over a depth clear of 2 (so
/// that a depth above 1 would show), drawn along `path`.
fn z_buffer(target: &mut Framebuffer, tri: &TriangleSetup, path: Path) -> Vec<(u32, u32)> {
    let (pattern, id, mode) = (target.sample_pattern(), MIN_TRIANGLE_ID, DepthMode::LESS_WRITE);
    let mut tiles: Vec<_> = rayon::iter::ParallelIterator::collect(target.tiles_mut());
    let tile = &mut tiles[0];
    tile.clear_visibility(Some(2.0));
    let args = (tri, tri.bbox.intersect(tile.rect).expect("a triangle in the tile"), id, mode);
    match path {
        Path::Lanes => resolve_sample_visibility(tri, id, mode, pattern, tile),
        Path::Baseline => lane_loop::<true, true>(args, tile, true),
        Path::Unclamped { baseline } => lane_loop::<true, false>(args, tile, baseline),
        Path::Scalar => resolve_samples_one_by_one(tri, id, mode, pattern, tile),
    }
    tile.depth.iter().map(|d| d.to_bits()).zip(tile.visibility.iter().copied()).collect()
}

/// With four samples or more the lanes skip the depth clamp for a plane whose values at the
/// vertices are all at least `CLAMP_FREE_MARGIN` inside [0, 1] (with one sample they always
/// clamp), and either way give the scalar path's bits; the loop without the clamp gives them
/// too wherever the plane stays inside, at any sample count. Slivers and steep triangles
/// with vertex depths at the ends of the range, at the margin and one unit in the last place
/// beyond it, and (as a vertex that clipping's rounding leaves just outside, or an unclipped
/// one) further out, where skipping the clamp must show.
#[test]
fn depths_at_the_ends_of_the_range_match_the_scalar_path_clamped_or_not() {
    let m = crate::setup::CLAMP_FREE_MARGIN;
    let ulp = |z: f32, k: i32| f32::from_bits(z.to_bits().wrapping_add_signed(k));
    // The first five are well inside the range; a third of the triangles take only those.
    let window =
        [2.0 * m, 1.0 - 2.0 * m, 0.25, 0.5, 0.75, 0.0, 1.0, m, 1.0 - m, ulp(m, -1), ulp(1.0 - m, 1), -0.25, 1.25];
    for samples in [1, 2, 4, 8, 16] {
        let mut target = Framebuffer::multisampled(24, 24, 32, samples).expect("a small framebuffer");
        let (mut seed, mut counts) = (12345u32, [0; 3]);
        let mut next = |range: f32| {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1 << 24) as f32 * range
        };
        for i in 0..300 {
            let corners = [0; 3].map(|_| (next(24.0), next(24.0)));
            let choices = if i % 3 == 0 { 5.0 } else { window.len() as f32 };
            let depths = [0; 3].map(|_| window[next(choices) as usize]);
            // NDC z whose window depth 0.5 · z + 0.5 is the one chosen.
            let Some(tri) = window_triangle_at(&target, corners, depths.map(|d| 2.0 * d - 1.0)) else { continue };
            let scalar = z_buffer(&mut target, &tri, Path::Scalar);
            assert!(z_buffer(&mut target, &tri, Path::Lanes) == scalar, "{samples} samples, {depths:?}: lanes differ");
            let baseline = z_buffer(&mut target, &tri, Path::Baseline);
            assert!(baseline == scalar, "{samples} samples, {depths:?}: baseline lanes differ");
            let unclamped = z_buffer(&mut target, &tri, Path::Unclamped { baseline: false });
            let same = unclamped == z_buffer(&mut target, &tri, Path::Unclamped { baseline: true });
            assert!(same, "{samples} samples, {depths:?}: unclamped lane widths differ");
            let clamp_matters = unclamped != scalar;
            let clamped = tri.depth_may_leave_range();
            assert!(clamped || !clamp_matters, "{samples} samples, {depths:?}: the clamp was needed");
            counts[if clamped { 1 + usize::from(clamp_matters) } else { 0 }] += 1;
        }
        // Each kind often enough: clamp-free, clamped without effect, clamped where it matters.
        assert!(counts.iter().all(|&c| c > 20), "{samples} samples: {counts:?}");
    }
}

/// The depths and ids of every tile of `target` (its padding too) after `triangles` are
/// drawn in order with `mode`, each through `draw(tri, id, tile)`.
fn draw_all(
    target: &mut Framebuffer,
    triangles: &[TriangleSetup],
    draw: impl Fn(&TriangleSetup, u32, &mut Tile<'_>),
) -> Vec<(u32, u32)> {
    let mut tiles: Vec<_> = rayon::iter::ParallelIterator::collect(target.tiles_mut());
    let mut left = Vec::new();
    for tile in &mut tiles {
        tile.clear_visibility(Some(0.75));
        for (k, tri) in triangles.iter().enumerate() {
            if tri.bbox.intersect(tile.rect).is_some() {
                draw(tri, MIN_TRIANGLE_ID + k as u32, tile);
            }
        }
        left.extend(tile.depth.iter().map(|d| d.to_bits()).zip(tile.visibility.iter().copied()));
    }
    left
}

/// The lane loops in the widest lanes the CPU has (eight with AVX2, where a group holds two
/// pixels at 4×; at 1× eight, which only the tests run) and in the baseline four leave the
/// sample-by-sample path's depths and ids, in every depth mode the lanes take and in border
/// tiles five pixels wide (where groups reach past the tile), for every sample count.
#[test]
fn every_lane_width_matches_the_scalar_path_in_every_depth_mode() {
    let modes = [
        DepthMode::LESS_WRITE,
        DepthMode { test: DepthTest::Less, write: false },
        DepthMode::ALWAYS_WRITE,
        DepthMode::OFF,
    ];
    let mut seed = 4242u32;
    let mut next = |range: f32| {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) as f32 / (1 << 24) as f32 * range
    };
    for samples in [1, 2, 4, 8, 16] {
        let mut target = Framebuffer::multisampled(21, 13, 8, samples).expect("a small framebuffer");
        let (w, h) = (target.width() as f32, target.height() as f32);
        let triangles: Vec<_> = (0..60)
            .filter_map(|_| {
                let corners = [0; 3].map(|_| (next(w + 8.0) - 4.0, next(h + 8.0) - 4.0));
                window_triangle_at(&target, corners, [0; 3].map(|_| next(2.4) - 1.2))
            })
            .collect();
        assert!(triangles.len() > 40, "{samples} samples: {} triangles", triangles.len());
        let pattern = target.sample_pattern();
        for mode in modes {
            let scalar = draw_all(&mut target, &triangles, |tri, id, tile| {
                resolve_samples_one_by_one(tri, id, mode, pattern, tile);
            });
            for baseline in [false, true] {
                let lanes = draw_all(&mut target, &triangles, |tri, id, tile| {
                    let args = (tri, tri.bbox.intersect(tile.rect).expect("a triangle in the tile"), id, mode);
                    if mode == DepthMode::LESS_WRITE {
                        lane_loop::<true, true>(args, tile, baseline);
                    } else {
                        lane_loop::<false, true>(args, tile, baseline);
                    }
                });
                assert!(lanes == scalar, "{samples} samples, {mode:?}, baseline lanes {baseline}: differ");
            }
        }
    }
}

/// Triangles for the span tests: corners on the 1/16-pixel grid of the sample offsets (in a
/// 32-pixel image, where window and NDC positions convert exactly), so that edges run
/// through samples, and slivers, nearly horizontal and nearly vertical edges, which put a
/// row's crossings anywhere.
fn span_test_triangles(target: &Framebuffer, count: u32) -> Vec<TriangleSetup> {
    let mut seed = 777u32;
    let mut next = |n: u32| {
        seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (seed >> 8) % n
    };
    let mut grid = |pixels: u32| next(pixels * 16) as f32 / 16.0;
    let corners = |i: u32, grid: &mut dyn FnMut(u32) -> f32| {
        let a = (grid(32), grid(32));
        match i % 4 {
            0 => [a, (grid(32), grid(32)), (grid(32), grid(32))],
            1 => [a, (a.0 + grid(2) - 1.0, a.1 + grid(2) - 1.0), (grid(32), grid(32))],
            2 => [a, (grid(32), a.1 + grid(1)), (grid(32), grid(32))],
            _ => [a, (a.0 + grid(1), grid(32)), (grid(32), grid(32))],
        }
    };
    (0..count).filter_map(|i| window_triangle_at(target, corners(i, &mut grid), [0.0; 3])).collect()
}

/// Each row's span holds every column with a sample inside the triangle (found by the
/// oracle, [`crate::raster_ref::sample_coverage`]), and is seldom wider: over all rows, less than half a column more at
/// the two ends together on average (measured: 0.13–0.18).
#[test]
fn row_spans_hold_every_covered_column_and_little_more() {
    for samples in [4, 8, 16] {
        let target = Framebuffer::multisampled(32, 32, 32, samples).expect("a small framebuffer");
        let pattern = target.sample_pattern();
        let (mut rows, mut slack) = (0, 0);
        for tri in span_test_triangles(&target, 300).iter().filter(|tri| fits_lanes(tri)) {
            let (edges, rect) = (tri.edges(), tri.bbox.intersect(target.rect()).expect("a triangle in the image"));
            let (cx, cy) = (pixel_centre(i64::from(rect.x0)), pixel_centre(i64::from(rect.y0)));
            let first = edges.map(|e| (e.at(cx, cy) - e.min) as i32);
            let mut spans = spans::RowSpans::new(&edges, first, pattern.offsets(), rect.x1 - rect.x0);
            for y in rect.y0..rect.y1 {
                let (start, end) = spans.next_row();
                let covered = |x: u32| pattern.offsets().any(|o| raster_ref::sample_coverage(tri, x, y, o).is_some());
                let columns: Vec<usize> =
                    (rect.x0..rect.x1).filter(|&x| covered(x)).map(|x| (x - rect.x0) as usize).collect();
                if let (Some(&lo), Some(&hi)) = (columns.first(), columns.last()) {
                    assert!(start <= lo && hi < end, "{samples} samples, row {y}: {start}..{end} misses {columns:?}");
                    slack += (end - start) - (hi + 1 - lo);
                } else {
                    slack += end - start;
                }
                rows += 1;
            }
        }
        assert!(rows > 2000 && 2 * slack < rows, "{samples} samples: {slack} columns of slack over {rows} rows");
    }
}

/// The lanes of a row's span ([`spans`], from 8 samples on) skip no covered sample: every
/// span test triangle leaves the sample-by-sample path's depths and ids.
#[test]
fn row_spans_skip_no_covered_sample() {
    for samples in [4, 8, 16] {
        let mut target = Framebuffer::multisampled(32, 32, 32, samples).expect("a small framebuffer");
        let triangles = span_test_triangles(&target, 900);
        assert!(triangles.len() > 600, "{samples} samples: only {} triangles", triangles.len());
        for tri in &triangles {
            let scalar = z_buffer(&mut target, tri, Path::Scalar);
            assert!(
                z_buffer(&mut target, tri, Path::Lanes) == scalar,
                "{samples} samples, {:?}: lanes differ",
                tri.vertices
            );
        }
    }
}
