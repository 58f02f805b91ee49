//! Scene files: one TOML file describes one image (the format of the reference renderer's
//! `--scene`, plus `builtin:NAME` meshes), read into a [`zpipe::Scene`].
//!
//! Every value is checked before any mesh is loaded. A missing key keeps the value of
//! [`Scene::new`]; anything else that is not exactly right is an [`Error::Scene`] naming the
//! key and saying what was expected and what was found, e.g.
//! `scene.toml: [camera].fov_y: expected a number in (0, 180), got 200`.
//!
//! Here are the entry points; `settings` reads `[image]`, `[camera]`, `[render]`,
//! `[[light]]` and `[animation]`, `objects` the `[[object]]` tables and their meshes,
//! `maps` the texture keys, and `fields` holds the typed readers they all use.

use std::path::Path;

use toml::Value;
use zpipe::{Scene, ShaderKind};

use self::fields::{Context, Field};
use self::maps::{TextureLoader, check_shader_maps};
use self::objects::{Loaders, load_meshes, objects};
use self::settings::{ANIMATION_KEYS, CAMERA_KEYS, IMAGE_KEYS, RENDER_KEYS, animation, camera, image, lights, render};
use crate::mesh_maps::{MeshMaps, Wanted};
use crate::{Error, MaterialSource};

mod fields;
mod maps;
mod objects;
mod settings;

pub(crate) use self::objects::normalize;
pub use self::settings::MAX_LIGHTS;

type Result<T> = std::result::Result<T, Error>;

const TOP_KEYS: &[&str] = &["image", "camera", "render", "light", "object", "animation"];
/// The key path of the document itself.
const TOP: &str = "top level";

/// Reads and validates the scene file at `path`; meshes are resolved relative to its folder.
///
/// # Errors
/// [`Error::Io`] if the file cannot be read, otherwise as [`parse_scene`].
pub fn load_scene(path: &Path) -> Result<Scene> {
    load_scene_within(path, u64::MAX)
}

/// [`load_scene`], refusing a mesh file that would need more than `memory_limit` bytes
/// ([`crate::obj::load_within`]).
///
/// # Errors
/// As [`load_scene`], and [`Error::Mesh`] for a mesh over the limit.
pub fn load_scene_within(path: &Path, memory_limit: u64) -> Result<Scene> {
    load_scene_with_sources(path, memory_limit).map(|loaded| loaded.scene)
}

/// [`load_scene_within`], also returning what the mesh files say about each object's
/// material and textures.
///
/// # Errors
/// As [`load_scene_within`].
pub fn load_scene_with_sources(path: &Path, memory_limit: u64) -> Result<LoadedScene> {
    load_scene_with(path, LoadOptions { memory_limit, ..LoadOptions::default() })
}

/// What [`load_scene_with`] is told beyond the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LoadOptions {
    /// Refuse a mesh file or texture that would need more than this many bytes.
    pub memory_limit: u64,
    /// The shader to use instead of `[render].shader` (the command line's `--shader`), so
    /// that the textures it maps are loaded and checked.
    pub shader: Option<ShaderKind>,
    /// Decode every texture the mesh files name, not only those the shader maps (for the
    /// viewer, whose keys switch shaders).
    pub all_textures: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { memory_limit: u64::MAX, shader: None, all_textures: false }
    }
}

/// [`load_scene_with_sources`] as `options` say.
///
/// # Errors
/// As [`load_scene_within`], and what [`MeshMaps::attach`] reports for a texture a mesh file
/// names.
pub fn load_scene_with(path: &Path, options: LoadOptions) -> Result<LoadedScene> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, path, path.parent().unwrap_or(Path::new(".")), options)
}

/// The same for scene text already in memory; `file` names it in errors, `base_dir` resolves
/// mesh paths.
///
/// # Errors
/// [`Error::Syntax`] for invalid TOML, [`Error::Scene`] for a value that is missing, unknown,
/// of the wrong type or out of range, and whatever [`crate::load_mesh`] reports for a mesh.
pub fn parse_scene(text: &str, file: &Path, base_dir: &Path) -> Result<Scene> {
    parse(text, file, base_dir, LoadOptions::default()).map(|loaded| loaded.scene)
}

/// [`parse_scene`] as `options` say.
fn parse(text: &str, file: &Path, base_dir: &Path, options: LoadOptions) -> Result<LoadedScene> {
    let doc = Value::Table(text.parse().map_err(|e| syntax_error(text, file, &e))?);
    let cx = Context { file, base_dir };
    let top = Field { cx: &cx, path: TOP.into(), value: &doc }.table(TOP_KEYS)?;

    let mut scene = Scene::new(Vec::new());
    scene.image = image(&top.section("image", IMAGE_KEYS)?, scene.image)?;
    scene.camera = camera(&top.section("camera", CAMERA_KEYS)?, scene.camera)?;
    scene.render = render(&top.section("render", RENDER_KEYS)?, scene.render)?;
    scene.animation = animation(&top.section("animation", ANIMATION_KEYS)?, scene.animation)?;
    if let Some(lights) = lights(&top)? {
        scene.lights = lights;
    }
    if let Some(shader) = options.shader {
        scene.render.shader = shader;
    }
    let memory_limit = options.memory_limit;
    let wanted = if options.all_textures { Wanted::ALL } else { Wanted::for_shader(scene.render.shader) };
    let mut loaders = Loaders {
        scene_maps: TextureLoader::new(file, base_dir, memory_limit),
        mesh_maps: MeshMaps::new(memory_limit),
        wanted,
    };
    let loaded = load_meshes(objects(&top)?, base_dir, memory_limit, &mut loaders)?;
    scene.objects = loaded.objects;
    check_shader_maps(file, scene.render.shader, &scene.objects)?;
    Ok(LoadedScene { scene, sources: loaded.sources, entries: loaded.entries })
}

/// A TOML syntax error at the line its span starts on, without toml's source excerpt.
fn syntax_error(text: &str, file: &Path, e: &toml::de::Error) -> Error {
    let start = e.span().map_or(0, |span| span.start);
    let line = 1 + text.bytes().take(start).filter(|&b| b == b'\n').count();
    let message = e.message().lines().next().unwrap_or("invalid TOML").to_owned();
    Error::Syntax { file: file.into(), line, message }
}

/// A scene file read, with what its mesh files say about materials and textures.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedScene {
    /// The scene, each object's material already the file's with the scene's keys over it.
    pub scene: Scene,
    /// For each of `scene.objects`, the material its mesh file gives (with the textures it
    /// names, not loaded), `None` for a built-in or a file without materials.
    pub sources: Vec<Option<MaterialSource>>,
    /// For each of `scene.objects`, the `[[object]]` it comes from, counting from 0 (an
    /// object whose mesh file has several materials is several objects).
    pub entries: Vec<usize>,
}

#[cfg(test)]
mod tests;
