//! Stage 1, vertex processing: run the vertex shader once per vertex of the vertex buffer.
//!
//! In: a shader and its vertex buffer. Out: [`ShadedVertices`], one [`ClipVertex`] and one
//! [`ScreenVertex`] per vertex, in buffer order. Triangles index this output, so a vertex
//! shared by many triangles is shaded — and projected to the screen — once (the whole
//! buffer is the post-transform vertex cache).
//!
//! That cache pays only when vertices are shared. A mesh with face normals has three
//! vertices of its own per triangle; storing them costs more memory traffic than the shader
//! costs arithmetic. Such a buffer is *streamed* instead: the triangle stage shades each
//! vertex as it assembles the triangle, and fragment shading shades again the vertices of
//! the triangles a pixel shows. The shader is a pure function, so both give the same bits.

use prefetch_index::prefetch_index;
use rayon::prelude::*;

use crate::clip::ClipVolume;
use crate::pass::SharedPositions;
use crate::samples::Viewport;
use crate::setup::ScreenVertex;
use crate::shader::{ClipVertex, Shader};

/// A vertex buffer is stored when its triangles use each vertex at least this often on
/// average; below it, shading a vertex again is cheaper than storing and fetching it.
const MIN_USES_TO_STORE: usize = 2;

/// Whether `process` stores the shaded vertices of a buffer (else they are streamed).
#[must_use]
pub fn worth_storing(vertices: usize, triangles: usize) -> bool {
    3 * triangles >= MIN_USES_TO_STORE * vertices
}

/// Vertices per parallel work item: small enough to spread a 3k-vertex mesh over two
/// threads, large enough that scheduling costs little next to the shader.
const VERTICES_PER_TASK: usize = 1024;

/// The vertex stage's output for one vertex buffer.
#[derive(Clone, Debug)]
pub struct ShadedVertices<V> {
    /// What the shader returned: for clipping and interpolation.
    pub clip: Vec<ClipVertex<V>>,
    /// The projected positions: for culling, setup and binning.
    pub screen: Vec<ScreenVertex>,
    /// The projected shared positions ([`SharedPositions`]), if the buffer has them.
    pub shared_screen: Vec<ScreenVertex>,
}

impl<V> Default for ShadedVertices<V> {
    fn default() -> Self {
        Self { clip: Vec::new(), screen: Vec::new(), shared_screen: Vec::new() }
    }
}

/// The clip volume and viewport that vertices are projected into.
pub type Screen<'a> = (&'a ClipVolume, Viewport);

/// Shades every vertex of `vertices` for `screen` into `out` (whose allocations are reused).
pub fn process<S: Shader>(
    shader: &S,
    vertices: &[S::Vertex],
    (volume, viewport): Screen<'_>,
    out: &mut ShadedVertices<S::Varyings>,
) {
    vertices
        .par_iter()
        .with_min_len(VERTICES_PER_TASK)
        .map(|v| {
            let clip = shader.vertex(v);
            (clip, ScreenVertex::new(clip.position, volume, viewport.rect))
        })
        .unzip_into_vecs(&mut out.clip, &mut out.screen);
}

/// Projects every shared position of a buffer once, from a vertex that has it, into
/// `out.shared_screen`.
pub fn process_shared<S: Shader>(
    shader: &S,
    vertices: &[S::Vertex],
    shared: &SharedPositions,
    (volume, viewport): Screen<'_>,
    out: &mut ShadedVertices<S::Varyings>,
) {
    debug_assert!(S::POSITION_ONLY);
    shared
        .representatives
        .par_iter()
        .with_min_len(VERTICES_PER_TASK)
        .map(|&v| ScreenVertex::new(shader.vertex(&vertices[v as usize]).position, volume, viewport.rect))
        .collect_into_vec(&mut out.shared_screen);
}

/// One draw's vertices after vertex processing, stored or streamed: where the later stages
/// fetch a shaded vertex.
pub struct Shaded<'a, S: Shader> {
    /// The shader and the buffer it shades, for streamed vertices.
    pub shader: &'a S,
    /// The unshaded vertices.
    pub vertices: &'a [S::Vertex],
    /// The stored output of [`process`], if the buffer was worth storing.
    pub stored: Option<&'a ShadedVertices<S::Varyings>>,
    /// The buffer's shared positions with their projections ([`process_shared`]), if any.
    pub shared: Option<(&'a SharedPositions, &'a [ScreenVertex])>,
}

impl<S: Shader> Shaded<'_, S> {
    /// The screen vertices of triangle `t`, whose vertex indices are `[a, b, c]`.
    #[inline]
    #[must_use]
    pub fn screen_triangle(&self, t: usize, [a, b, c]: [usize; 3], screen: Screen<'_>) -> [ScreenVertex; 3] {
        match self.shared {
            Some((shared, projected)) => {
                let [a, b, c] = shared.triangles[t].map(|p| p as usize);
                [projected[a], projected[b], projected[c]]
            }
            None => [self.screen(a, screen), self.screen(b, screen), self.screen(c, screen)],
        }
    }

    /// Vertex `i` in clip space, with its varyings.
    #[inline]
    #[must_use]
    pub fn clip(&self, i: usize) -> ClipVertex<S::Varyings> {
        match self.stored {
            Some(stored) => stored.clip[i],
            None => self.shader.vertex(&self.vertices[i]),
        }
    }

    /// Vertex `i` projected to `screen`.
    #[inline]
    #[must_use]
    pub fn screen(&self, i: usize, (volume, viewport): Screen<'_>) -> ScreenVertex {
        match self.stored {
            Some(stored) => stored.screen[i],
            None => ScreenVertex::new(self.shader.vertex(&self.vertices[i]).position, volume, viewport.rect),
        }
    }

    /// Starts loading what [`Shaded::interpolated`] reads of vertex `i`.
    #[inline]
    pub fn prefetch(&self, i: usize) {
        match self.stored {
            Some(stored) => {
                prefetch_index(&stored.screen, i);
                prefetch_index(&stored.clip, i);
            }
            None => prefetch_index(self.vertices, i),
        }
    }

    /// What interpolation needs of vertex `i`: `1 / w_clip` and the varyings.
    #[inline]
    #[must_use]
    pub fn interpolated(&self, i: usize) -> (f32, S::Varyings) {
        match self.stored {
            Some(stored) => (stored.screen[i].inv_w, stored.clip[i].varyings),
            None => {
                let v = self.shader.vertex(&self.vertices[i]);
                // The same division as the projection of a stored vertex.
                (1.0 / v.position.w, v.varyings)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::{Mat3, Vec3};

    use super::*;
    use crate::camera::Camera;
    use crate::mesh::Vertex;
    use crate::shading::{NormalColor, PerPixel, Spaces};

    #[test]
    fn streamed_vertices_are_the_stored_ones_bit_for_bit() {
        let camera = Camera::default();
        let view = camera.view().as_mat4();
        let clip = camera.projection(1.6).as_mat4() * view;
        let spaces = Spaces { clip, shading: view, normal: Mat3::from_mat4(view) };
        let shader = PerPixel { spaces, surface: NormalColor };
        let vertices: Vec<Vertex> = (0..500)
            .map(|i| {
                let t = i as f32 * 0.37;
                Vertex { position: Vec3::new(t.sin() * 3.0, t.cos() * 2.0, (t * 0.7).sin() * 15.0), normal: Vec3::Y }
            })
            .collect();
        let volume = ClipVolume::new(320, 200);
        let screen = (&volume, crate::framebuffer::PixelRect { x0: 0, y0: 0, x1: 320, y1: 200 }.into());
        let mut out = ShadedVertices::default();
        process(&shader, &vertices, screen, &mut out);
        let stored = Shaded { shader: &shader, vertices: &vertices, stored: Some(&out), shared: None };
        let streamed = Shaded { shader: &shader, vertices: &vertices, stored: None, shared: None };
        for i in 0..vertices.len() {
            assert_eq!(stored.clip(i), streamed.clip(i));
            assert_eq!(stored.screen(i, screen), streamed.screen(i, screen));
            let (a, b) = (stored.interpolated(i), streamed.interpolated(i));
            assert_eq!((a.0.to_bits(), a.1), (b.0.to_bits(), b.1));
        }
        assert!(out.screen.iter().any(|v| v.code != 0) && out.screen.iter().any(|v| v.code == 0));
    }

    #[test]
    fn face_normal_buffers_are_streamed_and_shared_ones_stored() {
        assert!(!worth_storing(3 * 1000, 1000), "three vertices per triangle");
        assert!(worth_storing(500, 1000), "a closed mesh uses each vertex about six times");
    }
}
