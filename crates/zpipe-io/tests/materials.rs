//! `.mtl` materials: an OBJ split by `usemtl`, each part with its library's coefficients and
//! texture paths, and the scene's `[object.material]` keys over them.

use std::path::Path;

use glam::Vec3;
use zpipe::{Material, SceneRenderer, ShaderKind};
use zpipe_io::{TextureOrigin, TextureSource, load_parts_within, load_scene_with_sources};

const LIBRARY: &str = "# Two materials.
newmtl red
Ka 0.1 0 0
Kd 1 0 0
Ks 0.5 0.5 0.5
Ns 0
map_Kd textures/red.png

newmtl blue
Kd 0 0 1
bump -bm 0.5 blue_normal.png
";

/// Two triangles red, one blue, one without a material, in the image's lower left, lower
/// right and upper left quarters.
const OBJ: &str = "mtllib lib/two.mtl
v -3 -3 0
v -1 -3 0
v -3 -1 0
v 1 -3 0
v 3 -3 0
v 1 -1 0
v -3 1 0
v -1 1 0
v -3 3 0
usemtl red
f 1 2 3
usemtl blue
f 4 5 6
usemtl red
f 3 2 1
usemtl nothing
f 7 8 9
";

fn write_files(dir: &Path) {
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    std::fs::write(dir.join("lib/two.mtl"), LIBRARY).unwrap();
    std::fs::write(dir.join("m.obj"), OBJ).unwrap();
}

#[test]
fn an_obj_is_split_by_material_in_order_of_first_use() {
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path());
    let parts = load_parts_within("m.obj", dir.path(), u64::MAX).unwrap();
    let counts: Vec<usize> = parts.iter().map(|p| p.mesh.triangles().len()).collect();
    assert_eq!(counts, [2, 1, 1]);
    let red = parts[0].material.as_ref().unwrap();
    let d = Material::default();
    let expected = Material { ka: Vec3::new(0.1, 0.0, 0.0), kd: Vec3::X, ks: Vec3::splat(0.5), shininess: 1.0 };
    assert_eq!(red.material, expected, "Ns 0 is raised to 1");
    let red_texture = red.kd_texture.as_ref().unwrap();
    assert_eq!(red_texture.source, TextureSource::File(dir.path().join("lib/textures/red.png")));
    let origin = |library: &str, line, keyword: &str, name: &str| TextureOrigin::Mtl {
        library: dir.path().join(library),
        line,
        keyword: keyword.into(),
        name: name.into(),
    };
    assert_eq!(red_texture.origin, origin("lib/two.mtl", 7, "map_Kd", "textures/red.png"));
    let blue = parts[1].material.as_ref().unwrap();
    assert_eq!(blue.material, Material { kd: Vec3::Z, ..d }, "what the library leaves out is the default");
    let blue_normal = blue.normal_texture.as_ref().unwrap();
    assert_eq!(blue_normal.source, TextureSource::File(dir.path().join("lib/blue_normal.png")));
    assert_eq!(blue_normal.origin, origin("lib/two.mtl", 11, "bump", "blue_normal.png"));
    assert!(!blue_normal.origin.is_surely_normal_map(), "bump may hold heights");
    assert_eq!(parts[2].material, None, "usemtl of an unknown material");
    // The blue part holds only its own three vertices.
    assert_eq!(parts[1].mesh.positions().len(), 3);
}

#[test]
fn the_scene_s_material_keys_override_the_library_key_by_key() {
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path());
    let scene = "[render]\nshader = \"unlit\"\n[[object]]\nmesh = \"m.obj\"\n[object.material]\nks = [0, 0, 0]\n";
    std::fs::write(dir.path().join("s.toml"), scene).unwrap();
    let loaded = load_scene_with_sources(&dir.path().join("s.toml"), u64::MAX).unwrap();
    let objects = &loaded.scene.objects;
    assert_eq!(objects.len(), 3);
    assert_eq!(loaded.sources.len(), 3);
    assert_eq!(objects[0].material.kd, Vec3::X);
    assert_eq!(objects[0].material.ks, Vec3::ZERO);
    assert_eq!(objects[1].material.kd, Vec3::Z);
    assert_eq!(objects[2].material.kd, Material::default().kd);
    assert!(loaded.sources[0].as_ref().unwrap().kd_texture.is_some());

    // Drawn unlit: each quarter shows its material's colour.
    let mut renderer = SceneRenderer::new(&loaded.scene).unwrap();
    assert_eq!(loaded.scene.render.shader, ShaderKind::Unlit);
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    let width = loaded.scene.image.width as usize;
    // The pixel that shows (x, y, 0) from the default camera (z = 10, 45°, square image).
    let half_extent = 10.0 * 22.5f64.to_radians().tan();
    let at = |x: f64, y: f64| {
        let column = ((x / half_extent + 1.0) / 2.0 * width as f64) as usize;
        let row = ((1.0 - y / half_extent) / 2.0 * width as f64) as usize;
        rgb[3 * (row * width + column)..3 * (row * width + column) + 3].to_vec()
    };
    assert_eq!(at(-2.5, -2.5), [255, 0, 0]);
    assert_eq!(at(1.5, -2.5), [0, 0, 255]);
    assert_eq!(at(-2.5, 1.5), [148, 121, 92]);
}

#[test]
fn a_damaged_library_is_an_error_or_materials_never_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    write_files(dir.path());
    let mut outcomes = [0usize; 2];
    for i in 0..LIBRARY.len() {
        for replacement in ["\n", " ", "x", "-", "é", ""] {
            let mut bytes = LIBRARY.as_bytes().to_vec();
            bytes.splice(i..=i, replacement.bytes());
            std::fs::write(dir.path().join("lib/two.mtl"), &bytes).unwrap();
            let result = std::panic::catch_unwind(|| load_parts_within("m.obj", dir.path(), u64::MAX).is_ok());
            let ok = result.unwrap_or_else(|_| panic!("byte {i} replaced by {replacement:?} panics"));
            outcomes[usize::from(ok)] += 1;
        }
    }
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
}

#[test]
fn norm_is_the_normal_map_over_bump_and_lines_are_counted_per_material() {
    let dir = tempfile::tempdir().unwrap();
    let library = "newmtl first\nmap_Kd a.png\n\nnewmtl second\nnorm n.png\nbump -bm 2 h.png\nmap_Kd b.png\n";
    std::fs::write(dir.path().join("l.mtl"), library).unwrap();
    let obj = "mtllib l.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl first\nf 1 2 3\nusemtl second\nf 3 2 1\n";
    std::fs::write(dir.path().join("m.obj"), obj).unwrap();
    let parts = load_parts_within("m.obj", dir.path(), u64::MAX).unwrap();
    let texture = |part: usize, normal: bool| {
        let source = parts[part].material.as_ref().unwrap();
        let texture = if normal { &source.normal_texture } else { &source.kd_texture };
        texture.as_ref().map(|t| t.origin.clone())
    };
    let at = |line, keyword: &str, name: &str| {
        Some(TextureOrigin::Mtl { library: dir.path().join("l.mtl"), line, keyword: keyword.into(), name: name.into() })
    };
    assert_eq!(texture(0, false), at(2, "map_Kd", "a.png"));
    assert_eq!(texture(0, true), None);
    assert_eq!(texture(1, false), at(7, "map_Kd", "b.png"));
    assert_eq!(texture(1, true), at(5, "norm", "n.png"));
    assert!(texture(1, true).unwrap().is_surely_normal_map());
}
