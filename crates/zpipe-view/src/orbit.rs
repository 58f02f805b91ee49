//! Camera moves for the mouse: orbit about the target, pan in the view plane, zoom towards
//! the target. Each takes a valid [`Camera`] and returns a valid one with the same `up`.

use glam::DVec3;
use zpipe::Camera;

/// Degrees of orbit per pixel of mouse movement.
pub const ORBIT_DEGREES_PER_PIXEL: f64 = 0.4;
/// How much one wheel notch towards the screen shortens the distance to the target.
pub const ZOOM_PER_NOTCH: f64 = 0.9;
/// The closest the view direction comes to `up` (or `−up`), in degrees: at the pole `up`
/// would be parallel to the view direction and the camera unusable.
const POLE_MARGIN_DEGREES: f64 = 1.0;
/// The eye stays at least this many near-plane distances from the target, so the target is
/// never clipped away by zooming in.
const MIN_DISTANCE_IN_NEARS: f64 = 2.0;

/// Turns the eye about the target: `dx` pixels right turns it about `up` (the model seems to
/// follow the mouse), `dy` pixels down raises it towards `up`.
#[must_use]
pub fn orbit(camera: &Camera, dx: f64, dy: f64) -> Camera {
    let up = camera.up.normalize();
    let offset = camera.eye - camera.target;
    let distance = offset.length();
    let yaw = glam::DQuat::from_axis_angle(up, (-dx * ORBIT_DEGREES_PER_PIXEL).to_radians());
    let offset = yaw * offset;
    let polar = (offset.dot(up) / distance).clamp(-1.0, 1.0).acos().to_degrees();
    let new_polar = (polar - dy * ORBIT_DEGREES_PER_PIXEL).clamp(POLE_MARGIN_DEGREES, 180.0 - POLE_MARGIN_DEGREES);
    // The horizontal direction of the offset; at a pole (only reachable from a scene file's
    // camera), the camera's right vector keeps the turn well defined.
    let horizontal = (offset - up * offset.dot(up)).try_normalize().unwrap_or_else(|| right(camera).cross(up));
    let (sin, cos) = new_polar.to_radians().sin_cos();
    Camera { eye: camera.target + (up * cos + horizontal * sin) * distance, ..*camera }
}

/// Moves eye and target together in the view plane so that the point at the target follows
/// the mouse: `dx` pixels right, `dy` pixels down, in a viewport `height` pixels high.
#[must_use]
pub fn pan(camera: &Camera, dx: f64, dy: f64, height: u32) -> Camera {
    let distance = (camera.eye - camera.target).length();
    let world_per_pixel = 2.0 * distance * (camera.fov_y_degrees.to_radians() * 0.5).tan() / f64::from(height.max(1));
    let right = right(camera);
    let screen_up = right.cross((camera.target - camera.eye).normalize());
    let shift = (right * -dx + screen_up * dy) * world_per_pixel;
    Camera { eye: camera.eye + shift, target: camera.target + shift, ..*camera }
}

/// Moves the eye towards the target by `notches` wheel notches (negative: away), keeping it
/// between a few near distances and the far plane.
#[must_use]
pub fn zoom(camera: &Camera, notches: f64) -> Camera {
    let offset = camera.eye - camera.target;
    let distance = offset.length() * ZOOM_PER_NOTCH.powf(notches);
    let distance = distance.clamp(camera.near * MIN_DISTANCE_IN_NEARS, camera.far);
    Camera { eye: camera.target + offset.normalize() * distance, ..*camera }
}

/// The camera's right vector, as `lookAt` builds it.
fn right(camera: &Camera) -> DVec3 {
    (camera.target - camera.eye).normalize().cross(camera.up).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-9;

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).length() < EPS
    }

    #[test]
    fn orbiting_right_turns_the_eye_about_up_and_keeps_the_distance() {
        let camera = Camera::default();
        let pixels = 90.0 / ORBIT_DEGREES_PER_PIXEL;
        let turned = orbit(&camera, pixels, 0.0);
        // Eye at +z turned by −90° about +y lands on −x: the model turns right with the mouse.
        assert!(close(turned.eye, DVec3::new(-10.0, 0.0, 0.0)), "{}", turned.eye);
        assert_eq!(turned.target, camera.target);
        assert_eq!(turned.validate(), Ok(()));
    }

    #[test]
    fn orbiting_down_raises_the_eye_and_stops_short_of_the_pole() {
        let camera = Camera::default();
        let raised = orbit(&camera, 0.0, 30.0 / ORBIT_DEGREES_PER_PIXEL);
        let (sin, cos) = 30f64.to_radians().sin_cos();
        assert!(close(raised.eye, DVec3::new(0.0, 10.0 * sin, 10.0 * cos)), "{}", raised.eye);
        let over = orbit(&camera, 0.0, 1000.0 / ORBIT_DEGREES_PER_PIXEL);
        let polar = over.eye.normalize().dot(DVec3::Y).acos().to_degrees();
        assert!((polar - POLE_MARGIN_DEGREES).abs() < 1e-6, "{polar}");
        assert_eq!(over.validate(), Ok(()));
        let under = orbit(&camera, 0.0, -1000.0 / ORBIT_DEGREES_PER_PIXEL);
        assert!(under.eye.y < -9.9 && under.validate().is_ok());
    }

    #[test]
    fn panning_moves_the_target_with_the_mouse() {
        let camera = Camera::default();
        // At distance 10 and 45°, a 100-pixel-high viewport spans 2·10·tan 22.5° world units.
        let span = 20.0 * 22.5f64.to_radians().tan();
        let moved = pan(&camera, 50.0, 0.0, 100);
        assert!(close(moved.target, DVec3::new(-span / 2.0, 0.0, 0.0)), "{}", moved.target);
        assert!(close(moved.eye - moved.target, camera.eye - camera.target));
        let moved = pan(&camera, 0.0, 100.0, 100);
        assert!(close(moved.target, DVec3::new(0.0, span, 0.0)), "{}", moved.target);
    }

    #[test]
    fn zooming_scales_the_distance_within_limits() {
        let camera = Camera::default();
        let closer = zoom(&camera, 2.0);
        assert!(close(closer.eye, DVec3::new(0.0, 0.0, 10.0 * ZOOM_PER_NOTCH * ZOOM_PER_NOTCH)));
        assert!(close(zoom(&closer, -2.0).eye, camera.eye));
        assert!(close(zoom(&camera, 1000.0).eye, DVec3::new(0.0, 0.0, camera.near * MIN_DISTANCE_IN_NEARS)));
        assert!(close(zoom(&camera, -1000.0).eye, DVec3::new(0.0, 0.0, camera.far)));
    }
}
