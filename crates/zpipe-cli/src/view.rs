//! `zpipe view`: load the input as `zpipe render` does, then hand it to the viewer crate.

use zpipe_view::source::Source;

use crate::args::ViewArgs;
use crate::input;

/// Shows what `args` describe until the window closes; the error is the one line to print.
pub fn run(args: &ViewArgs) -> Result<(), String> {
    let textures = input::Textures::All;
    let mut scene = input::load(args.input.as_deref(), args.memory_limit, textures).map_err(|e| e.to_string())?;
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
    let meshes = per_object(source.mesh_names()?, &source, scene.objects.len(), args.memory_limit)?;
    let options = zpipe_view::Options { screenshot: args.screenshot.clone(), scene_file: args.save_scene.clone() };
    zpipe_view::run(scene, meshes, &options).map_err(|e| e.to_string())
}

/// One mesh name per object of the scene: a mesh file with several materials (or glTF
/// primitives) is several objects, the first named by the file and the others by an empty
/// name, so that a saved scene names the file once ([`zpipe_view::save::scene_toml`]).
fn per_object(
    names: Vec<String>,
    source: &Source<'_>,
    objects: usize,
    memory_limit: u64,
) -> Result<Vec<String>, String> {
    if names.len() == objects {
        return Ok(names);
    }
    match *source {
        Source::SceneFile(path) => {
            let loaded = zpipe_io::load_scene_with_sources(path, memory_limit).map_err(|e| e.to_string())?;
            let first = |i: usize| i == 0 || loaded.entries[i - 1] != loaded.entries[i];
            let name = |(i, &entry): (usize, &usize)| if first(i) { names[entry].clone() } else { String::new() };
            Ok(loaded.entries.iter().enumerate().map(name).collect())
        }
        _ => Ok((0..objects).map(|i| if i == 0 { names[0].clone() } else { String::new() }).collect()),
    }
}
