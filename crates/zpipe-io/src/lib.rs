//! # zpipe-io
//!
//! The edges of zpipe, where files come in and images go out: scene files ([`scene_file`],
//! TOML), meshes ([`obj`], Wavefront OBJ through `tobj`, and the built-in shapes) and images
//! ([`image`], PNG written atomically), and textures ([`texture`], PNG and JPEG). The pipeline itself never touches a file.

mod error;
pub mod image;
pub mod meshes;
pub mod obj;
pub mod scene_file;
pub mod texture;

pub use error::Error;
pub use meshes::{default_scene, load_mesh, load_mesh_within};
pub use scene_file::{load_scene, load_scene_within};
pub use texture::{load_texture, load_texture_within};
