//! The turntable: a scene's objects (or its camera) turned about an axis by an angle. The
//! angle is part of the scene, so a render shows the turntable where it stands; an animation
//! is the same scene at `angle + 360° · i / frames` for frame `i`.

use glam::{DMat4, DVec3};

use crate::camera::Camera;
use crate::transform::Rotation;

/// What the turntable turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Orbit {
    /// Every object, about the axis through the world origin: the model matrix becomes
    /// `R · T · R₀ · S`. Lights and camera stay.
    #[default]
    Object,
    /// The camera's eye and up, about the axis through the camera's target. Objects and
    /// lights stay.
    Camera,
}

/// The turntable state and how an animation of it plays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Animation {
    /// The turntable's axis (any non-zero length).
    pub axis: DVec3,
    /// What turns.
    pub orbit: Orbit,
    /// The turntable's angle in degrees, counter-clockwise when the axis points at the viewer.
    pub degrees: f64,
    /// Frames in one full turn.
    pub frames: u32,
    /// Frames per second when played.
    pub fps: u32,
}

impl Animation {
    /// A turn about +y of the objects, in 60 frames played at 30 frames per second, standing
    /// at 0°.
    pub const DEFAULT: Self = Self { axis: DVec3::Y, orbit: Orbit::Object, degrees: 0.0, frames: 60, fps: 30 };

    /// The most frames an animation may have.
    pub const MAX_FRAMES: u32 = 100_000;

    /// The most frames per second.
    pub const MAX_FPS: u32 = 1000;

    /// The turntable angle of frame `i`: the start angle plus `i` of `frames` equal steps of a
    /// full turn.
    #[must_use]
    pub fn frame_degrees(&self, i: u32) -> f64 {
        self.degrees + 360.0 * f64::from(i) / f64::from(self.frames)
    }

    /// This animation standing at frame `i`.
    #[must_use]
    pub fn at_frame(&self, i: u32) -> Self {
        Self { degrees: self.frame_degrees(i), ..*self }
    }

    /// The turntable's rotation, `None` at a whole number of turns, so that a scene standing
    /// at 0° renders exactly as one without a turntable (Rodrigues' formula is not exactly
    /// the identity at 0° for an oblique axis).
    fn rotation(&self) -> Option<DMat4> {
        let turned = self.degrees.rem_euclid(360.0) != 0.0 && self.axis.try_normalize().is_some();
        turned.then(|| DMat4::from_mat3(Rotation { axis: self.axis, degrees: self.degrees }.matrix()))
    }

    /// An object's model matrix on the turntable.
    #[must_use]
    pub fn model(&self, model: DMat4) -> DMat4 {
        match (self.orbit, self.rotation()) {
            (Orbit::Object, Some(r)) => r * model,
            _ => model,
        }
    }

    /// The camera on the turntable: the eye turned about the axis through the target, and up
    /// turned with it.
    #[must_use]
    pub fn camera(&self, camera: Camera) -> Camera {
        match (self.orbit, self.rotation()) {
            (Orbit::Camera, Some(r)) => Camera {
                eye: camera.target + r.transform_vector3(camera.eye - camera.target),
                up: r.transform_vector3(camera.up),
                ..camera
            },
            _ => camera,
        }
    }
}

impl Default for Animation {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_zero_degrees_nothing_moves() {
        let oblique = Animation { axis: DVec3::new(1.0, 2.0, 3.0), ..Animation::DEFAULT };
        let model = DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0));
        assert_eq!(oblique.model(model), model);
        assert_eq!(oblique.at_frame(oblique.frames).model(model), model, "a full turn is exact");
        let camera = Animation { orbit: Orbit::Camera, ..oblique };
        assert_eq!(camera.camera(Camera::default()), Camera::default());
    }

    #[test]
    fn a_quarter_turn_about_y_moves_x_to_minus_z() {
        let quarter = Animation { frames: 4, ..Animation::DEFAULT }.at_frame(1);
        assert_eq!(quarter.degrees, 90.0);
        let p = quarter.model(DMat4::IDENTITY).transform_point3(DVec3::X);
        assert!((p - DVec3::NEG_Z).length() < 1e-15);
        assert_eq!(quarter.camera(Camera::default()), Camera::default(), "the object turns, not the camera");
    }

    #[test]
    fn a_scene_on_the_turntable_renders_as_the_object_rotated_by_hand() {
        use std::sync::Arc;

        use crate::scene::{Object, Scene};
        use crate::transform::Transform;
        use crate::{SceneRenderer, shapes};

        let rgb = |scene: &Scene| {
            let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
            renderer.render();
            let mut rgb = Vec::new();
            renderer.to_rgb8(&mut rgb);
            rgb
        };
        // A box longer in x than in z: a quarter turn changes its silhouette.
        let scale = DVec3::new(2.0, 1.0, 0.5);
        let mut scene = Scene::new(vec![Object {
            transform: Transform { scale, ..Transform::default() },
            ..Object::new(Arc::new(shapes::cube()))
        }]);
        (scene.image.width, scene.image.height) = (40, 30);
        let still = rgb(&scene);
        let quarter = Rotation { axis: DVec3::Y, degrees: 90.0 };
        let by_hand = Scene {
            objects: vec![Object {
                transform: Transform { scale, rotation: quarter, ..Transform::default() },
                ..scene.objects[0].clone()
            }],
            ..scene.clone()
        };
        scene.animation.degrees = 90.0;
        assert_eq!(rgb(&scene), rgb(&by_hand), "R · S is R · S, however it is reached");
        assert_ne!(rgb(&scene), still);
        scene.animation.degrees = 360.0;
        assert_eq!(rgb(&scene), still, "a full turn is exactly no turn");
    }

    #[test]
    fn the_camera_orbits_its_target() {
        let camera = Camera { target: DVec3::new(0.0, 0.0, 5.0), ..Camera::default() };
        let half = Animation { orbit: Orbit::Camera, degrees: 180.0, ..Animation::DEFAULT };
        let turned = half.camera(camera);
        assert!((turned.eye - DVec3::new(0.0, 0.0, 0.0)).length() < 1e-12, "{:?}", turned.eye);
        assert!((turned.up - DVec3::Y).length() < 1e-15);
        assert_eq!(half.model(DMat4::IDENTITY), DMat4::IDENTITY);
        let tilt = Animation { axis: DVec3::Z, ..half }.camera(camera);
        assert!((tilt.up + DVec3::Y).length() < 1e-12, "up turns with the eye about z");
    }
}
