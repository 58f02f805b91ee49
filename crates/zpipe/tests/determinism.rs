//! The image never depends on how the work is split: not on the number of threads, not on the
//! tile size, not on which rasterizer runs, not on how many frames came before.

mod common;

use std::sync::Arc;

use common::{ClipTriangle, Rng, bit_difference, draw_tagged, render_tagged};
use glam::{DVec3, Vec3, Vec4};
use zpipe::{
    Antialias, Camera, CullMode, DirectionalLight, Encoding, Framebuffer, Frequency, Mesh, Object, Pipeline,
    PointLight, RasterState, Rasterizer, Scene, SceneRenderer, ShaderKind, Transform, Visibility, shapes,
};

const THREAD_COUNTS: [usize; 3] = [1, 2, 7];
const SCENE_TILE_SIZES: [u32; 4] = [8, 32, 64, 256];

/// Every tile size the framebuffer accepts, 8 to 1024 (more than the image: a single tile).
const ALL_TILE_SIZES: [u32; 8] = [8, 16, 32, 64, 128, 256, 512, 1024];

/// `count` random triangles of up to two units across, scattered over a 6-unit cube so that
/// they overlap and interpenetrate: more than one chunk of triangle processing.
fn random_mesh(count: usize, seed: u64) -> Mesh {
    let mut rng = Rng::new(seed);
    let mut positions = Vec::with_capacity(3 * count);
    for _ in 0..count {
        let centre = rng.point(-3.0, 3.0);
        positions.extend((0..3).map(|_| centre + rng.point(-1.0, 1.0)));
    }
    let triangles = (0..count as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    Mesh::new(positions, triangles).expect("finite positions, indices in range")
}

/// `pile` random triangles as in [`random_mesh`] in a 2-unit cube, then `tiny` triangles of
/// at most 0.004 units (a tenth of a pixel or less from the camera of [`clipped_and_tiny`])
/// scattered through the same cube.
fn pile_and_dust(pile: usize, tiny: usize, seed: u64) -> Mesh {
    let mut rng = Rng::new(seed);
    let mut positions = Vec::with_capacity(3 * (pile + tiny));
    for (count, half_size) in [(pile, 0.5), (tiny, 0.002)] {
        for _ in 0..count {
            let centre = rng.point(-1.0, 1.0);
            positions.extend((0..3).map(|_| centre + rng.point(-half_size, half_size)));
        }
    }
    let triangles = (0..(pile + tiny) as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    Mesh::new(positions, triangles).expect("finite positions, indices in range")
}

/// The camera inside a pile of triangles: many cross the near plane (clipped), some are
/// behind the eye, and thousands are specks smaller than a pixel.
fn clipped_and_tiny() -> Scene {
    scene(Object::new(Arc::new(pile_and_dust(3000, 20_000, 5))), |s| {
        s.camera =
            Camera { eye: DVec3::new(0.2, 0.1, 0.4), target: DVec3::new(0.0, 0.0, -1.0), near: 0.05, ..s.camera };
    })
}

/// How many triangles of `scene`'s first object have vertices on both sides of the near plane.
fn crossing_the_near_plane(scene: &Scene) -> usize {
    let mesh = &scene.objects[0].mesh;
    let view = scene.camera.view();
    let in_front = |i: u32| (view * mesh.positions()[i as usize].as_dvec3().extend(1.0)).z < -scene.camera.near;
    mesh.triangles().iter().filter(|t| t.iter().any(|&i| in_front(i)) && !t.iter().all(|&i| in_front(i))).count()
}

/// A scene with default camera and lights, 160 × 120 pixels.
fn scene(object: Object, configure: impl FnOnce(&mut Scene)) -> Scene {
    let mut scene = Scene::new(vec![object]);
    (scene.image.width, scene.image.height) = (160, 120);
    scene.image.background = Vec3::new(0.1, 0.2, 0.3);
    configure(&mut scene);
    scene
}

/// The built-in sphere, scaled to fill much of the frame.
fn sphere_object() -> Object {
    Object {
        transform: Transform { scale: DVec3::splat(3.0), ..Transform::default() },
        ..Object::new(Arc::new(shapes::sphere()))
    }
}

/// The scenes every test renders, with a name for messages.
fn scenes() -> Vec<(&'static str, Scene)> {
    let sphere = sphere_object();
    let pile = Object::new(Arc::new(random_mesh(5000, 7)));
    vec![
        ("sphere, Phong", scene(sphere.clone(), |_| {})),
        (
            "sphere, Gouraud, back faces culled, sRGB",
            scene(sphere, |s| {
                s.render.frequency = Frequency::Gouraud;
                s.render.cull = CullMode::Back;
                s.render.output = Encoding::Srgb;
            }),
        ),
        ("random pile, z-buffer", scene(pile.clone(), |_| {})),
        ("random pile, z-buffer, 4× MSAA", scene(pile.clone(), |s| s.image.samples = 4)),
        (
            "sphere, painter, 8× SSAA",
            scene(sphere_object(), |s| {
                s.image.samples = 8;
                s.render.visibility = Visibility::Painter;
                s.render.antialias = Antialias::Ssaa;
            }),
        ),
        (
            "random pile, wireframe",
            scene(pile.clone(), |s| {
                s.render.shader = ShaderKind::Wireframe;
            }),
        ),
        (
            "sphere, a directional and a coloured point light",
            scene(sphere_object(), |s| {
                let sun = DirectionalLight { direction: Vec3::new(1.0, -1.0, -1.0).normalize(), intensity: Vec3::ONE };
                let red = PointLight { position: Vec3::new(-5.0, 0.0, 5.0), intensity: Vec3::new(40.0, 0.0, 0.0) };
                s.lights = vec![sun.into(), red.into()];
            }),
        ),
        (
            "random pile seen from inside (near-clipped), 4× MSAA, wireframe overlay",
            scene(pile.clone(), |s| {
                s.image.samples = 4;
                s.camera = Camera { eye: DVec3::new(0.2, 0.1, 0.4), near: 0.05, ..s.camera };
                s.render.wireframe = true;
            }),
        ),
        (
            "sphere, painter, Gouraud, wireframe overlay",
            scene(sphere_object(), |s| {
                s.render.visibility = Visibility::Painter;
                s.render.frequency = Frequency::Gouraud;
                (s.render.wireframe, s.render.wireframe_color) = (true, Vec3::new(1.0, 0.5, 0.0));
            }),
        ),
        (
            "random pile and sphere, painter, flat",
            scene(pile, |s| {
                // Two draws, sorted together into one explicit order.
                s.objects.push(sphere_object());
                s.render.visibility = Visibility::Painter;
                s.render.frequency = Frequency::Flat;
            }),
        ),
    ]
}

/// One frame of `scene` rendered inside a pool of `threads` threads: the RGB8 image and the
/// float framebuffer it came from.
fn render(scene: &Scene, threads: usize, rasterizer: Rasterizer, tile_size: u32) -> (Vec<u8>, Framebuffer) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
    pool.install(|| {
        let mut renderer = SceneRenderer::with_options(scene, rasterizer, tile_size).expect("a valid scene");
        renderer.render();
        let mut rgb = Vec::new();
        renderer.to_rgb8(&mut rgb);
        (rgb, renderer.framebuffer().clone())
    })
}

/// Asserts byte-identical RGB8 and bit-identical colour and depth.
fn assert_same_frame(expected: &(Vec<u8>, Framebuffer), actual: &(Vec<u8>, Framebuffer), context: &str) {
    if let Some(i) = expected.0.iter().zip(&actual.0).position(|(a, b)| a != b) {
        let differing = expected.0.iter().zip(&actual.0).filter(|(a, b)| a != b).count();
        panic!("{context}: {differing} RGB8 byte(s) differ, first at pixel {}", i / 3);
    }
    if let Some(difference) = bit_difference(&expected.1, &actual.1) {
        panic!("{context}: {difference}");
    }
}

/// Guards against comparing empty images: a good part of the frame shows the scene.
fn assert_draws_something(frame: &(Vec<u8>, Framebuffer), background: [u8; 3], name: &str) {
    let covered = frame.0.chunks(3).filter(|p| *p != background).count();
    assert!(covered > frame.0.len() / 3 / 10, "{name}: only {covered} pixels differ from the background");
}

#[test]
fn scene_images_are_identical_for_every_thread_count_and_tile_size() {
    for (name, scene) in scenes() {
        let baseline = render(&scene, 1, Rasterizer::Tiled, 64);
        let background = SceneRenderer::new(&scene).expect("a valid scene").background_rgb8();
        assert_draws_something(&baseline, background, name);
        for threads in THREAD_COUNTS {
            for tile_size in SCENE_TILE_SIZES {
                let frame = render(&scene, threads, Rasterizer::Tiled, tile_size);
                assert_same_frame(&baseline, &frame, &format!("{name}, {threads} thread(s), tiles of {tile_size}"));
            }
        }
    }
}

#[test]
fn the_reference_rasterizer_renders_scenes_identically_to_the_tiled_one() {
    for (name, scene) in scenes() {
        let reference = render(&scene, 1, Rasterizer::Reference, 64);
        for (threads, tile_size) in [(1, 64), (2, 8), (7, 256)] {
            let tiled = render(&scene, threads, Rasterizer::Tiled, tile_size);
            assert_same_frame(&reference, &tiled, &format!("{name}, {threads} thread(s), tiles of {tile_size}"));
        }
    }
}

#[test]
fn clipped_and_tiny_triangles_draw_the_same_for_every_thread_count_and_tile_size() {
    let scene = clipped_and_tiny();
    let crossing = crossing_the_near_plane(&scene);
    assert!(crossing > 100, "only {crossing} triangles cross the near plane");
    let baseline = render(&scene, 1, Rasterizer::Reference, 64);
    let background = SceneRenderer::new(&scene).expect("a valid scene").background_rgb8();
    assert_draws_something(&baseline, background, "clipped and tiny");
    for threads in THREAD_COUNTS {
        for tile_size in ALL_TILE_SIZES {
            let frame = render(&scene, threads, Rasterizer::Tiled, tile_size);
            assert_same_frame(
                &baseline,
                &frame,
                &format!("clipped and tiny, {threads} thread(s), tiles of {tile_size}"),
            );
        }
    }
}

/// Set-up triangles from which deferred shading prefetches rows ahead
/// (`PREFETCH_MIN_TRIANGLES` in zpipe's draw.rs).
const PREFETCHING_FROM: usize = 16_384;

/// A pile big enough that shading prefetches each triangle's data rows ahead (which reads
/// visibility ids beyond the row being shaded): the same image whatever the threads, tiles
/// and rasterizer, with one sample and with four.
#[test]
fn a_pile_big_enough_to_prefetch_draws_the_same_for_every_thread_count_and_tile_size() {
    let pile = Object::new(Arc::new(pile_and_dust(24_000, 0, 13)));
    for samples in [1, 4] {
        let scene = scene(pile.clone(), |s| s.image.samples = samples);
        let mut renderer = SceneRenderer::new(&scene).expect("a valid scene");
        renderer.render();
        let set_up = renderer.stats().set_up;
        assert!(set_up >= PREFETCHING_FROM, "only {set_up} triangles set up");
        let reference = render(&scene, 1, Rasterizer::Reference, 64);
        let background = renderer.background_rgb8();
        assert_draws_something(&reference, background, "big pile");
        for (threads, tile_size) in [(1, 64), (2, 8), (7, 256), (2, 1024)] {
            let tiled = render(&scene, threads, Rasterizer::Tiled, tile_size);
            let context = format!("big pile, {samples} sample(s), {threads} thread(s), tiles of {tile_size}");
            assert_same_frame(&reference, &tiled, &context);
        }
    }
}

/// The renderer keeps its buffers from frame to frame; nothing of one frame may leak into the
/// next.
#[test]
fn rendering_the_same_scene_again_gives_the_same_frame() {
    for (name, scene) in scenes() {
        let mut renderer = SceneRenderer::with_options(&scene, Rasterizer::Tiled, 32).expect("a valid scene");
        let frames: Vec<(Vec<u8>, Framebuffer)> = (0..3)
            .map(|_| {
                renderer.render();
                let mut rgb = Vec::new();
                renderer.to_rgb8(&mut rgb);
                (rgb, renderer.framebuffer().clone())
            })
            .collect();
        assert_same_frame(&frames[0], &frames[1], &format!("{name}, second frame"));
        assert_same_frame(&frames[0], &frames[2], &format!("{name}, third frame"));
    }
}

/// A pipeline keeps its working memory from pass to pass; a pass after a larger or smaller
/// one must draw exactly what it draws in a fresh pipeline.
#[test]
fn a_reused_pipeline_draws_each_pass_like_a_fresh_one() {
    let mut rng = Rng::new(11);
    let mut vertex = || {
        let w = rng.range(0.5, 2.0);
        Vec4::new(rng.range(-1.2, 1.2) * w, rng.range(-1.2, 1.2) * w, rng.range(-1.0, 1.0) * w, w)
    };
    // Three chunks of triangle processing, then one.
    let many: Vec<ClipTriangle> = (0..5000).map(|_| [vertex(), vertex(), vertex()]).collect();
    let few = many[..20].to_vec();
    let size = (90, 70);
    for rasterizer in [Rasterizer::Tiled, Rasterizer::Reference] {
        let mut pipeline = Pipeline::new(rasterizer);
        for (name, triangles) in [("many", &many), ("few", &few), ("many again", &many), ("few again", &few)] {
            for state in [RasterState::Z_BUFFER, RasterState::PAINTER] {
                let reused = draw_tagged(&mut pipeline, triangles, size, 16, state);
                let fresh = render_tagged(triangles, size, 16, rasterizer, state);
                if let Some(difference) = bit_difference(&fresh, &reused) {
                    panic!("{rasterizer:?}, {name}, {state:?}: {difference}");
                }
            }
        }
    }
}
