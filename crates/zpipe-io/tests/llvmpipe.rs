//! zpipe against Mesa llvmpipe: every `tests/llvmpipe/NAME.toml` rendered by zpipe must match
//! `NAME.png`, rendered from the same file by llvmpipe (the shared reference, or `textured.py`
//! for textured scenes; see `render.sh` there), with PSNR ≥ 40 dB and fewer than 0.5% of the
//! covered pixels off by more than 2/255 — unless the scene's entry below says why it allows
//! more. Trilinear scenes are also held to that bar against `NAME.exact_lod.png`, llvmpipe given
//! the level of detail the GL specification defines.

mod common;

use common::{Image, data_dir, keep, read, render};

/// How close zpipe's image must be to llvmpipe's.
#[derive(Clone, Copy, Debug)]
struct Bar {
    /// Lowest acceptable peak signal-to-noise ratio over the whole image.
    min_psnr_db: f64,
    /// Largest per-channel difference (in 1/255) that still counts as equal.
    tolerance: u8,
    /// Largest share of covered pixels allowed to differ by more than `tolerance`.
    max_off_fraction: f64,
}

/// The bar for every scene that does not say otherwise.
const STRICT: Bar = Bar { min_psnr_db: 40.0, tolerance: 2, max_off_fraction: 0.005 };

/// Mipmapped scenes against llvmpipe's own level of detail. llvmpipe approximates the GL
/// specification's `λ = log2 ρ`: by default it takes the derivatives as differences across each
/// 2×2 pixel quad and one λ per quad, and it computes `½·log2 ρ²` with a piecewise-linear log2
/// (exact at powers of two, up to 0.043 too low between them). zpipe computes the exact λ at
/// each pixel. Where λ is fractional, trilinear filtering blends two mip levels by its fraction,
/// so the blend differs by a few 1/255 wherever neighbouring levels differ. Measured: the checker
/// far away has 7.4% of its covered pixels off by more than 2, at most 9 (PSNR 48.5 dB);
/// `wrap_modes` 0.8%, at most 5 (58.5 dB) — its squares face the camera, so the derivatives are
/// constant and this is the log2 alone. With the exact λ (`NAME.exact_lod.png`, `textured.py
/// --lod exact`) llvmpipe matches zpipe to 1/255 on every pixel, so these scenes allow
/// differences up to 12/255 here and hold the strict bar there.
const LLVMPIPE_LOD: Bar = Bar { tolerance: 12, ..STRICT };

/// How far apart two images are.
#[derive(Debug)]
struct Difference {
    psnr_db: f64,
    covered: usize,
    off: usize,
}

fn difference(a: &Image, b: &Image, background: [u8; 3], tolerance: u8) -> Difference {
    assert_eq!((a.width, a.height), (b.width, b.height), "image sizes differ");
    let squared: f64 = a.rgb.iter().zip(&b.rgb).map(|(&x, &y)| (f64::from(x) - f64::from(y)).powi(2)).sum();
    let mse = squared / a.rgb.len() as f64;
    let psnr_db = if mse == 0.0 { f64::INFINITY } else { 10.0 * (255.0f64.powi(2) / mse).log10() };
    let (mut covered, mut off) = (0, 0);
    for (p, q) in a.rgb.chunks_exact(3).zip(b.rgb.chunks_exact(3)) {
        if p != background || q != background {
            covered += 1;
            off += usize::from(p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > tolerance));
        }
    }
    Difference { psnr_db, covered, off }
}

/// zpipe's image of `NAME.toml` against llvmpipe's `png` (in the same folder).
fn check(name: &str, png: &str, bar: Bar) {
    let dir = data_dir("llvmpipe");
    let (actual, background) = render(&dir.join(format!("{name}.toml")));
    let expected = read(&dir.join(png));
    let d = difference(&actual, &expected, background, bar.tolerance);
    let off_fraction = d.off as f64 / d.covered.max(1) as f64;
    if d.psnr_db < bar.min_psnr_db || off_fraction >= bar.max_off_fraction {
        let kept = keep("llvmpipe", name, &actual);
        panic!(
            "{name} against {png}: PSNR {:.2} dB (min {}), {} of {} covered pixels off by > {} \
             ({:.3}%, max {}%); zpipe's image: {}",
            d.psnr_db,
            bar.min_psnr_db,
            d.off,
            d.covered,
            bar.tolerance,
            off_fraction * 100.0,
            bar.max_off_fraction * 100.0,
            kept.display()
        );
    }
}

/// One test per scene, `name` or `name => BAR`; and one that no scene file lacks its test.
macro_rules! llvmpipe_scenes {
    ($($name:ident $(=> $bar:expr)?),* $(,)?) => {
        $(#[test] fn $name() { check(stringify!($name), concat!(stringify!($name), ".png"), bar!($($bar)?)); })*

        #[test]
        fn every_scene_file_has_a_test() {
            common::assert_every_scene_is_tested("llvmpipe", &[$(stringify!($name)),*]);
        }
    };
}

macro_rules! bar {
    () => {
        STRICT
    };
    ($bar:expr) => {
        $bar
    };
}

/// Trilinear scenes against llvmpipe given the exact level of detail, at the strict bar; and
/// a test that every `NAME.exact_lod.png` is one of them.
macro_rules! exact_lod_scenes {
    ($($test:ident: $name:ident),* $(,)?) => {
        $(#[test] fn $test() { check(stringify!($name), concat!(stringify!($name), ".exact_lod.png"), STRICT); })*

        #[test]
        fn every_exact_lod_image_has_a_test() {
            let tested = [$(concat!(stringify!($name), ".exact_lod.png")),*];
            for entry in std::fs::read_dir(data_dir("llvmpipe")).expect("read the llvmpipe folder") {
                let file = entry.expect("a folder entry").file_name().to_string_lossy().into_owned();
                assert!(!file.ends_with(".exact_lod.png") || tested.contains(&file.as_str()), "{file} has no test");
            }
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
    spot_texture_nearest,
    spot_texture_bilinear,
    spot_texture_msaa4,
    ground_trilinear => LLVMPIPE_LOD,
    wrap_modes => LLVMPIPE_LOD,
);

exact_lod_scenes!(
    ground_trilinear_with_the_exact_lod: ground_trilinear,
    wrap_modes_with_the_exact_lod: wrap_modes,
    spot_texture_msaa4_with_the_exact_lod: spot_texture_msaa4,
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
