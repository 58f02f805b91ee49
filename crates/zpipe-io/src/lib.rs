//! # zpipe-io
//!
//! The edges of zpipe, where files come in and images go out: scene files ([`scene_file`],
//! TOML), meshes ([`obj`], Wavefront OBJ through `tobj` with [`mtl`] materials; [`gltf`];
//! and the built-in shapes), textures ([`texture`], PNG and JPEG) and images ([`image`], PNG
//! written atomically; [`animation`], GIF, APNG and PNG sequences, with [`palette`] for the
//! GIF's colours). The pipeline itself never touches a file.

pub mod animation;
mod error;
pub mod gltf;
pub mod image;
pub mod mesh_maps;
pub mod meshes;
pub mod mtl;
pub mod obj;
pub mod palette;
pub mod scene_file;
pub mod texture;

pub use error::Error;
pub use meshes::{MeshPart, default_scene, is_gltf, load_mesh, load_mesh_within, load_parts_within};
pub use mtl::{MaterialSource, TextureOrigin, TextureRef, TextureSource};
pub use scene_file::{
    LoadOptions, LoadedScene, load_scene, load_scene_with, load_scene_with_sources, load_scene_within,
};
pub use texture::{load_texture, load_texture_within};
