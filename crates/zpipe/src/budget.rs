//! How much memory rendering a scene takes, estimated before anything is allocated, so that
//! a caller can refuse a job that would not fit instead of being killed half-way.
//!
//! The estimate counts what grows with the image and with the meshes: the framebuffer
//! (colour, depth, visibility), the 8-bit output, each object's vertex buffer and shaded
//! vertices, the per-triangle set-up, bins and painter's order (twice with the wireframe
//! overlay, which is a second pass), and the textures with their mip chains. It is an upper bound for the pipeline's own buffers, not counting what the
//! mesh itself takes.

use std::mem::size_of;
use std::sync::Arc;

use glam::Vec3;

use crate::mesh::{FlatVertex, TexturedVertex, Vertex};
use crate::scene::{Frequency, Scene, ShaderKind};
use crate::setup::{ScreenVertex, Source, TriangleSetup};
use crate::shading::{TexturedPoint, WireVertex};
use crate::texture::Texture;

/// Bytes per framebuffer pixel: linear RGB colour, depth and visibility.
pub const FRAMEBUFFER_BYTES_PER_PIXEL: u64 = (size_of::<Vec3>() + size_of::<f32>() + size_of::<u32>()) as u64;

/// Bytes per pixel of the 8-bit RGB output.
pub const OUTPUT_BYTES_PER_PIXEL: u64 = 3;

/// Bytes per pixel of a multisampled framebuffer's uniform marks.
pub const UNIFORM_MARK_BYTES_PER_PIXEL: u64 = size_of::<bool>() as u64;

/// Bytes a shaded, stored vertex takes with `varyings` bytes of varyings (clip position,
/// varyings, screen vertex).
const fn shaded_vertex_bytes(varyings: usize) -> u64 {
    (16 + varyings + size_of::<ScreenVertex>()) as u64
}

/// The varyings of the built-in shaders: at most two vectors (position and normal), the
/// wireframe's three edge lines, and a texture-mapping [`TexturedPoint`].
const SURFACE_VARYINGS: usize = 2 * size_of::<Vec3>();
const WIRE_VARYINGS: usize = 3 * size_of::<Vec3>();
const TEXTURED_VARYINGS: usize = size_of::<TexturedPoint>();

/// Bytes per triangle after setup: coverage, the source of its interpolants, a bin entry
/// (most triangles fall in one tile) and a painter's-order entry.
const TRIANGLE_BYTES: u64 =
    (size_of::<TriangleSetup>() + size_of::<Source>() + size_of::<u32>() + 2 * size_of::<u32>()) as u64;

/// Bytes per triangle of the wireframe overlay's pass: three wireframe vertices, each
/// counted as stored, and the set-up, bin and order entries.
pub const OVERLAY_BYTES_PER_TRIANGLE: u64 =
    3 * (size_of::<WireVertex>() as u64 + shaded_vertex_bytes(WIRE_VARYINGS)) + TRIANGLE_BYTES;

/// The most one pass needs per triangle of a mesh, whatever it is drawn with: three stored
/// vertices of the largest kind (wireframe or texture-mapping) and the triangle's set-up,
/// bin and order entries. The wireframe overlay, a second pass, adds
/// [`OVERLAY_BYTES_PER_TRIANGLE`] ([`MemoryEstimate::of`] counts it).
pub const MAX_BYTES_PER_TRIANGLE: u64 = {
    let wire = size_of::<WireVertex>() as u64 + shaded_vertex_bytes(WIRE_VARYINGS);
    let textured = size_of::<TexturedVertex>() as u64 + shaded_vertex_bytes(TEXTURED_VARYINGS);
    3 * if wire > textured { wire } else { textured } + TRIANGLE_BYTES
};

/// A byte count for people: `5.8 GiB`, `512 B`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bytes(pub u64);

impl std::fmt::Display for Bytes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
        let mut value = self.0 as f64;
        let mut unit = 0;
        while value >= 1024.0 && unit + 1 < UNITS.len() {
            value /= 1024.0;
            unit += 1;
        }
        if unit == 0 { write!(f, "{} B", self.0) } else { write!(f, "{value:.1} {}", UNITS[unit]) }
    }
}

/// What rendering a scene needs, in bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Framebuffer and 8-bit output.
    pub image: u64,
    /// Vertex buffers, shaded vertices and per-triangle pipeline data of every object.
    pub geometry: u64,
    /// Texels of every texture and its mip levels, each texture counted once.
    pub textures: u64,
}

impl MemoryEstimate {
    /// The estimate for `scene`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let (pixels, samples) =
            (u64::from(scene.image.width) * u64::from(scene.image.height), u64::from(scene.image.samples));
        let marks = if samples > 1 { UNIFORM_MARK_BYTES_PER_PIXEL } else { 0 };
        let image = pixels * (samples * FRAMEBUFFER_BYTES_PER_PIXEL + OUTPUT_BYTES_PER_PIXEL + marks);
        // At worst three vertices per triangle (face normals, flat shading, wireframe), each stored.
        let (vertex, varyings) = match (scene.render.shader, scene.render.frequency) {
            (ShaderKind::Wireframe, _) => (size_of::<WireVertex>(), WIRE_VARYINGS),
            (shader, _) if shader.is_textured() => (size_of::<TexturedVertex>(), TEXTURED_VARYINGS),
            (_, Frequency::Flat) => (size_of::<FlatVertex>(), SURFACE_VARYINGS),
            _ => (size_of::<Vertex>(), SURFACE_VARYINGS),
        };
        let overlay = if scene.render.wireframe { OVERLAY_BYTES_PER_TRIANGLE } else { 0 };
        let per_triangle = 3 * (vertex as u64 + shaded_vertex_bytes(varyings)) + TRIANGLE_BYTES + overlay;
        debug_assert!(per_triangle <= MAX_BYTES_PER_TRIANGLE + overlay);
        let geometry = scene.objects.iter().map(|o| o.mesh.triangles().len() as u64 * per_triangle).sum();
        let mut textures: Vec<&Arc<Texture>> =
            scene.objects.iter().flat_map(|o| [&o.maps.diffuse, &o.maps.height, &o.maps.normal]).flatten().collect();
        textures.sort_by_key(|t| Arc::as_ptr(t));
        textures.dedup_by(|a, b| Arc::ptr_eq(a, b));
        Self { image, geometry, textures: textures.iter().map(|t| t.bytes()).sum() }
    }

    /// The whole estimate.
    #[must_use]
    pub fn total(&self) -> u64 {
        self.image + self.geometry + self.textures
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Object, shapes};

    #[test]
    fn the_image_part_is_twenty_three_bytes_a_pixel() {
        let mut scene = Scene::new(vec![Object::new(Arc::new(shapes::cube()))]);
        (scene.image.width, scene.image.height) = (1920, 1080);
        assert_eq!(MemoryEstimate::of(&scene).image, 1920 * 1080 * 23);
        assert!(MemoryEstimate::of(&scene).geometry > 0);
    }

    #[test]
    fn samples_multiply_the_framebuffer_but_not_the_output() {
        let mut scene = Scene::new(vec![Object::new(Arc::new(shapes::cube()))]);
        (scene.image.width, scene.image.height, scene.image.samples) = (3840, 2160, 4);
        assert_eq!(MemoryEstimate::of(&scene).image, 3840 * 2160 * (4 * 20 + 3 + 1));
    }

    #[test]
    fn no_shader_needs_more_than_the_maximum_per_triangle() {
        let mut scene = Scene::new(vec![Object::new(Arc::new(shapes::cube()))]);
        let mut largest = 0;
        for &(_, shader) in ShaderKind::NAMES {
            for &(_, frequency) in Frequency::NAMES {
                (scene.render.shader, scene.render.frequency) = (shader, frequency);
                let one_pass = MemoryEstimate::of(&scene).geometry;
                largest = largest.max(one_pass);
                scene.render.wireframe = true;
                assert_eq!(MemoryEstimate::of(&scene).geometry, one_pass + 12 * OVERLAY_BYTES_PER_TRIANGLE);
                scene.render.wireframe = false;
            }
        }
        assert_eq!(largest, 12 * MAX_BYTES_PER_TRIANGLE, "the maximum is some shader's");
    }

    #[test]
    fn textures_count_once_with_their_mip_chains() {
        let texture = Arc::new(Texture::new(4, 4, vec![Vec3::ONE; 16]).unwrap());
        let mut object = Object::new(Arc::new(shapes::plane()));
        (object.maps.diffuse, object.maps.height) = (Some(Arc::clone(&texture)), Some(Arc::clone(&texture)));
        let scene = Scene::new(vec![object.clone(), object]);
        // 16 + 4 + 1 texels of 12 bytes.
        assert_eq!(MemoryEstimate::of(&scene).textures, 21 * 12);
    }
}
