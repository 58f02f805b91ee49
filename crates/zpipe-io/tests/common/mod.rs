//! Helpers shared by the image tests: render a scene file, compare images, keep failures.

// Every test crate compiles this module but uses only some of its helpers.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use zpipe::SceneRenderer;

/// An 8-bit RGB image, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

/// The folder of this crate's test data.
pub fn data_dir(sub: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join(sub)
}

/// Renders the scene file at `path` exactly as `zpipe render` would, and returns the image
/// and the background colour as encoded in it.
pub fn render(path: &Path) -> (Image, [u8; 3]) {
    let scene = zpipe_io::load_scene(path).unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = SceneRenderer::new(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    (Image { width: scene.image.width, height: scene.image.height, rgb }, renderer.background_rgb8())
}

/// Reads a PNG.
pub fn read(path: &Path) -> Image {
    let (width, height, rgb) = zpipe_io::image::read_png(path).unwrap_or_else(|e| panic!("{e}"));
    Image { width, height, rgb }
}

/// Writes `image` under `target/tmp/<folder>/<name>.png` and returns the path, so that a
/// failing comparison can say where to look.
pub fn keep(folder: &str, name: &str, image: &Image) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(folder);
    std::fs::create_dir_all(&dir).expect("create the output folder");
    let path = dir.join(format!("{name}.png"));
    zpipe_io::image::write_png(&path, image.width, image.height, &image.rgb).expect("write the actual image");
    path
}

/// `dir/NAME.toml` rendered and compared with `dir/NAME.png` byte for byte — or, with
/// `ZPIPE_BLESS` set, written into it. A mismatch keeps the actual image under
/// `target/tmp/<kept>/` and fails saying how many pixels differ; returns the image.
pub fn golden(dir: &Path, name: &str, kept: &str) -> Image {
    let (actual, _) = render(&dir.join(format!("{name}.toml")));
    let expected_path = dir.join(format!("{name}.png"));
    if std::env::var_os("ZPIPE_BLESS").is_some() {
        zpipe_io::image::write_png(&expected_path, actual.width, actual.height, &actual.rgb).unwrap();
        return actual;
    }
    if !expected_path.exists() {
        panic!("{} is missing; bless it: ZPIPE_BLESS=1 cargo test --release --test {kept}", expected_path.display());
    }
    let expected = read(&expected_path);
    if actual != expected {
        let differing = actual.rgb.chunks_exact(3).zip(expected.rgb.chunks_exact(3)).filter(|(a, b)| a != b).count();
        let kept = keep(kept, &name.replace('/', "_"), &actual);
        panic!("{name}: {differing} pixels differ from {}; actual image: {}", expected_path.display(), kept.display());
    }
    actual
}

/// Fails if a `.toml` file in `tests/<folder>` is not among `tested`, so that a new scene
/// file cannot be forgotten.
pub fn assert_every_scene_is_tested(folder: &str, tested: &[&str]) {
    for entry in std::fs::read_dir(data_dir(folder)).expect("read the test data folder") {
        let path = entry.expect("a folder entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let stem = path.file_stem().unwrap_or_default().to_string_lossy().into_owned();
            assert!(tested.contains(&stem.as_str()), "{} has no test", path.display());
        }
    }
}
