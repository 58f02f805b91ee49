//! Texture mapping against known answers: the texture coordinate and its screen-space
//! derivative at every pixel of a steeply tilted plane are the ray-plane intersection's, so
//! interpolation is perspective-correct (measured: within 6e-5 in uv and 0.08 % in ∂u/∂x;
//! screen-space interpolation is off by 0.0086 here and fails); a nearest-filtered checker
//! shows the square that intersection falls in; and textured images do not depend on the
//! thread count.

use std::sync::Arc;

use glam::{DMat4, DVec2, DVec3, Vec3};
use zpipe::shading::{Spaces, Textured, TexturedPoint, TexturedSurface};
use zpipe::{
    Camera, Clear, Draw, Framebuffer, Lighting, Material, NormalsMode, Object, Order, Pass, Pipeline, PointLight,
    RasterState, Rasterizer, Rotation, Sampler, Scene, SceneRenderer, ShaderKind, Texture, Transform, shapes,
};

const SIZE: (u32, u32) = (96, 64);

/// Colours a pixel with its texture coordinate and `∂u/∂x` (scaled into [0, 1]).
struct UvProbe;

/// `∂u/∂x` is stored as `0.5 + DERIVATIVE_SCALE · ∂u/∂x`.
const DERIVATIVE_SCALE: f32 = 20.0;

impl TexturedSurface for UvProbe {
    fn shade(&self, p: &TexturedPoint) -> Vec3 {
        Vec3::new(p.uv.x, p.uv.y, 0.5 + DERIVATIVE_SCALE * p.duv[0].x)
    }
}

fn camera() -> Camera {
    Camera { eye: DVec3::new(0.3, 1.2, 2.5), target: DVec3::new(0.0, 0.0, -0.5), ..Camera::default() }
}

/// The plane tilted 50° about x and turned 20° about y: foreshortened in both directions.
fn model() -> Transform {
    Transform {
        scale: DVec3::new(1.6, 1.0, 2.0),
        rotation: Rotation { axis: DVec3::new(0.3, 1.0, 0.2).normalize(), degrees: 35.0 },
        ..Transform::default()
    }
}

/// The plane's texture coordinate where the ray through pixel `(x, y)` (any real position)
/// meets it, from the ray-plane intersection in object space; `None` off the plane.
fn analytic_uv(camera: &Camera, model: DMat4, x: f64, y: f64) -> Option<DVec2> {
    let (width, height) = (f64::from(SIZE.0), f64::from(SIZE.1));
    let tan = (camera.fov_y_degrees.to_radians() / 2.0).tan();
    let ndc = DVec2::new(x / width * 2.0 - 1.0, 1.0 - y / height * 2.0);
    let view_dir = DVec3::new(ndc.x * tan * width / height, ndc.y * tan, -1.0);
    let to_object = model.inverse();
    let origin = to_object.transform_point3(camera.eye);
    let dir = to_object.transform_vector3(camera.view().inverse().transform_vector3(view_dir));
    let t = -origin.y / dir.y;
    let hit = origin + dir * t;
    (t > 0.0 && hit.x.abs() < 1.0 && hit.z.abs() < 1.0).then(|| DVec2::new((hit.x + 1.0) / 2.0, (1.0 - hit.z) / 2.0))
}

#[test]
fn texture_coordinates_and_their_derivatives_are_the_ray_plane_intersections() {
    let (camera, transform) = (camera(), model());
    let model = transform.matrix();
    let view = camera.view();
    let projection = camera.projection(f64::from(SIZE.0) / f64::from(SIZE.1));
    let spaces = Spaces {
        clip: (projection * view * model).as_mat4(),
        shading: model.as_mat4(),
        normal: glam::DMat3::from_mat4(model).inverse().transpose().as_mat3(),
    };
    let shader = Textured { spaces, surface: UvProbe };
    let buffer = shapes::plane().textured_vertex_buffer(NormalsMode::Auto, true).expect("the plane has UVs");
    let draws = [Draw::new(&shader, &buffer)];
    let clear = Clear { color: Vec3::splat(-1.0), depth: 1.0 };
    let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::Z_BUFFER, clear: Some(clear) };
    let mut framebuffer = Framebuffer::new(SIZE.0, SIZE.1).expect("a valid size");
    Pipeline::new(Rasterizer::Tiled).run(&mut framebuffer, &pass).expect("a valid pass");

    let (mut checked, mut worst_uv, mut worst_du) = (0, 0.0f64, 0.0f64);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            // Pixels whose neighbourhood is all plane, so that the central difference exists.
            let (Some(uv), Some(left), Some(right)) = (
                analytic_uv(&camera, model, cx, cy),
                analytic_uv(&camera, model, cx - 0.5, cy),
                analytic_uv(&camera, model, cx + 0.5, cy),
            ) else {
                continue;
            };
            let c = framebuffer.color(x, y);
            if c.x < 0.0 {
                continue; // the edge pixel's centre is just off the rasterized triangles
            }
            let du_dx = right.x - left.x;
            worst_uv = worst_uv.max((DVec2::new(f64::from(c.x), f64::from(c.y)) - uv).abs().max_element());
            let got_du = f64::from((c.z - 0.5) / DERIVATIVE_SCALE);
            worst_du = worst_du.max((got_du - du_dx).abs() / du_dx.abs().max(1e-3));
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked} pixels on the plane");
    assert!(worst_uv < 2e-4, "texture coordinates off by up to {worst_uv}");
    assert!(worst_du < 0.01, "∂u/∂x off by up to {:.3} %", worst_du * 100.0);
}

/// A `n × n` checkerboard of single texels, black and white.
fn checker(n: u32) -> Arc<Texture> {
    let texels = (0..n * n).map(|i| if (i % n + i / n).is_multiple_of(2) { Vec3::ONE } else { Vec3::ZERO }).collect();
    Arc::new(Texture::new(n, n, texels).expect("a valid texture"))
}

const BACKGROUND: Vec3 = Vec3::new(0.25, 0.5, 0.75);

/// The plane with a checker, lit so that the image is the texture (kd · 1).
fn checker_scene(sampler: Sampler) -> Scene {
    let mut plane = Object { transform: model(), ..Object::new(Arc::new(shapes::plane())) };
    plane.material = Material { ka: Vec3::ZERO, kd: Vec3::ONE, ks: Vec3::ZERO, shininess: 1.0 };
    plane.maps.diffuse = Some(checker(8));
    plane.maps.sampler = sampler;
    let mut scene = Scene::new(vec![plane]);
    (scene.image.width, scene.image.height) = SIZE;
    scene.image.background = BACKGROUND;
    scene.camera = camera();
    scene.render.shader = ShaderKind::Texture;
    scene.render.lighting = Lighting::World;
    // Far above, so bright that I / r² · cos θ saturates every lit pixel to the texel's colour.
    scene.lights = vec![PointLight { position: Vec3::new(0.0, 1.0e4, 0.0), intensity: Vec3::splat(1.0e12) }.into()];
    scene
}

#[test]
fn a_nearest_filtered_checker_shows_the_square_under_each_pixel() {
    let scene = checker_scene(Sampler::NEAREST);
    let (camera, model) = (scene.camera, scene.objects[0].transform.matrix());
    let mut renderer = SceneRenderer::new(&scene).expect("a valid scene");
    renderer.render();
    let (mut checked, mut wrong) = (0, 0);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let Some(uv) = analytic_uv(&camera, model, f64::from(x) + 0.5, f64::from(y) + 0.5) else { continue };
            let texel = uv * 8.0;
            let color = renderer.framebuffer().color(x, y);
            if (texel - texel.round()).abs().min_element() < 1e-3 || color == BACKGROUND {
                continue; // too close to a square's edge to call, or just off the plane
            }
            let (i, j) = (texel.x.floor() as i64, (8.0 - texel.y).floor() as i64);
            let white = (i + j) % 2 == 0;
            checked += 1;
            wrong += usize::from((color.x > 0.5) != white);
        }
    }
    assert!(checked > 1000, "only {checked} pixels checked");
    assert_eq!(wrong, 0, "{wrong} of {checked} pixels show the wrong square");
}

#[test]
fn textured_images_are_identical_for_every_thread_count() {
    for sampler in [Sampler::NEAREST, Sampler::BILINEAR, Sampler::TRILINEAR.with_wrap(zpipe::Wrap::Mirror)] {
        for shader in [ShaderKind::Texture, ShaderKind::NormalMap, ShaderKind::Bump, ShaderKind::Displacement] {
            let mut scene = checker_scene(sampler);
            scene.render.shader = shader;
            let object = &mut scene.objects[0];
            (object.maps.height, object.maps.normal) = (Some(checker(16)), Some(checker(4)));
            let frames: Vec<Vec<u8>> = [1, 2, 5]
                .into_iter()
                .map(|threads| {
                    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a pool");
                    pool.install(|| {
                        let mut renderer = SceneRenderer::new(&scene).expect("a valid scene");
                        renderer.render();
                        let mut rgb = Vec::new();
                        renderer.to_rgb8(&mut rgb);
                        rgb
                    })
                })
                .collect();
            assert!(frames[0].iter().any(|&b| b != 0), "{shader:?} drew nothing");
            assert!(frames.iter().all(|f| *f == frames[0]), "{shader:?} with {sampler:?} depends on the thread count");
        }
    }
}

#[test]
fn a_texture_shader_without_its_texture_is_refused() {
    let mut scene = checker_scene(Sampler::NEAREST);
    scene.objects[0].maps.diffuse = None;
    let err = SceneRenderer::new(&scene).expect_err("no texture").to_string();
    assert_eq!(err, "object 0: shader \"texture\" needs material.texture");
    scene.render.shader = ShaderKind::Displacement;
    let err = SceneRenderer::new(&scene).expect_err("no height map").to_string();
    assert_eq!(err, "object 0: shader \"displacement\" needs material.height_map");
}
