//! What a draw call is made of: vertex buffers, draws, the order triangles are submitted in,
//! and the pass that groups them — the input of [`crate::draw::Pipeline::run`] — and what a
//! pass reports back.

use std::time::Duration;

use crate::Error;
use crate::draw::{MAX_CHUNKS, chunk_count};
use crate::shader::Shader;
use crate::state::{Clear, DepthTest, RasterState};

/// Vertices and the triangles that index them: the input of vertex processing.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexBuffer<T> {
    vertices: Vec<T>,
    triangles: Vec<[u32; 3]>,
    shared: Option<SharedPositions>,
}

/// Which vertices of a buffer have the same position: a second indexing of the buffer's
/// triangles, by position. A mesh with face normals has three vertices per triangle, but
/// each position is shared by about six triangles; a shader whose clip position depends on
/// the position alone ([`Shader::POSITION_ONLY`]) is then projected once per position.
#[derive(Clone, Debug, PartialEq)]
pub struct SharedPositions {
    /// Per triangle, the positions of its corners, in the corners' order.
    pub(crate) triangles: Vec<[u32; 3]>,
    /// Per position, a vertex that has it.
    pub(crate) representatives: Vec<u32>,
}

impl<T> VertexBuffer<T> {
    /// A vertex buffer of `triangles`, three indices into `vertices` each.
    ///
    /// # Errors
    /// [`Error::VertexIndex`] if a triangle refers past the end of `vertices`.
    pub fn new(vertices: Vec<T>, triangles: Vec<[u32; 3]>) -> Result<Self, Error> {
        let len = vertices.len();
        let bad =
            triangles.iter().enumerate().find_map(|(t, tri)| tri.iter().find(|&&i| i as usize >= len).map(|&i| (t, i)));
        match bad {
            Some((triangle, index)) => Err(Error::VertexIndex { triangle, index, len }),
            None => Ok(Self { vertices, triangles, shared: None }),
        }
    }

    /// The same buffer, told which of its vertices have the same position: corner `k` of
    /// triangle `t` has position `positions[t][k]`, and vertices with the same position must
    /// have bit-identical positions.
    ///
    /// # Errors
    /// [`Error::SharedPositions`] unless there is one position triangle per triangle.
    pub fn with_shared_positions(mut self, positions: Vec<[u32; 3]>) -> Result<Self, Error> {
        if positions.len() != self.triangles.len() {
            return Err(Error::SharedPositions(positions.len(), self.triangles.len()));
        }
        // Renumbered in order of first use, so that projecting them reads the vertices in
        // buffer order rather than jumping about.
        let count = positions.iter().flatten().max().map_or(0, |&p| p as usize + 1);
        let mut renumbered = vec![u32::MAX; count];
        let mut representatives = Vec::new();
        let triangles = positions
            .iter()
            .zip(&self.triangles)
            .map(|(corners, vertices)| {
                [0, 1, 2].map(|k| {
                    let new = &mut renumbered[corners[k] as usize];
                    if *new == u32::MAX {
                        *new = representatives.len() as u32;
                        representatives.push(vertices[k]);
                    }
                    *new
                })
            })
            .collect();
        self.shared = Some(SharedPositions { triangles, representatives });
        Ok(self)
    }

    /// The vertices.
    #[must_use]
    pub fn vertices(&self) -> &[T] {
        &self.vertices
    }

    /// The triangles, as indices into [`VertexBuffer::vertices`].
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
}

/// One vertex buffer drawn with one shader.
pub struct Draw<'a, S: Shader> {
    pub(crate) shader: &'a S,
    pub(crate) vertices: &'a [S::Vertex],
    pub(crate) triangles: &'a [[u32; 3]],
    /// The buffer's shared positions, if the shader's clip position allows using them.
    pub(crate) shared: Option<&'a SharedPositions>,
}

impl<S: Shader> Clone for Draw<'_, S> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Shader> Copy for Draw<'_, S> {}

impl<'a, S: Shader> Draw<'a, S> {
    /// A draw of `buffer`'s triangles with `shader`.
    #[must_use]
    pub fn new(shader: &'a S, buffer: &'a VertexBuffer<S::Vertex>) -> Self {
        let shared = buffer.shared.as_ref().filter(|_| S::POSITION_ONLY);
        Self { shader, vertices: &buffer.vertices, triangles: &buffer.triangles, shared }
    }

    /// The number of triangles.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }
}

/// One triangle of one draw of a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TriangleRef {
    /// Index into the pass's draws.
    pub draw: u32,
    /// Index into that draw's triangles.
    pub triangle: u32,
}

/// The order in which a pass submits its triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order<'a> {
    /// Draws in order, each draw's triangles in order.
    Submission,
    /// Exactly these triangles in this order (the painter's algorithm sorts them).
    Explicit(&'a [TriangleRef]),
}

/// A render pass: optionally clear, then draw.
pub struct Pass<'a, S: Shader> {
    /// The draws, all with shaders of one type.
    pub draws: &'a [Draw<'a, S>],
    /// Which of their triangles to submit, in which order.
    pub order: Order<'a>,
    /// Culling and depth.
    pub state: RasterState,
    /// Values written to every pixel first, if any.
    pub clear: Option<Clear>,
}

impl<S: Shader> Pass<'_, S> {
    /// Whether the pass shades fragments as they arrive instead of resolving visibility
    /// first: shaders that may discard need each triangle's fragments shaded before the
    /// next triangle's depth test, and an `EQUAL` pass draws over what is there, with no
    /// visibility of its own. Such a pass numbers no triangles.
    pub(crate) fn shades_forward(&self) -> bool {
        S::DISCARDS || self.state.depth.test == DepthTest::Equal
    }

    /// Refuses a pass the pipeline cannot draw: too many chunks for its visibility ids (only
    /// a pass that resolves visibility numbers its triangles), or an explicit order that
    /// names a triangle the draws do not have.
    pub(crate) fn validate(&self) -> Result<(), Error> {
        let chunks = chunk_count(self);
        if chunks > MAX_CHUNKS && !self.shades_forward() {
            let triangles = match self.order {
                Order::Submission => self.draws.iter().map(Draw::triangle_count).sum(),
                Order::Explicit(refs) => refs.len(),
            };
            return Err(Error::PassTooLarge { draws: self.draws.len(), triangles, chunks, max: MAX_CHUNKS });
        }
        let Order::Explicit(refs) = self.order else { return Ok(()) };
        let valid = |r: &TriangleRef| {
            self.draws.get(r.draw as usize).is_some_and(|d| (r.triangle as usize) < d.triangles.len())
        };
        match refs.iter().position(|r| !valid(r)) {
            Some(index) => Err(Error::TriangleRef { index }),
            None => Ok(()),
        }
    }
}

/// What one pass did, and how long each group of stages took.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassStats {
    /// Vertices shaded.
    pub vertices: usize,
    /// Triangles submitted.
    pub triangles: usize,
    /// Triangles left after clipping, culling and setup (a clipped triangle can become several).
    pub set_up: usize,
    /// (triangle, tile) pairs binned.
    pub binned: usize,
    /// Fragments that passed the depth test and were shaded.
    pub fragments: u64,
    /// Vertex processing.
    pub vertex: Duration,
    /// Primitive assembly, clipping, setup and binning.
    pub triangle: Duration,
    /// Clearing, rasterization and fragment processing.
    pub raster: Duration,
}

impl std::ops::AddAssign for PassStats {
    /// Adds another pass's work and time: what a frame of several passes did.
    fn add_assign(&mut self, other: Self) {
        self.vertices += other.vertices;
        self.triangles += other.triangles;
        self.set_up += other.set_up;
        self.binned += other.binned;
        self.fragments += other.fragments;
        self.vertex += other.vertex;
        self.triangle += other.triangle;
        self.raster += other.raster;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_positions_are_numbered_by_first_use() {
        let buffer = VertexBuffer::new(vec![(); 6], vec![[0, 1, 2], [3, 4, 5]]).unwrap();
        let shared = buffer.with_shared_positions(vec![[7, 2, 5], [2, 5, 9]]).unwrap().shared.unwrap();
        assert_eq!(shared.triangles, vec![[0, 1, 2], [1, 2, 3]]);
        assert_eq!(shared.representatives, vec![0, 1, 2, 5], "the first vertex at each position");
    }

    #[test]
    fn shared_positions_must_cover_every_triangle() {
        let buffer = VertexBuffer::new(vec![(); 3], vec![[0, 1, 2]]).unwrap();
        assert_eq!(buffer.with_shared_positions(vec![]), Err(Error::SharedPositions(0, 1)));
    }
}
