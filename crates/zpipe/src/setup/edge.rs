//! Edge functions in sub-pixel fixed point: the fill rule that decides the pixel centres
//! exactly on an edge, and the window depth read from a triangle's edge values — the plane
//! every path interpolates with, and the clamp to [0, 1] that matches the lanes bit for bit.

/// A point in raster space, snapped to sub-pixel fixed point.
pub type FixedPoint = [i64; 2];

/// The signed doubled area of `a, b, c` in raster space (positive: clockwise as displayed).
#[inline]
#[must_use]
pub fn orient2d(a: FixedPoint, b: FixedPoint, c: FixedPoint) -> i64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// A shift that puts an edge's `dx` above every bit of its `dy`, which is below `2^24` in
/// magnitude (the fixed-point budget), so that `dx · 2^32 − dy` has the sign of `dx`, or of
/// `−dy` when `dx` is 0: [`Edge::new`]'s fill-rule test without a jump.
const OWNER_SHIFT: u32 = 32;

/// One edge function `E(X, Y) = dx · X + dy · Y + c` in sub-pixel units, positive inside.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// Change of `E` per sub-pixel step in x.
    pub dx: i64,
    /// Change of `E` per sub-pixel step in y.
    pub dy: i64,
    /// `E` at the origin.
    pub c: i64,
    /// The smallest value of `E` that counts as covered: 0 for an edge that owns the pixel
    /// centres exactly on it (a left or bottom edge), 1 otherwise.
    pub min: i64,
}

impl Edge {
    /// The edge from `a` to `b` of a triangle with positive area.
    ///
    /// Fill rule (llvmpipe's, measured): a centre exactly on the edge is covered when the
    /// edge is a *left* edge (the inside lies towards +x) or a *bottom* edge as displayed
    /// (horizontal, the inside above it, towards −y in raster space).
    #[must_use]
    pub fn new(a: FixedPoint, b: FixedPoint) -> Self {
        let (dx, dy) = (a[1] - b[1], b[0] - a[0]);
        debug_assert!(dx.abs() < 1 << OWNER_SHIFT && dy.abs() < 1 << OWNER_SHIFT, "outside the budget");
        // `dx > 0 || (dx == 0 && dy < 0)` as the sign of one number: an edge's direction is
        // a coin toss, and the jumps of `||` and `&&` on it were mispredicted (one thread,
        // paired runs: cow −5 %, Igea 1080p −2 %, for 2 % more instructions).
        let owns_centres_on_it = (dx << OWNER_SHIFT) - dy > 0;
        Self { dx, dy, c: -(dx * a[0] + dy * a[1]), min: i64::from(!owns_centres_on_it) }
    }

    /// `E` at sub-pixel point `(x, y)`.
    #[inline]
    #[must_use]
    pub fn at(&self, x: i64, y: i64) -> i64 {
        self.dx * x + self.dy * y + self.c
    }

    /// Whether an edge-function value counts as inside under the fill rule.
    #[inline]
    #[must_use]
    pub fn covers(&self, value: i64) -> bool {
        value >= self.min
    }
}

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
    /// `plane` read from raw edge values: it takes off the fill-rule minimums of edges 0 and 1
    /// of the triangle with (positive-order) vertices `v`.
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
