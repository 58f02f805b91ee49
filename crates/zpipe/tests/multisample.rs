//! Multisample antialiasing: what the samples add up to.
//!
//! * MSAA shades once per pixel and triangle, SSAA every sample: on flat-coloured scenes the
//!   two must give the same image, bit for bit.
//! * Each sample keeps its own colour: the shared edge of two triangles of one surface leaves
//!   no seam (GAMES101 assignment 2's "black edges"), while outer edges get partial coverage.
//! * Forward shading (shaders that may discard) and deferred shading agree with MSAA too, and
//!   both run the shader once per pixel and triangle, told the samples it colours.

mod common;

use std::sync::{Arc, Mutex};

use common::{White, at_raster};
use glam::{DVec3, Vec3, Vec4};
use zpipe::{
    Antialias, ClipVertex, Draw, Fragment, Framebuffer, Material, Object, Order, Pass, Pipeline, RasterState,
    Rasterizer, Scene, SceneRenderer, Shader, ShaderKind, Transform, VertexBuffer, shapes,
};

const SIZE: (u32, u32) = (96, 72);

/// Overlapping objects with one colour each, at `samples` samples per pixel.
fn flat_coloured_scene(samples: u32, antialias: Antialias) -> Scene {
    let object = |mesh, kd: Vec3, translation: DVec3, scale: f64| Object {
        transform: Transform { scale: DVec3::splat(scale), translation, ..Transform::default() },
        material: Material { kd, ..Material::default() },
        ..Object::new(Arc::new(mesh))
    };
    let mut scene = Scene::new(vec![
        object(shapes::sphere(), Vec3::new(0.9, 0.3, 0.2), DVec3::new(-0.8, 0.2, 0.0), 2.0),
        object(shapes::cube(), Vec3::new(0.2, 0.5, 0.9), DVec3::new(1.0, -0.3, 0.5), 1.5),
    ]);
    (scene.image.width, scene.image.height, scene.image.samples) = (SIZE.0, SIZE.1, samples);
    scene.render.shader = ShaderKind::Unlit;
    scene.render.antialias = antialias;
    scene
}

fn rgb8(scene: &Scene) -> Vec<u8> {
    let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

#[test]
fn msaa_and_ssaa_agree_on_flat_coloured_scenes() {
    for samples in [2, 4, 8, 16] {
        let msaa = rgb8(&flat_coloured_scene(samples, Antialias::Msaa));
        let ssaa = rgb8(&flat_coloured_scene(samples, Antialias::Ssaa));
        assert!(msaa == ssaa, "{samples} samples: MSAA and SSAA differ");
        let single = rgb8(&flat_coloured_scene(1, Antialias::Msaa));
        let blended = msaa.iter().zip(&single).filter(|(a, b)| a != b).count();
        assert!(blended > 100, "{samples} samples: only {blended} bytes differ from one sample");
    }
}

/// A quad from (10.3, 8.7) to (80.6, 60.2) pixels, as two triangles sharing a diagonal that
/// crosses many samples, drawn white over black with 4 samples per pixel.
fn white_quad<S: Shader<Vertex = Vec4, Varyings = ()>>(shader: &S) -> Framebuffer {
    let (w, h) = SIZE;
    let corners = [[10.3, 8.7], [80.6, 8.7], [80.6, 60.2], [10.3, 60.2]].map(|[x, y]| at_raster(x, y, w, h));
    let buffer = VertexBuffer::new(corners.to_vec(), vec![[0, 1, 2], [0, 2, 3]]).expect("valid indices");
    let draws = [Draw::new(shader, &buffer)];
    let pass = Pass {
        draws: &draws,
        order: Order::Submission,
        state: RasterState::Z_BUFFER,
        clear: Some(zpipe::Clear::BLACK),
    };
    let mut framebuffer = Framebuffer::multisampled(w, h, 16, 4).expect("a valid framebuffer");
    Pipeline::new(Rasterizer::Tiled).run(&mut framebuffer, &pass).expect("a valid pass");
    framebuffer
}

#[test]
fn a_shared_edge_leaves_no_seam_and_outer_edges_blend() {
    let framebuffer = white_quad(&White::<false>);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            let c = framebuffer.color(x, y).x;
            let inside = (11..80).contains(&x) && (9..60).contains(&y);
            let outside = !(10..=80).contains(&x) || !(8..=60).contains(&y);
            if inside {
                assert_eq!(c, 1.0, "pixel ({x}, {y}) inside the quad is not white");
            } else if outside {
                assert_eq!(c, 0.0, "pixel ({x}, {y}) outside the quad is not black");
            } else {
                assert!([0.0, 0.25, 0.5, 0.75, 1.0].contains(&c), "pixel ({x}, {y}) on the border is {c}");
            }
        }
    }
    let partial = (0..SIZE.0).filter(|&x| ![0.0, 1.0].contains(&framebuffer.color(x, 8).x)).count();
    assert!(partial > 60, "the top edge at y = 8.7 covers part of row 8: {partial} partial pixels");
}

#[test]
fn forward_and_deferred_shading_agree_with_msaa() {
    let deferred = white_quad(&White::<false>);
    let forward = white_quad(&White::<true>);
    for y in 0..SIZE.1 {
        for x in 0..SIZE.0 {
            for s in 0..4 {
                assert_eq!(deferred.sample_color(x, y, s), forward.sample_color(x, y, s), "({x}, {y}) sample {s}");
                assert_eq!(deferred.sample_depth(x, y, s), forward.sample_depth(x, y, s), "({x}, {y}) sample {s}");
            }
        }
    }
}

/// Colours every fragment white and notes, per pixel, how often it ran, the union of the
/// samples its runs coloured and the sum of their counts.
struct Census<const DISCARDS: bool> {
    pixels: Mutex<Vec<(u32, u32, u32)>>,
}

impl<const D: bool> Shader for Census<D> {
    type Vertex = Vec4;
    type Varyings = ();
    const DISCARDS: bool = D;

    fn vertex(&self, position: &Vec4) -> ClipVertex<()> {
        ClipVertex { position: *position, varyings: () }
    }

    fn fragment(&self, fragment: &Fragment<()>) -> Option<Vec3> {
        let mut pixels = self.pixels.lock().expect("no test thread panicked");
        let (runs, union, sum) = &mut pixels[(fragment.y * SIZE.0 + fragment.x) as usize];
        (*runs, *union, *sum) = (*runs + 1, *union | fragment.coverage, *sum + fragment.coverage.count_ones());
        Some(Vec3::ONE)
    }
}

/// The white quad drawn by a census, and the census per pixel.
fn census<const DISCARDS: bool>() -> (Framebuffer, Vec<(u32, u32, u32)>) {
    let shader = Census::<DISCARDS> { pixels: Mutex::new(vec![(0, 0, 0); (SIZE.0 * SIZE.1) as usize]) };
    let framebuffer = white_quad(&shader);
    (framebuffer, shader.pixels.into_inner().expect("no test thread panicked"))
}

#[test]
fn msaa_runs_the_shader_once_per_pixel_and_triangle_for_the_samples_it_covers() {
    for (forward, (framebuffer, pixels)) in [(false, census::<false>()), (true, census::<true>())] {
        let (mut runs, mut samples) = (0, 0);
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                let white = (0..4).filter(|&s| framebuffer.sample_color(x, y, s).x == 1.0);
                let covered = white.fold(0u32, |mask, s| mask | 1 << s);
                let (n, union, sum) = pixels[(y * SIZE.0 + x) as usize];
                let at = format!("pixel ({x}, {y}), forward: {forward}");
                // One run per triangle that shows, each for its own samples: at most the two
                // of the shared diagonal, never one per sample.
                assert!(n <= 2, "{at}: {n} shader runs");
                assert_eq!((union, sum), (covered, covered.count_ones()), "{at}: runs colour each covered sample once");
                (runs, samples) = (runs + n, samples + sum);
            }
        }
        assert!(samples > 3 * runs, "forward: {forward}: {runs} runs for {samples} samples");
    }
}

/// Colours every fragment the same, never discarding.
struct Solid(Vec3);

impl Shader for Solid {
    type Vertex = Vec4;
    type Varyings = ();
    const DISCARDS: bool = false;

    fn vertex(&self, position: &Vec4) -> ClipVertex<()> {
        ClipVertex { position: *position, varyings: () }
    }

    fn fragment(&self, _: &Fragment<()>) -> Option<Vec3> {
        Some(self.0)
    }
}

/// Draws the full-height band `x0..x1` (pixels) in `color`, clearing first if `clear`.
fn draw_band(pipeline: &mut Pipeline<()>, target: &mut Framebuffer, (x0, x1): (f32, f32), color: Vec3, clear: bool) {
    let (w, h) = (target.width(), target.height());
    let corners = [[x0, 0.0], [x1, 0.0], [x1, h as f32], [x0, h as f32]].map(|[x, y]| at_raster(x, y, w, h));
    let buffer = VertexBuffer::new(corners.to_vec(), vec![[0, 1, 2], [0, 2, 3]]).expect("valid indices");
    let shader = Solid(color);
    let draws = [Draw::new(&shader, &buffer)];
    let clear = clear.then_some(zpipe::Clear::BLACK);
    let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::Z_BUFFER, clear };
    pipeline.run(target, &pass).expect("a valid pass");
}

/// A multisampled framebuffer keeps each sample's colour from pass to pass: a second pass
/// without a clear changes only the samples it covers. With 4 samples, pixel 40's samples
/// lie at x = 40.375, 40.875, 40.125 and 40.625; an edge at 40.5 splits them two and two.
#[test]
fn samples_keep_their_colour_across_passes() {
    let (red, green) = (Vec3::X, Vec3::Y);
    let mut framebuffer = Framebuffer::multisampled(SIZE.0, SIZE.1, 16, 4).expect("a valid framebuffer");
    let mut pipeline = Pipeline::new(Rasterizer::Tiled);
    draw_band(&mut pipeline, &mut framebuffer, (0.0, 40.5), red, true);
    draw_band(&mut pipeline, &mut framebuffer, (40.5, SIZE.0 as f32), green, false);
    let samples: Vec<Vec3> = (0..4).map(|s| framebuffer.sample_color(40, 30, s)).collect();
    assert_eq!(samples, [red, green, red, green]);
    assert_eq!(framebuffer.color(40, 30), Vec3::new(0.5, 0.5, 0.0));
    assert_eq!((framebuffer.color(39, 30), framebuffer.color(41, 30)), (red, green));
}
