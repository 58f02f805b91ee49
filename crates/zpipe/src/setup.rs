//! Stage 2b, triangle setup: perspective divide, viewport transform, snapping to fixed
//! point, face culling, and the edge functions and interpolation data the rasterizer uses.
//!
//! In: a mesh triangle inside the clip volume, as three [`ScreenVertex`]es (each vertex
//! projected once, in the vertex stage), or a clipped primitive — the convex polygon
//! clipping left of a triangle — as clip-space vertices. Out: [`TriangleSetup`]s (coverage
//! and depth, for the rasterizer), each with the [`Source`] of its [`Interpolants`] (for
//! fragment shading) — none for a primitive that is culled, has zero area after snapping,
//! or covers no pixel centre.
//!
//! Raster space is window space with y pointing down: `x = (x_ndc + 1) · width/2`,
//! `y = (1 − y_ndc) · height/2`, so row 0 is the top of the image and a triangle that is
//! counter-clockwise in window space (front-facing) has a negative signed area here.

mod edge;
mod window;

use self::edge::depth_minimums;
use crate::clip::MAX_POLYGON;
use crate::fixed::{self, first_pixel_at_or_after, last_pixel_at_or_before};
use crate::framebuffer::PixelRect;
use crate::samples::Viewport;
use crate::shader::{ClipVertex, Varyings};
use crate::state::CullMode;

pub use self::edge::{CLAMP_FREE_MARGIN, DepthPlane, Edge, EdgeDepth, FixedPoint, clamp_depth, orient2d};
pub use self::window::{ScreenVertex, WindowVertex, to_window};

/// What rasterization needs of a triangle: its coverage and depth.
///
/// Kept small (56 bytes) because the raster stage reads one for every (triangle, tile) pair,
/// long after setup wrote it; what only shading needs is in [`Interpolants`]. Edge `i`
/// ([`TriangleSetup::edges`]) is the edge opposite vertex `i`, so `E_i / area` is vertex
/// `i`'s screen-space barycentric coordinate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleSetup {
    /// The snapped vertices, in positive (clockwise-as-displayed) order; each coordinate is
    /// below `2^23` in magnitude (the fixed-point budget), so `i32` holds it.
    pub vertices: [[i32; 2]; 3],
    /// The pixels with a sample that can be covered (with one sample per pixel: whose
    /// centres can be), clamped to the viewport; never empty.
    pub bbox: PixelRect,
    /// `1 / (2 · area)` in sub-pixel² units, to turn edge values into barycentrics.
    pub inv_area: f32,
    /// Window depth, from the edge values.
    pub depth: DepthPlane,
}

/// What fragment shading needs of a triangle, gathered only for triangles that some pixel
/// shows (see [`Source`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interpolants<V> {
    /// `1 / w_clip` of each vertex, for perspective-correct weights.
    pub inv_w: [f32; 3],
    /// The vertices' varyings.
    pub varyings: [V; 3],
    /// Counter-clockwise in window space.
    pub front_facing: bool,
    /// Index of the draw the triangle belongs to.
    pub draw: u32,
}

/// Where a set-up triangle's [`Interpolants`] are.
///
/// Most triangles reach setup unclipped, and most of those (on a dense mesh, nearly all)
/// are hidden or cover no pixel at all: their interpolants are not copied at setup but
/// gathered from the shaded vertices when a pixel turns out to show them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// Triangle `triangle` of draw `draw`, unclipped, its vertices in index order for a
    /// back-facing triangle and in the order (0, 2, 1) for a front-facing one (setup
    /// rasterizes in positive order).
    Mesh {
        /// Index of the draw.
        draw: u32,
        /// Index into the draw's triangles.
        triangle: u32,
        /// Counter-clockwise in window space.
        front_facing: bool,
    },
    /// A piece of a clipped polygon: index into [`SetUp::interpolants`].
    Stored(u32),
}

/// Set-up triangles in drawing order, each with the [`Source`] of its interpolants.
#[derive(Clone, Debug)]
pub struct SetUp<V> {
    /// Coverage and depth.
    pub triangles: Vec<TriangleSetup>,
    /// Where each triangle's interpolants are.
    pub sources: Vec<Source>,
    /// The interpolants of the pieces of clipped polygons, which exist nowhere else.
    pub interpolants: Vec<Interpolants<V>>,
}

impl<V> Default for SetUp<V> {
    fn default() -> Self {
        Self { triangles: Vec::new(), sources: Vec::new(), interpolants: Vec::new() }
    }
}

impl<V> SetUp<V> {
    /// No triangles, keeping the allocations.
    pub fn clear(&mut self) {
        self.triangles.clear();
        self.sources.clear();
        self.interpolants.clear();
    }

    /// The number of triangles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
}

impl TriangleSetup {
    /// Vertex `i` in sub-pixel fixed point.
    #[inline]
    #[must_use]
    pub fn vertex(&self, i: usize) -> FixedPoint {
        self.vertices[i].map(i64::from)
    }

    /// The three edge functions, edge `i` opposite vertex `i`. They are derived when needed
    /// rather than stored: a few integer operations are cheaper than carrying 96 more bytes
    /// per triangle through binning.
    #[inline]
    #[must_use]
    pub fn edges(&self) -> [Edge; 3] {
        let v = [self.vertex(0), self.vertex(1), self.vertex(2)];
        [Edge::new(v[1], v[2]), Edge::new(v[2], v[0]), Edge::new(v[0], v[1])]
    }

    /// Screen-space barycentric coordinates from the three edge-function values.
    #[inline]
    #[must_use]
    pub fn barycentrics(&self, e: [i64; 3]) -> [f32; 3] {
        e.map(|v| v as f32 * self.inv_area)
    }

    /// How the screen-space barycentrics change one pixel to the right (`[0]`) and one row
    /// down (`[1]`): constants of the triangle, from its edge functions.
    #[must_use]
    pub fn barycentric_gradients(&self) -> [[f32; 3]; 2] {
        let edges = self.edges();
        let per_pixel = fixed::SUBPIXEL_ONE as f32 * self.inv_area;
        [edges.map(|e| e.dx as f32 * per_pixel), edges.map(|e| e.dy as f32 * per_pixel)]
    }

    /// Window depth where the edge values are `e`, interpolated linearly in screen space (it
    /// is affine there; [`DepthPlane`]), clamped to [0, 1] ([`clamp_depth`]): the products
    /// are rounded, so a triangle from depth 0 to 1 can interpolate to just outside.
    #[inline]
    #[must_use]
    pub fn depth_at(&self, e: [i64; 3]) -> f32 {
        self.edge_depth().at(e)
    }

    /// Whether the depth plane may leave [0, 1] inside the triangle, where the clamp then
    /// matters; false when its values at the vertices are all at least [`CLAMP_FREE_MARGIN`]
    /// inside the range. Vertex 2 is where `E₀′ = −m₀` and `E₁′ = −m₁`, the others one
    /// edge's `2A` further; the minimums `mᵢ` (0 or 1) add at most the slopes' sizes.
    #[inline]
    #[must_use]
    pub fn depth_may_leave_range(&self) -> bool {
        let DepthPlane { base, slopes: [s0, s1] } = self.depth;
        let (two_area, slack) = (1.0 / self.inv_area, s0.abs() + s1.abs());
        // `&`, not `&&`: no jump per vertex. Each test is false for NaN.
        let inside = |z: f32| (z - 0.5).abs() <= 0.5 - CLAMP_FREE_MARGIN - slack;
        !(inside(base) & inside(base + s0 * two_area) & inside(base + s1 * two_area))
    }

    /// [`TriangleSetup::depth_at`] for many samples: the edges' minimums worked out once.
    #[inline]
    #[must_use]
    pub fn edge_depth(&self) -> EdgeDepth {
        EdgeDepth::new(self.depth, [0, 1, 2].map(|i| self.vertex(i)))
    }
}

impl<V> Interpolants<V> {
    /// Perspective-correct weights: screen-space barycentrics divided by `w`, renormalised.
    #[inline]
    #[must_use]
    pub fn perspective_weights(&self, b: [f32; 3]) -> [f32; 3] {
        let q = [b[0] * self.inv_w[0], b[1] * self.inv_w[1], b[2] * self.inv_w[2]];
        let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
        q.map(|q| q * inv_sum)
    }

    /// The derivatives of [`Interpolants::perspective_weights`] at `b`, given the screen-space
    /// barycentric gradients `g` ([`TriangleSetup::barycentric_gradients`]): with `q = b / w`
    /// and `s = Σ q`, the weight `q_i / s` changes by `(∂q_i − λ_i · ∂s) / s`. Exact for the
    /// triangle's plane, with no neighbouring pixels needed.
    #[inline]
    #[must_use]
    pub fn perspective_weight_derivatives(&self, b: [f32; 3], g: [[f32; 3]; 2]) -> [[f32; 3]; 2] {
        let q = [b[0] * self.inv_w[0], b[1] * self.inv_w[1], b[2] * self.inv_w[2]];
        let inv_sum = 1.0 / (q[0] + q[1] + q[2]);
        let weights = q.map(|q| q * inv_sum);
        g.map(|g| {
            let dq = [g[0] * self.inv_w[0], g[1] * self.inv_w[1], g[2] * self.inv_w[2]];
            let ds = dq[0] + dq[1] + dq[2];
            [0, 1, 2].map(|i| (dq[i] - weights[i] * ds) * inv_sum)
        })
    }
}

/// The pixels of `viewport` with a sample inside the snapped bounding box of `p` (with one
/// sample: whose centres lie inside it).
#[inline]
pub(crate) fn pixel_bounds(p: &[FixedPoint; 3], viewport: Viewport) -> Option<PixelRect> {
    let (rect, span) = (viewport.rect, viewport.span);
    let axis = |i: usize, (lo, hi): (u32, u32)| {
        let min = p[0][i].min(p[1][i]).min(p[2][i]);
        let max = p[0][i].max(p[1][i]).max(p[2][i]);
        // The first pixel whose last sample is at or after `min`, the last whose first is at
        // or before `max`.
        let first = first_pixel_at_or_after(min, span.hi[i]).max(i64::from(lo));
        let last = last_pixel_at_or_before(max, span.lo[i]).min(i64::from(hi) - 1);
        (first <= last).then(|| (first as u32, last as u32 + 1))
    };
    let ((x0, x1), (y0, y1)) = (axis(0, (rect.x0, rect.x1))?, axis(1, (rect.y0, rect.y1))?);
    Some(PixelRect { x0, y0, x1, y1 })
}

/// Sets up a convex polygon — a triangle, or what clipping left of one — as a fan of
/// triangles around its first vertex, appending them to `out`.
///
/// The polygon is one primitive: its facing comes from its whole snapped signed area and it
/// is culled or kept as a whole. A fan piece that snapping has flipped or flattened (a sliver
/// along an edge that clipping made almost zero-length) is dropped, so that no pixel is
/// covered twice and no piece shows the wrong face.
pub fn setup_polygon<V: Varyings>(
    polygon: &[ClipVertex<V>],
    viewport: Viewport,
    cull: CullMode,
    draw: u32,
    out: &mut SetUp<V>,
) {
    debug_assert!((3..=MAX_POLYGON).contains(&polygon.len()));
    debug_assert_eq!((viewport.rect.x0, viewport.rect.y0), (0, 0));
    // The unclipped triangle is by far the common case: no polygon-sized buffer for it.
    if let [a, b, c] = polygon {
        let (Some(a), Some(b), Some(c)) =
            (to_window(a, viewport.rect), to_window(b, viewport.rect), to_window(c, viewport.rect))
        else {
            return;
        };
        let tri = [a, b, c];
        let area = orient2d(tri[0].position, tri[1].position, tri[2].position);
        if let Some(front_facing) = facing(area, cull) {
            store_triangle(tri, front_facing, viewport, draw, out);
        }
        return;
    }
    let Some(first) = to_window(&polygon[0], viewport.rect) else { return };
    let mut window = [first; MAX_POLYGON];
    for (w, v) in window.iter_mut().zip(polygon).skip(1) {
        let Some(snapped) = to_window(v, viewport.rect) else { return };
        *w = snapped;
    }
    let window = &window[..polygon.len()];
    let fan = || (1..window.len() - 1).map(|i| [window[0], window[i], window[i + 1]]);
    let area: i64 = fan().map(|[a, b, c]| orient2d(a.position, b.position, c.position)).sum();
    if let Some(front_facing) = facing(area, cull) {
        fan().for_each(|tri| store_triangle(tri, front_facing, viewport, draw, out));
    }
}

/// The facing of a primitive with snapped signed `area` (negative: counter-clockwise in
/// window space, front-facing), or `None` if it has no area or is culled.
fn facing(area: i64, cull: CullMode) -> Option<bool> {
    let front_facing = area < 0;
    (area != 0 && cull.keeps(front_facing)).then_some(front_facing)
}

/// Sets up triangle `triangle` of draw `draw`, whose vertices all have code 0, into `out`,
/// unless it is culled, has no area or covers no pixel centre. Its interpolants stay with
/// the shaded vertices ([`Source::Mesh`]). Always inlined into the triangle loop: as a
/// call, its prologue waited on the vertex loads before it (one thread, Igea 1080p 31.0 →
/// 29.5 ms; 268.7 → 259.8 M instructions a frame).
#[inline(always)]
pub fn setup_mesh_triangle<V>(
    v: [ScreenVertex; 3],
    viewport: Viewport,
    cull: CullMode,
    (draw, triangle): (u32, u32),
    out: &mut SetUp<V>,
) {
    debug_assert!(v.iter().all(|v| v.code == 0));
    let positions = v.map(|v| v.position.map(i64::from));
    let Some(front_facing) = facing(orient2d(positions[0], positions[1], positions[2]), cull) else { return };
    if let Some(tri) = setup_triangle(positions, v.map(|v| v.depth), front_facing, viewport) {
        out.triangles.push(tri);
        out.sources.push(Source::Mesh { draw, triangle, front_facing });
    }
}

/// Sets up one triangle of a clipped primitive, storing its interpolants with it.
fn store_triangle<V: Varyings>(
    tri: [WindowVertex<V>; 3],
    front_facing: bool,
    viewport: Viewport,
    draw: u32,
    out: &mut SetUp<V>,
) {
    let Some(setup) = setup_triangle(tri.map(|v| v.position), tri.map(|v| v.depth), front_facing, viewport) else {
        return;
    };
    let tri = positive_order(tri, front_facing);
    out.triangles.push(setup);
    out.sources.push(Source::Stored(out.interpolants.len() as u32));
    out.interpolants.push(Interpolants {
        inv_w: tri.map(|v| v.inv_w),
        varyings: tri.map(|v| v.varyings),
        front_facing,
        draw,
    });
}

/// A triangle's vertices in the order setup rasterizes them: swapping two vertices of a
/// front-facing (negative-area) triangle makes its area positive.
#[inline]
#[must_use]
pub fn positive_order<T>([a, b, c]: [T; 3], front_facing: bool) -> [T; 3] {
    if front_facing { [a, c, b] } else { [a, b, c] }
}

/// The set-up of one triangle of a primitive that faces `front_facing`, unless its own
/// snapped area is zero or disagrees with that facing, or it covers no pixel centre.
/// Always inlined into its two callers: as a call, the set-up it returns goes through
/// memory (Igea: about 15 M instructions a frame more).
#[inline(always)]
fn setup_triangle(
    positions: [FixedPoint; 3],
    depth: [f32; 3],
    front_facing: bool,
    viewport: Viewport,
) -> Option<TriangleSetup> {
    // Swapped as scalars: selecting whole arrays makes the compiler copy them through memory.
    let [a, b, c] = positions;
    let (b, c) = if front_facing { (c, b) } else { (b, c) };
    let area = orient2d(a, b, c);
    if area <= 0 {
        return None;
    }
    let bbox = pixel_bounds(&[a, b, c], viewport)?;
    // Snapped coordinates are inside the budget (|X| < 2^23), so they fit i32.
    let vertices = [a, b, c].map(|v| v.map(|c| c as i32));
    let inv_area = 1.0 / area as f32;
    Some(TriangleSetup {
        vertices,
        bbox,
        inv_area,
        depth: DepthPlane::new(positive_order(depth, front_facing), inv_area, depth_minimums([a, b, c])),
    })
}

#[cfg(test)]
mod tests;
