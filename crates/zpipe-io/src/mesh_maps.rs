//! The textures mesh files name (`.mtl` `map_Kd`, `norm`, `bump`; glTF base colour and
//! normal textures), decoded into the objects' texture maps.
//!
//! Only the maps a shader reads are decoded ([`Wanted`]): decoding the cow's 1024² texture
//! costs more than drawing it, and a `normal` run needs none. Whatever sets a map first wins:
//! a scene file's `[object.material]` keys are applied before this, so they override the mesh
//! file's textures map by map.
//!
//! A model whose parts do not all have a map gets a neutral one on the others (a 1 × 1
//! texture of its `kd`, or a flat normal), so that the texture shaders draw them as plain
//! Blinn-Phong instead of refusing the model.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Vec2, Vec3};
use zpipe::shading::TextureMaps;
use zpipe::{Encoding, Filter, Mesh, Object, Sampler, ShaderKind, Texture, Wrap};

use crate::Error;
use crate::meshes::MeshPart;
use crate::mtl::{MaterialSource, TextureOrigin, TextureRef, TextureSource, warn};
use crate::scene_file::normalize;
use crate::texture::decode_scaled;

/// The tangent-space normal of an unperturbed surface, `(0, 0, 1)`, as a texel.
const FLAT_NORMAL_TEXEL: Vec3 = Vec3::new(0.5, 0.5, 1.0);

/// Which maps of the mesh files to decode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Wanted {
    /// The base colour texture.
    pub diffuse: bool,
    /// The normal map.
    pub normal: bool,
}

impl Wanted {
    /// Every map (for the viewer, whose keys switch between shaders).
    pub const ALL: Self = Self { diffuse: true, normal: true };

    /// The maps `shader` reads.
    #[must_use]
    pub fn for_shader(shader: ShaderKind) -> Self {
        Self {
            diffuse: matches!(shader, ShaderKind::Texture | ShaderKind::NormalMap),
            normal: shader == ShaderKind::NormalMap,
        }
    }
}

/// The scene's texture keys that also apply to the mesh files' textures, where given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MapKeys {
    /// `filter`.
    pub filter: Option<Filter>,
    /// `wrap`.
    pub wrap: Option<Wrap>,
    /// `texture_encoding`, for the base colour texture.
    pub encoding: Option<Encoding>,
}

/// The shader that shows a model's textures: `normal-map` when a part with texture
/// coordinates has a texture that is surely a normal map, else `texture` when one has a base
/// colour texture; `None` for a model whose textures cannot show.
#[must_use]
pub fn textured_shader(parts: &[MeshPart]) -> Option<ShaderKind> {
    let mapped = || parts.iter().filter(|p| p.mesh.tex_coord_triangles().is_some()).filter_map(|p| p.material.as_ref());
    if mapped().any(|m| m.normal_texture.as_ref().is_some_and(|t| t.origin.is_surely_normal_map())) {
        Some(ShaderKind::NormalMap)
    } else if mapped().any(|m| m.kd_texture.is_some()) {
        Some(ShaderKind::Texture)
    } else {
        None
    }
}

/// Warns about every texture a part of the model names that cannot be mapped because the
/// part has no texture coordinates (when no shader asks for them, so nothing else would).
pub fn warn_unmapped(parts: &[MeshPart]) {
    for part in parts.iter().filter(|p| p.mesh.tex_coord_triangles().is_none()) {
        let Some(source) = &part.material else { continue };
        for texture in [&source.kd_texture, &source.normal_texture].into_iter().flatten() {
            warn(&unmapped(texture));
        }
    }
}

/// The warning for a texture on a mesh without texture coordinates.
fn unmapped(texture: &TextureRef) -> String {
    format!("{}: not drawn: the mesh has no texture coordinates", describe(&texture.origin))
}

/// One of the maps a mesh file can give.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Slot {
    Diffuse,
    Normal,
}

impl Slot {
    fn named(self, source: &MaterialSource) -> Option<&TextureRef> {
        match self {
            Self::Diffuse => source.kd_texture.as_ref(),
            Self::Normal => source.normal_texture.as_ref(),
        }
    }

    fn map(self, maps: &mut TextureMaps) -> &mut Option<Arc<Texture>> {
        match self {
            Self::Diffuse => &mut maps.diffuse,
            Self::Normal => &mut maps.normal,
        }
    }

    /// A 1 × 1 texture that leaves `object` as it is without the map.
    fn neutral(self, object: &Object) -> Arc<Texture> {
        let texel = match self {
            Self::Diffuse => object.material.kd,
            Self::Normal => FLAT_NORMAL_TEXEL,
        };
        Arc::new(Texture::new(1, 1, vec![texel]).expect("one texel is a texture"))
    }
}

/// What makes two textures one: the image, how it is decoded, and its factor.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    image: PathBuf,
    /// The index of a glTF image in its file; `None` for an image file.
    index: Option<usize>,
    srgb: bool,
    factor: [u32; 3],
}

/// Decodes mesh files' textures, each image once per decoding.
pub struct MeshMaps {
    memory_limit: u64,
    loaded: HashMap<Key, Arc<Texture>>,
}

impl MeshMaps {
    /// A loader refusing any image that would need more than `memory_limit` bytes.
    #[must_use]
    pub fn new(memory_limit: u64) -> Self {
        Self { memory_limit, loaded: HashMap::new() }
    }

    /// Gives the objects of one model (`objects[i]` drawn from the part whose file says
    /// `sources[i]`) the `wanted` maps their files name, where they have none yet; the
    /// scene's `keys` where given, else the file's sampler. A part without texture
    /// coordinates cannot be mapped: its textures are skipped with a warning.
    ///
    /// # Errors
    /// A texture that cannot be read or decoded: [`Error::Syntax`] at the `.mtl` statement
    /// that names it, or [`Error::Texture`] naming the glTF file and the image.
    pub fn attach(
        &mut self,
        objects: &mut [Object],
        sources: &[Option<MaterialSource>],
        wanted: Wanted,
        keys: MapKeys,
    ) -> Result<(), Error> {
        let slots = [(Slot::Diffuse, wanted.diffuse), (Slot::Normal, wanted.normal)];
        // Each object's sampler from its file, from the first map that has one.
        let mut samplers: Vec<Option<Sampler>> = vec![None; objects.len()];
        for slot in slots.into_iter().filter_map(|(slot, wanted)| wanted.then_some(slot)) {
            let mut attached = false;
            for ((object, source), sampler) in objects.iter_mut().zip(sources).zip(&mut samplers) {
                let Some(texture) = source.as_ref().and_then(|s| slot.named(s)) else { continue };
                if slot.map(&mut object.maps).is_some() {
                    continue;
                }
                if object.mesh.tex_coord_triangles().is_none() {
                    warn(&unmapped(texture));
                    continue;
                }
                *slot.map(&mut object.maps) = Some(self.load(texture, slot, keys)?);
                attached = true;
                if let Some(file) = texture.sampler {
                    note_sampler(sampler, file, texture);
                }
            }
            if attached {
                objects.iter_mut().for_each(|object| give_neutral(object, slot));
            }
        }
        for (object, sampler) in objects.iter_mut().zip(samplers) {
            if let Some(file) = sampler {
                let filter = keys.filter.unwrap_or(file.filter);
                object.maps.sampler = Sampler { filter, wrap: keys.wrap.unwrap_or(file.wrap) };
            }
        }
        Ok(())
    }

    /// The texture `texture` names, decoded for `slot`.
    fn load(&mut self, texture: &TextureRef, slot: Slot, keys: MapKeys) -> Result<Arc<Texture>, Error> {
        let encoding = match slot {
            Slot::Diffuse => keys.encoding.unwrap_or(texture.encoding),
            Slot::Normal => texture.encoding,
        };
        let key = key(texture, encoding);
        if let Some(loaded) = key.as_ref().and_then(|k| self.loaded.get(k)) {
            return Ok(Arc::clone(loaded));
        }
        for note in &texture.notes {
            warn(note);
        }
        let decoded = match &texture.source {
            TextureSource::File(path) => read_image(path)
                .and_then(|bytes| decode_scaled(&bytes, encoding, texture.factor, self.memory_limit))
                .map_err(|reason| error(&texture.origin, None, reason)),
            TextureSource::Bytes { data, mime_type } => {
                decode_scaled(data, encoding, texture.factor, self.memory_limit)
                    .map_err(|reason| error(&texture.origin, mime_type.as_deref(), reason))
            }
        };
        let decoded = Arc::new(decoded?);
        if let Some(key) = key {
            self.loaded.insert(key, Arc::clone(&decoded));
        }
        Ok(decoded)
    }
}

/// Records the sampler `file` that `texture` asks for as its object's, warning when the
/// object's first map (the base colour) asked for another: an object has one sampler.
fn note_sampler(sampler: &mut Option<Sampler>, file: Sampler, texture: &TextureRef) {
    match *sampler {
        None => *sampler = Some(file),
        Some(first) if first != file => warn(&format!(
            "{}: its sampler differs from the base colour texture's, which zpipe uses for both",
            describe(&texture.origin)
        )),
        Some(_) => {}
    }
}

/// Gives `object` the neutral map of `slot` if it has none, and texture coordinates (all 0,
/// since a 1 × 1 texture reads the same everywhere) if its mesh has none.
fn give_neutral(object: &mut Object, slot: Slot) {
    if slot.map(&mut object.maps).is_some() {
        return;
    }
    *slot.map(&mut object.maps) = Some(slot.neutral(object));
    if object.mesh.tex_coord_triangles().is_none() {
        object.mesh = Arc::new(with_zero_tex_coords(&object.mesh));
    }
}

fn with_zero_tex_coords(mesh: &Mesh) -> Mesh {
    let triangles = vec![[0; 3]; mesh.triangles().len()];
    mesh.clone().with_tex_coords(vec![Vec2::ZERO], triangles).expect("index 0 of one coordinate is valid")
}

/// The cache key of `texture` decoded as `encoding`: the canonical image file, or the glTF
/// file and image index; `None` (not cached) for bytes of unknown origin.
fn key(texture: &TextureRef, encoding: Encoding) -> Option<Key> {
    let canonical = |path: &Path| std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned());
    let (image, index) = match (&texture.source, &texture.origin) {
        (TextureSource::File(path), _) => (canonical(path), None),
        (TextureSource::Bytes { .. }, TextureOrigin::Gltf { file, image, .. }) => (canonical(file), Some(*image)),
        (TextureSource::Bytes { .. }, TextureOrigin::Mtl { .. }) => return None,
    };
    Some(Key { image, index, srgb: encoding == Encoding::Srgb, factor: texture.factor.to_array().map(f32::to_bits) })
}

/// The bytes of an image file, or why there are none.
fn read_image(path: &Path) -> Result<Vec<u8>, String> {
    if !path.exists() {
        let resolved = normalize(&std::path::absolute(path).unwrap_or_else(|_| path.to_owned()));
        return Err(format!("no such file (resolved to {})", resolved.display()));
    }
    if path.is_dir() {
        return Err(format!("{} is a directory, not an image", path.display()));
    }
    std::fs::read(path).map_err(|e| e.to_string())
}

/// Where a texture is named, for a warning.
fn describe(origin: &TextureOrigin) -> String {
    match origin {
        TextureOrigin::Mtl { library, line, keyword, name } => {
            format!("{}:{line}: {keyword} {name:?}", library.display())
        }
        TextureOrigin::Gltf { file, texture, image } => {
            format!("{}: texture {texture} (image {image})", file.display())
        }
    }
}

/// The error for a texture that cannot be used, where it is named; a glTF image embedded as
/// bytes is shown with its MIME type.
fn error(origin: &TextureOrigin, mime_type: Option<&str>, reason: String) -> Error {
    match origin {
        TextureOrigin::Mtl { library, line, keyword, name } => {
            Error::Syntax { file: library.clone(), line: *line, message: format!("{keyword} {name:?}: {reason}") }
        }
        TextureOrigin::Gltf { file, image, .. } => {
            let mime = mime_type.map_or_else(String::new, |mime| format!(" ({mime})"));
            Error::Texture { file: file.clone(), message: format!("image {image}{mime}: {reason}") }
        }
    }
}

#[cfg(test)]
mod tests;
