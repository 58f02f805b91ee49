//! `examples/games101/a1` and `a2`: each scene must render exactly as the image next to it
//! (checked by eye when blessed: `ZPIPE_BLESS=1 cargo test --release --test games101_a1_a2`),
//! and show what the assignment asks.

mod common;

use std::path::PathBuf;

use common::{Image, assert_every_scene_is_tested, data_dir, golden};
use glam::DVec3;

/// The examples' folder, from this crate's `tests`.
const EXAMPLES: &str = "../../../examples/games101";

fn example(name: &str) -> PathBuf {
    data_dir(EXAMPLES).join(name)
}

#[test]
fn every_a1_and_a2_scene_has_a_test() {
    assert_every_scene_is_tested(&format!("{EXAMPLES}/a1"), &["rotate_z", "rodrigues"]);
    assert_every_scene_is_tested(&format!("{EXAMPLES}/a2"), &["two_triangles", "two_triangles_wireframe"]);
}

/// Renders `examples/games101/NAME.toml` and compares it with `NAME.png` there.
fn check(name: &str) -> Image {
    golden(&data_dir(EXAMPLES), name, "games101_a1_a2")
}

/// The pixels that are not black.
fn lit(image: &Image) -> Vec<(u32, u32)> {
    let w = image.width as usize;
    (0..image.rgb.len() / 3)
        .filter(|&i| image.rgb[3 * i..3 * i + 3] != [0, 0, 0])
        .map(|i| ((i % w) as u32, (i / w) as u32))
        .collect()
}

/// The A1 triangle's corners as the scene places them, in pixels (x right, y down).
fn projected_corners(scene_name: &str) -> [(f64, f64); 3] {
    object_corners(scene_name, 0)
}

/// The corners of the triangle of object `index` of a scene, in pixels.
fn object_corners(scene_name: &str, index: usize) -> [(f64, f64); 3] {
    let scene = zpipe_io::load_scene(&example(&format!("{scene_name}.toml"))).unwrap();
    let object = &scene.objects[index];
    let (w, h) = (f64::from(scene.image.width), f64::from(scene.image.height));
    let mvp = scene.camera.projection(w / h) * scene.camera.view() * object.transform.matrix();
    [0, 1, 2].map(|i| {
        let p = mvp * object.mesh.positions()[i].as_dvec3().extend(1.0);
        ((p.x / p.w + 1.0) / 2.0 * w, (1.0 - p.y / p.w) / 2.0 * h)
    })
}

fn distance_to_segment((x, y): (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (p, a, b) = (DVec3::new(x, y, 0.0), DVec3::new(a.0, a.1, 0.0), DVec3::new(b.0, b.1, 0.0));
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    (a + (b - a) * t).distance(p)
}

/// Every lit pixel is on an edge, and the edges are drawn without gaps: about one pixel per
/// pixel of length.
fn assert_wireframe(image: &Image, corners: [(f64, f64); 3]) {
    let edges = [(corners[0], corners[1]), (corners[1], corners[2]), (corners[2], corners[0])];
    let pixels = lit(image);
    for &(x, y) in &pixels {
        let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
        let d = edges.iter().map(|&(a, b)| distance_to_segment(centre, a, b)).fold(f64::INFINITY, f64::min);
        assert!(d < 1.5, "pixel ({x}, {y}) is {d} px from every edge");
    }
    let perimeter: f64 = edges.iter().map(|&(a, b)| ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()).sum();
    let ratio = pixels.len() as f64 / perimeter;
    assert!((0.9..1.6).contains(&ratio), "{} pixels for a perimeter of {perimeter} px", pixels.len());
}

#[test]
fn a1_rotation_about_z_is_a_white_wireframe() {
    let image = check("a1/rotate_z");
    assert!(lit(&image).iter().all(|&(x, y)| image.rgb[3 * (y * image.width + x) as usize] == 255));
    assert_wireframe(&image, projected_corners("a1/rotate_z"));
}

#[test]
fn a1_rodrigues_rotation_about_any_axis() {
    let image = check("a1/rodrigues");
    assert_wireframe(&image, projected_corners("a1/rodrigues"));
}

/// The RGB8 image of `scene`.
fn render_scene(scene: &zpipe::Scene) -> Vec<u8> {
    let mut renderer = zpipe::SceneRenderer::new(scene).unwrap();
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

#[test]
fn a2_the_green_triangle_is_in_front_of_the_blue_one_without_black_edges() {
    const GREEN: [u8; 3] = [217, 238, 185];
    const BLUE: [u8; 3] = [185, 217, 238];
    let image = check("a2/two_triangles");
    // Where both cover the pixel, as the assignment's image shows: (420, 300) is inside both.
    let at = |x: u32, y: u32| &image.rgb[3 * (y * image.width + x) as usize..][..3];
    assert_eq!(at(420, 300), GREEN);
    assert_eq!(at(600, 380), BLUE);
    // One sample per pixel: only the two colours and black.
    let mut scene = zpipe_io::load_scene(&example("a2/two_triangles.toml")).unwrap();
    assert_eq!(scene.image.samples, 4, "2 × 2 supersampling");
    scene.image.samples = 1;
    let single = render_scene(&scene);
    let colours: std::collections::BTreeSet<[u8; 3]> = single.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect();
    assert_eq!(colours, [[0, 0, 0], BLUE, GREEN].into_iter().collect());
    // With 4 samples, a pixel the single sample shows blue or green and whose neighbours are
    // all blue or green (inside the union) is a mix of the two, never darker: no black edges.
    let w = image.width as usize;
    let single_at =
        |x: usize, y: usize| [single[3 * (y * w + x)], single[3 * (y * w + x) + 1], single[3 * (y * w + x) + 2]];
    let mut blended = 0;
    for y in 1..image.height as usize - 1 {
        for x in 1..w - 1 {
            let inside = (y - 1..=y + 1).all(|j| (x - 1..=x + 1).all(|i| single_at(i, j) != [0, 0, 0]));
            if !inside {
                continue;
            }
            let p = &image.rgb[3 * (y * w + x)..][..3];
            for c in 0..3 {
                let (lo, hi) = (GREEN[c].min(BLUE[c]), GREEN[c].max(BLUE[c]));
                assert!((lo..=hi).contains(&p[c]), "pixel ({x}, {y}) is {p:?}, not a mix of green and blue");
            }
            blended += usize::from(p != GREEN && p != BLUE);
        }
    }
    assert!(blended > 100, "only {blended} blended pixels along the overlap's edge");
}

/// How far `p` lies inside the triangle `corners` (either winding), in pixels: the least
/// distance to its edge lines, negative outside.
fn inside_distance((x, y): (f64, f64), corners: [(f64, f64); 3]) -> f64 {
    let c = corners.map(|(x, y)| DVec3::new(x, y, 0.0));
    let winding = (c[1] - c[0]).cross(c[2] - c[0]).z.signum();
    let p = DVec3::new(x, y, 0.0);
    (0..3)
        .map(|k| {
            let (a, b) = (c[k], c[(k + 1) % 3]);
            winding * (b - a).cross(p - a).z / (b - a).length()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a2_with_the_overlay_the_blue_edges_stop_under_the_green_triangle() {
    const GREEN: [u8; 3] = [217, 238, 185];
    const RED: [u8; 3] = [204, 26, 26];
    let name = "a2/two_triangles_wireframe";
    let image = check(name);
    let [blue, green] = [0, 1].map(|object| object_corners(name, object));
    let blue_edges = [(blue[0], blue[1]), (blue[1], blue[2]), (blue[2], blue[0])];
    let (mut hidden, mut shown) = (0, 0);
    for y in 0..image.height {
        for x in 0..image.width {
            let centre = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let on_blue_edge = blue_edges.iter().any(|&(a, b)| distance_to_segment(centre, a, b) < 0.5);
            let (in_green, in_blue) = (inside_distance(centre, green), inside_distance(centre, blue));
            let pixel = &image.rgb[3 * (y * image.width + x) as usize..][..3];
            // The 4 samples lie within half a pixel diagonal (0.71) of the centre: at more
            // than that inside blue, all are blue's, and within the line width (1) all are lines.
            if on_blue_edge && in_green > 1.0 {
                assert_eq!(pixel, GREEN, "({x}, {y}): a blue edge under the green triangle shows");
                hidden += 1;
            } else if (0.72..0.99).contains(&in_blue) && in_green < -1.0 {
                assert_eq!(pixel, RED, "({x}, {y}): a visible blue edge is not drawn");
                shown += 1;
            }
        }
    }
    assert!(hidden > 100 && shown > 100, "{hidden} hidden and {shown} visible edge pixels checked");
}
