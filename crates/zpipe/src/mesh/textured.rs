//! Vertex buffers for texture mapping: position, normal, texture coordinate and a tangent
//! frame computed from the texture coordinates.
//!
//! Tangents are computed the way MikkTSpace does in spirit: every triangle's tangent and
//! bitangent (the directions in which `u` and `v` grow on its plane) are accumulated at its
//! corners weighted by the corner angle, then each vertex's tangent is made perpendicular to
//! its normal (Gram-Schmidt) and the bitangent is kept only as a handedness sign.

use std::collections::HashMap;

use glam::{DVec2, DVec3, Vec2, Vec3, Vec4};

use super::{Mesh, MeshError, NormalsMode};
use crate::draw::VertexBuffer;

/// A vertex for texture-mapped shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexturedVertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space normal.
    pub normal: Vec3,
    /// Texture coordinate (`v` up, as in OBJ and OpenGL); zero when the mesh has none.
    pub uv: Vec2,
    /// Object-space unit tangent (the direction of growing `u`, perpendicular to the normal)
    /// and, in `w`, the handedness `±1`: the bitangent is `w · normal × tangent`.
    pub tangent: Vec4,
}

/// What makes two corners one vertex: the position, the normal's identity and the texture
/// coordinate's index.
type CornerKey = (u32, u32, u32);

impl Mesh {
    /// A vertex buffer for texture mapping, normals as `mode` says; one vertex per distinct
    /// (position, normal, texture coordinate). Without texture coordinates every vertex gets
    /// `uv = 0`, unless `need_uvs`.
    ///
    /// # Errors
    /// [`MeshError::MissingNormals`] as for [`Mesh::vertex_buffer`], and
    /// [`MeshError::MissingTexCoords`] if `need_uvs` and the mesh has no texture coordinates.
    pub fn textured_vertex_buffer(
        &self,
        mode: NormalsMode,
        need_uvs: bool,
    ) -> Result<VertexBuffer<TexturedVertex>, MeshError> {
        if need_uvs && self.tex_coords.is_none() {
            return Err(MeshError::MissingTexCoords);
        }
        let corners = self.corner_normals(mode)?;
        let mut index: HashMap<CornerKey, u32> = HashMap::new();
        let mut vertices = Vec::new();
        let triangles: Vec<[u32; 3]> = (0..self.triangles.len())
            .map(|t| {
                [0, 1, 2].map(|k| {
                    let (normal_id, normal) = corners[t][k];
                    let uv_index = self.tex_coords.as_ref().map_or(0, |uv| uv.triangles[t][k]);
                    let p = self.triangles[t][k];
                    *index.entry((p, normal_id, uv_index)).or_insert_with(|| {
                        let uv = self.tex_coords.as_ref().map_or(Vec2::ZERO, |uv| uv.values[uv_index as usize]);
                        let position = self.positions[p as usize];
                        vertices.push(TexturedVertex { position, normal, uv, tangent: Vec4::ZERO });
                        (vertices.len() - 1) as u32
                    })
                })
            })
            .collect();
        compute_tangents(&mut vertices, &triangles);
        let buffer = VertexBuffer::new(vertices, triangles)
            .and_then(|b| b.with_shared_positions(self.triangles.clone()))
            .expect("indices come from the map, positions from the mesh");
        Ok(buffer)
    }

    /// Per triangle corner, the normal `mode` gives it and an id that is equal for corners
    /// that share that normal.
    fn corner_normals(&self, mode: NormalsMode) -> Result<Vec<[(u32, Vec3); 3]>, MeshError> {
        let count = self.triangles.len();
        Ok(match (mode, &self.normals) {
            (NormalsMode::File, None) => return Err(MeshError::MissingNormals),
            (NormalsMode::Auto | NormalsMode::File, Some(n)) => {
                (0..count).map(|t| n.triangles[t].map(|i| (i, n.values[i as usize]))).collect()
            }
            (NormalsMode::Auto | NormalsMode::Face, _) => {
                (0..count).map(|t| [(t as u32, self.face_normal(t)); 3]).collect()
            }
            (NormalsMode::Smooth, _) => {
                let mut sums = vec![DVec3::ZERO; self.positions.len()];
                for (t, tri) in self.triangles.iter().enumerate() {
                    let cross = self.face_cross(t);
                    tri.iter().for_each(|&i| sums[i as usize] += cross);
                }
                let normal = |i: u32| (i, sums[i as usize].normalize_or_zero().as_vec3());
                self.triangles.iter().map(|tri| tri.map(normal)).collect()
            }
        })
    }
}

/// Fills in every vertex's tangent from the triangles' texture-coordinate gradients.
fn compute_tangents(vertices: &mut [TexturedVertex], triangles: &[[u32; 3]]) {
    let mut sums = vec![(DVec3::ZERO, DVec3::ZERO); vertices.len()];
    for tri in triangles {
        let p = tri.map(|i| vertices[i as usize].position.as_dvec3());
        let uv = tri.map(|i| vertices[i as usize].uv.as_dvec2());
        let Some((tangent, bitangent)) = face_tangents(p, uv) else { continue };
        for k in 0..3 {
            let weight = corner_angle(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
            let sum = &mut sums[tri[k] as usize];
            sum.0 += tangent * weight;
            sum.1 += bitangent * weight;
        }
    }
    for (v, (t, b)) in vertices.iter_mut().zip(sums) {
        v.tangent = orthonormal_tangent(v.normal.as_dvec3(), t, b);
    }
}

/// The unit directions in which `u` and `v` grow on the triangle's plane, or `None` where
/// the texture coordinates are degenerate (no area in texture space).
fn face_tangents(p: [DVec3; 3], uv: [DVec2; 3]) -> Option<(DVec3, DVec3)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let (d1, d2) = (uv[1] - uv[0], uv[2] - uv[0]);
    let det = d1.x * d2.y - d2.x * d1.y;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let tangent = ((e1 * d2.y - e2 * d1.y) / det).try_normalize()?;
    let bitangent = ((e2 * d1.x - e1 * d2.x) / det).try_normalize()?;
    Some((tangent, bitangent))
}

/// The angle at `a` of the triangle `a, b, c` (0 if degenerate).
fn corner_angle(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    match ((b - a).try_normalize(), (c - a).try_normalize()) {
        (Some(u), Some(v)) => u.dot(v).clamp(-1.0, 1.0).acos(),
        _ => 0.0,
    }
}

/// Gram-Schmidt: the part of `t` perpendicular to `n`, normalised, with the handedness of
/// `b` in `w`. Where `t` gives no direction (no texture coordinates, or `t` along `n`), any
/// unit vector perpendicular to `n`, right-handed.
fn orthonormal_tangent(n: DVec3, t: DVec3, b: DVec3) -> Vec4 {
    let n = n.normalize_or_zero();
    let tangent = (t - n * n.dot(t)).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
    let handedness = if n.cross(tangent).dot(b) < 0.0 { -1.0 } else { 1.0 };
    tangent.as_vec3().extend(handedness)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit quad in the xy-plane, uv = xy, as two triangles.
    fn quad(flip_u: bool) -> Mesh {
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let uvs: Vec<Vec2> = positions.iter().map(|p| Vec2::new(if flip_u { 1.0 - p.x } else { p.x }, p.y)).collect();
        let triangles = vec![[0, 1, 2], [0, 2, 3]];
        Mesh::new(positions, triangles.clone()).unwrap().with_tex_coords(uvs, triangles).unwrap()
    }

    #[test]
    fn tangents_follow_u_and_the_sign_records_a_mirrored_mapping() {
        let vb = quad(false).textured_vertex_buffer(NormalsMode::Smooth, true).unwrap();
        assert_eq!(vb.vertices().len(), 4);
        for v in vb.vertices() {
            assert!((v.tangent - Vec4::new(1.0, 0.0, 0.0, 1.0)).length() < 1e-6, "{:?}", v.tangent);
        }
        let mirrored = quad(true).textured_vertex_buffer(NormalsMode::Smooth, true).unwrap();
        for v in mirrored.vertices() {
            assert!((v.tangent - Vec4::new(-1.0, 0.0, 0.0, -1.0)).length() < 1e-6, "{:?}", v.tangent);
        }
    }

    #[test]
    fn tangents_are_perpendicular_to_curved_normals() {
        let mesh = crate::shapes::sphere();
        let Ok(vb) = mesh.textured_vertex_buffer(NormalsMode::Smooth, false) else { panic!("sphere") };
        for v in vb.vertices() {
            assert!(v.tangent.truncate().dot(v.normal).abs() < 1e-5);
            assert!((v.tangent.truncate().length() - 1.0).abs() < 1e-5);
            assert!(v.tangent.w.abs() == 1.0);
        }
    }

    #[test]
    fn a_mesh_without_texture_coordinates_is_refused_only_when_they_are_needed() {
        let mesh = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2]]).unwrap();
        assert_eq!(mesh.textured_vertex_buffer(NormalsMode::Auto, true), Err(MeshError::MissingTexCoords));
        let vb = mesh.textured_vertex_buffer(NormalsMode::Auto, false).unwrap();
        assert!(vb.vertices().iter().all(|v| v.uv == Vec2::ZERO && v.tangent.truncate().dot(v.normal) == 0.0));
    }

    #[test]
    fn uv_seams_split_vertices() {
        // One position, two texture coordinates: two vertices.
        let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)];
        let uvs = vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE, Vec2::new(0.5, 0.5)];
        let mesh = Mesh::new(positions, vec![[0, 1, 2], [1, 3, 2]]).unwrap();
        let mesh = mesh.with_tex_coords(uvs, vec![[0, 1, 2], [4, 3, 2]]).unwrap();
        let vb = mesh.textured_vertex_buffer(NormalsMode::Smooth, true).unwrap();
        assert_eq!(vb.vertices().len(), 5);
    }
}
