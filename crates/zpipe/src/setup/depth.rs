//! Window depth from a triangle's edge values: the plane every path interpolates with, and
//! the clamp to [0, 1] that matches the lanes' bit for bit.

use super::{Edge, FixedPoint};

/// Window depth as a function of two of a triangle's edge values, each less its fill-rule
/// minimum (`Eᵢ′ = Eᵢ − minᵢ`, what the lane rasterizer keeps):
/// `z = base + slopes[0] · E₀′ + slopes[1] · E₁′`, left to right, clamped to [0, 1].
///
/// It is the depth `d₀ b₀ + d₁ b₁ + d₂ b₂` of the vertices interpolated with the barycentrics
/// `bᵢ = Eᵢ / 2A`, rewritten with `b₂ = 1 − b₀ − b₁` (the edge values sum to `2A` exactly):
/// two products and two sums per sample instead of six products, and the minimums folded
/// into `base`, so that the lanes add nothing back. Every path (lanes, scalar, the reference
/// rasterizer, a shader that reads depth) uses this one formula, so they agree bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthPlane {
    /// The depth where `E₀′ = E₁′ = 0`: vertex 2's, plus each slope whose edge's minimum is 1.
    pub base: f32,
    /// `(dᵢ − d₂) / 2A` for edges 0 and 1.
    pub slopes: [f32; 2],
}

impl DepthPlane {
    /// The plane through depths `d` at the vertices of a triangle with `1 / 2A = inv_area`
    /// whose edges 0 and 1 have the fill-rule minimums `min`.
    #[must_use]
    pub fn new(d: [f32; 3], inv_area: f32, min: [i64; 2]) -> Self {
        let slopes = [(d[0] - d[2]) * inv_area, (d[1] - d[2]) * inv_area];
        Self { base: d[2] + slopes[0] * min[0] as f32 + slopes[1] * min[1] as f32, slopes }
    }

    /// The depth, unclamped, where the edge values less their minimums are `e0` and `e1`
    /// (as `f32`).
    #[inline]
    #[must_use]
    pub fn at(&self, e0: f32, e1: f32) -> f32 {
        self.base + self.slopes[0] * e0 + self.slopes[1] * e1
    }
}

/// How far inside [0, 1] a triangle's depth plane must be at its vertices for the clamp to
/// change nothing inside it
/// ([`TriangleSetup::depth_may_leave_range`](super::TriangleSetup::depth_may_leave_range)).
/// Inside the triangle the plane's exact values lie between its values at the vertices (the
/// edge values are in [0, 2A] and sum to it), and `f32` rounding moves a computed depth, or a
/// vertex's value, by a few units in the last place of terms of size at most about 2 (each
/// slope times its edge value is a vertex depth difference times a barycentric): a few 10⁻⁷,
/// 15 times less than the margin.
pub const CLAMP_FREE_MARGIN: f32 = 1.0 / 65536.0;

/// `z` clamped to [0, 1] by two tests, the way SSE's `maxps` and `minps` with `z` first
/// do it (so the lane rasterizer gives the same bits): 0 for NaN and for −0.
#[inline]
#[must_use]
pub fn clamp_depth(z: f32) -> f32 {
    let z = if z > 0.0 { z } else { 0.0 };
    if z < 1.0 { z } else { 1.0 }
}

/// A triangle's window depth from its raw edge values: its [`DepthPlane`] and the fill-rule
/// minimums of edges 0 and 1 that the plane takes off them.
#[derive(Clone, Copy, Debug)]
pub struct EdgeDepth {
    plane: DepthPlane,
    min: [i64; 2],
}

impl EdgeDepth {
    /// The depth of `plane`, the plane of the triangle with (positive-order) vertices `v`.
    #[inline]
    pub(super) fn new(plane: DepthPlane, v: [FixedPoint; 3]) -> Self {
        Self { plane, min: depth_minimums(v) }
    }

    /// The depth where the edge values are `e`, clamped to [0, 1].
    #[inline]
    #[must_use]
    pub fn at(&self, e: [i64; 3]) -> f32 {
        clamp_depth(self.plane.at((e[0] - self.min[0]) as f32, (e[1] - self.min[1]) as f32))
    }
}

/// The fill-rule minimums of edges 0 and 1 of the triangle with (positive-order) vertices `v`.
#[inline]
pub(super) fn depth_minimums([a, b, c]: [FixedPoint; 3]) -> [i64; 2] {
    [Edge::new(b, c).min, Edge::new(c, a).min]
}
