//! Deferred shading gives every sample the bits forward shading gives it.
//!
//! A shader that never discards is shaded after visibility, a run of pixels of one triangle
//! at a time (edge values stepped from pixel to pixel), in batches of eight; one that may
//! discard is shaded fragment by fragment as the rasterizer finds them, each evaluated anew.
//! The same tagging shader both ways must colour every sample identically: same triangle,
//! same facing, same perspective-correct barycentrics to the bit, and the same depths.

mod common;

use common::{ClipTriangle, Rng, Tag, TagShader, bit_difference, tagged_buffer};
use glam::{Vec3, Vec4};
use zpipe::{
    Antialias, ClipVertex, Draw, Fragment, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer, Shader,
};

const SIZE: (u32, u32) = (150, 110);

/// [`TagShader`] saying it never discards: shaded deferred.
struct DeferredTag;

impl Shader for DeferredTag {
    type Vertex = ClipVertex<Tag>;
    type Varyings = Tag;
    const DISCARDS: bool = false;

    fn vertex(&self, vertex: &ClipVertex<Tag>) -> ClipVertex<Tag> {
        TagShader.vertex(vertex)
    }

    fn fragment(&self, fragment: &Fragment<Tag>) -> Option<Vec3> {
        TagShader.fragment(fragment)
    }
}

/// Overlapping triangles of every size from a pixel to most of the image, at random depths
/// and with random `w` (so perspective correction matters), some facing away.
fn triangles(seed: u64) -> Vec<ClipTriangle> {
    let mut rng = Rng::new(seed);
    (0..400)
        .map(|i| {
            let spread = [1.2, 0.3, 0.05, 0.01][i % 4];
            let (cx, cy) = (rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            [0; 3].map(|_| {
                let w = rng.range(0.5, 2.0);
                let (x, y, z) =
                    (cx + rng.range(-spread, spread), cy + rng.range(-spread, spread), rng.range(-0.9, 0.9));
                Vec4::new(x * w, y * w, z * w, w)
            })
        })
        .collect()
}

/// `triangles` drawn with `shader` into a cleared framebuffer with `samples` samples per pixel.
fn draw<S: Shader<Vertex = ClipVertex<Tag>>>(
    shader: &S,
    triangles: &[ClipTriangle],
    samples: u32,
    antialias: Antialias,
) -> Framebuffer {
    let buffer = tagged_buffer(triangles);
    let draws = [Draw::new(shader, &buffer)];
    let state = RasterState::Z_BUFFER.with_antialias(antialias);
    let pass = Pass { draws: &draws, order: Order::Submission, state, clear: Some(common::TAG_CLEAR) };
    let mut framebuffer = Framebuffer::multisampled(SIZE.0, SIZE.1, 16, samples).expect("a valid framebuffer");
    Pipeline::new(Rasterizer::Tiled).run(&mut framebuffer, &pass).expect("a valid pass");
    framebuffer
}

#[test]
fn deferred_and_forward_shading_give_every_sample_the_same_bits() {
    for seed in [1, 2, 3] {
        let triangles = triangles(seed);
        for (samples, antialias) in
            [(1, Antialias::Msaa), (4, Antialias::Msaa), (4, Antialias::Ssaa), (2, Antialias::Msaa)]
        {
            let forward = draw(&TagShader, &triangles, samples, antialias);
            let deferred = draw(&DeferredTag, &triangles, samples, antialias);
            let at = format!("seed {seed}, {samples} samples, {antialias:?}");
            if let Some(difference) = bit_difference(&forward, &deferred) {
                panic!("{at}: {difference}");
            }
            let shown = (0..SIZE.1).flat_map(|y| (0..SIZE.0).map(move |x| (x, y)));
            let covered = shown.filter(|&(x, y)| forward.color(x, y).y >= 0.0).count();
            assert!(covered > SIZE.0 as usize * SIZE.1 as usize / 2, "{at}: only {covered} pixels drawn");
        }
    }
}
