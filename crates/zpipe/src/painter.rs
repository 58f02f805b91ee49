//! The painter's algorithm: draw far triangles first and let near ones paint over them.
//!
//! Triangles of all objects are sorted by the mean view-space z of their three vertices,
//! computed in `f64`, ascending (the farthest first). The sort is stable, so triangles with
//! equal keys keep their order in the scene (objects in order, triangles in mesh order).
//! Drawn with the depth test off, this is right for many scenes and visibly wrong where
//! triangles overlap cyclically or interpenetrate — which is why the z-buffer exists.

use glam::DMat4;

use crate::draw::TriangleRef;
use crate::mesh::Mesh;

/// Every triangle of `objects` (model-view matrix and mesh, in drawing order), back to front.
#[must_use]
pub fn back_to_front(objects: &[(DMat4, &Mesh)]) -> Vec<TriangleRef> {
    let mut keyed = Vec::with_capacity(objects.iter().map(|(_, m)| m.triangles().len()).sum());
    for (draw, (model_view, mesh)) in objects.iter().enumerate() {
        let z_row = model_view.row(2);
        let z: Vec<f64> = mesh.positions().iter().map(|p| z_row.dot(p.as_dvec3().extend(1.0))).collect();
        for (triangle, tri) in mesh.triangles().iter().enumerate() {
            let key = (z[tri[0] as usize] + z[tri[1] as usize] + z[tri[2] as usize]) / 3.0;
            keyed.push((key, TriangleRef { draw: draw as u32, triangle: triangle as u32 }));
        }
    }
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0));
    keyed.into_iter().map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;

    fn triangle_at(z: f32) -> Mesh {
        Mesh::new(vec![Vec3::new(0.0, 0.0, z), Vec3::new(1.0, 0.0, z), Vec3::new(0.0, 1.0, z)], vec![[0, 1, 2]])
            .unwrap()
    }

    #[test]
    fn far_triangles_come_first_and_ties_keep_scene_order() {
        let (near, far, also_far) = (triangle_at(-1.0), triangle_at(-5.0), triangle_at(-5.0));
        let order = back_to_front(&[(DMat4::IDENTITY, &near), (DMat4::IDENTITY, &far), (DMat4::IDENTITY, &also_far)]);
        let draws: Vec<u32> = order.iter().map(|r| r.draw).collect();
        assert_eq!(draws, [1, 2, 0]);
    }
}
