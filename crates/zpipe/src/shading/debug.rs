//! Surfaces for looking at the pipeline's data: the normal, the depth, a constant colour.

use glam::Vec3;

use super::Surface;

/// The normal as a colour, `(n + 1) / 2`. Use it with view-space [`super::Spaces`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct NormalColor;

impl Surface for NormalColor {
    fn shade(&self, _: Vec3, n: Vec3) -> Vec3 {
        (n + 1.0) * 0.5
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
    fn shade(&self, p: Vec3, _: Vec3) -> Vec3 {
        let distance = -p.z;
        Vec3::splat(((self.far - distance) / (self.far - self.near)).clamp(0.0, 1.0))
    }
}

/// A constant colour: no lighting at all.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unlit {
    /// The colour.
    pub color: Vec3,
}

impl Surface for Unlit {
    fn shade(&self, _: Vec3, _: Vec3) -> Vec3 {
        self.color
    }
}
