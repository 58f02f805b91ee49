//! Edge functions in sub-pixel fixed point, and the fill rule that decides the pixel centres
//! exactly on an edge.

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
