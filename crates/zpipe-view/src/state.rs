//! What the viewer shows, as plain data: the camera, the model's turn, the modes and the
//! window size. The scene for a state is what `zpipe render` draws for the saved scene file.

use glam::{DQuat, DVec3};
use zpipe::{Camera, Rotation, Scene, Transform};

use crate::modes::Modes;

/// The axis A and D turn the model about: the world's vertical, through the origin.
pub const SPIN_AXIS: DVec3 = DVec3::Y;

/// Everything that decides the pixels of a frame, besides the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewState {
    /// The camera.
    pub camera: Camera,
    /// How far the model is turned about [`SPIN_AXIS`] from the scene's placement.
    pub spin_degrees: f64,
    /// The render modes.
    pub modes: Modes,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl ViewState {
    /// The state that shows `scene` as it is, at `width × height`.
    #[must_use]
    pub fn initial(scene: &Scene, width: u32, height: u32) -> Self {
        Self { camera: scene.camera, spin_degrees: 0.0, modes: Modes::of(scene), width, height }
    }

    /// `base` seen in this state.
    #[must_use]
    pub fn scene(&self, base: &Scene) -> Scene {
        let mut scene = base.clone();
        scene.camera = self.camera;
        scene.image.width = self.width;
        scene.image.height = self.height;
        self.modes.apply_to(&mut scene);
        for object in &mut scene.objects {
            object.transform = spun(object.transform, self.spin_degrees);
        }
        scene
    }
}

/// `transform` followed by a turn of `degrees` about [`SPIN_AXIS`], as one `T · R · S`.
///
/// A turn about the object's own axis when that is the spin axis only adds degrees, so the
/// common case stays exactly what a scene file would say.
#[must_use]
pub fn spun(transform: Transform, degrees: f64) -> Transform {
    if degrees == 0.0 {
        return transform;
    }
    let spin = DQuat::from_axis_angle(SPIN_AXIS, degrees.to_radians());
    let own = transform.rotation;
    let rotation = if own.degrees == 0.0 || own.axis == SPIN_AXIS {
        Rotation { axis: SPIN_AXIS, degrees: own.degrees + degrees }
    } else {
        let (axis, radians) =
            (spin * DQuat::from_axis_angle(own.axis.normalize(), own.degrees.to_radians())).normalize().to_axis_angle();
        Rotation { axis: stable_unit(axis), degrees: radians.to_degrees() }
    };
    Transform { rotation, translation: spin * transform.translation, ..transform }
}

/// How many units in the last place each component of a unit axis may be moved to find a
/// neighbour that normalising leaves unchanged.
const ULP_SEARCH: i64 = 2;

/// A unit vector that normalising leaves bit for bit unchanged, as the scene file reader
/// normalises every axis it reads: `v` normalised, or the nearest such neighbour of it (the
/// rounding in normalising makes some unit vectors move by an ulp).
fn stable_unit(v: DVec3) -> DVec3 {
    let v = v.normalize();
    let side = 2 * ULP_SEARCH + 1;
    let mut offsets: Vec<[i64; 3]> =
        (0..side.pow(3)).map(|i| [i % side, i / side % side, i / side / side].map(|d| d - ULP_SEARCH)).collect();
    let nudged = |x: f64, d: i64| f64::from_bits(x.to_bits().wrapping_add_signed(d));
    offsets.sort_by_key(|d| d.iter().map(|x| x.abs()).sum::<i64>());
    offsets
        .into_iter()
        .map(|[a, b, c]| DVec3::new(nudged(v.x, a), nudged(v.y, b), nudged(v.z, c)))
        .find(|c| c.normalize() == *c)
        .unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: glam::DMat4, b: glam::DMat4) -> bool {
        a.abs_diff_eq(b, 1e-12)
    }

    #[test]
    fn spinning_is_a_turn_after_the_model_matrix() {
        let base = Transform {
            scale: DVec3::new(2.0, 1.0, 0.5),
            rotation: Rotation { axis: DVec3::new(1.0, 2.0, 3.0).normalize(), degrees: 33.0 },
            translation: DVec3::new(1.0, -2.0, 3.0),
        };
        let turn = glam::DMat4::from_axis_angle(SPIN_AXIS, 50f64.to_radians());
        assert!(close(spun(base, 50.0).matrix(), turn * base.matrix()));
        let about_y = Transform { rotation: Rotation { axis: DVec3::Y, degrees: 140.0 }, ..base };
        assert_eq!(spun(about_y, -20.0).rotation, Rotation { axis: DVec3::Y, degrees: 120.0 });
        assert!(close(
            spun(about_y, -20.0).matrix(),
            glam::DMat4::from_axis_angle(DVec3::Y, -20f64.to_radians()) * about_y.matrix()
        ));
        assert_eq!(spun(base, 0.0), base);
    }

    #[test]
    fn composed_axes_survive_renormalising() {
        let base = Transform {
            rotation: Rotation { axis: DVec3::new(0.3, 0.4, 0.5).normalize(), degrees: 71.0 },
            ..Transform::default()
        };
        for degrees in (1..200).map(|i| f64::from(i) * 7.0 - 600.0) {
            let axis = spun(base, degrees).rotation.axis;
            assert_eq!(axis.normalize(), axis);
        }
    }
}
