//! The exact answer for one clip-space triangle: clipped in `f64` (Sutherland–Hodgman)
//! against the near plane `z ≥ −w`, the far plane `z ≤ w` and a box one pixel outside the
//! viewport, projected to raster space, and each pixel centre tested against the polygon.
//! Nothing here uses the pipeline's clipper.

use glam::{DVec2, DVec4, Vec4};

/// How far, in pixels, the oracle's box lies outside the viewport. Pixel centres are half a
/// pixel inside it, so clipping there changes no centre's coverage.
const BOX_MARGIN_PX: f64 = 1.0;

/// Underflow in `f32`, in units of its roundoff: results below `2^-126` are denormal and off
/// by up to `2^-150` absolutely, which is `2^-126` roundoffs (`2^-24`) of 1. A weight `t`
/// that underflows (`10⁻⁵⁰` between vertices of `10⁻²³` and `10²⁷`) moves the new vertex by
/// that times both vertices; a product that does, by that alone.
const F32_UNDERFLOW: f64 = f32::MIN_POSITIVE as f64;

/// The unit roundoff of `f64`, `2^-53`.
const F64_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Roundings per vertex the oracle's own clipping may accumulate (as the pipeline's, see
/// `tolerance_px`).
const ORACLE_ROUNDINGS: f64 = 64.0;

/// How far, in pixels, the oracle's own vertices may be off before it gives up on a
/// triangle: the 10⁻³ px that `tolerance_px` leaves for it.
const ORACLE_ERROR_PX: f64 = 1e-3;

/// What the exact clipped polygon says about one pixel centre.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expected {
    /// More than the tolerance inside.
    Covered,
    /// More than the tolerance outside.
    Empty,
    /// Within the tolerance of an edge: either answer is right.
    OnEdge,
}

/// A clip-space vertex with the magnitude its floating-point error is proportional to.
#[derive(Clone, Copy, Debug)]
struct Tracked {
    position: DVec4,
    /// Per coordinate: its absolute value for an input vertex; `(1 + t) m_in + t m_out` (plus
    /// [`F32_UNDERFLOW`] terms) for one made at `t` along the edge from an inside vertex to
    /// an outside one (see `tolerance_px`).
    magnitude: DVec4,
}

/// The exactly clipped and projected polygon of a triangle.
#[derive(Clone, Debug)]
pub struct Exact {
    /// Raster-space vertices (pixels, y down), convex, in the triangle's winding.
    raster: Vec<DVec2>,
    /// The largest `(m_x + |x / w| m_w) / w · width / 2` (and likewise for y) of the clipped
    /// vertices: how many pixels `f32` rounding in the pipeline can move a vertex, per
    /// rounding of its coordinates.
    condition_px: f64,
    /// The largest `(m_z + |z / w| m_w) / w / 2` of the vertices clipped by the near and far
    /// planes only: the same for window depth.
    condition_depth: f64,
    /// The same vertices' error in pixels relative to their distance in viewport sizes:
    /// how far, per rounding, they move the interpolated depth at a pixel, in pixels of
    /// depth gradient.
    condition_far_px: f64,
}

impl Exact {
    /// The exact polygon of `triangle` in a `width × height` viewport; `None` when the
    /// triangle has a non-finite coordinate (the pipeline documents that it draws nothing)
    /// or a vertex at the origin of clip space (no point at all).
    pub fn new(triangle: &[Vec4; 3], (width, height): (u32, u32)) -> Option<Self> {
        if triangle.iter().any(|v| !v.is_finite() || *v == Vec4::ZERO) {
            return None;
        }
        let box_x = 1.0 + 2.0 * BOX_MARGIN_PX / f64::from(width);
        let box_y = 1.0 + 2.0 * BOX_MARGIN_PX / f64::from(height);
        let planes: [&dyn Fn(DVec4) -> f64; 6] = [
            &|p| p.z + p.w,
            &|p| p.w - p.z,
            &|p| box_x * p.w + p.x,
            &|p| box_x * p.w - p.x,
            &|p| box_y * p.w + p.y,
            &|p| box_y * p.w - p.y,
        ];
        let mut polygon: Vec<Tracked> =
            triangle.iter().map(|v| Tracked { position: v.as_dvec4(), magnitude: v.abs().as_dvec4() }).collect();
        let (near_far, sides) = planes.split_at(2);
        for distance in near_far {
            polygon = clip(&polygon, distance, &mut Vec::new());
        }
        // The pipeline's own vertices (before the guard band, which only cuts edges these
        // bound): what rounding does to them reaches a pixel's depth through interpolation.
        let (mut condition_depth, mut condition_far_px) = (0.0f64, 0.0f64);
        let side = f64::from(width.max(height));
        for v in polygon.iter().filter(|v| v.position.w > 0.0) {
            let (p, m) = (v.position, v.magnitude);
            let ndc = p.truncate() / p.w;
            let error = (m.truncate() + ndc.abs() * m.w) / p.w;
            condition_depth = condition_depth.max(error.z / 2.0);
            // A vertex `r` viewport sizes away contributes at most `1 / r` of its error to
            // a pixel inside the viewport (its barycentric weight there).
            let relative = (error.truncate() / ndc.truncate().abs().max(DVec2::ONE)).max_element();
            condition_far_px = condition_far_px.max(relative * side);
        }
        let half_side = DVec2::new(f64::from(width), f64::from(height)) / 2.0;
        // The oracle rounds too (in `f64`), with the same condition; a vertex it gets wrong
        // can cut away, or add, what is left after the next plane, so every vertex it makes
        // counts, not only the last ones.
        let mut created = Vec::new();
        for distance in sides {
            polygon = clip(&polygon, distance, &mut created);
        }
        let own_condition_px = created.iter().map(|v| raster_condition(v, half_side)).fold(0.0, f64::max);
        let mut condition_px = polygon.iter().map(|v| raster_condition(v, half_side)).fold(0.0, f64::max);
        if ORACLE_ROUNDINGS * F64_ROUNDOFF * own_condition_px > ORACLE_ERROR_PX {
            condition_px = f64::INFINITY;
        }
        let mut raster = Vec::with_capacity(polygon.len());
        for v in polygon.iter().filter(|v| v.position.w > 0.0) {
            let (p, m) = (v.position, v.magnitude);
            let ndc = p.truncate() / p.w;
            condition_depth = condition_depth.max((m.z + ndc.z.abs() * m.w) / p.w / 2.0);
            raster.push(DVec2::new((ndc.x + 1.0) * half_side.x, (1.0 - ndc.y) * half_side.y));
        }
        Some(Self { raster, condition_px, condition_depth, condition_far_px })
    }

    /// How many pixels a clipped vertex may be off per rounding (see `tolerance_px`); 0 for
    /// an empty polygon.
    pub fn condition_px(&self) -> f64 {
        self.condition_px
    }

    /// How much a clipped vertex's window depth may be off per rounding.
    pub fn condition_depth(&self) -> f64 {
        self.condition_depth
    }

    /// How many pixels of depth gradient the error of a vertex beyond the viewport is worth
    /// at a pixel inside it, per rounding.
    pub fn condition_far_px(&self) -> f64 {
        self.condition_far_px
    }

    /// Pixel `(x, y)`'s centre against the polygon, with `tolerance` pixels of doubt.
    pub fn classify(&self, x: u32, y: u32, tolerance: f64) -> Expected {
        let p = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
        let n = self.raster.len();
        if n == 0 {
            // Infinitely far from nothing: empty, unless the tolerance is infinite too.
            return if tolerance.is_finite() { Expected::Empty } else { Expected::OnEdge };
        }
        let edges = (0..n).map(|i| (self.raster[i], self.raster[(i + 1) % n]));
        let doubled_area: f64 = edges.clone().map(|(a, b)| a.perp_dot(b)).sum();
        let nearest = edges.clone().map(|(a, b)| segment_distance(a, b, p)).fold(f64::INFINITY, f64::min);
        if n >= 3 && doubled_area != 0.0 {
            // Signed distance to each edge's line, positive inside (convex polygon).
            let winding = doubled_area.signum();
            let inside = edges
                .filter(|(a, b)| a != b)
                .map(|(a, b)| winding * (b - a).perp_dot(p - a) / (b - a).length())
                .fold(f64::INFINITY, f64::min);
            if inside > tolerance {
                return Expected::Covered;
            }
            if inside > 0.0 {
                return Expected::OnEdge;
            }
        }
        if nearest > tolerance { Expected::Empty } else { Expected::OnEdge }
    }
}

/// How many pixels a vertex is off per rounding of its coordinates (relative to the
/// magnitudes it was made from): `d(x / w) = dx / w − (x / w) dw / w`, scaled to pixels.
/// Infinite for `w ≤ 0`, a vertex next to the origin of clip space, whose direction is lost.
fn raster_condition(v: &Tracked, half_side: DVec2) -> f64 {
    let (p, m) = (v.position, v.magnitude);
    if p.w <= 0.0 {
        return f64::INFINITY;
    }
    let ndc = p.truncate() / p.w;
    ((m.truncate().truncate() + ndc.truncate().abs() * m.w) / p.w * half_side).max_element()
}

/// One Sutherland–Hodgman pass in `f64`: the part of `polygon` where `distance ≥ 0`. New
/// vertices are convex combinations weighted by the distances; each is also appended to
/// `created`.
fn clip(polygon: &[Tracked], distance: &dyn Fn(DVec4) -> f64, created: &mut Vec<Tracked>) -> Vec<Tracked> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, &a) in polygon.iter().enumerate() {
        let b = polygon[(i + 1) % polygon.len()];
        let (da, db) = (distance(a.position), distance(b.position));
        if da >= 0.0 {
            out.push(a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            let (inside, outside, d_in, d_out) = if da >= 0.0 { (a, b, da, db) } else { (b, a, db, da) };
            // From the inside vertex, as the pipeline does: `t` and `1 − t` both exact to a
            // few roundings, since `d_in − d_out` adds magnitudes.
            let t = d_in / (d_in - d_out);
            let position = inside.position * (d_out.abs() / (d_in - d_out)) + outside.position * t;
            let magnitude = (1.0 + t) * inside.magnitude
                + t * outside.magnitude
                + (inside.magnitude + outside.magnitude + DVec4::ONE) * F32_UNDERFLOW;
            let new = Tracked { position, magnitude };
            out.push(new);
            created.push(new);
        }
    }
    out
}

/// The distance from `p` to the segment `a`–`b`.
fn segment_distance(a: DVec2, b: DVec2, p: DVec2) -> f64 {
    let ab = b - a;
    let t = if ab == DVec2::ZERO { 0.0 } else { ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0) };
    (a + ab * t - p).length()
}
