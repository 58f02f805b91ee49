//! GAMES101 assignment 3: every `examples/games101/a3/NAME.toml` rendered by zpipe must give
//! `NAME.png` next to it, byte for byte. The images are zpipe's own output, checked by eye
//! against the assignment's published results when blessed.
//!
//! A mismatch writes the actual image under `target/tmp/games101_a3/` and names it. To accept
//! new output (after checking it): `ZPIPE_BLESS=1 cargo test --release --test games101_a3`.

mod common;

use std::path::PathBuf;

use common::{data_dir, golden, render};

/// The examples folder, relative to this crate's `tests`.
const EXAMPLES: &str = "../../../examples/games101/a3";

fn examples() -> PathBuf {
    data_dir(EXAMPLES)
}

fn check(name: &str) {
    golden(&examples(), name, "games101_a3");
}

macro_rules! examples {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name)); })*

        #[test]
        fn every_example_has_a_test() {
            common::assert_every_scene_is_tested(EXAMPLES, &[$(stringify!($name)),*]);
        }
    };
}

examples!(normal, phong, texture, texture_trilinear, bump, displacement, normal_map);

/// The texture example is the assignment's image: its kd is the texel / 255 at the nearest
/// texel, so it differs from the untextured Blinn-Phong cow wherever the texture is not the
/// default brown, and the trilinear variant differs from it only slightly (filtering).
#[test]
fn the_filters_change_the_texture_image_only_a_little() {
    let dir = examples();
    let (nearest, _) = render(&dir.join("texture.toml"));
    let (trilinear, _) = render(&dir.join("texture_trilinear.toml"));
    let diff: u64 = nearest.rgb.iter().zip(&trilinear.rgb).map(|(&a, &b)| u64::from(a.abs_diff(b))).sum();
    let mean = diff as f64 / nearest.rgb.len() as f64;
    assert!(mean > 0.0 && mean < 1.0, "mean channel difference {mean}");
}
