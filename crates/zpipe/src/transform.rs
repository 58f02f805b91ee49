//! Model transforms: scale, then rotate, then translate (`M = T · R · S`).

use glam::{DMat3, DMat4, DVec3};

/// A rotation by `degrees` about `axis` through the origin, counter-clockwise when the axis
/// points at the viewer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotation {
    /// The axis; any non-zero length (it is normalised).
    pub axis: DVec3,
    /// The angle in degrees.
    pub degrees: f64,
}

impl Rotation {
    /// No rotation.
    pub const NONE: Self = Self { axis: DVec3::Y, degrees: 0.0 };

    /// Rodrigues' formula written as `k kᵀ + cos θ (I − k kᵀ) + sin θ [k]×`, which is exact
    /// for axis-aligned axes (about +y it gives the GAMES101 `get_model_matrix` entries).
    ///
    /// A zero or non-finite axis gives the identity.
    #[must_use]
    pub fn matrix(&self) -> DMat3 {
        let Some(k) = self.axis.try_normalize() else { return DMat3::IDENTITY };
        let (sin, cos) = self.degrees.to_radians().sin_cos();
        let kk = DMat3::from_cols(k * k.x, k * k.y, k * k.z);
        let cross =
            DMat3::from_cols(DVec3::new(0.0, k.z, -k.y), DVec3::new(-k.z, 0.0, k.x), DVec3::new(k.y, -k.x, 0.0));
        kk + (DMat3::IDENTITY - kk) * cos + cross * sin
    }
}

/// Where an object sits in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Scale per axis; no component may be zero.
    pub scale: DVec3,
    /// Rotation about an axis through the origin.
    pub rotation: Rotation,
    /// Translation.
    pub translation: DVec3,
}

impl Default for Transform {
    /// The identity.
    fn default() -> Self {
        Self { scale: DVec3::ONE, rotation: Rotation::NONE, translation: DVec3::ZERO }
    }
}

impl Transform {
    /// The model matrix `T · R · S`.
    #[must_use]
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_translation(self.translation)
            * DMat4::from_mat3(self.rotation.matrix())
            * DMat4::from_scale(self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_about_y_is_the_games101_matrix() {
        let r = Rotation { axis: DVec3::Y, degrees: 140.0 }.matrix();
        let (s, c) = 140f64.to_radians().sin_cos();
        let games101 = DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::Y, DVec3::new(s, 0.0, c));
        assert_eq!(r, games101);
    }

    #[test]
    fn rotation_turns_counter_clockwise_about_the_axis() {
        let r = Rotation { axis: DVec3::new(0.0, 0.0, 2.0), degrees: 90.0 }.matrix();
        assert!((r * DVec3::X - DVec3::Y).length() < 1e-15);
        let r = Rotation { axis: DVec3::ONE, degrees: 120.0 }.matrix();
        assert!((r * DVec3::X - DVec3::Y).length() < 1e-15, "a third of a turn about (1,1,1) cycles the axes");
    }

    #[test]
    fn the_model_matrix_scales_then_rotates_then_translates() {
        let t = Transform {
            scale: DVec3::splat(2.0),
            rotation: Rotation { axis: DVec3::Z, degrees: 90.0 },
            translation: DVec3::new(0.0, 0.0, 5.0),
        };
        let p = t.matrix().transform_point3(DVec3::X);
        assert!((p - DVec3::new(0.0, 2.0, 5.0)).length() < 1e-15);
    }
}
