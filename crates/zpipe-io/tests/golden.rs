//! Exact goldens: every `tests/golden/NAME.toml` rendered by zpipe must give `NAME.png`
//! byte for byte. The images are zpipe's own output, checked by eye when blessed.
//!
//! A mismatch writes the actual image under `target/tmp/golden/` and names it. To accept new
//! output (after checking it), re-bless: `ZPIPE_BLESS=1 cargo test --release --test golden`.

mod common;

use common::{data_dir, golden};

fn check(name: &str) {
    golden(&data_dir("golden"), name, "golden");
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
    cubes_wireframe_overlay,
    cube_wireframe_overlay_painter,
);
