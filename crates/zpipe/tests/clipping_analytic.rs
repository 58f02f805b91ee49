//! Clipping at the numeric extremes, against an analytic oracle: random clip-space triangles
//! with vertices behind the camera, exactly on the near or far plane, with `w` tiny, negative
//! or exactly 0, far outside the guard band, and scaled by anything from 10⁻³⁰ to 10³⁰. The
//! pipeline must not panic, must shade nothing outside the viewport, must cover exactly the
//! pixel centres the exactly clipped polygon covers (up to a tolerance next to its edges that
//! the comment on [`tolerance_px`] derives), and must give covered pixels a depth in [0, 1]
//! close to the triangle's.
//!
//! The oracle knows nothing of `clip.rs`: it clips in `f64` against the near and far planes
//! and a box one pixel outside the viewport (clipping against any plane outside the viewport
//! leaves the covered pixel centres unchanged; the pipeline clips at the guard band instead),
//! projects, and tests each pixel centre against the polygon.

mod common;

use std::path::PathBuf;

use common::{
    ClipTriangle, RASTERIZERS, TAG_CLEAR, TILE_SIZES, any_magnitude, coverage_counts, mask_text, tagged_buffer,
};
use glam::{DMat3, DVec2, DVec3, DVec4, Vec4};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use proptest::{array, sample};
use raster_case::RasterCase;

use zpipe::fixed::SUBPIXEL_BITS;
use zpipe::{Clear, CullMode, Draw, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer};

#[path = "clipping_analytic/oracle.rs"]
mod oracle;
// Only its text form is used here.
#[allow(dead_code)]
mod raster_case;

use oracle::{Exact, Expected};

/// Half the diagonal of a sub-pixel cell, in pixels: how far snapping a vertex to
/// `1 / 2^SUBPIXEL_BITS` px can move it.
const SNAP_PX: f64 = std::f64::consts::SQRT_2 / (2 << SUBPIXEL_BITS) as f64;

/// The unit roundoff of `f32`, `2^-24`.
const F32_ROUNDOFF: f64 = f32::EPSILON as f64 / 2.0;

/// Roundings per clip-space vertex the pipeline may accumulate, in units of
/// [`F32_ROUNDOFF`] times the vertex's magnitude (see [`tolerance_px`]).
const ROUNDINGS: f64 = 64.0;

/// A tolerance below this leaves next to nothing undecided (the snapping alone is 0.0028 px).
const DECISIVE_PX: f64 = 0.01;

/// The share of tame triangles (every family but [`Family::Wild`]) that must have a
/// tolerance below [`DECISIVE_PX`], so that the test decides something: a vertex far beyond
/// the guard band next to one near the eye is ill-conditioned in `f32` for real, but most are
/// not. (Measured: 85 % of them.)
const DECISIVE_SHARE: f64 = 0.8;

/// A clear depth beyond the far plane, so that fragments at depth exactly 1 pass `LESS` and
/// a pixel's depth shows whether anything was written to it.
const UNWRITTEN_DEPTH: f32 = 2.0;

/// How far from the exact polygon's edges a pixel centre may be covered or not either way.
///
/// * Snapping moves each vertex by at most [`SNAP_PX`]. If every vertex of a convex polygon
///   moves by at most `δ`, the moved polygon lies inside the original grown by `δ` and
///   contains every point more than `δ` inside it; the fan pieces snapping flips are dropped,
///   and lie within `δ` of the boundary too.
/// * Floating-point error. The pipeline computes a new vertex at the plane in `f64` and
///   rounds it to `f32` once, so the bound below, made for the `f32` formula
///   `a + (b − a) · t` it used before (which it found three bugs in), is generous. From the
///   inside vertex `a` towards the outside one `b`, with `t = d_a / (d_a − d_b)` from the two
///   plane distances (no cancellation there: their signs differ, so `t` and `1 − t` are
///   right to a few roundings), each step rounds relative to its operands, so with `m` the
///   largest coordinate of a vertex and `u` = [`F32_ROUNDOFF`] the new vertex is off by
///   about `8 u ((1 + t) m_a + t m_b)` in each coordinate; errors of earlier planes are
///   carried along with weights `1 − t` and `t`.
///   Six planes and the perspective divide stay below [`ROUNDINGS`] `· u · m`, where
///   [`Exact`] tracks `m` as it clips (`(1 + t) m_a + t m_b` for a new vertex, plus what
///   underflow to denormals can lose, for weights and products far below `f32`'s range). Divided by
///   `w` and scaled to pixels, a vertex is off by at most
///   `ROUNDINGS · u · m / w · (1 + |ndc|) · side / 2` px. The pipeline cuts at the guard
///   band, not at the oracle's box one pixel outside the viewport, but along an edge the
///   error of the pipeline's end points interpolates linearly, and where the edge crosses
///   the box (at `s · t` of the way, for a guard-band vertex at `t`) that is
///   `(1 − s) m_a + s ((1 + t) m_a + t m_b) = (1 + st) m_a + st m_b`: the oracle's bound at
///   its own vertex there.
/// * 10⁻³ px for the rest: the viewport transform and the raster-space distances in `f64`
///   (and the oracle's own rounding, which it checks: see [`Exact::new`]).
fn tolerance_px(exact: &Exact) -> f64 {
    SNAP_PX + 1e-3 + ROUNDINGS * F32_ROUNDOFF * exact.condition_px()
}

/// Draws `triangle` with a z-buffer into a framebuffer cleared to [`UNWRITTEN_DEPTH`].
fn depth_image(triangle: &ClipTriangle, (width, height): (u32, u32), tile_size: u32) -> Framebuffer {
    let buffer = tagged_buffer(&[*triangle]);
    let draws = [Draw::new(&common::TagShader, &buffer)];
    let clear = Clear { depth: UNWRITTEN_DEPTH, ..TAG_CLEAR };
    let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::Z_BUFFER, clear: Some(clear) };
    let mut framebuffer = Framebuffer::with_tile_size(width, height, tile_size).expect("valid image and tile size");
    Pipeline::new(Rasterizer::Tiled).run(&mut framebuffer, &pass).expect("submission order names existing triangles");
    framebuffer
}

/// Everything the module documentation promises, for one triangle.
fn check(triangle: &ClipTriangle, size: (u32, u32), tile_size: u32) -> Result<(), TestCaseError> {
    // `coverage_counts` itself fails on any fragment outside the viewport.
    let hits: Vec<Vec<u32>> =
        RASTERIZERS.iter().map(|&r| coverage_counts(&[*triangle], size, tile_size, r, CullMode::None)).collect();
    if !triangle.iter().all(|v| v.is_finite()) {
        prop_assert!(hits.iter().flatten().all(|&n| n == 0), "a triangle with a NaN or infinity was drawn");
        return Ok(());
    }
    let Some(exact) = Exact::new(triangle, size) else {
        // A vertex at the origin of clip space: no point at all, no area to compare.
        return Ok(());
    };
    let tolerance = tolerance_px(&exact);
    for (rasterizer, hits) in RASTERIZERS.iter().zip(&hits) {
        let wrong = (0..size.1)
            .flat_map(|y| (0..size.0).map(move |x| (x, y)))
            .zip(hits)
            .filter(|&((x, y), &n)| match exact.classify(x, y, tolerance) {
                Expected::Covered => n != 1,
                Expected::Empty => n != 0,
                // Next to an edge either answer is right, and a sliver of the fan may even
                // cover a centre twice (see `tests/clipping.rs`).
                Expected::OnEdge => false,
            })
            .collect::<Vec<_>>();
        prop_assert!(
            wrong.is_empty(),
            "{rasterizer:?}: {} pixel(s) wrong, first ((x, y), hits) {:?}, tolerance {tolerance} px\n{}",
            wrong.len(),
            wrong.first(),
            mask_text(hits, size.0)
        );
    }
    check_depth(triangle, &exact, &hits[0], size, tile_size, tolerance)
}

/// Covered pixels have a depth in [0, 1] within the analytic depth's tolerance.
fn check_depth(
    triangle: &ClipTriangle,
    exact: &Exact,
    hits: &[u32],
    size: (u32, u32),
    tile_size: u32,
    tolerance_px: f64,
) -> Result<(), TestCaseError> {
    let framebuffer = depth_image(triangle, size, tile_size);
    let plane = DepthPlane::new(triangle, size);
    for y in 0..size.1 {
        for x in 0..size.0 {
            let depth = framebuffer.depth(x, y);
            let covered = hits[(y * size.0 + x) as usize] > 0;
            prop_assert_eq!(covered, depth != UNWRITTEN_DEPTH, "pixel ({}, {}): covered but no depth: {}", x, y, depth);
            if !covered {
                continue;
            }
            prop_assert!((0.0..=1.0).contains(&depth), "pixel ({x}, {y}): depth {depth} outside [0, 1]");
            let Some(plane) = plane.filter(|_| tolerance_px.is_finite()) else { continue };
            let centre = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
            let expected = plane.at(centre);
            // Vertices moved by `tolerance_px` move the interpolated depth by at most the
            // gradient times that; their own depths are off like their positions (the
            // condition number again); then a few roundings of the interpolation in `f32`.
            let allowed = plane.gradient * (tolerance_px + ROUNDINGS * F32_ROUNDOFF * exact.condition_far_px())
                + ROUNDINGS * F32_ROUNDOFF * exact.condition_depth()
                + 16.0 * F32_ROUNDOFF;
            prop_assert!(
                (f64::from(depth) - expected).abs() <= allowed,
                "pixel ({x}, {y}): depth {depth} vs exact {expected}, allowed {allowed}"
            );
        }
    }
    Ok(())
}

/// The window depth of the triangle's plane, affine in raster space.
#[derive(Clone, Copy, Debug)]
struct DepthPlane {
    /// Depth at raster (0, 0).
    origin: f64,
    /// Change per pixel in x and y.
    slope: DVec2,
    /// `|slope|`.
    gradient: f64,
}

impl DepthPlane {
    /// The plane through the triangle, or `None` if the triangle is degenerate or its plane
    /// passes through the eye (seen edge-on: no depth as a function of raster position).
    fn new(triangle: &ClipTriangle, size: (u32, u32)) -> Option<Self> {
        let at = |raster: DVec2| depth_at(triangle, size, raster);
        let origin = at(DVec2::ZERO)?;
        let slope = DVec2::new(at(DVec2::X)? - origin, at(DVec2::Y)? - origin);
        Some(Self { origin, slope, gradient: slope.length() })
    }

    fn at(&self, raster: DVec2) -> f64 {
        self.origin + self.slope.dot(raster)
    }
}

/// The window depth of the point of the triangle's plane that projects to `raster`.
///
/// Each vertex is first scaled by a positive factor to unit size, which changes neither where
/// it projects nor the plane; then the weights `b` solve `Σ bᵢ (xᵢ − X wᵢ) = 0`,
/// `Σ bᵢ (yᵢ − Y wᵢ) = 0`, `Σ bᵢ = 1` for NDC point `(X, Y)`.
fn depth_at(triangle: &ClipTriangle, (width, height): (u32, u32), raster: DVec2) -> Option<f64> {
    let v = triangle.map(|v| {
        let v = v.as_dvec4();
        v / v.abs().max_element()
    });
    let ndc = DVec2::new(raster.x / f64::from(width) * 2.0 - 1.0, 1.0 - raster.y / f64::from(height) * 2.0);
    let column = |v: DVec4| DVec3::new(v.x - ndc.x * v.w, v.y - ndc.y * v.w, 1.0);
    let system = DMat3::from_cols(column(v[0]), column(v[1]), column(v[2]));
    if system.determinant().abs() < 1e-9 {
        return None;
    }
    let b = system.inverse() * DVec3::Z;
    let point = v[0] * b.x + v[1] * b.y + v[2] * b.z;
    (point.w.abs() > 1e-9).then(|| point.z / point.w * 0.5 + 0.5)
}

/// Where a vertex is put, before the whole triangle is scaled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Family {
    /// In front of the near plane, NDC `x`, `y` up to `reach`.
    Front,
    /// Exactly on the near plane (`z = −w`).
    OnNear,
    /// Exactly on the far plane (`z = w`).
    OnFar,
    /// Between the eye and the near plane (`w > 0`, `z < −w`).
    BeforeNear,
    /// Behind the camera (`w < 0`).
    Behind,
    /// `w` tiny, of either sign, or exactly 0.
    NearlyZeroW,
    /// Every coordinate of any sign and any magnitude from 10⁻³⁰ to 10³⁰, independently.
    Wild,
}

const FAMILIES: [Family; 7] = [
    Family::Front,
    Family::OnNear,
    Family::OnFar,
    Family::BeforeNear,
    Family::Behind,
    Family::NearlyZeroW,
    Family::Wild,
];

/// A vertex of `family` (at unit scale), from uniform numbers `r` in [0, 1).
fn vertex(family: Family, r: [f64; 6]) -> DVec4 {
    let signed = |u: f64| 2.0 * u - 1.0;
    // w log-uniform in [0.05, 20]; NDC reach log-uniform in [0.1, 10⁶] (the guard band ends
    // at 1 + 2 · 8192 / side).
    let w = 0.05 * 400f64.powf(r[0]);
    let reach = 0.1 * 1e7f64.powf(r[1]);
    let (x, y) = (signed(r[2]) * reach * w, signed(r[3]) * reach * w);
    match family {
        Family::Front => DVec4::new(x, y, signed(r[4]) * w, w),
        Family::OnNear => DVec4::new(x, y, -w, w),
        Family::OnFar => DVec4::new(x, y, w, w),
        Family::BeforeNear => DVec4::new(x, y, -w * (1.0 + 10.0 * r[4]), w),
        Family::Behind => DVec4::new(x, y, signed(r[4]) * 20.0, -w),
        Family::NearlyZeroW => {
            // 0 exactly one time in eight, otherwise ±10^e with e in [−40, −6].
            let tiny = if r[5] < 0.125 { 0.0 } else { signed(r[4]).signum() * 10f64.powf(-40.0 + 34.0 * r[5]) };
            DVec4::new(signed(r[2]) * 10.0, signed(r[3]) * 10.0, signed(r[4]) * 10.0, tiny)
        }
        Family::Wild => unreachable!("wild vertices are drawn coordinate by coordinate"),
    }
}

/// A triangle: three vertices of any family (wild ones only together), each scaled by its
/// own factor in [10⁻³, 10³] and all by a common factor in [10⁻³⁰, 10³⁰], rounded to `f32`.
fn triangle() -> impl Strategy<Value = (ClipTriangle, Family)> {
    let families = FAMILIES[..FAMILIES.len() - 1].to_vec();
    let tame =
        (array::uniform3((sample::select(families), array::uniform6(0.0f64..1.0), -3.0f64..3.0)), -30.0f64..30.0)
            .prop_map(|(vertices, scale)| {
                let family = vertices[0].0;
                let positions = vertices.map(|(f, r, own)| (vertex(f, r) * 10f64.powf(scale + own)).as_vec4());
                (positions, family)
            });
    let wild = array::uniform3(array::uniform4(any_magnitude(-30.0..30.0)).prop_map(Vec4::from_array))
        .prop_map(|triangle| (triangle, Family::Wild));
    prop_oneof![9 => tame, 1 => wild]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(8192))]

    #[test]
    fn extreme_triangles_cover_their_exactly_clipped_polygon(
        (triangle, _) in triangle(),
        size in (1u32..=64, 1u32..=64),
        tile_size in sample::select(TILE_SIZES.to_vec()),
    ) {
        check(&triangle, size, tile_size)?;
    }
}

/// The tolerance is computed per triangle, so it could grow until nothing is decided; for
/// most tame triangles it must stay small.
#[test]
fn the_oracle_decides_most_tame_triangles() {
    let mut runner = TestRunner::deterministic();
    let (mut tame, mut decisive) = (0, 0);
    for _ in 0..4096 {
        let (triangle, family) = triangle().new_tree(&mut runner).expect("a triangle").current();
        let Some(exact) = Exact::new(&triangle, (64, 64)) else { continue };
        if family != Family::Wild {
            tame += 1;
            decisive += usize::from(tolerance_px(&exact) < DECISIVE_PX);
        }
    }
    let share = decisive as f64 / f64::from(tame);
    assert!(
        share >= DECISIVE_SHARE,
        "only {decisive} of {tame} tame triangles have a tolerance below {DECISIVE_PX} px"
    );
}

/// Every case in `tests/regression/clipping/` (the text form of `tests/raster_case/mod.rs`),
/// each triangle on its own, passes [`check`].
#[test]
fn every_saved_clipping_case_matches_the_oracle() {
    let folder = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/regression/clipping");
    for (name, case) in RasterCase::saved(&folder) {
        for bits in &case.triangles {
            let triangle = bits.map(|v| Vec4::from_array(v.map(f32::from_bits)));
            if let Err(failure) = check(&triangle, (case.width, case.height), case.tile_size) {
                panic!("{name}: {failure}");
            }
        }
    }
}
