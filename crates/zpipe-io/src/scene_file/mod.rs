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

use glam::{DVec3, Vec3};
use toml::Value;
use zpipe::samples::SAMPLE_COUNTS;
use zpipe::{
    Animation, Antialias, Camera, CameraError, CullMode, DirectionalLight, Encoding, Frequency, ImageSettings, Light,
    Lighting, Material, Mesh, NormalsMode, Object, Orbit, PointLight, RenderSettings, Rotation, Scene, ShaderKind,
    Transform, Visibility,
};

use self::fields::{Context, Field, Range, Section, show_vec};
use self::maps::{MapSpecs, TextureLoader, check_shader_maps, map_specs};
use crate::mesh_maps::{MeshMaps, Wanted};
use crate::meshes::{BUILTIN_MESHES, BUILTIN_PREFIX, load_parts_within};
use crate::{Error, MaterialSource};

mod fields;
mod maps;

type Result<T> = std::result::Result<T, Error>;

const TOP_KEYS: &[&str] = &["image", "camera", "render", "light", "object", "animation"];
const IMAGE_KEYS: &[&str] = &["width", "height", "samples", "background"];
const CAMERA_KEYS: &[&str] = &["eye", "target", "up", "fov_y", "near", "far"];
const RENDER_KEYS: &[&str] = &[
    "visibility",
    "shader",
    "frequency",
    "cull",
    "lighting",
    "ambient",
    "ambient_per_light",
    "output",
    "antialias",
    "wireframe",
    "wireframe_color",
];
const LIGHT_KEYS: &[&str] = &["type", "position", "direction", "intensity"];
/// The `type` of a `[[light]]`.
const LIGHT_TYPES: &[(&str, LightType)] = &[("point", LightType::Point), ("directional", LightType::Directional)];
const OBJECT_KEYS: &[&str] = &["mesh", "scale", "rotate", "translate", "normals", "material"];
const ROTATE_KEYS: &[&str] = &["axis", "degrees"];
const MATERIAL_KEYS: &[&str] =
    &["ka", "kd", "ks", "shininess", "texture", "height_map", "normal_map", "filter", "wrap", "texture_encoding"];
const ANIMATION_KEYS: &[&str] = &["axis", "orbit", "angle", "frames", "fps"];

/// The largest image side, the pipeline's limit.
const MAX_SIZE: u32 = zpipe::fixed::MAX_IMAGE_SIZE;
/// The most lights a scene may have. Every light costs every shaded pixel a few dozen
/// operations, so this is far more than a useful scene has; the llvmpipe reference renderer
/// takes at most 16.
pub const MAX_LIGHTS: usize = 256;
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

fn image(s: &Section, d: ImageSettings) -> Result<ImageSettings> {
    let size = |f: &Field| {
        let i = f.integer()?;
        let size = u32::try_from(i).ok().filter(|n| (1..=MAX_SIZE).contains(n));
        size.ok_or_else(|| f.error(format!("expected an integer in 1..={MAX_SIZE}, got {i}")))
    };
    let samples = |f: &Field| {
        let n = f.integer()?;
        let count = u32::try_from(n).ok().filter(|n| SAMPLE_COUNTS.contains(n));
        count.ok_or_else(|| f.error(format!("must be 1, 2, 4, 8 or 16, got {n}")))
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
    let render = RenderSettings {
        visibility: s.read("visibility", d.visibility, |f| f.choice(Visibility::NAMES))?,
        shader: s.read("shader", d.shader, |f| f.choice(ShaderKind::NAMES))?,
        frequency: s.read("frequency", d.frequency, |f| f.choice(Frequency::NAMES))?,
        cull: s.read("cull", d.cull, |f| f.choice(CullMode::NAMES))?,
        lighting: s.read("lighting", d.lighting, |f| f.choice(Lighting::NAMES))?,
        ambient: s.read("ambient", d.ambient, |f| f.vec3_f32(Range::NonNegative))?,
        ambient_per_light: s.read("ambient_per_light", d.ambient_per_light, Field::boolean)?,
        output: s.read("output", d.output, |f| f.choice(Encoding::NAMES))?,
        antialias: s.read("antialias", d.antialias, |f| f.choice(Antialias::NAMES))?,
        wireframe: s.read("wireframe", d.wireframe, Field::boolean)?,
        wireframe_color: s.read("wireframe_color", d.wireframe_color, |f| f.vec3_f32(Range::Unit))?,
    };
    if render.wireframe && render.shader == ShaderKind::Wireframe {
        let problem = "the overlay draws on a shaded surface, and shader \"wireframe\" draws only edges";
        return Err(s.cx.error(s.key_path("wireframe"), problem));
    }
    Ok(render)
}

/// The `[[light]]` tables, `None` without a `light` key (so the defaults stay).
fn lights(top: &Section) -> Result<Option<Vec<Light>>> {
    let Some(tables) = top.tables("light", LIGHT_KEYS, MAX_LIGHTS)? else { return Ok(None) };
    tables.iter().map(light).collect::<Result<_>>().map(Some)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum LightType {
    Point,
    Directional,
}

/// One `[[light]]`. Each key defaults separately: a point light to the first GAMES101 light,
/// a directional light to [`DEFAULT_DIRECTIONAL`].
fn light(s: &Section) -> Result<Light> {
    let kind = s.read("type", LightType::Point, |f| f.choice(LIGHT_TYPES))?;
    let (wrong, name) = match kind {
        LightType::Point => ("direction", "point"),
        LightType::Directional => ("position", "directional"),
    };
    if s.field(wrong).is_some() {
        return Err(s.cx.error(s.key_path(wrong), format!("a {name} light has no {wrong}")));
    }
    Ok(match kind {
        LightType::Point => {
            let d = PointLight::GAMES101[0];
            Light::Point(PointLight {
                position: s.read("position", d.position, |f| f.vec3_f32(Range::Any))?,
                intensity: s.read("intensity", d.intensity, |f| f.vec3_f32(Range::NonNegative))?,
            })
        }
        LightType::Directional => {
            let d = DEFAULT_DIRECTIONAL;
            Light::Directional(DirectionalLight {
                direction: s.read("direction", d.direction, |f| f.direction())?,
                intensity: s.read("intensity", d.intensity, |f| f.vec3_f32(Range::NonNegative))?,
            })
        }
    })
}

/// A directional light's defaults: white, shining straight down.
const DEFAULT_DIRECTIONAL: DirectionalLight = DirectionalLight { direction: Vec3::NEG_Y, intensity: Vec3::ONE };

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

/// A rotation axis, normalised; `try_normalize` also refuses axes so short that their length
/// underflows.
fn axis(f: &Field) -> Result<DVec3> {
    let axis = f.vec3(Range::Any)?;
    axis.try_normalize().ok_or_else(|| f.error(format!("expected a non-zero axis, got {}", show_vec(axis))))
}

fn rotation(s: &Section) -> Result<Rotation> {
    let d = Rotation::NONE;
    Ok(Rotation {
        axis: s.read("axis", d.axis, |f| f.unit_vector("axis"))?,
        degrees: s.read("degrees", d.degrees, |f| f.number(Range::Any))?,
    })
}

fn animation(s: &Section, d: Animation) -> Result<Animation> {
    let count = |max: u32| {
        move |f: &Field| {
            let i = f.integer()?;
            let n = u32::try_from(i).ok().filter(|n| (1..=max).contains(n));
            n.ok_or_else(|| f.error(format!("expected an integer in 1..={max}, got {i}")))
        }
    };
    Ok(Animation {
        axis: s.read("axis", d.axis, axis)?,
        orbit: s.read("orbit", d.orbit, |f| f.choice(Orbit::NAMES))?,
        degrees: s.read("angle", d.degrees, |f| f.number(Range::Any))?,
        frames: s.read("frames", d.frames, count(Animation::MAX_FRAMES))?,
        fps: s.read("fps", d.fps, count(Animation::MAX_FPS))?,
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
struct Loaders<'a> {
    scene_maps: TextureLoader<'a>,
    mesh_maps: MeshMaps,
    /// The mesh files' maps to decode.
    wanted: Wanted,
}

/// Loads each mesh once and gives the objects that name it the same `Arc`s. An object whose
/// mesh file has several materials becomes one object per material, with the same transform
/// and texture maps: the scene's keys, then the maps the mesh file names for that material.
fn load_meshes(specs: Vec<ObjectSpec>, base_dir: &Path, memory_limit: u64, loaders: &mut Loaders) -> Result<Loaded> {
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
struct Loaded {
    objects: Vec<Object>,
    sources: Vec<Option<MaterialSource>>,
    entries: Vec<usize>,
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
