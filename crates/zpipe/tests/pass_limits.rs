//! A pass that resolves visibility and is larger than its ids can number is refused with an
//! error, whole: a draw of one triangle takes one chunk of triangles, and such a pass numbers
//! at most [`MAX_CHUNKS`]. A pass shaded forward numbers nothing and has no such limit.

mod common;

use common::White;
use glam::{Vec3, Vec4};
use zpipe::draw::MAX_CHUNKS;
use zpipe::{Draw, Error, Framebuffer, Order, Pass, Pipeline, RasterState, Rasterizer, Shader, VertexBuffer};

/// A small triangle in the middle of a 16 × 16 image, drawn `draws` times with `shader` in
/// the painter's state (each draw covers the one before, so the pixels show the last); the
/// triangles drawn and the colour of the middle pixel.
fn draw_again_and_again<S: Shader<Vertex = Vec4>>(shader: &S, draws: usize) -> Result<(usize, Vec3), Error> {
    let corners = vec![Vec4::new(-0.5, -0.5, 0.0, 1.0), Vec4::new(0.5, -0.5, 0.0, 1.0), Vec4::new(0.0, 0.5, 0.0, 1.0)];
    let buffer = VertexBuffer::new(corners, vec![[0, 1, 2]]).expect("valid indices");
    let draws = vec![Draw::new(shader, &buffer); draws];
    let pass = Pass { draws: &draws, order: Order::Submission, state: RasterState::PAINTER, clear: None };
    let mut framebuffer = Framebuffer::new(16, 16).expect("a valid size");
    let stats = Pipeline::new(Rasterizer::Tiled).run(&mut framebuffer, &pass)?;
    Ok((stats.triangles, framebuffer.color(8, 8)))
}

#[test]
fn a_pass_of_more_draws_than_ids_can_number_is_refused() {
    // Deferred: the pixels show the triangle with the largest id, that of the last chunk a
    // pass can have.
    let deferred = White::<false>;
    assert_eq!(
        draw_again_and_again(&deferred, MAX_CHUNKS),
        Ok((MAX_CHUNKS, Vec3::ONE)),
        "the largest pass draws, its last triangle shows"
    );
    let too_many = MAX_CHUNKS + 1;
    let refused = Error::PassTooLarge { draws: too_many, triangles: too_many, chunks: too_many, max: MAX_CHUNKS };
    assert_eq!(draw_again_and_again(&deferred, too_many), Err(refused.clone()));
    assert_eq!(
        refused.to_string(),
        "a pass of 32513 draws and 32513 triangles takes 32513 chunks of triangles, over the 32512 that a pass can \
         number; draw it in several passes (or fewer, larger draws)"
    );
}

#[test]
fn a_pass_shaded_forward_is_not_limited_by_ids() {
    let draws = MAX_CHUNKS + 100;
    assert_eq!(draw_again_and_again(&White::<true>, draws), Ok((draws, Vec3::ONE)));
}
