//! The texture keys of `[object.material]`: `texture`, `height_map`, `normal_map` (PNG or
//! JPEG paths relative to the scene file, or `builtin:NAME`), `filter`, `wrap` and
//! `texture_encoding`. Paths are checked with the other keys; the images are loaded after
//! the meshes, each file once, and a file that cannot be used is an error naming the key.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use toml::Value;
use zpipe::shading::TextureMaps;
use zpipe::{Encoding, Filter, Mesh, Object, Sampler, ShaderKind, Texture, Wrap};

use super::fields::{Field, Section};
use super::{Result, normalize};
use crate::Error;
use crate::mesh_maps::MapKeys;
use crate::meshes::BUILTIN_PREFIX;
use crate::texture::{BUILTIN_TEXTURES, load_texture_within};

/// What makes two texture keys one texture: the file (or built-in) and whether it is
/// decoded as sRGB.
#[derive(Clone, PartialEq, Eq, Hash)]
enum TextureKey {
    Builtin(String, bool),
    File(PathBuf, bool),
}

/// One texture key, checked, its image not loaded yet.
#[derive(Clone)]
pub(super) struct MapSpec {
    spec: String,
    key_path: String,
    encoding: Encoding,
    key: TextureKey,
}

/// An object's texture keys, checked.
#[derive(Clone)]
pub(super) struct MapSpecs {
    diffuse: Option<MapSpec>,
    height: Option<MapSpec>,
    normal: Option<MapSpec>,
    /// `filter`, `wrap` and `texture_encoding` as given, which apply to the mesh file's
    /// textures too.
    keys: MapKeys,
}

impl MapSpecs {
    /// The keys that also apply to the mesh file's textures.
    pub(super) fn keys(&self) -> MapKeys {
        self.keys
    }
}

/// Reads the texture keys of a material table. Height and normal maps are data, so they are
/// always decoded linearly; `texture_encoding` applies to `texture`.
pub(super) fn map_specs(s: &Section) -> Result<MapSpecs> {
    let keys = MapKeys {
        filter: s.read("filter", None, |f| f.choice(Filter::NAMES).map(Some))?,
        wrap: s.read("wrap", None, |f| f.choice(Wrap::NAMES).map(Some))?,
        encoding: s.read("texture_encoding", None, |f| f.choice(Encoding::NAMES).map(Some))?,
    };
    let map = |key: &str, encoding| s.field(key).map(|f| map_spec(&f, encoding)).transpose();
    Ok(MapSpecs {
        diffuse: map("texture", keys.encoding.unwrap_or(Encoding::Linear))?,
        height: map("height_map", Encoding::Linear)?,
        normal: map("normal_map", Encoding::Linear)?,
        keys,
    })
}

/// A `builtin:NAME` that exists, or a path to a file (checked here, so that the error names
/// the key and where the path led).
fn map_spec(f: &Field, encoding: Encoding) -> Result<MapSpec> {
    let spec = match f.value {
        Value::String(spec) if !spec.is_empty() => spec.clone(),
        _ => return Err(f.type_error("a non-empty string (a PNG or JPEG path, or builtin:NAME)")),
    };
    let key_path = f.path.clone();
    if let Some(name) = spec.strip_prefix(BUILTIN_PREFIX) {
        if !BUILTIN_TEXTURES.contains(&name) {
            let builtins = BUILTIN_TEXTURES.join(", ");
            return Err(f.error(format!("no such built-in texture {spec:?} (built-ins: {builtins})")));
        }
        return Ok(MapSpec {
            key: TextureKey::Builtin(name.into(), encoding == Encoding::Srgb),
            spec,
            key_path,
            encoding,
        });
    }
    let path = f.cx.base_dir.join(&spec);
    if path.is_file() {
        let key = TextureKey::File(std::fs::canonicalize(&path).unwrap_or(path), encoding == Encoding::Srgb);
        return Ok(MapSpec { spec, key_path, encoding, key });
    }
    let problem =
        if path.is_dir() { format!("{spec:?} is a directory, not an image") } else { format!("no such file {spec:?}") };
    let resolved = normalize(&std::path::absolute(&path).unwrap_or(path));
    let hint = "relative paths start at the scene file's folder";
    Err(f.error(format!("{problem} (resolved to {}; {hint})", resolved.display())))
}

/// Loads textures, each file once per decoding, for the objects of one scene.
pub(super) struct TextureLoader<'a> {
    file: &'a Path,
    base_dir: &'a Path,
    memory_limit: u64,
    loaded: HashMap<TextureKey, Arc<Texture>>,
}

impl<'a> TextureLoader<'a> {
    /// A loader for the scene file `file`, paths relative to `base_dir`.
    pub(super) fn new(file: &'a Path, base_dir: &'a Path, memory_limit: u64) -> Self {
        Self { file, base_dir, memory_limit, loaded: HashMap::new() }
    }

    /// The textures `specs` name for an object whose mesh is `mesh` (named `mesh_spec`); an
    /// image that cannot be used, or a mesh without texture coordinates, is an
    /// [`Error::Scene`] at the texture's key.
    pub(super) fn load(&mut self, specs: MapSpecs, mesh: &Mesh, mesh_spec: &str) -> Result<TextureMaps> {
        let first = [&specs.diffuse, &specs.height, &specs.normal].into_iter().flatten().next();
        if let Some(spec) = first.filter(|_| mesh.tex_coord_triangles().is_none()) {
            let message =
                format!("the mesh {mesh_spec:?} has no texture coordinates (vt) on every face to map it with");
            return Err(Error::Scene { file: self.file.into(), key: spec.key_path.clone(), message });
        }
        Ok(TextureMaps {
            diffuse: self.one(specs.diffuse)?,
            height: self.one(specs.height)?,
            normal: self.one(specs.normal)?,
            sampler: Sampler {
                filter: specs.keys.filter.unwrap_or_default(),
                wrap: specs.keys.wrap.unwrap_or_default(),
            },
        })
    }

    fn one(&mut self, spec: Option<MapSpec>) -> Result<Option<Arc<Texture>>> {
        let Some(spec) = spec else { return Ok(None) };
        if let Some(texture) = self.loaded.get(&spec.key) {
            return Ok(Some(Arc::clone(texture)));
        }
        let texture = load_texture_within(&spec.spec, self.base_dir, spec.encoding, self.memory_limit)
            .map_err(|e| Error::Scene { file: self.file.into(), key: spec.key_path.clone(), message: e.to_string() })?;
        Ok(Some(Arc::clone(self.loaded.entry(spec.key).or_insert(Arc::new(texture)))))
    }
}

/// Every object has the texture the scene's shader maps (the pipeline checks this too, but
/// here the error can name the key).
pub(super) fn check_shader_maps(file: &Path, shader: ShaderKind, objects: &[Object]) -> Result<()> {
    let (key, has): (_, fn(&TextureMaps) -> bool) = match shader {
        ShaderKind::Texture => ("texture", |m| m.diffuse.is_some()),
        ShaderKind::Bump | ShaderKind::Displacement => ("height_map", |m| m.height.is_some()),
        ShaderKind::NormalMap => ("normal_map", |m| m.normal.is_some()),
        _ => return Ok(()),
    };
    match objects.iter().position(|o| !has(&o.maps)) {
        Some(i) => Err(Error::Scene {
            file: file.into(),
            key: format!("[[object]] #{}.material.{key}", i + 1),
            message: format!("missing (shader {:?} maps it)", shader.name()),
        }),
        None => Ok(()),
    }
}
