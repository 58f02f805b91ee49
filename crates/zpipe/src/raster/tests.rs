use glam::Vec4;

use super::*;
use crate::framebuffer::{Framebuffer, MIN_TRIANGLE_ID, NO_TRIANGLE};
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
    let (w, h) = (target.width() as f32, target.height() as f32);
    let clip = |(x, y): (f32, f32)| ClipVertex {
        position: Vec4::new(2.0 * x / w - 1.0, 2.0 * y / h - 1.0, z, 1.0),
        varyings: (),
    };
    let mut set_up = SetUp::default();
    let viewport = Viewport::new(target.rect(), target.sample_pattern());
    setup_polygon(&corners.map(clip), viewport, CullMode::None, 0, &mut set_up);
    set_up.triangles[0]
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

/// Border tiles 5 pixels wide: lane groups of four pixels (one sample) or two (two samples)
/// reach past them, where the triangle goes on. Every pixel of the image right of x = 48 is
/// covered, and the padding keeps its clear.
#[test]
fn lane_groups_past_a_border_tile_leave_its_padding_alone() {
    for samples in [1, 2] {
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
