//! Stage 2a, clipping in homogeneous clip space (Sutherland–Hodgman).
//!
//! In: the three [`ClipVertex`]es of a triangle. Out: its [`Classification`] by outcodes —
//! outside a plane (dropped), inside all of them (the common case: drawn unchanged), or
//! crossing — and for a crossing triangle the convex polygon of up to [`MAX_POLYGON`]
//! vertices that is left of it, which the setup stage fans into triangles.
//!
//! Planes: near `z ≥ −w` and far `z ≤ w` exactly as OpenGL (no depth clamp), and, for `x`
//! and `y`, a guard band [`GUARD_BAND_PX`] pixels beyond the viewport instead of the
//! viewport's own edges. Triangles that cross the viewport edge are therefore not cut (the
//! rasterizer clamps its bounding box instead); only huge ones are, to keep snapped
//! coordinates inside the fixed-point budget.
//!
//! Every intersection is computed from the inside vertex towards the outside one, so two
//! triangles sharing an edge produce bit-identical new vertices on it and stay watertight.

use glam::{DVec4, Vec2, Vec4};

use crate::fixed::GUARD_BAND_PX;
use crate::shader::{ClipVertex, Varyings};

/// Planes a triangle may be clipped against.
const PLANES: usize = 6;

/// A triangle clipped by every plane grows by at most one vertex per plane.
pub const MAX_POLYGON: usize = 3 + PLANES;

/// The clip volume of one viewport: the near and far planes plus the x/y guard band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVolume {
    /// `|x| ≤ guard.x · w` and `|y| ≤ guard.y · w` keep a vertex inside the guard band.
    guard: Vec2,
}

impl ClipVolume {
    /// The clip volume for a viewport of `width × height` pixels.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        // x_window = (x/w + 1) · width/2 stays within [−G, width + G] ⇔ |x/w| ≤ 1 + 2G/width.
        let factor = |side: u32| 1.0 + 2.0 * GUARD_BAND_PX / side as f32;
        Self { guard: Vec2::new(factor(width), factor(height)) }
    }

    /// Signed distances to the planes (near, far, left, right, bottom, top); `≥ 0` is inside.
    #[inline]
    fn distances(&self, p: Vec4) -> [f32; PLANES] {
        let (gx, gy) = (self.guard.x * p.w, self.guard.y * p.w);
        [p.z + p.w, p.w - p.z, p.x + gx, gx - p.x, p.y + gy, gy - p.y]
    }

    /// The signed distance to plane `plane` (as [`ClipVolume::distances`]) in `f64`.
    #[inline]
    fn distance_f64(&self, p: DVec4, plane: usize) -> f64 {
        let (gx, gy) = (f64::from(self.guard.x) * p.w, f64::from(self.guard.y) * p.w);
        [p.z + p.w, p.w - p.z, p.x + gx, gx - p.x, p.y + gy, gy - p.y][plane]
    }

    /// One bit per plane the point is outside of; a NaN distance counts as outside.
    #[inline]
    #[must_use]
    pub fn outcode(&self, p: Vec4) -> u8 {
        self.distances(p).iter().enumerate().fold(0, |code, (i, &d)| code | (u8::from(d.is_nan() || d < 0.0) << i))
    }

    /// The [`ClipVolume::outcode`], plus [`NOT_FINITE`] for a position that is not finite:
    /// 0 exactly for the vertices [`classify`] counts as inside.
    #[inline]
    #[must_use]
    pub fn code(&self, p: Vec4) -> u8 {
        self.outcode(p) | if p.is_finite() { 0 } else { NOT_FINITE }
    }
}

/// The bit of [`ClipVolume::code`] for a position with a NaN or infinite coordinate.
pub const NOT_FINITE: u8 = 1 << PLANES;

/// Where a triangle lies relative to the clip volume.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Classification {
    /// Entirely outside one plane, or not finite: nothing to draw.
    Outside,
    /// Entirely inside every plane: draw it as it is (the common case, which costs only the
    /// outcodes).
    Inside,
    /// Crossing the planes whose bits are set: [`clip_triangle`] it.
    Crossing(u8),
}

/// A convex polygon in clip space, vertices in the triangle's winding order.
#[derive(Clone, Copy, Debug)]
pub struct Polygon<V> {
    vertices: [ClipVertex<V>; MAX_POLYGON],
    len: usize,
}

impl<V: Varyings> Polygon<V> {
    /// The vertices in order.
    #[must_use]
    pub fn vertices(&self) -> &[ClipVertex<V>] {
        &self.vertices[..self.len]
    }

    /// Appends `v`; `false` when the polygon is full.
    fn push(&mut self, v: ClipVertex<V>) -> bool {
        let Some(slot) = self.vertices.get_mut(self.len) else { return false };
        *slot = v;
        self.len += 1;
        true
    }
}

/// Classifies a triangle by its vertices' outcodes. A triangle with a NaN or infinite
/// coordinate has no meaningful inside and counts as outside.
#[must_use]
pub fn classify<V>(volume: &ClipVolume, tri: &[ClipVertex<V>; 3]) -> Classification {
    if !tri.iter().all(|v| v.position.is_finite()) {
        return Classification::Outside;
    }
    let codes = [0, 1, 2].map(|i| volume.outcode(tri[i].position));
    match (codes[0] & codes[1] & codes[2], codes[0] | codes[1] | codes[2]) {
        (0, 0) => Classification::Inside,
        (0, crossed) => Classification::Crossing(crossed),
        _ => Classification::Outside,
    }
}

/// Clips a triangle against the planes in `crossed` (from [`classify`]); `None` when nothing
/// is left.
#[must_use]
pub fn clip_triangle<V: Varyings>(volume: &ClipVolume, tri: &[ClipVertex<V>; 3], crossed: u8) -> Option<Polygon<V>> {
    let mut poly = Polygon { vertices: [tri[0]; MAX_POLYGON], len: 3 };
    poly.vertices[..3].copy_from_slice(tri);
    for plane in (0..PLANES).filter(|p| crossed & (1 << p) != 0) {
        poly = clip_polygon(volume, &poly, plane);
        if poly.len < 3 {
            return None;
        }
    }
    Some(poly)
}

/// One Sutherland–Hodgman pass: the part of `poly` inside `plane`.
///
/// In exact arithmetic a convex polygon gains at most one vertex per plane. Rounding can break
/// that only for degenerate input (vertices at the eye, where every plane meets, or
/// coordinates that overflow to infinity); such a polygon comes back empty (dropped) rather
/// than overflowing, and so does one with a non-finite intersection.
fn clip_polygon<V: Varyings>(volume: &ClipVolume, poly: &Polygon<V>, plane: usize) -> Polygon<V> {
    let mut out = Polygon { vertices: poly.vertices, len: 0 };
    let dropped = Polygon { vertices: poly.vertices, len: 0 };
    let verts = poly.vertices();
    for (i, &a) in verts.iter().enumerate() {
        let b = verts[(i + 1) % verts.len()];
        let (da, db) = (volume.distances(a.position)[plane], volume.distances(b.position)[plane]);
        let (a_in, b_in) = (da >= 0.0, db >= 0.0);
        if a_in && !out.push(a) {
            return dropped;
        }
        if a_in != b_in {
            let new = if a_in { intersect(volume, plane, a, b) } else { intersect(volume, plane, b, a) };
            if !new.position.is_finite() || !out.push(new) {
                return dropped;
            }
        }
    }
    out
}

/// The point where the edge from `inside` to `outside` meets `plane`.
///
/// Computed in `f64` from the `f32` vertices and rounded once: the weighted sum
/// `inside · (1 − t) + outside · t`, both weights from the plane distances (`d_in − d_out`
/// adds magnitudes, so neither cancels). In `f32`, `inside + (outside − inside) · t` rounds
/// relative to the inside vertex alone: a huge inside vertex next to a tiny outside one made
/// `t` round to 1 and the new vertex land at the origin, the middle of the viewport; and a
/// distance that cancels (`z = 10²³` against `z = −10²⁶`) or a weight below `f32`'s range
/// moved it by tens of pixels (`tests/clipping_analytic.rs`, `tests/regression/`).
fn intersect<V: Varyings>(
    volume: &ClipVolume,
    plane: usize,
    inside: ClipVertex<V>,
    outside: ClipVertex<V>,
) -> ClipVertex<V> {
    let (a, b) = (inside.position.as_dvec4(), outside.position.as_dvec4());
    // The f32 outcodes decided which side each vertex is on; f64 may round a distance
    // next to 0 to the other side, hence the clamps.
    let (d_in, d_out) = (volume.distance_f64(a, plane).max(0.0), volume.distance_f64(b, plane).min(0.0));
    let sum = d_in - d_out;
    let t = if sum > 0.0 { d_in / sum } else { 0.0 };
    let position = if sum > 0.0 { a * (-d_out / sum) + b * t } else { a };
    ClipVertex { position: position.as_vec4(), varyings: V::lerp(inside.varyings, outside.varyings, t as f32) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(x: f32, y: f32, z: f32, w: f32) -> ClipVertex<f32> {
        ClipVertex { position: Vec4::new(x, y, z, w), varyings: z }
    }

    #[test]
    fn triangles_inside_are_untouched_and_outside_are_dropped() {
        let volume = ClipVolume::new(100, 100);
        let inside = [vertex(0.0, 0.0, 0.0, 1.0), vertex(1.0, 0.0, 0.0, 1.0), vertex(0.0, 1.0, 0.0, 1.0)];
        assert_eq!(classify(&volume, &inside), Classification::Inside);
        let behind = [vertex(0.0, 0.0, -2.0, 1.0), vertex(1.0, 0.0, -2.0, 1.0), vertex(0.0, 1.0, -3.0, 1.0)];
        assert_eq!(classify(&volume, &behind), Classification::Outside);
        let nan = [vertex(0.0, 0.0, 0.0, 1.0), vertex(f32::NAN, 0.0, 0.0, 1.0), vertex(0.0, 1.0, 0.0, 1.0)];
        assert_eq!(classify(&volume, &nan), Classification::Outside);
    }

    #[test]
    fn the_near_plane_cuts_a_crossing_triangle_into_a_quad() {
        let volume = ClipVolume::new(100, 100);
        let tri = [vertex(0.0, 0.0, -3.0, 1.0), vertex(1.0, 0.0, 0.0, 1.0), vertex(0.0, 1.0, 0.0, 1.0)];
        assert_eq!(classify(&volume, &tri), Classification::Crossing(0b1), "only the near plane");
        let poly = clip_triangle(&volume, &tri, 0b1).expect("a polygon");
        assert_eq!(poly.vertices().len(), 4);
        for v in poly.vertices() {
            assert!(v.position.z >= -v.position.w - 1e-6);
            assert_eq!(v.varyings, v.position.z, "varyings follow the position");
        }
    }

    #[test]
    fn a_shared_edge_is_cut_at_the_same_point_from_both_sides() {
        let volume = ClipVolume::new(100, 100);
        let (a, b) = (vertex(0.3, 0.1, -5.0, 1.0), vertex(0.2, 0.7, 0.5, 1.0));
        let left = [a, b, vertex(-0.5, 0.0, 0.0, 1.0)];
        let right = [b, a, vertex(0.9, 0.2, 0.0, 1.0)];
        let points = |tri| {
            let Classification::Crossing(planes) = classify(&volume, &tri) else { panic!("expected a crossing") };
            let polygon = clip_triangle(&volume, &tri, planes).expect("a polygon");
            polygon.vertices().iter().map(|v| v.position).collect::<Vec<_>>()
        };
        let (l, r) = (points(left), points(right));
        let on_plane = |ps: &[Vec4]| ps.iter().copied().filter(|p| (p.z + p.w).abs() < 1e-6).collect::<Vec<_>>();
        assert!(on_plane(&l).iter().any(|p| on_plane(&r).contains(p)), "{l:?} vs {r:?}");
    }

    #[test]
    fn nan_positions_are_outside() {
        let volume = ClipVolume::new(10, 10);
        assert_eq!(volume.outcode(Vec4::new(0.0, 0.0, 0.0, f32::NAN)), 0b11_1111);
        assert_eq!(volume.outcode(Vec4::new(f32::NAN, 0.0, 0.0, 1.0)), 0b00_1100, "x planes only");
    }
}
