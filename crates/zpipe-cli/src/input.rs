//! Turning the command line's input and flags into a scene.

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;
use zpipe::{Antialias, CullMode, Frequency, Object, Scene, ShaderKind, Transform, Visibility};
use zpipe_io::{Error, default_scene, load_mesh_within, load_scene_within};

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
    let mut scene = match &args.input {
        None => default()?,
        Some(input) => load(Some(input), args.memory_limit)?,
    };
    apply_overrides(&mut scene, args);
    Ok(scene)
}

/// The scene a command line input names: the default scene, a scene file, or a mesh fitted
/// to the default camera.
pub fn load(input: Option<&Path>, memory_limit: u64) -> Result<Scene, Error> {
    match input {
        None => Ok(default_scene()),
        Some(path) if is_scene_file(path) => load_scene_within(path, memory_limit),
        Some(mesh) => fitted_mesh_scene(mesh, memory_limit),
    }
}

/// Whether an input is read as a scene file (by its `.toml` extension).
pub fn is_scene_file(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"))
}

/// The default camera, lights and material, looking at `mesh` centred and scaled to fit.
fn fitted_mesh_scene(mesh: &Path, memory_limit: u64) -> Result<Scene, Error> {
    let mesh = load_mesh_within(&mesh.to_string_lossy(), Path::new(""), memory_limit)?;
    let (min, max) = mesh.bounds();
    let (centre, half_diagonal) = ((min + max).as_dvec3() * 0.5, (max - min).as_dvec3().length() * 0.5);
    let scale = if half_diagonal > 0.0 { FIT_RADIUS / half_diagonal } else { 1.0 };
    let object = Object {
        transform: Transform { scale: DVec3::splat(scale), translation: -centre * scale, ..Transform::default() },
        ..Object::new(Arc::new(mesh))
    };
    Ok(Scene::new(vec![object]))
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
}

/// The value a flag names, or `current` without the flag (clap has checked the name).
fn pick<T>(flag: &Option<String>, from_name: fn(&str) -> Option<T>, current: T) -> T {
    flag.as_deref().and_then(from_name).unwrap_or(current)
}
