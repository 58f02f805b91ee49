//! The aliasing mipmaps remove, measured: `examples/textures/ground_FILTER.toml` is a
//! checkerboard plane at a grazing angle. Far away, nearest and bilinear filtering alias (the
//! squares turn into high-contrast moiré); trilinear filtering reads coarser mip levels and
//! fades to the checker's average grey, and anisotropic filtering keeps the squares sharp
//! twice as far before it does. Each image is also a golden next to its scene, as is
//! `wrap_modes.toml` (clamp, repeat and mirror side by side).
//!
//! To accept new output (after checking it): `ZPIPE_BLESS=1 cargo test --release --test mipmaps`.

mod common;

use common::{Image, data_dir};

/// The examples folder, relative to this crate's `tests`.
const EXAMPLES: &str = "../../../examples/textures";

/// The farthest rows of ground measured for aliasing.
const FAR_ROWS: usize = 24;

fn rendered(filter: &str) -> Image {
    golden(&format!("ground_{filter}"))
}

/// `examples/textures/NAME.toml` rendered, checked against (or blessed into) `NAME.png`.
fn golden(name: &str) -> Image {
    common::golden(&data_dir(EXAMPLES), name, "mipmaps")
}

/// Per row farthest first, the green channel of the first `count` rows that are all ground
/// (the sky is the background colour, whose green is not 0 or 255 or near grey).
fn far_ground_rows(image: &Image, sky: u8, count: usize) -> Vec<Vec<f64>> {
    let rows = image.rgb.chunks_exact(3 * image.width as usize);
    let ground = rows.filter(|row| row.chunks_exact(3).all(|p| !(p[0] == 89 && p[1] == sky)));
    ground.take(count).map(|row| row.chunks_exact(3).map(|p| f64::from(p[1])).collect()).collect()
}

/// Mean absolute difference between horizontal neighbours: high-frequency energy.
fn energy(rows: &[Vec<f64>]) -> f64 {
    let diffs: Vec<f64> = rows.iter().flat_map(|r| r.windows(2).map(|w| (w[1] - w[0]).abs())).collect();
    diffs.iter().sum::<f64>() / diffs.len() as f64
}

fn mean(rows: &[Vec<f64>]) -> f64 {
    let all: Vec<f64> = rows.iter().flatten().copied().collect();
    all.iter().sum::<f64>() / all.len() as f64
}

/// The background [0.35, 0.55, 0.85] in 8 bits: green 140 (red 89).
const SKY_GREEN: u8 = 140;

#[test]
fn trilinear_filtering_removes_the_far_aliasing() {
    let (nearest, bilinear, trilinear) = (rendered("nearest"), rendered("bilinear"), rendered("trilinear"));
    let [n, b, t] = [&nearest, &bilinear, &trilinear].map(|i| far_ground_rows(i, SKY_GREEN, FAR_ROWS));
    assert_eq!(t.len(), FAR_ROWS, "the far ground is in the image");
    let (en, eb, et) = (energy(&n), energy(&b), energy(&t));
    // Measured when written: nearest 157.7, bilinear 144.2, trilinear 0.0 (of 255).
    assert!(
        et < en / 10.0 && et < eb / 10.0,
        "high-frequency energy: nearest {en:.1}, bilinear {eb:.1}, trilinear {et:.1}"
    );
    // Far away the trilinear ground is the checker's average, mid grey.
    let grey = mean(&t);
    assert!((grey - 127.5).abs() < 6.0, "trilinear far ground mean {grey:.1}");
}

/// Standard deviation of all values: contrast.
fn spread(rows: &[Vec<f64>]) -> f64 {
    let m = mean(rows);
    let all: Vec<f64> = rows.iter().flatten().map(|v| (v - m).powi(2)).collect();
    (all.iter().sum::<f64>() / all.len() as f64).sqrt()
}

/// The ground rows just nearer than [`FAR_ROWS`]: far enough that trilinear blurs them,
/// near enough that their squares are wider than a pixel across.
const MIDDLE_ROWS: std::ops::Range<usize> = FAR_ROWS..3 * FAR_ROWS;

#[test]
fn anisotropic_filtering_keeps_the_detail_trilinear_blurs() {
    let (nearest, trilinear, anisotropic) = (rendered("nearest"), rendered("trilinear"), rendered("anisotropic"));
    let [n, t, a] = [&nearest, &trilinear, &anisotropic].map(|i| far_ground_rows(i, SKY_GREEN, MIDDLE_ROWS.end));
    assert_eq!(a.len(), MIDDLE_ROWS.end, "the far and middle ground is in the image");
    // Measured when written: the farthest rows' energy nearest 157.7, anisotropic 6.5; the
    // middle rows' spread trilinear 47.1, anisotropic 69.7 (of 255).
    let (en, ea) = (energy(&n[..FAR_ROWS]), energy(&a[..FAR_ROWS]));
    assert!(ea < en / 10.0, "far aliasing: nearest {en:.1}, anisotropic {ea:.1}");
    let (st, sa) = (spread(&t[MIDDLE_ROWS]), spread(&a[MIDDLE_ROWS]));
    assert!(sa > 1.3 * st, "middle rows' contrast: trilinear {st:.1}, anisotropic {sa:.1}");
    let grey = mean(&a[..FAR_ROWS]);
    assert!((grey - 127.5).abs() < 6.0, "anisotropic far ground mean {grey:.1}");
}

/// Clamp, repeat and mirror side by side (checked by eye when blessed).
#[test]
fn wrap_modes() {
    golden("wrap_modes");
}

#[test]
fn every_example_has_a_test() {
    let tested = ["ground_nearest", "ground_bilinear", "ground_trilinear", "ground_anisotropic", "wrap_modes"];
    common::assert_every_scene_is_tested(EXAMPLES, &tested);
}
