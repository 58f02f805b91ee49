//! Built-in meshes, so scenes and tests can draw without files.
//!
//! | name | geometry | triangles | normals |
//! | --- | --- | --- | --- |
//! | `cube` | side 2, centred at the origin, faces on ±1 | 12 (8 shared positions) | one per face |
//! | `sphere` | radius 1, centred at the origin, 32 stacks × 64 slices | 3,968 | exact, = position |
//! | `plane` | 2 × 2 square in the xz-plane (y = 0), centred, facing +y, 8 × 8 quads | 128 | +y |
//!
//! Every triangle is counter-clockwise seen from outside (its geometric normal points out).

use std::f64::consts::PI;

use glam::{DVec3, Vec3};

use crate::mesh::Mesh;

/// Stacks (latitude bands) of the built-in sphere.
pub const SPHERE_STACKS: u32 = 32;
/// Slices (longitude bands) of the built-in sphere.
pub const SPHERE_SLICES: u32 = 64;
/// Quads along each side of the built-in plane.
pub const PLANE_QUADS: u32 = 8;

/// The names [`builtin`] knows.
pub const BUILTIN_NAMES: [&str; 3] = ["cube", "sphere", "plane"];

/// The built-in mesh called `name`, if there is one.
#[must_use]
pub fn builtin(name: &str) -> Option<Mesh> {
    match name {
        "cube" => Some(cube()),
        "sphere" => Some(sphere()),
        "plane" => Some(plane()),
        _ => None,
    }
}

/// The cube `[−1, 1]³`: 8 positions, 12 triangles, one normal per face.
#[must_use]
pub fn cube() -> Mesh {
    // Position index = 4·(x > 0) + 2·(y > 0) + (z > 0).
    let positions = (0..8).map(|i| Vec3::new(sign(i & 4), sign(i & 2), sign(i & 1))).collect();
    // Each face as a quad, counter-clockwise seen from outside, with its normal.
    let faces: [([u32; 4], Vec3); 6] = [
        ([0, 1, 3, 2], Vec3::NEG_X),
        ([4, 6, 7, 5], Vec3::X),
        ([0, 4, 5, 1], Vec3::NEG_Y),
        ([2, 3, 7, 6], Vec3::Y),
        ([0, 2, 6, 4], Vec3::NEG_Z),
        ([1, 5, 7, 3], Vec3::Z),
    ];
    let triangles = faces.iter().flat_map(|([a, b, c, d], _)| [[*a, *b, *c], [*a, *c, *d]]).collect();
    let normals = faces.iter().map(|(_, n)| *n).collect();
    let normal_triangles = (0..6).flat_map(|f| [[f; 3], [f; 3]]).collect();
    Mesh::new(positions, triangles)
        .and_then(|m| m.with_normals(normals, normal_triangles))
        .expect("valid by construction")
}

fn sign(bit: u32) -> f32 {
    if bit != 0 { 1.0 } else { -1.0 }
}

/// The unit sphere as a UV sphere with a single vertex at each pole.
#[must_use]
pub fn sphere() -> Mesh {
    let (stacks, slices) = (SPHERE_STACKS, SPHERE_SLICES);
    let point = |stack: u32, slice: u32| {
        let (theta, phi) = (PI * f64::from(stack) / f64::from(stacks), 2.0 * PI * f64::from(slice) / f64::from(slices));
        DVec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin()).as_vec3()
    };
    // Index 0 is the north pole, then rings 1..stacks of `slices` vertices, then the south pole.
    let mut positions = vec![Vec3::Y];
    positions.extend((1..stacks).flat_map(|s| (0..slices).map(move |k| point(s, k))));
    positions.push(Vec3::NEG_Y);
    let ring = |s: u32, k: u32| 1 + (s - 1) * slices + k % slices;
    let south = positions.len() as u32 - 1;
    let mut triangles = Vec::new();
    for k in 0..slices {
        triangles.push([0, ring(1, k), ring(1, k + 1)]);
        for s in 1..stacks - 1 {
            let (a, b, c, d) = (ring(s, k), ring(s + 1, k), ring(s + 1, k + 1), ring(s, k + 1));
            triangles.extend([[a, b, c], [a, c, d]]);
        }
        triangles.push([ring(stacks - 1, k), south, ring(stacks - 1, k + 1)]);
    }
    let normals = positions.clone();
    let normal_triangles = triangles.clone();
    Mesh::new(positions, triangles)
        .and_then(|m| m.with_normals(normals, normal_triangles))
        .expect("valid by construction")
}

/// The square `[−1, 1]²` in the xz-plane, facing +y, with texture coordinates
/// `u = (x + 1)/2`, `v = (1 − z)/2` (the image upright seen from above, `−z` at the top).
#[must_use]
pub fn plane() -> Mesh {
    let n = PLANE_QUADS;
    let coord = |i: u32| -1.0 + 2.0 * i as f32 / n as f32;
    let positions: Vec<Vec3> = (0..=n).flat_map(|j| (0..=n).map(move |i| Vec3::new(coord(i), 0.0, coord(j)))).collect();
    let uvs = positions.iter().map(|p| glam::Vec2::new((p.x + 1.0) / 2.0, (1.0 - p.z) / 2.0)).collect();
    let at = |i: u32, j: u32| j * (n + 1) + i;
    let triangles: Vec<[u32; 3]> = (0..n)
        .flat_map(|j| {
            (0..n).flat_map(move |i| {
                [[at(i, j), at(i, j + 1), at(i + 1, j)], [at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)]]
            })
        })
        .collect();
    let normal_triangles = vec![[0; 3]; triangles.len()];
    Mesh::new(positions, triangles.clone())
        .and_then(|m| m.with_normals(vec![Vec3::Y], normal_triangles))
        .and_then(|m| m.with_tex_coords(uvs, triangles))
        .expect("valid by construction")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::NormalsMode;

    fn assert_outward(mesh: &Mesh, outward: impl Fn(Vec3) -> Vec3) {
        for tri in mesh.triangles() {
            let [a, b, c] = tri.map(|i| mesh.positions()[i as usize]);
            let normal = (b - a).cross(c - a);
            assert!(normal.length() > 0.0, "degenerate triangle {tri:?}");
            assert!(normal.dot(outward((a + b + c) / 3.0)) > 0.0, "triangle {tri:?} faces inwards");
        }
    }

    #[test]
    fn every_builtin_faces_outwards() {
        assert_outward(&cube(), |c| c);
        assert_outward(&sphere(), |c| c);
        assert_outward(&plane(), |_| Vec3::Y);
    }

    #[test]
    fn builtins_have_the_documented_sizes() {
        assert_eq!(cube().triangles().len(), 12);
        assert_eq!(cube().positions().len(), 8);
        assert_eq!(sphere().triangles().len(), 3968);
        assert_eq!(plane().triangles().len(), 128);
        assert!(BUILTIN_NAMES.iter().all(|n| builtin(n).is_some()));
        assert!(builtin("teapot").is_none());
    }

    #[test]
    fn file_normals_agree_with_the_geometry() {
        for mesh in [cube(), sphere(), plane()] {
            let vb = mesh.vertex_buffer(NormalsMode::File).unwrap();
            for tri in vb.triangles() {
                let [a, b, c] = tri.map(|i| vb.vertices()[i as usize]);
                let face = (b.position - a.position).cross(c.position - a.position);
                assert!([a, b, c].iter().all(|v| v.normal.dot(face) > 0.0));
            }
        }
    }
}
