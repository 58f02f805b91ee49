//! Exact goldens: every `tests/golden/NAME.toml` rendered by zpipe must give `NAME.png`
//! byte for byte. The images are zpipe's own output, checked by eye when blessed.
//!
//! A mismatch writes the actual image under `target/tmp/golden/` and names it. To accept new
//! output (after checking it), re-bless: `ZPIPE_BLESS=1 cargo test --release --test golden`.

mod common;

use common::{data_dir, keep, read, render};

fn check(name: &str) {
    let dir = data_dir("golden");
    let (actual, _) = render(&dir.join(format!("{name}.toml")));
    let expected_path = dir.join(format!("{name}.png"));
    if std::env::var_os("ZPIPE_BLESS").is_some() {
        zpipe_io::image::write_png(&expected_path, actual.width, actual.height, &actual.rgb).unwrap();
        return;
    }
    if !expected_path.exists() {
        panic!("{} is missing; bless it: ZPIPE_BLESS=1 cargo test --release --test golden", expected_path.display());
    }
    let expected = read(&expected_path);
    if actual != expected {
        let differing = actual.rgb.chunks_exact(3).zip(expected.rgb.chunks_exact(3)).filter(|(a, b)| a != b).count();
        let kept = keep("golden", name, &actual);
        panic!("{name}: {differing} pixels differ from {}; actual image: {}", expected_path.display(), kept.display());
    }
}

macro_rules! goldens {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name)); })*

        #[test]
        fn every_golden_scene_has_a_test() {
            common::assert_every_scene_is_tested("golden", &[$(stringify!($name)),*]);
        }
    };
}

goldens!(
    cow_phong,
    cow_gouraud,
    cow_flat,
    cow_normal,
    cow_depth,
    cow_unlit,
    shapes_painter_cull,
    sphere_inside_near_plane,
    strips_zbuffer,
    strips_painter,
    cow_lights,
    gltf_quad,
);
