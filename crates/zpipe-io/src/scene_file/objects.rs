//! The `[[object]]` tables and their meshes: each object's keys are checked first, then
//! every mesh is loaded once and shared by the objects that name it, with the scene's
//! material keys over the mesh file's and the textures of both attached.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use glam::{DVec3, Vec3};
use toml::Value;
use zpipe::{Material, Mesh, NormalsMode, Object, Rotation, Transform};

use super::Result;
use super::fields::{Field, Range, Section};
use super::maps::{MapSpecs, TextureLoader, map_specs};
use crate::MaterialSource;
use crate::mesh_maps::{MeshMaps, Wanted};
use crate::meshes::{BUILTIN_MESHES, BUILTIN_PREFIX, load_parts_within};

const OBJECT_KEYS: &[&str] = &["mesh", "scale", "rotate", "translate", "normals", "material"];
const ROTATE_KEYS: &[&str] = &["axis", "degrees"];
const MATERIAL_KEYS: &[&str] =
    &["ka", "kd", "ks", "shininess", "texture", "height_map", "normal_map", "filter", "wrap", "texture_encoding"];

/// Where an object's mesh comes from, and what makes two objects share it.
struct MeshSource {
    spec: String,
    key: MeshKey,
}

#[derive(Clone, PartialEq, Eq, Hash)]
enum MeshKey {
    Builtin(String),
    File(PathBuf),
}

/// An `[[object]]` checked, its mesh not loaded yet.
pub(super) struct ObjectSpec {
    mesh: MeshSource,
    transform: Transform,
    normals: NormalsMode,
    material: MaterialKeys,
    maps: MapSpecs,
}

/// The `[object.material]` keys a scene gives; each overrides the mesh file's value.
#[derive(Clone, Copy, Default)]
struct MaterialKeys {
    ka: Option<Vec3>,
    kd: Option<Vec3>,
    ks: Option<Vec3>,
    shininess: Option<f32>,
}

impl MaterialKeys {
    /// `base` (the mesh file's material, or the default) with the scene's keys over it.
    fn over(self, base: Material) -> Material {
        Material {
            ka: self.ka.unwrap_or(base.ka),
            kd: self.kd.unwrap_or(base.kd),
            ks: self.ks.unwrap_or(base.ks),
            shininess: self.shininess.unwrap_or(base.shininess),
        }
    }
}

pub(super) fn objects(top: &Section) -> Result<Vec<ObjectSpec>> {
    let tables = top.tables("object", OBJECT_KEYS, usize::MAX)?.unwrap_or_default();
    if tables.is_empty() {
        return Err(top.cx.error("[[object]]", "a scene needs at least one [[object]] with a mesh"));
    }
    tables.iter().map(object).collect()
}

fn object(s: &Section) -> Result<ObjectSpec> {
    let mesh = match s.field("mesh") {
        Some(field) => mesh_source(&field)?,
        None => {
            let message = "missing (every object names its mesh: an OBJ path or builtin:NAME)";
            return Err(s.cx.error(s.key_path("mesh"), message));
        }
    };
    let d = Transform::default();
    let transform = Transform {
        scale: s.read("scale", d.scale, scale)?,
        rotation: rotation(&s.section("rotate", ROTATE_KEYS)?)?,
        translation: s.read("translate", d.translation, |f| f.vec3(Range::Any))?,
    };
    Ok(ObjectSpec {
        mesh,
        transform,
        normals: s.read("normals", NormalsMode::Auto, |f| f.choice(NormalsMode::NAMES))?,
        material: material(&s.section("material", MATERIAL_KEYS)?)?,
        maps: map_specs(&s.section("material", MATERIAL_KEYS)?)?,
    })
}

/// A number for all three axes, or one per axis; zero would make the model matrix singular.
fn scale(f: &Field) -> Result<DVec3> {
    match f.value {
        Value::Array(_) => f.vec3(Range::NonZero),
        Value::Integer(_) | Value::Float(_) => f.number(Range::NonZero).map(DVec3::splat),
        _ => Err(f.type_error("a number or an array of 3 numbers")),
    }
}

fn rotation(s: &Section) -> Result<Rotation> {
    let d = Rotation::NONE;
    Ok(Rotation {
        axis: s.read("axis", d.axis, |f| f.unit_vector("axis"))?,
        degrees: s.read("degrees", d.degrees, |f| f.number(Range::Any))?,
    })
}

fn material(s: &Section) -> Result<MaterialKeys> {
    let color = |f: &Field| f.vec3_f32(Range::NonNegative).map(Some);
    Ok(MaterialKeys {
        ka: s.read("ka", None, color)?,
        kd: s.read("kd", None, color)?,
        ks: s.read("ks", None, color)?,
        shininess: s.read("shininess", None, |f| f.number_f32(Range::Positive).map(Some))?,
    })
}

/// A `builtin:NAME` that exists, or a path to a file (checked here, so that the error names
/// the object and where the path led).
fn mesh_source(f: &Field) -> Result<MeshSource> {
    let spec = match f.value {
        Value::String(spec) if !spec.is_empty() => spec.clone(),
        _ => return Err(f.type_error("a non-empty string (an OBJ path or builtin:NAME)")),
    };
    if let Some(name) = spec.strip_prefix(BUILTIN_PREFIX) {
        if !BUILTIN_MESHES.contains(&name) {
            let builtins = BUILTIN_MESHES.join(", ");
            return Err(f.error(format!("no such built-in mesh {spec:?} (built-ins: {builtins})")));
        }
        return Ok(MeshSource { key: MeshKey::Builtin(name.into()), spec });
    }
    let path = f.cx.base_dir.join(&spec);
    if path.is_file() {
        // The canonical path, so that different spellings of one file share its mesh.
        let key = MeshKey::File(std::fs::canonicalize(&path).unwrap_or(path));
        return Ok(MeshSource { spec, key });
    }
    let problem = if path.is_dir() {
        format!("{spec:?} is a directory, not an OBJ file")
    } else {
        format!("no such file {spec:?}")
    };
    let resolved = normalize(&std::path::absolute(&path).unwrap_or(path));
    let hint = "relative paths start at the scene file's folder";
    Err(f.error(format!("{problem} (resolved to {}; {hint})", resolved.display())))
}

/// `path` without `.` components and with `dir/..` pairs removed, without asking the file
/// system (the path may not exist).
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.components().next_back(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// What loads the textures of a scene's objects: its own keys', then its mesh files' maps.
pub(super) struct Loaders<'a> {
    pub(super) scene_maps: TextureLoader<'a>,
    pub(super) mesh_maps: MeshMaps,
    /// The mesh files' maps to decode.
    pub(super) wanted: Wanted,
}

/// Loads each mesh once and gives the objects that name it the same `Arc`s. An object whose
/// mesh file has several materials becomes one object per material, with the same transform
/// and texture maps: the scene's keys, then the maps the mesh file names for that material.
pub(super) fn load_meshes(
    specs: Vec<ObjectSpec>,
    base_dir: &Path,
    memory_limit: u64,
    loaders: &mut Loaders,
) -> Result<Loaded> {
    type Parts = Arc<Vec<(Arc<Mesh>, Option<MaterialSource>)>>;
    let mut loaded: HashMap<MeshKey, Parts> = HashMap::new();
    let mut result = Loaded::default();
    for (entry, spec) in specs.into_iter().enumerate() {
        let parts = match loaded.entry(spec.mesh.key) {
            Entry::Occupied(entry) => Arc::clone(entry.get()),
            Entry::Vacant(entry) => {
                let parts = load_parts_within(&spec.mesh.spec, base_dir, memory_limit)?;
                let parts = parts.into_iter().map(|p| (Arc::new(p.mesh), p.material)).collect();
                Arc::clone(entry.insert(Arc::new(parts)))
            }
        };
        let first = result.objects.len();
        for (mesh, source) in parts.iter() {
            let base = source.as_ref().map_or_else(Material::default, |s| s.material);
            let material = spec.material.over(base);
            let maps = loaders.scene_maps.load(spec.maps.clone(), mesh, &spec.mesh.spec)?;
            let object =
                Object { mesh: Arc::clone(mesh), transform: spec.transform, normals: spec.normals, material, maps };
            result.objects.push(object);
            result.sources.push(source.clone());
            result.entries.push(entry);
        }
        let (objects, sources) = (&mut result.objects[first..], &result.sources[first..]);
        loaders.mesh_maps.attach(objects, sources, loaders.wanted, spec.maps.keys())?;
    }
    Ok(result)
}

/// The objects of a scene and, for each, what its mesh file says about its surface.
#[derive(Default)]
pub(super) struct Loaded {
    pub(super) objects: Vec<Object>,
    pub(super) sources: Vec<Option<MaterialSource>>,
    pub(super) entries: Vec<usize>,
}
