//! `zpipe view`: load the input as `zpipe render` does, then hand it to the viewer crate.

use zpipe_view::source::Source;

use crate::args::ViewArgs;
use crate::input;

/// Shows what `args` describe until the window closes; the error is the one line to print.
pub fn run(args: &ViewArgs) -> Result<(), String> {
    let source = match args.input.as_deref() {
        None => Source::Default,
        Some(path) if input::is_scene_file(path) => Source::SceneFile(path),
        Some(mesh) => Source::Mesh(mesh),
    };
    // A scene file is read once, with the `[[object]]` each object comes from.
    // Every texture: the viewer's keys switch shaders.
    let (textures, limit) = (input::Textures::All, args.memory_limit);
    let (mut scene, entries) = match source {
        Source::SceneFile(path) => {
            let loaded = input::load_scene_file(path, limit, textures).map_err(|e| e.to_string())?;
            (loaded.scene, Some(loaded.entries))
        }
        _ => (input::load(args.input.as_deref(), limit, textures).map_err(|e| e.to_string())?, None),
    };
    if let Some(w) = args.width {
        scene.image.width = w;
    }
    if let Some(h) = args.height {
        scene.image.height = h;
    }
    let meshes = per_object(source.mesh_names()?, entries.as_deref(), scene.objects.len());
    let options = zpipe_view::Options { screenshot: args.screenshot.clone(), scene_file: args.save_scene.clone() };
    zpipe_view::run(scene, meshes, &options).map_err(|e| e.to_string())
}

/// One mesh name per object of the scene: a mesh file with several materials (or glTF
/// primitives) is several objects, the first named by the file and the others by an empty
/// name, so that a saved scene names the file once ([`zpipe_view::save::scene_toml`]).
/// `entries` says which of a scene file's `[[object]]`s (and `names`) each object comes from;
/// without it, all come from the one mesh.
fn per_object(names: Vec<String>, entries: Option<&[usize]>, objects: usize) -> Vec<String> {
    if names.len() == objects {
        return names;
    }
    match entries {
        Some(entries) => {
            let first = |i: usize| i == 0 || entries[i - 1] != entries[i];
            let name = |(i, &entry): (usize, &usize)| if first(i) { names[entry].clone() } else { String::new() };
            entries.iter().enumerate().map(name).collect()
        }
        None => (0..objects).map(|i| if i == 0 { names[0].clone() } else { String::new() }).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mesh_of_several_objects_is_named_by_its_first() {
        let names = || vec!["cow.obj".to_owned(), "two.obj".to_owned()];
        let named = per_object(names(), Some(&[0, 0, 1, 1, 1]), 5);
        assert_eq!(named, ["cow.obj", "", "two.obj", "", ""]);
        assert_eq!(per_object(names(), Some(&[0, 1]), 2), names(), "one object each");
        assert_eq!(per_object(vec!["model.glb".to_owned()], None, 3), ["model.glb", "", ""]);
    }
}
