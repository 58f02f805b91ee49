//! `examples/painter/cyclic.toml`: three triangles that overlap cyclically (a over b, b over c,
//! c over a). The z-buffer must get every overlap right; the painter's algorithm, which draws
//! them in file order (their mean depths tie), must show the later strip on every overlap,
//! and so get a–b and b–c wrong.

use std::path::Path;

use zpipe::{Scene, SceneRenderer, Visibility};

/// Each strip is in front of the next one (a of b, b of c, c of a).
const STRIPS: usize = 3;

fn example() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/painter/cyclic.toml");
    zpipe_io::load_scene(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn render(scene: &Scene) -> Vec<[u8; 3]> {
    let mut renderer = SceneRenderer::new(scene).unwrap();
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb.chunks_exact(3).map(|p| [p[0], p[1], p[2]]).collect()
}

/// Strip `k` drawn alone: which pixels it covers, and its colour.
fn strip_alone(scene: &Scene, k: usize) -> (Vec<bool>, [u8; 3]) {
    let alone = Scene { objects: vec![scene.objects[k].clone()], ..scene.clone() };
    let background = SceneRenderer::new(&alone).unwrap().background_rgb8();
    let pixels = render(&alone);
    let mask: Vec<bool> = pixels.iter().map(|p| *p != background).collect();
    let color = pixels[mask.iter().position(|&m| m).expect("the strip is visible")];
    (mask, color)
}

/// The colours an image shows where strips `front` and `behind` overlap.
fn overlap_colors(image: &[[u8; 3]], front: &[bool], behind: &[bool]) -> Vec<[u8; 3]> {
    (0..image.len()).filter(|&i| front[i] && behind[i]).map(|i| image[i]).collect()
}

#[test]
fn the_z_buffer_draws_the_cycle_and_the_painter_cannot() {
    let scene = example();
    assert_eq!(scene.objects.len(), STRIPS);
    let strips: Vec<_> = (0..STRIPS).map(|k| strip_alone(&scene, k)).collect();
    let z_buffer = render(&Scene {
        render: zpipe::RenderSettings { visibility: Visibility::ZBuffer, ..scene.render },
        ..scene.clone()
    });
    let painter = render(&Scene {
        render: zpipe::RenderSettings { visibility: Visibility::Painter, ..scene.render },
        ..scene.clone()
    });
    let mut painter_wrong = 0;
    for front in 0..STRIPS {
        let behind = (front + 1) % STRIPS;
        let ((front_mask, front_color), (behind_mask, behind_color)) = (&strips[front], &strips[behind]);
        let z = overlap_colors(&z_buffer, front_mask, behind_mask);
        assert!(z.len() > 20, "strips {front} and {behind} overlap in {} pixels only", z.len());
        assert!(z.iter().all(|c| c == front_color), "the z-buffer shows strip {behind} over {front}");
        // The painter draws in file order, so the later strip covers the whole overlap.
        let later_color = if behind > front { behind_color } else { front_color };
        assert!(overlap_colors(&painter, front_mask, behind_mask).iter().all(|c| c == later_color));
        painter_wrong += usize::from(later_color != front_color);
    }
    assert_eq!(painter_wrong, 2, "file order gets a–b and b–c wrong and c–a right");
}
