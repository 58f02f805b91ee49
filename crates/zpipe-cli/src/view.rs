//! `zpipe view`: load the input as `zpipe render` does, then hand it to the viewer crate.

use zpipe_view::source::Source;

use crate::args::ViewArgs;
use crate::input;

/// Shows what `args` describe until the window closes; the error is the one line to print.
pub fn run(args: &ViewArgs) -> Result<(), String> {
    let mut scene = input::load(args.input.as_deref(), args.memory_limit).map_err(|e| e.to_string())?;
    if let Some(w) = args.width {
        scene.image.width = w;
    }
    if let Some(h) = args.height {
        scene.image.height = h;
    }
    let source = match args.input.as_deref() {
        None => Source::Default,
        Some(path) if input::is_scene_file(path) => Source::SceneFile(path),
        Some(mesh) => Source::Mesh(mesh),
    };
    let meshes = source.mesh_names()?;
    let options = zpipe_view::Options { screenshot: args.screenshot.clone(), scene_file: args.save_scene.clone() };
    zpipe_view::run(scene, meshes, &options).map_err(|e| e.to_string())
}
