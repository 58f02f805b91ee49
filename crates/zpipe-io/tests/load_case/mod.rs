//! What the `obj`, `scene` and `gltf` fuzz targets do with one input, shared by `tests/regression.rs`
//! and the fuzz targets (`fuzz/fuzz_targets/{obj,scene}.rs` include this file), so a saved
//! input runs through exactly the code that found it.
//!
//! Errors are fine; panics are not.

use std::path::{Path, PathBuf};

use zpipe::SceneRenderer;

/// The largest image (in pixels) a scene case is rendered at; larger ones are only parsed.
pub const MAX_RENDER_PIXELS: u32 = 64 * 64;

/// Parses `bytes` as an OBJ file; a mesh must have every triangle index in range, and an
/// error must format.
///
/// # Panics
/// If the loader panics or the mesh is inconsistent.
pub fn check_obj(bytes: &[u8]) {
    match zpipe_io::obj::parse(bytes, Path::new("fuzz.obj")) {
        Ok(mesh) => {
            let n = mesh.positions().len();
            assert!(mesh.triangles().iter().flatten().all(|&i| (i as usize) < n), "a triangle index is out of range");
        }
        Err(e) => drop(e.to_string()),
    }
}

/// Parses `bytes` as a glTF or GLB file in [`missing_dir`] (external buffers cannot load;
/// embedded and data-URI ones can); every part's triangles must index its positions, and an
/// error must format.
///
/// # Panics
/// If the loader panics or a mesh is inconsistent.
pub fn check_gltf(bytes: &[u8]) {
    match zpipe_io::gltf::parse(bytes, &missing_dir().join("fuzz.glb")) {
        Ok(scene) => {
            for part in &scene.parts {
                let n = part.mesh.positions().len();
                assert!(part.mesh.triangles().iter().flatten().all(|&i| (i as usize) < n), "an index is out of range");
            }
        }
        Err(e) => drop(e.to_string()),
    }
}

/// A folder that does not exist: scene cases cannot load mesh files, only `builtin:NAME`.
#[must_use]
pub fn missing_dir() -> PathBuf {
    std::env::temp_dir().join("zpipe-fuzz-no-such-folder")
}

/// Parses `text` as a scene file with meshes relative to [`missing_dir`]; when that succeeds
/// and the image has at most [`MAX_RENDER_PIXELS`], prepares it and renders one frame.
///
/// # Panics
/// If the loader or the renderer panics.
pub fn check_scene(text: &str) {
    let scene = match zpipe_io::scene_file::parse_scene(text, Path::new("fuzz.toml"), &missing_dir()) {
        Ok(scene) => scene,
        Err(e) => return drop(e.to_string()),
    };
    if scene.image.width * scene.image.height > MAX_RENDER_PIXELS {
        return;
    }
    match SceneRenderer::new(&scene) {
        Ok(mut renderer) => {
            renderer.render();
            let mut rgb = Vec::new();
            renderer.to_rgb8(&mut rgb);
            assert_eq!(rgb.len(), 3 * (scene.image.width * scene.image.height) as usize, "RGB8 output size");
        }
        Err(e) => drop(e.to_string()),
    }
}
