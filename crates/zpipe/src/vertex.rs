//! Stage 1, vertex processing: run the vertex shader once per vertex of the vertex buffer.
//!
//! In: a shader and its vertex buffer. Out: one [`ClipVertex`] per vertex, in buffer order.
//! Triangles index this output, so a vertex shared by many triangles is shaded once (the
//! whole buffer is the post-transform vertex cache).

use rayon::prelude::*;

use crate::shader::{ClipVertex, Shader};

/// Vertices per parallel work item: small enough to spread a 3k-vertex mesh over two
/// threads, large enough that scheduling costs little next to the shader.
const VERTICES_PER_TASK: usize = 1024;

/// Shades every vertex of `vertices` into `out` (whose allocation is reused).
pub fn process<S: Shader>(shader: &S, vertices: &[S::Vertex], out: &mut Vec<ClipVertex<S::Varyings>>) {
    vertices.par_iter().with_min_len(VERTICES_PER_TASK).map(|v| shader.vertex(v)).collect_into_vec(out);
}
