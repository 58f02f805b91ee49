//! A pass larger than its visibility ids can number is refused with an error, whole: a draw
//! of one triangle takes one chunk of triangles, and a pass numbers at most [`MAX_CHUNKS`].

mod common;

use common::CoverageCounter;
use glam::{Vec3, Vec4};
use zpipe::draw::MAX_CHUNKS;
use zpipe::{Draw, Error, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer, VertexBuffer};

#[test]
fn a_pass_of_more_draws_than_ids_can_number_is_refused() {
    // A small triangle in the middle of the image, drawn again and again.
    let corners = vec![Vec4::new(-0.5, -0.5, 0.0, 1.0), Vec4::new(0.5, -0.5, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
    let buffer = VertexBuffer::new(corners, vec![[0, 1, 2]]).expect("valid indices");
    let (mut pipeline, white) = (Pipeline::new(Rasterizer::Tiled), CoverageCounter::new(16, 16));
    // The painter's state: each draw covers the one before, so the pixels show the last,
    // whose id is that of the last chunk a pass can have.
    let mut run = |n: usize| {
        let draws = vec![Draw::new(&white, &buffer); n];
        let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::PAINTER, clear: None };
        let mut framebuffer = Framebuffer::new(16, 16).expect("a valid size");
        pipeline.run(&mut framebuffer, &pass).map(|stats| (stats.triangles, framebuffer.color(8, 8)))
    };
    assert_eq!(run(MAX_CHUNKS), Ok((MAX_CHUNKS, Vec3::ONE)), "the largest pass draws, its last triangle shows");
    let too_many = MAX_CHUNKS + 1;
    let refused = Error::PassTooLarge { draws: too_many, triangles: too_many, chunks: too_many, max: MAX_CHUNKS };
    assert_eq!(run(too_many), Err(refused.clone()));
    assert_eq!(
        refused.to_string(),
        "a pass of 32513 draws and 32513 triangles takes 32513 chunks of triangles, over the 32512 that a pass can \
         number; draw it in several passes (or fewer, larger draws)"
    );
}
