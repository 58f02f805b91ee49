use glam::Vec4;

use super::*;
use crate::framebuffer::{Framebuffer, NO_TRIANGLE};
use crate::samples::Viewport;
use crate::setup::{SetUp, setup_polygon};
use crate::shader::ClipVertex;
use crate::state::CullMode;

/// A triangle over the right-hand tiles of `target` and on beyond its right edge, within
/// the lane path's extent: window corners (40, −2), (100, −2), (40, 50).
fn beyond_the_right_edge(target: &Framebuffer) -> TriangleSetup {
    let (w, h) = (target.width() as f32, target.height() as f32);
    let clip = |x: f32, y: f32| ClipVertex {
        position: Vec4::new(2.0 * x / w - 1.0, 2.0 * y / h - 1.0, 0.5, 1.0),
        varyings: (),
    };
    let mut set_up = SetUp::default();
    let viewport = Viewport::new(target.rect(), target.sample_pattern());
    setup_polygon(&[clip(40.0, -2.0), clip(100.0, -2.0), clip(40.0, 50.0)], viewport, CullMode::None, 0, &mut set_up);
    set_up.triangles[0]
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
            resolve_sample_visibility(&tri, 7, DepthMode::LESS_WRITE, pattern, &mut tile);
            let (rect, size, n) = (tile.rect, tile.size, tile.samples);
            for y in 0..size {
                for x in 0..size {
                    let inside = x < rect.x1 - rect.x0 && y < rect.y1 - rect.y0;
                    if rect.x0 < 48 && inside {
                        continue;
                    }
                    let ids = &tile.visibility[(y * size + x) as usize * n..][..n];
                    let want = if inside { 7 } else { NO_TRIANGLE };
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
