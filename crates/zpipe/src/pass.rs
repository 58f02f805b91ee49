//! What a draw call is made of: vertex buffers, draws, the order triangles are submitted in,
//! and the pass that groups them — the input of [`crate::draw::Pipeline::run`] — and what a
//! pass reports back.

use std::time::Duration;

use crate::Error;
use crate::shader::Shader;
use crate::state::{Clear, RasterState};

/// Vertices and the triangles that index them: the input of vertex processing.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexBuffer<T> {
    vertices: Vec<T>,
    triangles: Vec<[u32; 3]>,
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
            None => Ok(Self { vertices, triangles }),
        }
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
        Self { shader, vertices: &buffer.vertices, triangles: &buffer.triangles }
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
    pub(crate) fn validate(&self) -> Result<(), Error> {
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
