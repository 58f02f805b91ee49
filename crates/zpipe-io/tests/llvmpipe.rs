//! zpipe against Mesa llvmpipe: every `tests/llvmpipe/NAME.toml` rendered by zpipe must match
//! `NAME.png`, rendered from the same file by the llvmpipe reference (see `render.sh` there),
//! with PSNR ≥ 40 dB and fewer than 0.5% of the covered pixels off by more than 2/255.

mod common;

use common::{Image, data_dir, keep, read, render};

/// Lowest acceptable peak signal-to-noise ratio over the whole image.
const MIN_PSNR_DB: f64 = 40.0;
/// Largest per-channel difference (in 1/255) that still counts as equal.
const TOLERANCE: u8 = 2;
/// Largest share of covered pixels allowed to differ by more than [`TOLERANCE`].
const MAX_OFF_FRACTION: f64 = 0.005;

/// How far apart two images are.
#[derive(Debug)]
struct Difference {
    psnr_db: f64,
    covered: usize,
    off: usize,
}

fn difference(a: &Image, b: &Image, background: [u8; 3]) -> Difference {
    assert_eq!((a.width, a.height), (b.width, b.height), "image sizes differ");
    let squared: f64 = a.rgb.iter().zip(&b.rgb).map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2)).sum();
    let mse = squared / a.rgb.len() as f64;
    let psnr_db = if mse == 0.0 { f64::INFINITY } else { 10.0 * (255.0f64.powi(2) / mse).log10() };
    let (mut covered, mut off) = (0, 0);
    for (p, q) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        if p != background || q != background {
            covered += 1;
            off += usize::from(p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > TOLERANCE));
        }
    }
    Difference { psnr_db, covered, off }
}

fn check(name: &str) {
    let dir = data_dir("llvmpipe");
    let (actual, background) = render(&dir.join(format!("{name}.toml")));
    let expected = read(&dir.join(format!("{name}.png")));
    let d = difference(&actual, &expected, background);
    let off_fraction = d.off as f64 / d.covered.max(1) as f64;
    if d.psnr_db < MIN_PSNR_DB || off_fraction >= MAX_OFF_FRACTION {
        let kept = keep("llvmpipe", name, &actual);
        panic!(
            "{name}: PSNR {:.2} dB (min {MIN_PSNR_DB}), {} of {} covered pixels off by > {TOLERANCE} \
             ({:.3}%, max {}%); zpipe's image: {}",
            d.psnr_db,
            d.off,
            d.covered,
            off_fraction * 100.0,
            MAX_OFF_FRACTION * 100.0,
            kept.display()
        );
    }
}

macro_rules! llvmpipe_scenes {
    ($($name:ident),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name)); })*

        #[test]
        fn every_scene_file_has_a_test() {
            common::assert_every_scene_is_tested("llvmpipe", &[$(stringify!($name)),*]);
        }
    };
}

llvmpipe_scenes!(
    games101_default,
    spot_world_gouraud,
    shapes_flat_cull,
    near_plane_cut,
    spot_normal_smooth,
    spot_depth_gouraud,
    spot_painter_cull,
    painter_cyclic,
    fill_rule,
    games101_msaa4,
    shapes_msaa4,
    painter_msaa4,
);

#[test]
fn the_built_in_default_scene_is_the_games101_file() {
    let scene = zpipe_io::default_scene();
    let mut renderer = zpipe::SceneRenderer::new(&scene).unwrap();
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    let (from_file, _) = render(&data_dir("llvmpipe").join("games101_default.toml"));
    assert!(rgb == from_file.rgb, "the embedded default scene differs from games101_default.toml");
}

/// Flat shading makes every colour the same float computation in both renderers, so 4× MSAA
/// coverage, sample positions and resolve must agree to the byte.
#[test]
fn multisampled_flat_shapes_match_llvmpipe_exactly() {
    let dir = data_dir("llvmpipe");
    let (actual, _) = render(&dir.join("shapes_msaa4.toml"));
    assert!(actual == read(&dir.join("shapes_msaa4.png")), "4x MSAA differs from llvmpipe");
}

#[test]
fn the_fill_rule_matches_llvmpipe_exactly() {
    let dir = data_dir("llvmpipe");
    let (actual, _) = render(&dir.join("fill_rule.toml"));
    assert!(actual == read(&dir.join("fill_rule.png")), "fill-rule coverage differs from llvmpipe");
}
