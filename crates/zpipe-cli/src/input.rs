//! Turning the command line's input and flags into a scene.

use std::path::Path;
use std::sync::Arc;

use glam::DVec3;
use zpipe::{CullMode, Frequency, Object, Scene, ShaderKind, Transform, Visibility};
use zpipe_io::{Error, default_scene, load_mesh_within, load_scene_within};

use crate::args::RenderArgs;

/// A mesh given on the command line is scaled so that its bounding box's half-diagonal is
/// this long: a sphere of radius 3 seen from the default camera (distance 10, 45°) fills
/// about three quarters of the image height.
const FIT_RADIUS: f64 = 3.0;

/// The scene the arguments describe, with the flags' overrides applied; a mesh file that
/// alone would exceed `--memory-limit` is refused before it is loaded.
pub fn scene(args: &RenderArgs) -> Result<Scene, Error> {
    let mut scene = match &args.input {
        None => default_scene(),
        Some(path) if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("toml")) => {
            load_scene_within(path, args.memory_limit)?
        }
        Some(mesh) => fitted_mesh_scene(mesh, args.memory_limit)?,
    };
    apply_overrides(&mut scene, args);
    if args.input.is_none() && scene.render.shader.is_textured() {
        // Decoding the cow's textures costs more than a frame, so only shaders that map them do.
        scene.objects[0].maps = zpipe_io::meshes::default_scene_maps()?;
    }
    Ok(scene)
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

fn apply_overrides(scene: &mut Scene, args: &RenderArgs) {
    if let Some(w) = args.width {
        scene.image.width = w;
    }
    if let Some(h) = args.height {
        scene.image.height = h;
    }
    let render = &mut scene.render;
    render.shader = pick(&args.shader, ShaderKind::from_name, render.shader);
    render.frequency = pick(&args.frequency, Frequency::from_name, render.frequency);
    render.visibility = pick(&args.visibility, Visibility::from_name, render.visibility);
    render.cull = pick(&args.cull, CullMode::from_name, render.cull);
}

/// The value a flag names, or `current` without the flag (clap has checked the name).
fn pick<T>(flag: &Option<String>, from_name: fn(&str) -> Option<T>, current: T) -> T {
    flag.as_deref().and_then(from_name).unwrap_or(current)
}
