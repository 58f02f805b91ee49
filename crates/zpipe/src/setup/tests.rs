use glam::Vec4;

use super::*;
use crate::fixed::pixel_centre;

fn clip(x: f32, y: f32) -> ClipVertex<()> {
    ClipVertex { position: Vec4::new(x, y, 0.0, 1.0), varyings: () }
}

const VIEWPORT: PixelRect = PixelRect { x0: 0, y0: 0, x1: 8, y1: 8 };

fn setup_all(polygon: &[ClipVertex<()>], cull: CullMode) -> SetUp<()> {
    let mut out = SetUp::default();
    setup_polygon(polygon, VIEWPORT.into(), cull, 0, &mut out);
    out
}

/// The one triangle a triangle sets up into, if any, and whether it is front-facing.
fn setup_one(tri: [ClipVertex<()>; 3], cull: CullMode) -> Option<(TriangleSetup, bool)> {
    let out = setup_all(&tri, cull);
    assert!(out.len() <= 1);
    out.triangles.first().map(|&t| (t, out.interpolants[0].front_facing))
}

#[test]
fn counter_clockwise_in_window_space_is_front_facing() {
    let ccw = [clip(-1.0, -1.0), clip(1.0, -1.0), clip(-1.0, 1.0)];
    assert!(setup_one(ccw, CullMode::None).unwrap().1);
    assert!(setup_one(ccw, CullMode::Front).is_none());
    assert!(setup_one(ccw, CullMode::Back).is_some());
    let cw = [clip(-1.0, -1.0), clip(-1.0, 1.0), clip(1.0, -1.0)];
    assert!(!setup_one(cw, CullMode::None).unwrap().1);
    assert!(setup_one(cw, CullMode::Back).is_none());
}

#[test]
fn edge_functions_are_positive_inside_and_match_orient2d() {
    let tri = [clip(-0.9, -0.8), clip(0.7, -0.2), clip(-0.1, 0.9)];
    let (s, _) = setup_one(tri, CullMode::None).unwrap();
    for (i, e) in s.edges().iter().enumerate() {
        let (a, b) = (s.vertex((i + 1) % 3), s.vertex((i + 2) % 3));
        assert!(e.at(s.vertex(i)[0], s.vertex(i)[1]) > 0);
        for p in [[0, 0], [1000, -77], [pixel_centre(3), pixel_centre(5)]] {
            assert_eq!(e.at(p[0], p[1]), orient2d(a, b, p));
        }
    }
}

#[test]
fn barycentrics_reproduce_the_vertices() {
    let tri = [clip(-0.9, -0.8), clip(0.7, -0.2), clip(-0.1, 0.9)];
    let (s, _) = setup_one(tri, CullMode::None).unwrap();
    for i in 0..3 {
        let v = s.vertex(i);
        let b = s.barycentrics(s.edges().map(|e| e.at(v[0], v[1])));
        for (j, bj) in b.iter().enumerate() {
            assert!((bj - f32::from(u8::from(i == j))).abs() < 1e-6, "{b:?}");
        }
    }
}

#[test]
fn degenerate_and_empty_triangles_are_dropped() {
    let line = [clip(-1.0, -1.0), clip(0.0, 0.0), clip(1.0, 1.0)];
    assert!(setup_one(line, CullMode::None).is_none());
    // A sliver between two rows of pixel centres covers nothing.
    let sliver = [clip(-0.9, 0.01), clip(0.9, 0.01), clip(0.0, 0.1)];
    assert!(setup_one(sliver, CullMode::None).is_none());
}

#[test]
fn a_fan_piece_flipped_by_snapping_is_dropped_and_the_polygon_keeps_one_facing() {
    // A counter-clockwise quad whose last vertex lies just right of the diagonal v0–v2:
    // the piece (v0, v2, v3) winds the wrong way.
    let quad = [clip(-1.0, -1.0), clip(1.0, -1.0), clip(1.0, 1.0), clip(0.5, 0.49)];
    let out = setup_all(&quad, CullMode::None);
    assert_eq!(out.len(), 1);
    assert!(out.interpolants[0].front_facing);
    assert!(setup_all(&quad, CullMode::Front).is_empty(), "the whole polygon is culled as front-facing");
}

/// The fill rule's owner test without jumps is `dx > 0 || (dx == 0 && dy < 0)` over the
/// whole fixed-point budget: signs, zeros and the largest differences.
#[test]
fn an_edge_owns_its_centres_when_left_or_bottom() {
    let limit = (crate::fixed::MAX_COORD_PX << crate::fixed::SUBPIXEL_BITS) * 2 - 1;
    let values = [-limit, -limit + 1, -65_536, -257, -1, 0, 1, 256, 65_536, limit - 1, limit];
    for dx in values {
        for dy in values {
            // The edge from a to b has dx = a.y − b.y and dy = b.x − a.x.
            let (a, b) = ([0, dx], [dy, 0]);
            let edge = Edge::new(a, b);
            assert_eq!((edge.dx, edge.dy), (dx, dy));
            let owns = dx > 0 || (dx == 0 && dy < 0);
            assert_eq!(edge.min, i64::from(!owns), "dx {dx}, dy {dy}");
        }
    }
}
