//! The wireframe shader: the edges of every triangle as lines of constant width in pixels,
//! the interiors discarded (GAMES101 assignment 1 draws its triangle this way).
//!
//! A fragment is on an edge when its pixel centre is less than [`EDGE_WIDTH`] pixels from the
//! line the edge projects to. Each vertex carries its triangle's three corners, so the vertex
//! shader can project all three and hand every fragment the three edge lines in window
//! coordinates, as homogeneous 2D lines. A line through two projected points is the cross
//! product of their homogeneous window coordinates, which stays right when a corner is behind
//! the eye (the clipper keeps only the visible part of the edge, on the same line).
//!
//! Lines are drawn inside the triangles only, so an edge two triangles share is twice as wide
//! as an edge on the mesh's boundary. Hidden edges are drawn too: discarded interiors write
//! no depth, so nothing hides a line except another line drawn nearer.

use glam::{DVec3, DVec4, Mat4, Vec3};

use crate::mesh::Mesh;
use crate::pass::VertexBuffer;
use crate::shader::{ClipVertex, Flat, Fragment, Shader};

/// How far from an edge, in pixels, a pixel centre still shows the line.
pub const EDGE_WIDTH: f32 = 1.0;

/// A vertex of a wireframe: its position and the three corners of its triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WireVertex {
    /// Object-space position.
    pub position: Vec3,
    /// Object-space corners of the vertex's triangle, in order.
    pub corners: [Vec3; 3],
}

/// Three vertices per triangle, each with the triangle's corners.
#[must_use]
pub fn wire_vertex_buffer(mesh: &Mesh) -> VertexBuffer<WireVertex> {
    let positions = mesh.positions();
    let vertices = mesh
        .triangles()
        .iter()
        .flat_map(|t| {
            let corners = t.map(|i| positions[i as usize]);
            corners.map(|position| WireVertex { position, corners })
        })
        .collect();
    let triangles = (0..mesh.triangles().len() as u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
    VertexBuffer::new(vertices, triangles)
        .and_then(|b| b.with_shared_positions(mesh.triangles().to_vec()))
        .expect("three fresh vertices per triangle, at the mesh's positions")
}

/// Edges in a constant colour on a discarded interior.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wireframe {
    /// Object → clip space.
    pub clip: Mat4,
    /// The image size in pixels, for the viewport transform.
    pub size: (u32, u32),
    /// The colour of the lines.
    pub color: Vec3,
}

impl Wireframe {
    /// A clip-space point in homogeneous image coordinates: x to the right and y down, in
    /// pixels, times w.
    fn homogeneous_pixel(&self, p: Vec3) -> DVec3 {
        let c: DVec4 = (self.clip * p.extend(1.0)).as_dvec4();
        let (width, height) = (f64::from(self.size.0), f64::from(self.size.1));
        DVec3::new((c.x + c.w) * width / 2.0, (c.w - c.y) * height / 2.0, c.w)
    }

    /// The line through two projected points, scaled so that `line · (x, y, 1)` is the signed
    /// distance in pixels; a line no point is near when both project to one point.
    fn edge_line(a: DVec3, b: DVec3) -> Vec3 {
        let line = a.cross(b);
        let length = line.truncate().length();
        if length > 0.0 { (line / length).as_vec3() } else { Vec3::new(0.0, 0.0, f32::INFINITY) }
    }
}

impl Shader for Wireframe {
    type Vertex = WireVertex;
    type Varyings = Flat<[Vec3; 3]>;
    // The clip position is `clip · position`.
    const POSITION_ONLY: bool = true;
    const READS_DEPTH: bool = false;

    fn vertex(&self, v: &WireVertex) -> ClipVertex<Self::Varyings> {
        let [a, b, c] = v.corners.map(|p| self.homogeneous_pixel(p));
        let lines = [Self::edge_line(a, b), Self::edge_line(b, c), Self::edge_line(c, a)];
        ClipVertex { position: self.clip * v.position.extend(1.0), varyings: Flat(lines) }
    }

    fn fragment(&self, f: &Fragment<Self::Varyings>) -> Option<Vec3> {
        let centre = Vec3::new(f.x as f32 + 0.5, f.y as f32 + 0.5, 1.0);
        let distance = f.varyings.0.iter().map(|line| line.dot(centre).abs()).fold(f32::INFINITY, f32::min);
        (distance < EDGE_WIDTH).then_some(self.color)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_edge_line_measures_pixels() {
        // Image coordinates of (10, 20) and (30, 20), at different w.
        let line = Wireframe::edge_line(DVec3::new(10.0, 20.0, 1.0), DVec3::new(60.0, 40.0, 2.0));
        assert!((line.dot(Vec3::new(17.0, 23.5, 1.0)).abs() - 3.5).abs() < 1e-5);
        assert_eq!(line.dot(Vec3::new(100.0, 20.0, 1.0)).abs(), 0.0);
        let point = Wireframe::edge_line(DVec3::new(1.0, 2.0, 1.0), DVec3::new(2.0, 4.0, 2.0));
        assert_eq!(point.dot(Vec3::new(1.0, 2.0, 1.0)), f32::INFINITY);
    }
}
