//! A scene: what to draw and how, as plain data. Defaults are the GAMES101 assignment-3
//! values; the scene file format (in `zpipe-io`) fills the same structs.

use std::sync::Arc;

use glam::Vec3;

use crate::animation::{Animation, Orbit};
use crate::camera::Camera;
use crate::mesh::{Mesh, NormalsMode};
use crate::resolve::Encoding;
use crate::shading::{Light, Material, TextureMaps};
use crate::state::{Antialias, CullMode};
use crate::texture::{Filter, Wrap};
use crate::transform::Transform;

/// How hidden surfaces are removed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Visibility {
    /// Depth test `LESS` against a depth buffer cleared to the far plane.
    #[default]
    ZBuffer,
    /// Triangles sorted back to front by mean view-space depth and drawn without a depth
    /// test: the painter's algorithm, which fails for cyclic or interpenetrating triangles.
    Painter,
}

/// Which surface function colours the pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ShaderKind {
    /// Blinn-Phong reflection.
    #[default]
    BlinnPhong,
    /// The view-space normal as a colour, `(n + 1) / 2`.
    Normal,
    /// The view-space distance as grey, white at `near`, black at `far`.
    Depth,
    /// The material's `kd`, unlit.
    Unlit,
    /// The triangles' edges in the material's `kd`, unlit, the interiors not drawn.
    Wireframe,
    /// Blinn-Phong with `kd` from the object's texture (GAMES101 A3 `texture`); per pixel.
    Texture,
    /// The normal bumped by the height map, as a colour (GAMES101 A3 `bump`); per pixel.
    Bump,
    /// The shading point moved along the normal by the height map and Blinn-Phong with the
    /// bumped normal (GAMES101 A3 `displacement`); per pixel.
    Displacement,
    /// Blinn-Phong with the normal from a tangent-space normal map and `kd` from the texture
    /// if there is one; per pixel.
    NormalMap,
}

impl ShaderKind {
    /// Whether the shader maps textures, and so always shades per pixel.
    #[must_use]
    pub fn is_textured(self) -> bool {
        matches!(self, Self::Texture | Self::Bump | Self::Displacement | Self::NormalMap)
    }
}

/// Where the surface function is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Frequency {
    /// Once per triangle, at its centroid with its face normal.
    Flat,
    /// Per vertex, the colour interpolated.
    Gouraud,
    /// Per pixel, the normal and position interpolated.
    #[default]
    Phong,
}

/// The space in which Blinn-Phong positions, normals and lights live.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Lighting {
    /// World space: lights in world coordinates, the viewer at `camera.eye`.
    #[default]
    World,
    /// GAMES101's view space: positions and normals transformed by view · model, lights and
    /// the viewer (the numeric value of `camera.eye`) taken as view-space constants.
    Games101,
}

/// Names of enum values, as scene files and the command line spell them.
macro_rules! named {
    ($t:ty { $($name:literal => $value:ident),* $(,)? }) => {
        impl $t {
            /// Every value with its name in scene files and on the command line.
            pub const NAMES: &'static [(&'static str, Self)] = &[$(($name, Self::$value)),*];

            /// The value called `name`.
            #[must_use]
            pub fn from_name(name: &str) -> Option<Self> {
                Self::NAMES.iter().find(|(n, _)| *n == name).map(|&(_, v)| v)
            }

            /// The name of this value.
            #[must_use]
            pub fn name(self) -> &'static str {
                Self::NAMES.iter().find(|(_, v)| *v == self).map(|&(n, _)| n).expect("every value has a name")
            }
        }
    };
}

named!(Visibility { "z-buffer" => ZBuffer, "painter" => Painter });
named!(ShaderKind {
    "blinn-phong" => BlinnPhong,
    "normal" => Normal,
    "depth" => Depth,
    "unlit" => Unlit,
    "wireframe" => Wireframe,
    "texture" => Texture,
    "bump" => Bump,
    "displacement" => Displacement,
    "normal-map" => NormalMap,
});
named!(Frequency { "flat" => Flat, "gouraud" => Gouraud, "phong" => Phong });
named!(Lighting { "world" => World, "games101" => Games101 });
named!(CullMode { "none" => None, "back" => Back, "front" => Front });
named!(NormalsMode { "auto" => Auto, "file" => File, "face" => Face, "smooth" => Smooth });
named!(Encoding { "linear" => Linear, "srgb" => Srgb });
named!(Antialias { "msaa" => Msaa, "ssaa" => Ssaa });
named!(Orbit { "object" => Object, "camera" => Camera });
named!(Filter { "nearest" => Nearest, "bilinear" => Bilinear, "trilinear" => Trilinear, "anisotropic" => Anisotropic });
named!(Wrap { "repeat" => Repeat, "clamp" => Clamp, "mirror" => Mirror });

/// The output image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Coverage samples per pixel: 1, 2, 4, 8 or 16 ([`crate::samples::SamplePattern`]).
    pub samples: u32,
    /// Linear RGB colour of pixels no triangle covers.
    pub background: Vec3,
}

impl Default for ImageSettings {
    /// 700 × 700, one sample, black.
    fn default() -> Self {
        Self { width: 700, height: 700, samples: 1, background: Vec3::ZERO }
    }
}

/// How the scene is rendered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Hidden-surface removal.
    pub visibility: Visibility,
    /// Surface function.
    pub shader: ShaderKind,
    /// Shading frequency.
    pub frequency: Frequency,
    /// Face culling.
    pub cull: CullMode,
    /// The space Blinn-Phong works in.
    pub lighting: Lighting,
    /// Ambient intensity `Ia`.
    pub ambient: Vec3,
    /// Add the ambient term once per light instead of once.
    pub ambient_per_light: bool,
    /// Encoding of the 8-bit output.
    pub output: Encoding,
    /// How pixels with several samples are shaded.
    pub antialias: Antialias,
    /// Draw the edges of every visible triangle over the shaded image (the wireframe
    /// overlay); hidden edges stay hidden.
    pub wireframe: bool,
    /// Linear RGB colour of the overlay's lines.
    pub wireframe_color: Vec3,
}

impl Default for RenderSettings {
    /// Z-buffer, per-pixel Blinn-Phong in world space, ambient 10 once, no culling, linear,
    /// no wireframe overlay.
    fn default() -> Self {
        Self {
            visibility: Visibility::ZBuffer,
            shader: ShaderKind::BlinnPhong,
            frequency: Frequency::Phong,
            cull: CullMode::None,
            lighting: Lighting::World,
            ambient: Vec3::splat(10.0),
            ambient_per_light: false,
            output: Encoding::Linear,
            antialias: Antialias::Msaa,
            wireframe: false,
            wireframe_color: DEFAULT_WIREFRAME_COLOR,
        }
    }
}

/// The overlay's line colour unless the scene says otherwise: white, as GAMES101 draws its
/// wireframes, and seen on the dark surfaces of its scenes.
pub const DEFAULT_WIREFRAME_COLOR: Vec3 = Vec3::ONE;

/// One mesh placed in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Object {
    /// The mesh (shared between objects that use the same file).
    pub mesh: Arc<Mesh>,
    /// Model transform.
    pub transform: Transform,
    /// Where vertex normals come from.
    pub normals: NormalsMode,
    /// Reflection coefficients.
    pub material: Material,
    /// Textures, for the texture-mapping shaders.
    pub maps: TextureMaps,
}

impl Object {
    /// `mesh` untransformed, with automatic normals, the default material and no textures.
    #[must_use]
    pub fn new(mesh: Arc<Mesh>) -> Self {
        Self {
            mesh,
            transform: Transform::default(),
            normals: NormalsMode::Auto,
            material: Material::default(),
            maps: TextureMaps::default(),
        }
    }
}

/// Everything needed to render one image.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The output image.
    pub image: ImageSettings,
    /// The camera.
    pub camera: Camera,
    /// How to render.
    pub render: RenderSettings,
    /// The lights.
    pub lights: Vec<Light>,
    /// The objects, drawn in this order.
    pub objects: Vec<Object>,
    /// The turntable: its angle turns the objects or the camera in every render, and
    /// `zpipe animate` turns it a full circle.
    pub animation: Animation,
}

impl Scene {
    /// `objects` with every other setting at its default and the two GAMES101 lights.
    #[must_use]
    pub fn new(objects: Vec<Object>) -> Self {
        Self {
            image: ImageSettings::default(),
            camera: Camera::default(),
            render: RenderSettings::default(),
            lights: Light::GAMES101.to_vec(),
            objects,
            animation: Animation::DEFAULT,
        }
    }

    /// The number of triangles over all objects.
    #[must_use]
    pub fn triangle_count(&self) -> usize {
        self.objects.iter().map(|o| o.mesh.triangles().len()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for &(name, v) in Frequency::NAMES {
            assert_eq!(Frequency::from_name(name), Some(v));
            assert_eq!(v.name(), name);
        }
        assert_eq!(CullMode::from_name("back"), Some(CullMode::Back));
        assert_eq!(Visibility::from_name("painters"), None);
    }
}
