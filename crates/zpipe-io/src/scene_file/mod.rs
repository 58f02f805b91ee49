//! Scene files: one TOML file describes one image (the format of the reference renderer's
//! `--scene`, plus `builtin:NAME` meshes), read into a [`zpipe::Scene`].
//!
//! Every value is checked before any mesh is loaded. A missing key keeps the value of
//! [`Scene::new`]; anything else that is not exactly right is an [`Error::Scene`] naming the
//! key and saying what was expected and what was found, e.g.
//! `scene.toml: [camera].fov_y: expected a number in (0, 180), got 200`.

use std::collections::HashMap;
use std::collections::hash_map::Entry;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use glam::DVec3;
use toml::Value;
use zpipe::{
    Camera, CameraError, CullMode, Encoding, Frequency, ImageSettings, Lighting, Material, Mesh, NormalsMode, Object,
    PointLight, RenderSettings, Rotation, Scene, ShaderKind, Transform, Visibility,
};

use self::fields::{Context, Field, Range, Section, show_vec};
use self::maps::{MapSpecs, TextureLoader, check_shader_maps, map_specs};
use crate::Error;
use crate::meshes::{BUILTIN_MESHES, BUILTIN_PREFIX, load_mesh_within};

mod fields;
mod maps;

type Result<T> = std::result::Result<T, Error>;

const TOP_KEYS: &[&str] = &["image", "camera", "render", "light", "object"];
const IMAGE_KEYS: &[&str] = &["width", "height", "samples", "background"];
const CAMERA_KEYS: &[&str] = &["eye", "target", "up", "fov_y", "near", "far"];
const RENDER_KEYS: &[&str] =
    &["visibility", "shader", "frequency", "cull", "lighting", "ambient", "ambient_per_light", "output"];
const LIGHT_KEYS: &[&str] = &["position", "intensity"];
const OBJECT_KEYS: &[&str] = &["mesh", "scale", "rotate", "translate", "normals", "material"];
const ROTATE_KEYS: &[&str] = &["axis", "degrees"];
const MATERIAL_KEYS: &[&str] =
    &["ka", "kd", "ks", "shininess", "texture", "height_map", "normal_map", "filter", "wrap", "texture_encoding"];

/// The largest image side, the pipeline's limit.
const MAX_SIZE: u32 = zpipe::fixed::MAX_IMAGE_SIZE;
/// The most lights a scene may have, as in the reference.
const MAX_LIGHTS: usize = 16;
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
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse(&text, path, path.parent().unwrap_or(Path::new(".")), memory_limit)
}

/// The same for scene text already in memory; `file` names it in errors, `base_dir` resolves
/// mesh paths.
///
/// # Errors
/// [`Error::Syntax`] for invalid TOML, [`Error::Scene`] for a value that is missing, unknown,
/// of the wrong type or out of range, and whatever [`crate::load_mesh`] reports for a mesh.
pub fn parse_scene(text: &str, file: &Path, base_dir: &Path) -> Result<Scene> {
    parse(text, file, base_dir, u64::MAX)
}

/// [`parse_scene`] with a memory limit for its mesh files.
fn parse(text: &str, file: &Path, base_dir: &Path, memory_limit: u64) -> Result<Scene> {
    let doc = Value::Table(text.parse().map_err(|e| syntax_error(text, file, &e))?);
    let cx = Context { file, base_dir };
    let top = Field { cx: &cx, path: TOP.into(), value: &doc }.table(TOP_KEYS)?;

    let mut scene = Scene::new(Vec::new());
    scene.image = image(&top.section("image", IMAGE_KEYS)?, scene.image)?;
    scene.camera = camera(&top.section("camera", CAMERA_KEYS)?, scene.camera)?;
    scene.render = render(&top.section("render", RENDER_KEYS)?, scene.render)?;
    if let Some(lights) = lights(&top)? {
        scene.lights = lights;
    }
    let mut textures = TextureLoader::new(file, base_dir, memory_limit);
    scene.objects = load_meshes(objects(&top)?, base_dir, memory_limit, &mut textures)?;
    check_shader_maps(file, scene.render.shader, &scene.objects)?;
    Ok(scene)
}

/// A TOML syntax error at the line its span starts on, without toml's source excerpt.
fn syntax_error(text: &str, file: &Path, e: &toml::de::Error) -> Error {
    let start = e.span().map_or(0, |span| span.start);
    let line = 1 + text.bytes().take(start).filter(|&b| b == b'\n').count();
    let message = e.message().lines().next().unwrap_or("invalid TOML").to_owned();
    Error::Syntax { file: file.into(), line, message }
}

fn image(s: &Section, d: ImageSettings) -> Result<ImageSettings> {
    let size = |f: &Field| {
        let i = f.integer()?;
        let size = u32::try_from(i).ok().filter(|n| (1..=MAX_SIZE).contains(n));
        size.ok_or_else(|| f.error(format!("expected an integer in 1..={MAX_SIZE}, got {i}")))
    };
    let samples = |f: &Field| match f.integer()? {
        1 => Ok(1),
        n => Err(f.error(format!("must be 1 (multisampling is not implemented yet), got {n}"))),
    };
    Ok(ImageSettings {
        width: s.read("width", d.width, size)?,
        height: s.read("height", d.height, size)?,
        samples: s.read("samples", d.samples, samples)?,
        background: s.read("background", d.background, |f| f.vec3_f32(Range::Unit))?,
    })
}

fn camera(s: &Section, d: Camera) -> Result<Camera> {
    let near = s.read("near", d.near, |f| f.number(Range::Positive))?;
    let camera = Camera {
        eye: s.read("eye", d.eye, |f| f.vec3(Range::Any))?,
        target: s.read("target", d.target, |f| f.vec3(Range::Any))?,
        up: s.read("up", d.up, |f| f.vec3(Range::Any))?,
        fov_y_degrees: s.read("fov_y", d.fov_y_degrees, |f| f.number(Range::FieldOfView))?,
        near,
        far: s.read("far", d.far, |f| f.number(Range::Above("near", near)))?,
    };
    // The per-key checks leave what involves several keys (and a default far behind an
    // explicit near) to the camera's own validation.
    camera.validate().map_err(|e| s.cx.error(s.path.as_str(), camera_problem(&camera, e)))?;
    Ok(camera)
}

fn camera_problem(camera: &Camera, e: CameraError) -> String {
    match e {
        CameraError::EyeIsTarget => format!("eye and target are the same point {}", show_vec(camera.eye)),
        CameraError::UpParallel => format!(
            "up {} is zero or parallel to the view direction target - eye = {}",
            show_vec(camera.up),
            show_vec(camera.target - camera.eye)
        ),
        other => other.to_string(),
    }
}

fn render(s: &Section, d: RenderSettings) -> Result<RenderSettings> {
    Ok(RenderSettings {
        visibility: s.read("visibility", d.visibility, |f| f.choice(Visibility::NAMES))?,
        shader: s.read("shader", d.shader, |f| f.choice(ShaderKind::NAMES))?,
        frequency: s.read("frequency", d.frequency, |f| f.choice(Frequency::NAMES))?,
        cull: s.read("cull", d.cull, |f| f.choice(CullMode::NAMES))?,
        lighting: s.read("lighting", d.lighting, |f| f.choice(Lighting::NAMES))?,
        ambient: s.read("ambient", d.ambient, |f| f.vec3_f32(Range::NonNegative))?,
        ambient_per_light: s.read("ambient_per_light", d.ambient_per_light, Field::boolean)?,
        output: s.read("output", d.output, |f| f.choice(Encoding::NAMES))?,
    })
}

/// The `[[light]]` tables, `None` without a `light` key (so the defaults stay).
fn lights(top: &Section) -> Result<Option<Vec<PointLight>>> {
    let Some(tables) = top.tables("light", LIGHT_KEYS, MAX_LIGHTS)? else { return Ok(None) };
    // Each key defaults separately, to the first GAMES101 light.
    let d = PointLight::GAMES101[0];
    let light = |s: &Section| {
        Ok(PointLight {
            position: s.read("position", d.position, |f| f.vec3_f32(Range::Any))?,
            intensity: s.read("intensity", d.intensity, |f| f.vec3_f32(Range::NonNegative))?,
        })
    };
    tables.iter().map(light).collect::<Result<_>>().map(Some)
}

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
struct ObjectSpec {
    mesh: MeshSource,
    transform: Transform,
    normals: NormalsMode,
    material: Material,
    maps: MapSpecs,
}

fn objects(top: &Section) -> Result<Vec<ObjectSpec>> {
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
    let axis = |f: &Field| {
        let axis = f.vec3(Range::Any)?;
        // `try_normalize` also refuses axes so short that their length underflows.
        axis.try_normalize().ok_or_else(|| f.error(format!("expected a non-zero axis, got {}", show_vec(axis))))
    };
    Ok(Rotation {
        axis: s.read("axis", d.axis, axis)?,
        degrees: s.read("degrees", d.degrees, |f| f.number(Range::Any))?,
    })
}

fn material(s: &Section) -> Result<Material> {
    let d = Material::default();
    Ok(Material {
        ka: s.read("ka", d.ka, |f| f.vec3_f32(Range::NonNegative))?,
        kd: s.read("kd", d.kd, |f| f.vec3_f32(Range::NonNegative))?,
        ks: s.read("ks", d.ks, |f| f.vec3_f32(Range::NonNegative))?,
        shininess: s.read("shininess", d.shininess, |f| f.number_f32(Range::Positive))?,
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
fn normalize(path: &Path) -> PathBuf {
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

/// Loads each mesh once and gives the objects that name it the same `Arc`.
fn load_meshes(
    specs: Vec<ObjectSpec>,
    base_dir: &Path,
    memory_limit: u64,
    textures: &mut TextureLoader,
) -> Result<Vec<Object>> {
    let mut loaded: HashMap<MeshKey, Arc<Mesh>> = HashMap::new();
    let object = |spec: ObjectSpec| {
        let mesh = match loaded.entry(spec.mesh.key) {
            Entry::Occupied(entry) => Arc::clone(entry.get()),
            Entry::Vacant(entry) => {
                Arc::clone(entry.insert(Arc::new(load_mesh_within(&spec.mesh.spec, base_dir, memory_limit)?)))
            }
        };
        let maps = textures.load(spec.maps, &mesh, &spec.mesh.spec)?;
        Ok(Object { mesh, transform: spec.transform, normals: spec.normals, material: spec.material, maps })
    };
    specs.into_iter().map(object).collect()
}

#[cfg(test)]
mod tests;
