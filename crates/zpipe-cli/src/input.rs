//! Turning the command line's input and flags into a scene.

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;
use zpipe::fixed::MAX_IMAGE_SIZE;
use zpipe::{
    Antialias, CullMode, Encoding, Frequency, Light, Material, Object, PointLight, Scene, ShaderKind, Transform,
    Visibility,
};
use zpipe_io::mesh_maps::{MapKeys, MeshMaps, Wanted, textured_shader, warn_unmapped};
use zpipe_io::{Error, LoadOptions, LoadedScene, MeshPart, default_scene, is_gltf, load_parts_within, load_scene_with};

use crate::args::SceneArgs;

/// A mesh given on the command line is scaled so that its bounding box's half-diagonal is
/// this long: a sphere of radius 3 seen from the default camera (distance 10, 45°) fills
/// about three quarters of the image height.
const FIT_RADIUS: f64 = 3.0;

/// The scene the arguments describe, with the flags' overrides applied; a mesh file that
/// alone would exceed `--memory-limit` is refused before it is loaded.
pub fn scene(args: &SceneArgs) -> Result<Scene, Error> {
    scene_or(args, || Ok(default_scene()))
}

/// [`scene`], with `default` the scene without an input.
pub fn scene_or(args: &SceneArgs, default: impl FnOnce() -> Result<Scene, Error>) -> Result<Scene, Error> {
    let shader = args.shader.as_deref().and_then(ShaderKind::from_name);
    let mut scene = match &args.input {
        None => default()?,
        Some(input) => load(Some(input), args.memory_limit, Textures::ForShader(shader))?,
    };
    // A glTF camera's aspect ratio (the image's, as loaded) decides the width from --height.
    if let (Some(path), Some(height), None) = (&args.input, args.height, args.width)
        && is_gltf(path)
    {
        let aspect = f64::from(scene.image.width) / f64::from(scene.image.height);
        scene.image.width = ((f64::from(height) * aspect).round() as u32).clamp(1, MAX_IMAGE_SIZE);
    }
    apply_overrides(&mut scene, args);
    if args.input.is_none() && scene.render.shader.is_textured() {
        // Decoding the cow's textures costs more than a frame, so only shaders that map them do.
        scene.objects[0].maps = zpipe_io::meshes::default_scene_maps()?;
    }
    Ok(scene)
}

/// Which of the textures that the input's mesh files name are decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Textures {
    /// Those the shader maps: this one (`--shader`), else the scene file's, else, for a mesh
    /// given alone, the one that shows its textures ([`textured_shader`]).
    ForShader(Option<ShaderKind>),
    /// All of them (the viewer's keys switch shaders); the shader as for `ForShader(None)`.
    All,
}

/// The scene a command line input names: the default scene, a scene file, a glTF file (with
/// its camera and lights, if it has them), or a mesh fitted to the default camera.
pub fn load(input: Option<&Path>, memory_limit: u64, textures: Textures) -> Result<Scene, Error> {
    match input {
        None => Ok(default_scene()),
        Some(path) if is_scene_file(path) => load_scene_file(path, memory_limit, textures).map(|loaded| loaded.scene),
        Some(path) if is_gltf(path) => gltf_scene(path, memory_limit, textures),
        Some(mesh) => fitted_mesh_scene(mesh, memory_limit, textures),
    }
}

/// A scene file, with the `[[object]]` each of its objects comes from, decoding the textures
/// `textures` asks for.
pub fn load_scene_file(path: &Path, memory_limit: u64, textures: Textures) -> Result<LoadedScene, Error> {
    let (shader, all_textures) = match textures {
        Textures::ForShader(shader) => (shader, false),
        Textures::All => (None, true),
    };
    load_scene_with(path, LoadOptions { memory_limit, shader, all_textures })
}

/// Whether an input is read as a scene file (by its `.toml` extension).
pub fn is_scene_file(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// The default camera, lights and material, looking at `mesh` (every part of it, each with
/// its file's material) centred and scaled to fit.
fn fitted_mesh_scene(mesh: &Path, memory_limit: u64, textures: Textures) -> Result<Scene, Error> {
    let parts = load_parts_within(&mesh.to_string_lossy(), Path::new(""), memory_limit)?;
    let fit = Fit::of(&parts);
    let (objects, shader) = model(parts, fit.transform(), memory_limit, textures)?;
    let mut scene = Scene::new(objects);
    scene.render.shader = shader;
    Ok(scene)
}

/// A glTF file as it says: with its camera (the image width following its aspect ratio), or
/// fitted like any mesh without one; with its lights, or the default lights placed as they
/// would be around a fitted mesh.
fn gltf_scene(path: &Path, memory_limit: u64, textures: Textures) -> Result<Scene, Error> {
    let gltf = zpipe_io::gltf::load(path)?;
    let fit = Fit::of(&gltf.parts);
    let transform = if gltf.camera.is_some() { Transform::default() } else { fit.transform() };
    let (objects, shader) = model(gltf.parts, transform, memory_limit, textures)?;
    let mut scene = Scene::new(objects);
    scene.render.shader = shader;
    if let Some(camera) = gltf.camera {
        scene.camera = camera.camera;
        if let Some(aspect) = camera.aspect_ratio {
            scene.image.width = ((f64::from(scene.image.height) * aspect).round() as u32).clamp(1, MAX_IMAGE_SIZE);
        }
        // The default lights, where they would be relative to the fitted mesh.
        scene.lights = scene.lights.iter().map(|light| fit.unfit(*light)).collect();
    }
    if !gltf.lights.is_empty() {
        scene.lights = gltf.lights;
    }
    Ok(scene)
}

/// One object per part, all with `transform`, each with its file's material (or the
/// default) and the textures its file names that `textures` asks for; and the shader: the
/// flag's, else the one that shows the model's textures, else the default.
fn model(
    parts: Vec<MeshPart>,
    transform: Transform,
    memory_limit: u64,
    textures: Textures,
) -> Result<(Vec<Object>, ShaderKind), Error> {
    let shader = match textures {
        Textures::ForShader(Some(shader)) => shader,
        _ => textured_shader(&parts).unwrap_or_else(|| {
            warn_unmapped(&parts);
            ShaderKind::default()
        }),
    };
    let wanted = if textures == Textures::All { Wanted::ALL } else { Wanted::for_shader(shader) };
    let sources: Vec<_> = parts.iter().map(|part| part.material.clone()).collect();
    let object = |part: MeshPart| Object {
        transform,
        material: part.material.map_or_else(Material::default, |m| m.material),
        ..Object::new(Arc::new(part.mesh))
    };
    let mut objects: Vec<Object> = parts.into_iter().map(object).collect();
    MeshMaps::new(memory_limit).attach(&mut objects, &sources, wanted, MapKeys::default())?;
    Ok((objects, shader))
}

/// How a mesh is centred and scaled to fit the default camera's view.
struct Fit {
    centre: DVec3,
    scale: f64,
}

impl Fit {
    /// The fit of the bounding box of every part.
    fn of(parts: &[MeshPart]) -> Self {
        let (mut min, mut max) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
        for part in parts {
            let (lo, hi) = part.mesh.bounds();
            (min, max) = (min.min(lo.as_dvec3()), max.max(hi.as_dvec3()));
        }
        let (centre, half_diagonal) = ((min + max) * 0.5, (max - min).length() * 0.5);
        let scale = if half_diagonal > 0.0 { FIT_RADIUS / half_diagonal } else { 1.0 };
        Self { centre, scale }
    }

    /// The model transform that centres and scales.
    fn transform(&self) -> Transform {
        Transform { scale: DVec3::splat(self.scale), translation: -self.centre * self.scale, ..Transform::default() }
    }

    /// A light meant for the fitted mesh, moved to light the mesh where it is: positions
    /// mapped back, intensities scaled with the square of the distances.
    fn unfit(&self, light: Light) -> Light {
        match light {
            Light::Point(p) => Light::Point(PointLight {
                position: (p.position.as_dvec3() / self.scale + self.centre).as_vec3(),
                intensity: p.intensity / (self.scale * self.scale) as f32,
            }),
            directional => directional,
        }
    }
}

fn apply_overrides(scene: &mut Scene, args: &SceneArgs) {
    if let Some(w) = args.width {
        scene.image.width = w;
    }
    if let Some(h) = args.height {
        scene.image.height = h;
    }
    if let Some(samples) = args.samples.as_deref().and_then(|s| s.parse().ok()) {
        scene.image.samples = samples;
    }
    let render = &mut scene.render;
    render.shader = pick(&args.shader, ShaderKind::from_name, render.shader);
    render.frequency = pick(&args.frequency, Frequency::from_name, render.frequency);
    render.visibility = pick(&args.visibility, Visibility::from_name, render.visibility);
    render.cull = pick(&args.cull, CullMode::from_name, render.cull);
    render.antialias = pick(&args.antialias, Antialias::from_name, render.antialias);
    render.output = pick(&args.encoding, Encoding::from_name, render.output);
    render.wireframe |= args.wireframe;
}

/// The value a flag names, or `current` without the flag (clap has checked the name).
fn pick<T>(flag: &Option<String>, from_name: fn(&str) -> Option<T>, current: T) -> T {
    flag.as_deref().and_then(from_name).unwrap_or(current)
}
