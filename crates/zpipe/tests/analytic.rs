//! Known answers for whole scenes: Lambertian falloff, z-buffer order independence, where the
//! painter's algorithm fails, and the debug shaders' colours.

mod common;

use std::sync::Arc;

use glam::{DVec3, Vec3};
use zpipe::{
    Camera, DirectionalLight, Frequency, Lighting, Material, Mesh, Object, PointLight, Rotation, Scene, SceneRenderer,
    ShaderKind, Transform, Visibility, shapes,
};

/// Renders `scene` with the default tiled rasterizer and returns the RGB8 image.
fn render_rgb8(scene: &Scene) -> Vec<u8> {
    let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

/// The RGB8 pixel `(x, y)` of an image `width` pixels wide.
fn rgb_at(rgb: &[u8], width: u32, x: u32, y: u32) -> [u8; 3] {
    let i = 3 * (y * width + x) as usize;
    [rgb[i], rgb[i + 1], rgb[i + 2]]
}

/// The ray from the eye through the centre of pixel `(x, y)`: origin and (unnormalised)
/// direction in world space, in `f64`.
fn pixel_ray(camera: &Camera, (width, height): (u32, u32), x: u32, y: u32) -> (DVec3, DVec3) {
    let tan = (camera.fov_y_degrees.to_radians() / 2.0).tan();
    let aspect = f64::from(width) / f64::from(height);
    let ndc_x = (f64::from(x) + 0.5) / f64::from(width) * 2.0 - 1.0;
    let ndc_y = 1.0 - (f64::from(y) + 0.5) / f64::from(height) * 2.0;
    let view = DVec3::new(ndc_x * tan * aspect, ndc_y * tan, -1.0);
    (camera.eye, camera.view().inverse().transform_vector3(view))
}

/// A triangle mesh of one triangle.
fn triangle(a: Vec3, b: Vec3, c: Vec3) -> Arc<Mesh> {
    Arc::new(Mesh::new(vec![a, b, c], vec![[0, 1, 2]]).expect("a valid triangle"))
}

/// An object drawn in a constant colour by [`ShaderKind::Unlit`].
fn unlit(mesh: Arc<Mesh>, color: Vec3) -> Object {
    Object { material: Material { kd: color, ..Material::default() }, ..Object::new(mesh) }
}

/// A scene of unlit objects seen by the default camera (from z = 10 towards the origin).
fn unlit_scene(objects: Vec<Object>, size: u32, visibility: Visibility) -> Scene {
    let mut scene = Scene::new(objects);
    scene.image.width = size;
    scene.image.height = size;
    scene.render.shader = ShaderKind::Unlit;
    scene.render.visibility = visibility;
    scene
}

/// The built-in plane (y = 0, 2 × 2) with a diffuse-only material `kd`, seen straight down
/// from y = 2: with a 90° field of view its 8 × 8 grid lands on exact sub-pixel positions,
/// and an odd image size puts the centre of the middle pixel exactly on the origin.
fn plane_from_above(kd: f32, (width, height): (u32, u32)) -> Scene {
    let plane = Object {
        material: Material { ka: Vec3::ZERO, kd: Vec3::splat(kd), ks: Vec3::ZERO, shininess: 1.0 },
        ..Object::new(Arc::new(shapes::plane()))
    };
    let mut scene = Scene::new(vec![plane]);
    (scene.image.width, scene.image.height) = (width, height);
    scene.camera = Camera {
        eye: DVec3::new(0.0, 2.0, 0.0),
        target: DVec3::ZERO,
        up: DVec3::NEG_Z,
        fov_y_degrees: 90.0,
        near: 0.1,
        far: 10.0,
    };
    scene
}

#[test]
fn a_lambertian_plane_under_a_point_light_falls_off_as_cosine_over_distance_squared() {
    let (kd, intensity, height) = (0.8, 2.0, 1.5);
    let size = (65, 65);
    let mut scene = plane_from_above(kd, size);
    let camera = scene.camera;
    scene.lights = vec![PointLight { position: Vec3::new(0.0, height, 0.0), intensity: Vec3::splat(intensity) }.into()];
    scene.render.shader = ShaderKind::BlinnPhong;
    scene.render.frequency = Frequency::Phong;
    scene.render.lighting = Lighting::World;
    let mut renderer = SceneRenderer::new(&scene).expect("a valid scene");
    let framebuffer = renderer.render();

    // Radiance from a point light at distance r and angle θ off the normal: kd · I · cos θ / r².
    let light = DVec3::new(0.0, f64::from(height), 0.0);
    let lambert = |p: DVec3| {
        let to_light = light - p;
        let r = to_light.length();
        f64::from(kd) * f64::from(intensity) * (to_light.y / r) / (r * r)
    };
    let centre = framebuffer.color(32, 32);
    let head_on = f64::from(kd * intensity / (height * height));
    assert!((centre - Vec3::splat(head_on as f32)).abs().max_element() < 1e-4, "centre {centre} vs {head_on}");

    // Pixels further and further from the centre, each on the plane, each darker.
    let mut previous = head_on;
    for (x, y) in [(36, 31), (40, 37), (44, 25), (47, 46), (17, 48)] {
        let (origin, direction) = pixel_ray(&camera, size, x, y);
        let on_plane = origin - direction * (origin.y / direction.y);
        assert!(on_plane.x.abs() < 1.0 && on_plane.z.abs() < 1.0, "pixel ({x}, {y}) misses the plane");
        let expected = lambert(on_plane);
        let color = framebuffer.color(x, y);
        assert!(
            (color - Vec3::splat(expected as f32)).abs().max_element() < 1e-4,
            "pixel ({x}, {y}) at {on_plane}: {color} vs {expected}"
        );
        assert!(expected < previous, "pixel ({x}, {y}) is not further out than the one before");
        previous = expected;
    }
}

#[test]
fn a_lambertian_plane_under_a_directional_light_is_kd_i_cos_theta_everywhere() {
    let (kd, intensity) = (0.8, Vec3::new(0.25, 0.5, 1.0));
    // 60° off the plane's normal (+y), towards −x: cos θ = 1/2.
    let direction = Vec3::new(3f32.sqrt() / 2.0, -0.5, 0.0);
    let mut scene = plane_from_above(kd, (33, 33));
    scene.lights = vec![DirectionalLight { direction, intensity }.into()];
    scene.render.lighting = Lighting::World;
    let mut renderer = SceneRenderer::new(&scene).expect("a valid scene");
    let framebuffer = renderer.render();
    let expected = kd * intensity * 0.5;
    let mut checked = 0;
    for y in 0..33 {
        for x in 0..33 {
            let (origin, direction) = pixel_ray(&scene.camera, (33, 33), x, y);
            let on_plane = origin - direction * (origin.y / direction.y);
            if on_plane.x.abs() < 0.99 && on_plane.z.abs() < 0.99 {
                let color = framebuffer.color(x, y);
                assert!((color - expected).abs().max_element() < 1e-5, "pixel ({x}, {y}): {color} vs {expected}");
                checked += 1;
            }
        }
    }
    assert!(checked > 250, "only {checked} pixels on the plane");
}

#[test]
fn z_buffered_images_do_not_depend_on_drawing_order() {
    // A red triangle at z = 0 and a tilted green one in front of it; they overlap in the
    // middle of the image.
    let red = unlit(triangle(Vec3::new(-3.0, -2.0, 0.0), Vec3::new(2.0, -2.5, 0.0), Vec3::new(0.0, 3.0, 0.0)), Vec3::X);
    let green =
        unlit(triangle(Vec3::new(-2.0, 2.0, 1.5), Vec3::new(-1.0, -3.0, 0.5), Vec3::new(3.0, 1.0, 2.5)), Vec3::Y);
    let size = 96;
    let forwards = render_rgb8(&unlit_scene(vec![red.clone(), green.clone()], size, Visibility::ZBuffer));
    let backwards = render_rgb8(&unlit_scene(vec![green.clone(), red.clone()], size, Visibility::ZBuffer));
    assert!(forwards == backwards, "the image depends on the order of the objects");
    // The green triangle is nearer everywhere, so sorting back to front is right here too.
    for objects in [vec![red.clone(), green.clone()], vec![green.clone(), red.clone()]] {
        assert!(render_rgb8(&unlit_scene(objects, size, Visibility::Painter)) == forwards, "the painter differs");
    }
    let count = |color: [u8; 3]| forwards.chunks(3).filter(|p| *p == color).count();
    assert!(count([255, 0, 0]) > 100 && count([0, 255, 0]) > 100, "both triangles show");
    // The origin is inside both; the green triangle is in front there.
    assert_eq!(rgb_at(&forwards, size, size / 2, size / 2), [0, 255, 0]);
}

/// The nearest of `triangles` that the ray hits, if any, and whether the answer is clear:
/// `false` when the ray passes within `margin` (in barycentric terms) of some triangle's edge.
fn nearest_hit(origin: DVec3, direction: DVec3, triangles: &[[DVec3; 3]], margin: f64) -> (Option<usize>, bool) {
    let mut nearest: Option<(f64, usize)> = None;
    let mut clear = true;
    for (i, [a, b, c]) in triangles.iter().enumerate() {
        // Möller–Trumbore: origin + t·direction = a + u·(b − a) + v·(c − a).
        let (e1, e2) = (*b - *a, *c - *a);
        let p = direction.cross(e2);
        let det = e1.dot(p);
        let s = origin - *a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = direction.dot(q) / det;
        let t = e2.dot(q) / det;
        let weights = [1.0 - u - v, u, v];
        if weights.iter().any(|w| w.abs() < margin) {
            clear = false;
        }
        if weights.iter().all(|&w| w > 0.0) && t > 0.0 && nearest.is_none_or(|(best, _)| t < best) {
            nearest = Some((t, i));
        }
    }
    (nearest.map(|(_, i)| i), clear)
}

#[test]
fn the_painter_fails_on_cyclic_overlap_where_the_z_buffer_is_right() {
    // Three long triangles along the sides of an equilateral triangle of corners C₀, C₁, C₂.
    // Triangle k starts at a tip before Cₖ, high (z = +1), and ends in a wide edge past Cₖ₊₁,
    // low (z = −1). At corner Cₖ its tip lies over the wide end of triangle k − 1: each is in
    // front of one neighbour and behind the other, so no drawing order is right everywhere.
    let corners: Vec<DVec3> = (0..3)
        .map(|k| {
            let angle = (90.0 + 120.0 * f64::from(k)).to_radians();
            DVec3::new(2.0 * angle.cos(), 2.0 * angle.sin(), 0.0)
        })
        .collect();
    let (extension, half_width) = (1.0, 1.0);
    let triangles: Vec<[DVec3; 3]> = (0..3)
        .map(|k| {
            let (from, to) = (corners[k], corners[(k + 1) % 3]);
            let along = (to - from).normalize();
            let across = DVec3::new(-along.y, along.x, 0.0) * half_width;
            let tip = from - along * extension + DVec3::Z;
            let end = to + along * extension - DVec3::Z;
            [tip, end - across, end + across]
        })
        .collect();
    let colors = [Vec3::X, Vec3::Y, Vec3::Z];
    let objects: Vec<Object> = triangles
        .iter()
        .zip(colors)
        .map(|(t, color)| unlit(triangle(t[0].as_vec3(), t[1].as_vec3(), t[2].as_vec3()), color))
        .collect();
    let size = 128;
    let z_buffer = render_rgb8(&unlit_scene(objects.clone(), size, Visibility::ZBuffer));
    let painter = render_rgb8(&unlit_scene(objects, size, Visibility::Painter));
    let rgb8 = |k: Option<usize>| k.map_or([0, 0, 0], |k| colors[k].to_array().map(|c| (c * 255.0) as u8));

    // The z-buffer agrees with ray casting wherever ray casting is unambiguous.
    let camera = Camera::default();
    let mut checked = 0;
    for y in 0..size {
        for x in 0..size {
            let (origin, direction) = pixel_ray(&camera, (size, size), x, y);
            if let (front, true) = nearest_hit(origin, direction, &triangles, 0.01) {
                assert_eq!(rgb_at(&z_buffer, size, x, y), rgb8(front), "z-buffer at ({x}, {y})");
                checked += 1;
            }
        }
    }
    assert!(checked > (size * size * 9 / 10) as usize, "only {checked} pixels were unambiguous");

    // At each corner the two triangles that meet there overlap, and the one whose tip it is
    // is in front. The z-buffer shows it at every corner, the painter not at every one.
    let mut painter_wrong = Vec::new();
    for (k, corner) in corners.iter().enumerate() {
        let ndc = camera.projection(1.0).project_point3(camera.view().transform_point3(*corner));
        let (x, y) = (((ndc.x + 1.0) / 2.0 * f64::from(size)) as u32, ((1.0 - ndc.y) / 2.0 * f64::from(size)) as u32);
        let (origin, direction) = pixel_ray(&camera, (size, size), x, y);
        let (front, clear) = nearest_hit(origin, direction, &triangles, 0.01);
        assert!(clear && front == Some(k), "corner {k} at ({x}, {y}): ray casting finds {front:?}");
        let behind = (k + 2) % 3;
        let without_front = [triangles[behind]];
        assert_eq!(nearest_hit(origin, direction, &without_front, 0.01).0, Some(0), "corner {k} overlaps {behind}");
        assert_eq!(rgb_at(&z_buffer, size, x, y), rgb8(Some(k)), "z-buffer at corner {k}");
        if rgb_at(&painter, size, x, y) != rgb8(Some(k)) {
            painter_wrong.push(k);
        }
    }
    assert!(!painter_wrong.is_empty(), "the painter got every corner of a cycle right");
    assert!(painter != z_buffer);
}

/// A 2 × 2 plane (scaled by `scale`) facing the default camera at `distance` from the eye.
fn facing_plane(distance: f64, scale: f64) -> Object {
    let camera = Camera::default();
    let transform = Transform {
        scale: DVec3::new(scale, 1.0, scale),
        // Turns the plane's normal +y towards +z, at the camera.
        rotation: Rotation { axis: DVec3::X, degrees: 90.0 },
        translation: camera.eye - DVec3::Z * distance,
    };
    Object { transform, ..Object::new(Arc::new(shapes::plane())) }
}

/// Renders a plane facing the camera with `shader` and returns its middle pixel.
fn middle_of_facing_plane(shader: ShaderKind, distance: f64, scale: f64) -> [u8; 3] {
    let mut scene = Scene::new(vec![facing_plane(distance, scale)]);
    let size = 33;
    (scene.image.width, scene.image.height) = (size, size);
    scene.render.shader = shader;
    let rgb = render_rgb8(&scene);
    let background = [0, 0, 0];
    assert!(rgb.chunks(3).all(|p| p != background), "the plane fills the image");
    rgb_at(&rgb, size, size / 2, size / 2)
}

fn assert_within_one(actual: [u8; 3], expected: [u8; 3]) {
    assert!(actual.iter().zip(expected).all(|(&a, e)| a.abs_diff(e) <= 1), "{actual:?} vs {expected:?}");
}

#[test]
fn the_depth_shader_is_white_at_the_near_plane_and_linear_in_distance() {
    let Camera { near, far, .. } = Camera::default();
    // Just beyond the near plane: on it, rounding could put the whole plane in front of it.
    assert_within_one(middle_of_facing_plane(ShaderKind::Depth, near * 1.001, 1.0), [255; 3]);
    let distance = 20.0;
    let grey = ((far - distance) / (far - near) * 255.0).round() as u8;
    assert_within_one(middle_of_facing_plane(ShaderKind::Depth, distance, 10.0), [grey; 3]);
}

#[test]
fn the_normal_shader_colours_a_surface_facing_the_camera_128_128_255() {
    assert_within_one(middle_of_facing_plane(ShaderKind::Normal, 5.0, 3.0), [128, 128, 255]);
}
