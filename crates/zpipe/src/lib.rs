//! # zpipe
//!
//! A z-buffered software graphics pipeline, stage by stage as GAMES101 lecture 7 draws it:
//! vertex processing → triangle processing → rasterization → fragment processing →
//! framebuffer. It renders real triangle meshes on the CPU with Blinn-Phong shading at flat,
//! Gouraud or Phong frequency, with the z-buffer (or, as the contrast, the painter's
//! algorithm) deciding visibility.
//!
//! The modules are the stages, in order: [`vertex`], [`clip`], [`setup`], [`bin`],
//! [`raster`] (with [`raster_ref`], the oracle), [`fragment`], [`resolve`]; [`draw`] runs
//! them. Shaders implement [`Shader`]; the built-in ones are in [`shading`].
//!
//! ```
//! use std::sync::Arc;
//! use zpipe::{Object, Scene, SceneRenderer, shapes};
//!
//! let mut scene = Scene::new(vec![Object::new(Arc::new(shapes::sphere()))]);
//! scene.image.width = 64;
//! scene.image.height = 48;
//! let mut renderer = SceneRenderer::new(&scene).unwrap();
//! renderer.render();
//! let mut rgb = Vec::new();
//! renderer.to_rgb8(&mut rgb);
//! assert_eq!(rgb.len(), 64 * 48 * 3);
//! ```
//!
//! Conventions are OpenGL's: a right-handed world, the camera looking down −z, NDC z in
//! [−1, 1], window depth in [0, 1], pixel centres at +0.5, counter-clockwise front faces in
//! window space (y up), and image row 0 at the top.

pub mod animation;
pub mod bin;
pub mod budget;
pub mod camera;
pub mod clip;
pub mod draw;
mod error;
pub mod fixed;
pub mod fragment;
pub mod framebuffer;
pub mod mesh;
pub mod painter;
pub mod pass;
pub mod raster;
pub mod raster_ref;
mod render;
pub mod resolve;
pub mod samples;
pub mod scene;
pub mod setup;
pub mod shader;
pub mod shading;
pub mod shapes;
#[cfg(target_arch = "x86_64")]
mod simd;
pub mod state;
pub mod texture;
pub mod transform;
pub mod vertex;

pub use animation::{Animation, Orbit};
pub use budget::MemoryEstimate;
pub use camera::{Camera, CameraError};
pub use draw::{Draw, Order, Pass, PassStats, Pipeline, Rasterizer, TriangleRef, VertexBuffer};
pub use error::Error;
pub use framebuffer::Framebuffer;
pub use mesh::{Mesh, MeshError, NormalsMode};
pub use render::SceneRenderer;
pub use resolve::Encoding;
pub use scene::{Frequency, ImageSettings, Lighting, Object, RenderSettings, Scene, ShaderKind, Visibility};
pub use shader::{ClipVertex, Flat, Fragment, Shader, Varyings};
pub use shading::{DirectionalLight, Light, Material, PointLight};
pub use state::{Antialias, Clear, CullMode, DepthMode, DepthTest, RasterState};
pub use texture::{Filter, Sampler, Texture, TextureError, Wrap};
pub use transform::{Rotation, Transform};
