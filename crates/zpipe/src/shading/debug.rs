//! Surfaces for looking at the pipeline's data: the normal, the depth, a constant colour.

use glam::Vec3;

use super::Surface;
use super::real::{Real, V3};

/// The normal as a colour, `(n + 1) / 2`. Use it with view-space [`super::Spaces`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct NormalColor;

impl Surface for NormalColor {
    #[inline(always)]
    fn shade<R: Real>(&self, _: V3<R>, n: V3<R>) -> V3<R> {
        (n + V3::splat(Vec3::ONE)).scale(R::splat(0.5))
    }
}

/// The view-space distance as grey: white at the near plane, black at the far plane. Use it
/// with view-space [`super::Spaces`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthGrey {
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
}

impl Surface for DepthGrey {
    #[inline(always)]
    fn shade<R: Real>(&self, p: V3<R>, _: V3<R>) -> V3<R> {
        let distance = R::splat(0.0) - p.z;
        let grey = ((R::splat(self.far) - distance) / R::splat(self.far - self.near)).clamp(0.0, 1.0);
        V3 { x: grey, y: grey, z: grey }
    }
}

/// A constant colour: no lighting at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unlit {
    /// The colour.
    pub color: Vec3,
}

impl Surface for Unlit {
    #[inline(always)]
    fn shade<R: Real>(&self, _: V3<R>, _: V3<R>) -> V3<R> {
        V3::splat(self.color)
    }
}
