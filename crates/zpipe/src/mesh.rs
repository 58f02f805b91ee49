//! Triangle meshes as loaded, and the vertex buffers each normals mode makes of them.
//!
//! A [`Mesh`] keeps the structure of an OBJ file: positions indexed per triangle, and
//! optionally normals and texture coordinates indexed separately. Vertex processing wants one index per vertex, so
//! [`Mesh::vertex_buffer`] and [`Mesh::flat_vertex_buffer`] build a [`VertexBuffer`] that
//! pairs each position with the normal the chosen mode gives it. Face normals and centroids
//! are computed in `f64`, like the reference renderer.

use std::collections::HashMap;

use glam::{DVec3, Vec2, Vec3};

use crate::draw::VertexBuffer;

mod textured;

pub use textured::TexturedVertex;

/// Why a mesh cannot be used.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum MeshError {
    /// There is nothing to draw.
    #[error("the mesh has no triangles")]
    NoTriangles,
    /// A vertex coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate ({value:?})")]
    NonFinitePosition {
        /// 0-based index of the vertex.
        vertex: usize,
        /// Its coordinates.
        value: [f32; 3],
    },
    /// A normal or texture coordinate is NaN or infinite.
    #[error("{what} {index} is not finite")]
    NonFiniteAttribute {
        /// "normal" or "texture coordinate".
        what: &'static str,
        /// Its 0-based index.
        index: usize,
    },
    /// A triangle refers past the end of the positions, normals or texture coordinates.
    #[error("triangle {triangle} uses {what} {index}, but there are only {len}")]
    IndexOutOfRange {
        /// 0-based index of the triangle.
        triangle: usize,
        /// "position", "normal" or "texture coordinate".
        what: &'static str,
        /// The bad index.
        index: u32,
        /// The number of elements of that kind.
        len: usize,
    },
    /// An attribute is indexed by a different number of triangles than the positions.
    #[error("{attribute_triangles} {what} triangles for {triangles} triangles")]
    AttributeTriangleCount {
        /// "normal" or "texture coordinate".
        what: &'static str,
        /// Position triangles.
        triangles: usize,
        /// Attribute triangles.
        attribute_triangles: usize,
    },
    /// `normals = "file"` on a mesh whose faces do not all have normals.
    #[error("not every face has a normal (normals = \"file\")")]
    MissingNormals,
    /// A texture is mapped onto a mesh whose faces do not all have texture coordinates.
    #[error("not every face has texture coordinates, which its textures need")]
    MissingTexCoords,
}

/// How vertex normals are chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NormalsMode {
    /// The mesh's own normals when every face has them, else face normals.
    #[default]
    Auto,
    /// The mesh's own normals; an error when a face lacks them.
    File,
    /// Each triangle's geometric normal, `cross(p1 − p0, p2 − p0)`; vertices are not shared.
    Face,
    /// Per position, the normalised sum of the unnormalised face normals of the triangles
    /// using it (area-weighted).
    Smooth,
}

/// A vertex for smooth (Gouraud and Phong) shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space normal (unit length unless the mesh's own normals are not).
    pub normal: Vec3,
}

/// A vertex for flat shading: it also carries its triangle's centroid and face normal,
/// identical for the three vertices of a triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlatVertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space centroid of the vertex's triangle.
    pub centroid: Vec3,
    /// Unit face normal of the vertex's triangle.
    pub normal: Vec3,
}

/// A vertex attribute indexed separately from the positions, as OBJ stores normals and
/// texture coordinates: `triangles[i]` gives the attribute at the corners of triangle `i`.
#[derive(Clone, Debug, PartialEq)]
struct Indexed<T> {
    values: Vec<T>,
    triangles: Vec<[u32; 3]>,
}

impl<T: Copy> Indexed<T> {
    /// Checks `values` and `triangles` against a mesh of `triangle_count` triangles.
    fn new(
        what: &'static str,
        values: Vec<T>,
        triangles: Vec<[u32; 3]>,
        triangle_count: usize,
        finite: impl Fn(&T) -> bool,
    ) -> Result<Self, MeshError> {
        if triangles.len() != triangle_count {
            let attribute_triangles = triangles.len();
            return Err(MeshError::AttributeTriangleCount { what, triangles: triangle_count, attribute_triangles });
        }
        if let Some(index) = values.iter().position(|v| !finite(v)) {
            return Err(MeshError::NonFiniteAttribute { what, index });
        }
        check_indices(&triangles, values.len(), what)?;
        Ok(Self { values, triangles })
    }
}

/// A triangle mesh: positions and, optionally, normals and texture coordinates, each indexed
/// separately.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Option<Indexed<Vec3>>,
    tex_coords: Option<Indexed<Vec2>>,
}

fn check_indices(triangles: &[[u32; 3]], len: usize, what: &'static str) -> Result<(), MeshError> {
    for (triangle, tri) in triangles.iter().enumerate() {
        if let Some(&index) = tri.iter().find(|&&i| i as usize >= len) {
            return Err(MeshError::IndexOutOfRange { triangle, what, index, len });
        }
    }
    Ok(())
}

impl Mesh {
    /// A mesh of positions only.
    ///
    /// # Errors
    /// [`MeshError`] for no triangles, a non-finite position or an index out of range.
    pub fn new(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if triangles.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinitePosition { vertex, value: positions[vertex].to_array() });
        }
        check_indices(&triangles, positions.len(), "position")?;
        Ok(Self { positions, triangles, normals: None, tex_coords: None })
    }

    /// The same mesh with normals: `normal_triangles[i]` gives the normals of triangle `i`.
    ///
    /// # Errors
    /// [`MeshError`] for a count mismatch, a non-finite normal or an index out of range.
    pub fn with_normals(self, normals: Vec<Vec3>, normal_triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let normals = Indexed::new("normal", normals, normal_triangles, self.triangles.len(), |n| n.is_finite())?;
        Ok(Self { normals: Some(normals), ..self })
    }

    /// The same mesh with texture coordinates, indexed per triangle like normals.
    ///
    /// # Errors
    /// [`MeshError`] for a count mismatch, a non-finite coordinate or an index out of range.
    pub fn with_tex_coords(self, uvs: Vec<Vec2>, uv_triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        let uvs = Indexed::new("texture coordinate", uvs, uv_triangles, self.triangles.len(), |t| t.is_finite())?;
        Ok(Self { tex_coords: Some(uvs), ..self })
    }

    /// Object-space positions.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Triangles as indices into [`Mesh::positions`].
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The mesh's own normals (empty without them).
    #[must_use]
    pub fn normals(&self) -> &[Vec3] {
        self.normals.as_ref().map_or(&[], |n| &n.values)
    }

    /// Per triangle, indices into [`Mesh::normals`], when every triangle has normals.
    #[must_use]
    pub fn normal_triangles(&self) -> Option<&[[u32; 3]]> {
        self.normals.as_ref().map(|n| n.triangles.as_slice())
    }

    /// Whether every triangle has normals of its own.
    #[must_use]
    pub fn has_normals(&self) -> bool {
        self.normals.is_some()
    }

    /// The mesh's texture coordinates (empty without them).
    #[must_use]
    pub fn tex_coords(&self) -> &[Vec2] {
        self.tex_coords.as_ref().map_or(&[], |t| &t.values)
    }

    /// Per triangle, indices into [`Mesh::tex_coords`], when every triangle has them.
    #[must_use]
    pub fn tex_coord_triangles(&self) -> Option<&[[u32; 3]]> {
        self.tex_coords.as_ref().map(|t| t.triangles.as_slice())
    }

    /// The axis-aligned bounding box `(min, max)` of the positions.
    #[must_use]
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let min = self.positions.iter().fold(Vec3::INFINITY, |a, &p| a.min(p));
        let max = self.positions.iter().fold(Vec3::NEG_INFINITY, |a, &p| a.max(p));
        (min, max)
    }

    /// The unnormalised geometric normal `cross(p1 − p0, p2 − p0)` of triangle `t`, in `f64`.
    fn face_cross(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.triangles[t].map(|i| self.positions[i as usize].as_dvec3());
        (b - a).cross(c - a)
    }

    /// The unit face normal of triangle `t` (zero for a degenerate triangle).
    fn face_normal(&self, t: usize) -> Vec3 {
        self.face_cross(t).normalize_or_zero().as_vec3()
    }

    /// A vertex buffer whose normals follow `mode`; triangles keep their order.
    ///
    /// # Errors
    /// [`MeshError::MissingNormals`] for [`NormalsMode::File`] on a mesh without normals.
    pub fn vertex_buffer(&self, mode: NormalsMode) -> Result<VertexBuffer<Vertex>, MeshError> {
        let buffer = match (mode, &self.normals) {
            (NormalsMode::File, None) => return Err(MeshError::MissingNormals),
            (NormalsMode::Auto | NormalsMode::File, Some(normals)) => self.file_normals(normals),
            (NormalsMode::Auto | NormalsMode::Face, _) => self.face_normals(),
            (NormalsMode::Smooth, _) => self.smooth_normals(),
        };
        Ok(buffer)
    }

    /// A vertex buffer for flat shading: three vertices per triangle, each carrying the
    /// triangle's centroid and face normal.
    #[must_use]
    pub fn flat_vertex_buffer(&self) -> VertexBuffer<FlatVertex> {
        let vertices = (0..self.triangles.len())
            .flat_map(|t| {
                let corners = self.triangles[t].map(|i| self.positions[i as usize]);
                let sum = corners.iter().fold(DVec3::ZERO, |s, p| s + p.as_dvec3());
                let (centroid, normal) = ((sum / 3.0).as_vec3(), self.face_normal(t));
                corners.map(|position| FlatVertex { position, centroid, normal })
            })
            .collect();
        self.unshared(vertices)
    }

    /// A buffer of three vertices per triangle, in mesh order, that knows which share a
    /// position.
    fn unshared<T>(&self, vertices: Vec<T>) -> VertexBuffer<T> {
        VertexBuffer::new(vertices, self.unshared_triangles())
            .and_then(|b| b.with_shared_positions(self.triangles.clone()))
            .expect("three fresh vertices per triangle, at the mesh's positions")
    }

    fn unshared_triangles(&self) -> Vec<[u32; 3]> {
        (0..self.triangles.len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect()
    }

    /// One vertex per distinct (position, normal) pair, in order of first use.
    fn file_normals(&self, normals: &Indexed<Vec3>) -> VertexBuffer<Vertex> {
        let mut index: HashMap<(u32, u32), u32> = HashMap::new();
        let mut vertices = Vec::new();
        let triangles = self
            .triangles
            .iter()
            .zip(&normals.triangles)
            .map(|(p, n)| {
                [0, 1, 2].map(|k| {
                    *index.entry((p[k], n[k])).or_insert_with(|| {
                        let (position, normal) = (self.positions[p[k] as usize], normals.values[n[k] as usize]);
                        vertices.push(Vertex { position, normal });
                        (vertices.len() - 1) as u32
                    })
                })
            })
            .collect();
        VertexBuffer::new(vertices, triangles).expect("indices come from the map")
    }

    fn face_normals(&self) -> VertexBuffer<Vertex> {
        let vertices = (0..self.triangles.len())
            .flat_map(|t| {
                let normal = self.face_normal(t);
                self.triangles[t].map(|i| Vertex { position: self.positions[i as usize], normal })
            })
            .collect();
        self.unshared(vertices)
    }

    fn smooth_normals(&self) -> VertexBuffer<Vertex> {
        let mut sums = vec![DVec3::ZERO; self.positions.len()];
        for (t, tri) in self.triangles.iter().enumerate() {
            let cross = self.face_cross(t);
            tri.iter().for_each(|&i| sums[i as usize] += cross);
        }
        let vertices = self
            .positions
            .iter()
            .zip(&sums)
            .map(|(&position, sum)| Vertex { position, normal: sum.normalize_or_zero().as_vec3() })
            .collect();
        VertexBuffer::new(vertices, self.triangles.clone()).expect("mesh indices were checked")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing the edge (1,0,0)–(0,1,0): one in the xy-plane, one tilted up.
    fn two_triangles() -> Mesh {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 1.0)];
        Mesh::new(positions, vec![[0, 1, 2], [1, 3, 2]]).unwrap()
    }

    #[test]
    fn invalid_meshes_are_refused() {
        assert_eq!(Mesh::new(vec![Vec3::ZERO], vec![]), Err(MeshError::NoTriangles));
        let nan = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::NAN, 0.0)], vec![[0, 1, 2]]);
        assert!(matches!(nan, Err(MeshError::NonFinitePosition { vertex: 2, .. })));
        let out = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 3]]);
        assert!(matches!(out, Err(MeshError::IndexOutOfRange { triangle: 0, index: 3, len: 3, .. })));
    }

    #[test]
    fn face_normals_unshare_vertices() {
        let vb = two_triangles().vertex_buffer(NormalsMode::Face).unwrap();
        assert_eq!(vb.vertices().len(), 6);
        assert_eq!(vb.vertices()[0].normal, Vec3::Z);
        let tilted = Vec3::new(-1.0, -1.0, 1.0).normalize();
        assert!((vb.vertices()[3].normal - tilted).length() < 1e-6);
    }

    #[test]
    fn smooth_normals_are_area_weighted_per_position() {
        let mesh = two_triangles();
        let vb = mesh.vertex_buffer(NormalsMode::Smooth).unwrap();
        assert_eq!(vb.vertices().len(), 4);
        assert_eq!(vb.triangles(), mesh.triangles());
        // Vertex 1 is shared: cross products (0,0,1) and (−1,−1,1) sum to (−1,−1,2).
        let expected = Vec3::new(-1.0, -1.0, 2.0).normalize();
        assert!((vb.vertices()[1].normal - expected).length() < 1e-6);
    }

    #[test]
    fn auto_uses_file_normals_only_when_present() {
        let mesh = two_triangles();
        assert_eq!(mesh.vertex_buffer(NormalsMode::File), Err(MeshError::MissingNormals));
        let with = mesh.with_normals(vec![Vec3::Y], vec![[0, 0, 0], [0, 0, 0]]).unwrap();
        let vb = with.vertex_buffer(NormalsMode::Auto).unwrap();
        assert_eq!(vb.vertices().len(), 4, "one vertex per (position, normal) pair");
        assert!(vb.vertices().iter().all(|v| v.normal == Vec3::Y));
    }

    #[test]
    fn flat_vertices_carry_their_triangle() {
        let vb = two_triangles().flat_vertex_buffer();
        assert_eq!(vb.vertices().len(), 6);
        let v = &vb.vertices()[..3];
        assert!(v.iter().all(|v| v.normal == Vec3::Z && v.centroid == Vec3::new(1.0 / 3.0, 1.0 / 3.0, 0.0)));
    }
}
