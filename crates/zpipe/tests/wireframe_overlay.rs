//! The wireframe overlay against geometry worked out in `f64`: every pixel within
//! [`EDGE_WIDTH`] of an edge of the triangle it shows has the line colour, every other pixel
//! is what the image without the overlay has — so hidden edges, clipped-off parts and the
//! clipper's own cuts draw nothing — with one sample and with four.

use std::sync::Arc;

use glam::{DMat4, DVec2, DVec3, Vec3};
use zpipe::shading::EDGE_WIDTH;
use zpipe::{Camera, Material, Mesh, Object, RenderSettings, Scene, SceneRenderer, ShaderKind, Visibility, shapes};

/// The overlay's colour in these tests: magenta, which no surface here is.
const LINE: Vec3 = Vec3::new(1.0, 0.0, 1.0);
const LINE_RGB8: [u8; 3] = [255, 0, 255];
/// The unlit triangle's colour.
const SURFACE: Vec3 = Vec3::new(0.2, 0.6, 0.4);

/// Pixels this close (in pixels) to a boundary are not judged: far above the pipeline's
/// snapping (1/256 px) and `f32` rounding, far below a pixel.
const MARGIN: f64 = 0.01;

/// The fewest pixels of each kind a test must check, so that no test passes by checking
/// nothing (with four samples, only lines at least [`SAMPLE_REACH`] inside are checked).
const MIN_CHECKED: usize = 80;

/// The distance from a pixel centre within which all four samples of the 4× pattern lie
/// (half the pixel diagonal).
const SAMPLE_REACH: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The camera of a scene, in `f64`, for projecting points to pixels and pixels back.
struct View {
    view: DMat4,
    clip: DMat4,
    size: DVec2,
    tan: f64,
}

impl View {
    fn of(scene: &Scene) -> Self {
        let size = DVec2::new(f64::from(scene.image.width), f64::from(scene.image.height));
        let camera = scene.camera;
        let clip = camera.projection(size.x / size.y) * camera.view();
        let tan = (camera.fov_y_degrees.to_radians() / 2.0).tan();
        Self { view: camera.view(), clip, size, tan }
    }

    /// Where world point `p` projects, in pixels (y down).
    fn pixel(&self, p: Vec3) -> DVec2 {
        let c = self.clip * p.as_dvec3().extend(1.0);
        DVec2::new((c.x / c.w + 1.0) * self.size.x / 2.0, (1.0 - c.y / c.w) * self.size.y / 2.0)
    }

    /// The view-space depth at which the ray through image point `q` meets the plane of the
    /// world-space triangle `tri`.
    fn depth_on(&self, tri: [Vec3; 3], q: DVec2) -> f64 {
        let [a, b, c] = tri.map(|p| self.view.transform_point3(p.as_dvec3()));
        let ndc = DVec2::new(q.x / self.size.x * 2.0 - 1.0, 1.0 - q.y / self.size.y * 2.0);
        let ray = DVec3::new(ndc.x * self.tan * self.size.x / self.size.y, ndc.y * self.tan, -1.0);
        let normal = (b - a).cross(c - a);
        normal.dot(a) / normal.dot(ray)
    }
}

/// How far `q` lies inside the screen triangle `tri` (either winding), in pixels: the least
/// distance to the lines of its edges, negative outside.
fn inside_distance(tri: [DVec2; 3], q: DVec2) -> f64 {
    let winding = (tri[1] - tri[0]).perp_dot(tri[2] - tri[0]).signum();
    (0..3)
        .map(|k| {
            let (p, r) = (tri[k], tri[(k + 1) % 3]);
            winding * (r - p).perp_dot(q - p) / (r - p).length()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The distance from `q` to the middle of segment `a`–`b` (its ends left out), if `q` is
/// beside it.
fn beside_segment(a: DVec2, b: DVec2, q: DVec2) -> Option<f64> {
    let t = (q - a).dot(b - a) / (b - a).length_squared();
    (0.05..0.95).contains(&t).then(|| (a + t * (b - a) - q).length())
}

fn render(scene: &Scene) -> Vec<u8> {
    let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

/// `scene` without the overlay.
fn plain(scene: &Scene) -> Scene {
    Scene { render: RenderSettings { wireframe: false, ..scene.render }, ..scene.clone() }
}

fn pixel_centres(scene: &Scene) -> impl Iterator<Item = (usize, DVec2)> {
    let (width, height) = (scene.image.width, scene.image.height);
    (0..height).flat_map(move |y| {
        (0..width).map(move |x| ((y * width + x) as usize, DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5)))
    })
}

fn rgb_at(rgb: &[u8], i: usize) -> [u8; 3] {
    [rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]]
}

/// What a pixel must be, when it can be told.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Expected {
    /// The line colour.
    Line,
    /// What the image without the overlay has there.
    Plain,
}

/// The expectation for a pixel whose samples all show one triangle, `inside` pixels from
/// its nearest edge line at the centre (where the overlay's shader measures).
fn on_triangle(inside: f64) -> Option<Expected> {
    let width = f64::from(EDGE_WIDTH);
    if inside < width - MARGIN {
        Some(Expected::Line)
    } else if inside > width + MARGIN {
        Some(Expected::Plain)
    } else {
        None
    }
}

/// How far from the centre a pixel's samples reach.
fn reach(samples: u32) -> f64 {
    if samples == 1 { 0.0 } else { SAMPLE_REACH }
}

/// Checks every pixel with an expectation; returns how many pixels of each kind were checked.
fn check(overlay: &[u8], plain: &[u8], expected: &[Option<Expected>], name: &str) -> [usize; 2] {
    let mut counts = [0; 2];
    for (i, e) in expected.iter().enumerate() {
        let Some(e) = e else { continue };
        let want = if *e == Expected::Line { LINE_RGB8 } else { rgb_at(plain, i) };
        assert_eq!(rgb_at(overlay, i), want, "{name}: pixel {i} should be {e:?}");
        counts[*e as usize] += 1;
    }
    counts
}

/// One unlit triangle seen by the default camera with `near`, its third corner close to the eye.
fn triangle_scene(samples: u32, near: f64) -> (Scene, [Vec3; 3]) {
    let corners = [Vec3::new(-3.0, -2.0, 0.0), Vec3::new(3.0, -2.5, 1.0), Vec3::new(0.2, 0.3, 8.5)];
    let mesh = Mesh::new(corners.to_vec(), vec![[0, 1, 2]]).expect("a valid triangle");
    let object = Object { material: Material { kd: SURFACE, ..Material::default() }, ..Object::new(Arc::new(mesh)) };
    let mut scene = Scene::new(vec![object]);
    (scene.image.width, scene.image.height, scene.image.samples) = (240, 180, samples);
    scene.camera = Camera { near, ..scene.camera };
    scene.render.shader = ShaderKind::Unlit;
    (scene.render.wireframe, scene.render.wireframe_color) = (true, LINE);
    (scene, corners)
}

/// Every pixel of the triangle within the line width of an edge has the line colour, every
/// other pixel is unchanged; with `near` past the third corner, the near plane cuts that
/// corner off and the clipper's cut and fan draw no line. Returns how many pixels were cut.
fn check_triangle(samples: u32, near: f64) -> usize {
    let (scene, corners) = triangle_scene(samples, near);
    let view = View::of(&scene);
    let screen = corners.map(|p| view.pixel(p));
    let r = reach(samples);
    // Where a pixel's samples are: `1 / depth` is affine on the screen, so the depths of a
    // whole pixel lie between its corners'.
    let spots: &[[f64; 2]] =
        if samples == 1 { &[[0.0, 0.0]] } else { &[[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]] };
    let mut cut = 0;
    let expected: Vec<_> = pixel_centres(&scene)
        .map(|(_, q)| {
            let inside = inside_distance(screen, q);
            let depths = spots.iter().map(|&[dx, dy]| view.depth_on(corners, q + DVec2::new(dx, dy)));
            let (front, behind) =
                depths.fold((true, true), |(f, b), d| (f && d > near * (1.0 + MARGIN), b && d < near * (1.0 - MARGIN)));
            if inside < -(r + MARGIN) {
                Some(Expected::Plain)
            } else if inside > r + MARGIN && behind {
                cut += 1;
                Some(Expected::Plain)
            } else if inside > r + MARGIN && front {
                on_triangle(inside)
            } else {
                None
            }
        })
        .collect();
    let name = format!("triangle, {samples} sample(s), near {near}");
    let counts = check(&render(&scene), &render(&plain(&scene)), &expected, &name);
    assert!(counts.iter().all(|&n| n > MIN_CHECKED), "{name}: too few pixels checked: {counts:?}");
    cut
}

#[test]
fn every_edge_pixel_of_a_triangle_has_the_line_colour_and_no_other_pixel_changes() {
    for samples in [1, 4] {
        assert_eq!(check_triangle(samples, 0.1), 0, "nothing is nearer than the near plane");
    }
}

#[test]
fn a_triangle_cut_by_the_near_plane_draws_only_its_own_edges() {
    for samples in [1, 4] {
        let cut = check_triangle(samples, 2.0);
        assert!(cut > 100, "{samples} sample(s): only {cut} pixels of the triangle are nearer than the near plane");
    }
}

/// The distance from `q` to the nearest of the lines through the edges of `tri`, inside or
/// outside: what the overlay's shader measures at a pixel centre.
fn line_distance(tri: [DVec2; 3], q: DVec2) -> f64 {
    (0..3)
        .map(|k| {
            let (p, r) = (tri[k], tri[(k + 1) % 3]);
            ((r - p).perp_dot(q - p) / (r - p).length()).abs()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Sample by sample, partly covered pixels too: every sample the triangle covers (it has the
/// surface colour without the overlay) in a pixel whose centre is within the line width of
/// an edge line gets the line colour; every other sample keeps its colour. The coverage is
/// the pipeline's own, so this holds exactly, whatever the clipper made of the triangle.
#[test]
fn every_covered_sample_of_a_pixel_on_an_edge_has_the_line_colour() {
    for (samples, near) in [(4, 0.1), (4, 2.0), (16, 2.0)] {
        let (scene, corners) = triangle_scene(samples, near);
        let view = View::of(&scene);
        let screen = corners.map(|p| view.pixel(p));
        let frame = |scene: &Scene| {
            let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
            renderer.render();
            renderer.framebuffer().clone()
        };
        let (overlay, plain) = (frame(&scene), frame(&plain(&scene)));
        let (mut lines, mut partial) = (0, 0);
        for y in 0..scene.image.height {
            for x in 0..scene.image.width {
                let q = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
                let Some(on_line) = on_triangle(line_distance(screen, q)) else { continue };
                let covered: Vec<bool> =
                    (0..samples as usize).map(|s| plain.sample_color(x, y, s) == SURFACE).collect();
                for (s, &covered) in covered.iter().enumerate() {
                    let want = if covered && on_line == Expected::Line { LINE } else { plain.sample_color(x, y, s) };
                    assert_eq!(
                        overlay.sample_color(x, y, s),
                        want,
                        "{samples} samples, near {near}: ({x}, {y}) sample {s}"
                    );
                }
                lines += usize::from(on_line == Expected::Line && covered.contains(&true));
                partial += usize::from(covered.contains(&true) && covered.contains(&false));
            }
        }
        assert!(
            lines > MIN_CHECKED && partial > MIN_CHECKED,
            "{samples} samples: {lines} on lines, {partial} partly covered"
        );
    }
}

/// The built-in cube seen from off its diagonal, so that its hidden edges project across the
/// interiors of its front faces.
fn cube_scene(samples: u32, visibility: Visibility) -> Scene {
    let mut scene = Scene::new(vec![Object::new(Arc::new(shapes::cube()))]);
    (scene.image.width, scene.image.height, scene.image.samples) = (160, 160, samples);
    scene.camera = Camera { eye: DVec3::new(4.0, 3.0, 5.0), fov_y_degrees: 30.0, ..scene.camera };
    scene.render.visibility = visibility;
    (scene.render.wireframe, scene.render.wireframe_color) = (true, LINE);
    scene
}

/// The cube's triangles that face the eye, on the screen, and its hidden edges (those of
/// back faces only), as screen segments.
fn front_and_hidden(scene: &Scene, view: &View) -> (Vec<[DVec2; 3]>, Vec<[DVec2; 2]>) {
    let mesh = &scene.objects[0].mesh;
    let world = |t: &[u32; 3]| t.map(|i| mesh.positions()[i as usize]);
    let eye = scene.camera.eye.as_vec3();
    let faces_eye = |t: &&[u32; 3]| {
        let [a, b, c] = world(t);
        (b - a).cross(c - a).dot(eye - a) > 0.0
    };
    let (front, back): (Vec<_>, Vec<_>) = mesh.triangles().iter().partition(faces_eye);
    let edges = |t: &[u32; 3]| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])].map(|(a, b)| (a.min(b), a.max(b)));
    let visible: Vec<_> = front.iter().copied().flat_map(edges).collect();
    let corner = |i: u32| view.pixel(mesh.positions()[i as usize]);
    let hidden = back.iter().copied().flat_map(edges).filter(|e| !visible.contains(e));
    let front = front.iter().map(|t| world(t).map(|p| view.pixel(p))).collect();
    (front, hidden.map(|(a, b)| [corner(a), corner(b)]).collect())
}

#[test]
fn hidden_edges_of_a_cube_do_not_show() {
    for (samples, visibility) in [(1, Visibility::ZBuffer), (4, Visibility::ZBuffer), (1, Visibility::Painter)] {
        let scene = cube_scene(samples, visibility);
        let name = format!("cube, {samples} sample(s), {visibility:?}");
        let (front, hidden) = front_and_hidden(&scene, &View::of(&scene));
        let r = reach(samples);
        let mut on_hidden = Vec::new();
        let expected: Vec<_> = pixel_centres(&scene)
            .map(|(i, q)| {
                // The front faces tile the silhouette without overlapping.
                let inside = front.iter().map(|&tri| inside_distance(tri, q)).fold(f64::NEG_INFINITY, f64::max);
                let e = if inside > r + MARGIN {
                    on_triangle(inside)
                } else if inside < -(r + MARGIN) {
                    Some(Expected::Plain)
                } else {
                    None
                };
                let near_hidden = hidden.iter().any(|&[a, b]| beside_segment(a, b, q).is_some_and(|d| d < 0.5));
                if e == Some(Expected::Plain) && near_hidden {
                    on_hidden.push(i);
                }
                e
            })
            .collect();
        let counts = check(&render(&scene), &render(&plain(&scene)), &expected, &name);
        assert!(counts.iter().all(|&n| n > MIN_CHECKED), "{name}: too few pixels checked: {counts:?}");
        assert!(on_hidden.len() > 100, "{name}: only {} pixels on hidden edges checked", on_hidden.len());

        // The bare wireframe shader draws hidden edges: these are pixels where they would show.
        let mut bare = plain(&scene);
        (bare.render.shader, bare.objects[0].material.kd) = (ShaderKind::Wireframe, LINE);
        let bare = render(&bare);
        let drawn = on_hidden.iter().filter(|&&i| rgb_at(&bare, i) == LINE_RGB8).count();
        assert_eq!(drawn, on_hidden.len(), "{name}: the bare wireframe shows the hidden edges there");
    }
}

#[test]
fn the_overlay_over_the_wireframe_shader_is_refused() {
    let mut scene = cube_scene(1, Visibility::ZBuffer);
    scene.render.shader = ShaderKind::Wireframe;
    assert_eq!(SceneRenderer::new(&scene).err(), Some(zpipe::Error::OverlayOnWireframe));
}
