//! From clip space to raster space: the perspective divide, the viewport transform and the
//! snap to sub-pixel fixed point, once per vertex ([`ScreenVertex`]) or per clipped vertex
//! ([`to_window`]).

use glam::Vec4;

use super::FixedPoint;
use crate::clip::ClipVolume;
use crate::fixed::{self, GUARD_BAND_PX};
use crate::framebuffer::PixelRect;
use crate::shader::{ClipVertex, Varyings};

/// A vertex after the perspective divide, the viewport transform and snapping.
#[derive(Clone, Copy, Debug)]
pub struct WindowVertex<V> {
    /// Raster-space position in sub-pixel fixed point.
    pub position: FixedPoint,
    /// Window depth.
    pub depth: f32,
    /// `1 / w_clip`.
    pub inv_w: f32,
    /// The vertex's varyings.
    pub varyings: V,
}

/// The perspective divide, viewport transform and snap of one clip-space vertex; `None` for a
/// vertex with no meaningful window position (NaN, or `w ≤ 0` left by rounding).
#[must_use]
pub fn to_window<V: Varyings>(v: &ClipVertex<V>, viewport: PixelRect) -> Option<WindowVertex<V>> {
    let (position, depth, inv_w) = project(v.position, viewport)?;
    Some(WindowVertex { position, depth, inv_w, varyings: v.varyings })
}

/// Window position (snapped), depth and `1 / w` of a clip-space position.
///
/// Clipping keeps vertices inside the guard band, but only up to `f32` rounding: a vertex the
/// clipper creates next to the eye (`w ≈ 0`, only possible for clip coordinates that no
/// perspective matrix produces) can have an `x / w` that is pure rounding error. Its exact
/// position is on the guard band, so that is where it is clamped; this keeps every snapped
/// coordinate inside the fixed-point budget.
#[inline]
fn project(position: Vec4, viewport: PixelRect) -> Option<(FixedPoint, f32, f32)> {
    let inv_w = 1.0 / position.w;
    let ndc = position.truncate() * inv_w;
    let (width, height) = (viewport.x1 as f32, viewport.y1 as f32);
    let x = (ndc.x + 1.0) * (width * 0.5);
    let y = (1.0 - ndc.y) * (height * 0.5);
    let depth = ndc.z * 0.5 + 0.5;
    if !(x.is_finite() && y.is_finite() && depth.is_finite() && inv_w > 0.0) {
        return None;
    }
    let guard = |v: f32, side: f32| fixed::snap(v.clamp(-GUARD_BAND_PX, side + GUARD_BAND_PX));
    Some(([guard(x, width), guard(y, height)], depth, inv_w))
}

/// A shaded vertex as triangle setup first sees it: projected once, however many triangles
/// share it, with the outcode that says whether its triangles need the clipper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScreenVertex {
    /// Raster-space position in sub-pixel fixed point (meaningful when `code` is 0).
    pub position: [i32; 2],
    /// Window depth.
    pub depth: f32,
    /// `1 / w_clip` (whatever the code).
    pub inv_w: f32,
    /// [`ClipVolume::code`], or [`ScreenVertex::UNPROJECTED`]: a triangle whose vertices all
    /// have code 0 is set up from these values alone.
    pub code: u8,
}

impl ScreenVertex {
    /// Code of a vertex inside the clip volume that still has no window position (`w = 0`).
    pub const UNPROJECTED: u8 = 0x80;

    /// The screen vertex of a clip-space position.
    #[inline]
    #[must_use]
    pub fn new(position: Vec4, volume: &ClipVolume, viewport: PixelRect) -> Self {
        let code = volume.code(position);
        let projected = if code == 0 { project(position, viewport) } else { None };
        match projected {
            // Snapped coordinates are inside the budget (|X| < 2^23), so they fit i32.
            Some((p, depth, inv_w)) => Self { position: p.map(|c| c as i32), depth, inv_w, code },
            None => Self { position: [0; 2], depth: 0.0, inv_w: 1.0 / position.w, code: code | Self::UNPROJECTED },
        }
    }
}
