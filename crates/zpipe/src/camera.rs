//! The camera: view and projection matrices, built in `f64` as OpenGL defines them.

use glam::{DMat4, DVec3, DVec4};

/// A perspective camera (right-handed world, looking down −z in view space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Position of the eye in world space.
    pub eye: DVec3,
    /// The point the camera looks at.
    pub target: DVec3,
    /// The world direction that appears upwards.
    pub up: DVec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub fov_y_degrees: f64,
    /// Distance of the near plane, > 0.
    pub near: f64,
    /// Distance of the far plane, > near.
    pub far: f64,
}

impl Default for Camera {
    /// GAMES101 assignment 3: eye (0, 0, 10) looking at the origin, 45°, near 0.1, far 50.
    fn default() -> Self {
        Self {
            eye: DVec3::new(0.0, 0.0, 10.0),
            target: DVec3::ZERO,
            up: DVec3::Y,
            fov_y_degrees: 45.0,
            near: 0.1,
            far: 50.0,
        }
    }
}

/// Why a camera cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// The field of view is not in (0, 180) degrees.
    #[error("fov_y must be in (0, 180) degrees, got {0}")]
    FieldOfView(f64),
    /// The near plane is not in front of the eye.
    #[error("near must be > 0, got {0}")]
    Near(f64),
    /// The far plane is not beyond the near plane.
    #[error("far ({far}) must be greater than near ({near})")]
    Far {
        /// The near distance.
        near: f64,
        /// The far distance.
        far: f64,
    },
    /// The eye and the target are the same point, so there is no view direction.
    #[error("eye and target are the same point")]
    EyeIsTarget,
    /// `up` is zero or parallel to the view direction, so there is no roll.
    #[error("up is zero or parallel to the view direction")]
    UpParallel,
}

impl Camera {
    /// Checks the ranges and the geometry of the camera.
    ///
    /// # Errors
    /// The first [`CameraError`] that applies.
    pub fn validate(&self) -> Result<(), CameraError> {
        let finite = [self.eye, self.target, self.up].iter().all(|v| v.is_finite());
        if !(self.fov_y_degrees > 0.0 && self.fov_y_degrees < 180.0) {
            return Err(CameraError::FieldOfView(self.fov_y_degrees));
        }
        if !(self.near > 0.0 && self.near.is_finite()) {
            return Err(CameraError::Near(self.near));
        }
        if !(self.far > self.near && self.far.is_finite()) {
            return Err(CameraError::Far { near: self.near, far: self.far });
        }
        let forward = self.target - self.eye;
        if !finite || forward.length() == 0.0 {
            return Err(CameraError::EyeIsTarget);
        }
        if self.up.length() == 0.0 || forward.normalize().cross(self.up.normalize()).length() < 1e-9 {
            return Err(CameraError::UpParallel);
        }
        Ok(())
    }

    /// World → view space (`lookAt`): the eye moves to the origin, `target − eye` to −z and
    /// `up` into the y–z half-plane with y > 0.
    #[must_use]
    pub fn view(&self) -> DMat4 {
        let f = (self.target - self.eye).normalize();
        let s = f.cross(self.up).normalize();
        let u = s.cross(f);
        // Rows s, u, −f (the camera's basis), then the eye's offset in that basis.
        DMat4::from_cols(
            DVec4::new(s.x, u.x, -f.x, 0.0),
            DVec4::new(s.y, u.y, -f.y, 0.0),
            DVec4::new(s.z, u.z, -f.z, 0.0),
            DVec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        )
    }

    /// View → clip space (`gluPerspective`): the frustum becomes `−w ≤ x, y, z ≤ w`, with the
    /// near plane at NDC z = −1 and the far plane at +1, and `w = −z_view`.
    #[must_use]
    pub fn projection(&self, aspect: f64) -> DMat4 {
        let f = 1.0 / (self.fov_y_degrees.to_radians() * 0.5).tan();
        let (n, far) = (self.near, self.far);
        DMat4::from_cols(
            DVec4::new(f / aspect, 0.0, 0.0, 0.0),
            DVec4::new(0.0, f, 0.0, 0.0),
            DVec4::new(0.0, 0.0, (far + n) / (n - far), -1.0),
            DVec4::new(0.0, 0.0, 2.0 * far * n / (n - far), 0.0),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_view_is_a_translation_by_minus_eye() {
        let view = Camera::default().view();
        assert_eq!(view, DMat4::from_translation(DVec3::new(0.0, 0.0, -10.0)));
    }

    #[test]
    fn near_and_far_map_to_the_ends_of_ndc_depth() {
        let cam = Camera::default();
        let proj = cam.projection(1.5);
        let ndc_z = |d: f64| {
            let c = proj * DVec4::new(0.0, 0.0, -d, 1.0);
            assert!((c.w - d).abs() < 1e-12, "w = −z_view");
            c.z / c.w
        };
        assert!((ndc_z(cam.near) + 1.0).abs() < 1e-12);
        assert!((ndc_z(cam.far) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn the_view_puts_the_target_straight_ahead() {
        let cam = Camera { eye: DVec3::new(3.0, 2.0, 1.0), target: DVec3::new(-1.0, 0.5, 0.0), ..Camera::default() };
        let t = cam.view().transform_point3(cam.target);
        assert!(t.x.abs() < 1e-12 && t.y.abs() < 1e-12 && t.z < 0.0);
        let up = cam.view().transform_vector3(DVec3::Y);
        assert!(up.y > 0.0 && up.x.abs() < 1e-12);
    }

    #[test]
    fn bad_cameras_are_refused() {
        let ok = Camera::default();
        assert_eq!(ok.validate(), Ok(()));
        assert_eq!(Camera { fov_y_degrees: 180.0, ..ok }.validate(), Err(CameraError::FieldOfView(180.0)));
        assert_eq!(Camera { near: 0.0, ..ok }.validate(), Err(CameraError::Near(0.0)));
        assert!(matches!(Camera { far: 0.1, ..ok }.validate(), Err(CameraError::Far { .. })));
        assert_eq!(Camera { target: ok.eye, ..ok }.validate(), Err(CameraError::EyeIsTarget));
        assert_eq!(Camera { up: DVec3::Z, ..ok }.validate(), Err(CameraError::UpParallel));
    }
}
