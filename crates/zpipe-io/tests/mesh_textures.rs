//! The textures a mesh file names, in scene files: drawn by the shaders that map them, the
//! scene's keys winning map by map, decoded only when the shader reads them.
//!
//! The scenes light a quad facing +z with one directional light straight at it and no
//! ambient or specular term, so a texel of byte value `b` is drawn as exactly `b`.

use std::path::Path;
use std::sync::Arc;

use zpipe::texture::srgb_decode;
use zpipe::{SceneRenderer, ShaderKind};
use zpipe_io::{LoadOptions, load_scene, load_scene_with};

/// A 2 × 2 texture, row 0 at the top: its texels' RGB bytes.
type Texels = [[u8; 3]; 4];
const MESH_TEXELS: Texels = [[200, 10, 10], [10, 200, 10], [10, 10, 200], [250, 250, 250]];
const SCENE_TEXELS: Texels = [[40, 80, 120], [160, 200, 240], [0, 0, 0], [255, 255, 255]];

/// A quad from (−1, −1) to (1, 1) facing +z, texture coordinates 0..1, one material.
const QUAD_OBJ: &str = "mtllib quad.mtl
v -1 -1 0
v 1 -1 0
v 1 1 0
v -1 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
usemtl checker
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
";

/// No ambient or specular term, so the colour is the diffuse texel times n·l = 1.
const QUAD_MTL: &str = "newmtl checker
Ka 0 0 0
Kd 1 1 1
Ks 0 0 0
map_Kd checker.png
";

/// The scene around the quad, scaled to fill most of a 32 × 32 image; `material` goes into
/// its `[object.material]`.
fn scene(shader: &str, material: &str) -> String {
    format!(
        "[image]\nwidth = 32\nheight = 32\n[render]\nshader = \"{shader}\"\n\
         [[light]]\ntype = \"directional\"\ndirection = [0.0, 0.0, -1.0]\nintensity = [1.0, 1.0, 1.0]\n\
         [[object]]\nmesh = \"quad.obj\"\nscale = 4.0\n[object.material]\nfilter = \"nearest\"\n{material}\n"
    )
}

fn write_texture(path: &Path, texels: &Texels) {
    zpipe_io::image::write_png(path, 2, 2, texels.as_flattened()).unwrap();
}

/// A folder with the quad, its library, the mesh's texture and another for the scene.
fn folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("quad.obj"), QUAD_OBJ).unwrap();
    std::fs::write(dir.path().join("quad.mtl"), QUAD_MTL).unwrap();
    write_texture(&dir.path().join("checker.png"), &MESH_TEXELS);
    write_texture(&dir.path().join("scene.png"), &SCENE_TEXELS);
    dir
}

/// The scene `text`, written into `dir` and rendered.
fn render(dir: &Path, text: &str) -> Vec<u8> {
    let path = dir.join("s.toml");
    std::fs::write(&path, text).unwrap();
    let scene = load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
    let mut renderer = SceneRenderer::new(&scene).unwrap();
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

/// The pixels in the middle of the four texels' quarters, in texel order.
fn quarters(rgb: &[u8]) -> Texels {
    let at = |x: usize, y: usize| rgb[3 * (y * 32 + x)..3 * (y * 32 + x) + 3].try_into().unwrap();
    [at(8, 8), at(24, 8), at(8, 24), at(24, 24)]
}

#[test]
fn the_mesh_s_map_kd_is_drawn_by_the_texture_shader_texel_for_texel() {
    let dir = folder();
    assert_eq!(quarters(&render(dir.path(), &scene("texture", ""))), MESH_TEXELS);
    // Blinn-Phong reads kd (white) and never the texture.
    assert_eq!(quarters(&render(dir.path(), &scene("blinn-phong", ""))), [[255; 3]; 4]);
}

#[test]
fn the_scene_s_texture_key_wins_over_the_mesh_s() {
    let dir = folder();
    let overridden = render(dir.path(), &scene("texture", "texture = \"scene.png\""));
    assert_eq!(quarters(&overridden), SCENE_TEXELS);
}

#[test]
fn the_scene_s_texture_encoding_applies_to_the_mesh_s_texture() {
    let dir = folder();
    let srgb = quarters(&render(dir.path(), &scene("texture", "texture_encoding = \"srgb\"")));
    let decoded = MESH_TEXELS.map(|t| t.map(|b| (srgb_decode(f32::from(b) / 255.0) * 255.0).round() as u8));
    assert_eq!(srgb, decoded);
    assert_ne!(srgb, MESH_TEXELS);
}

#[test]
fn a_mesh_texture_is_decoded_only_for_a_shader_that_maps_it() {
    let dir = folder();
    std::fs::remove_file(dir.path().join("checker.png")).unwrap();
    // Nothing reads the missing texture.
    render(dir.path(), &scene("blinn-phong", ""));
    let path = dir.path().join("s.toml");
    let expected = format!(
        "{}:5: map_Kd \"checker.png\": no such file (resolved to {})",
        dir.path().join("quad.mtl").display(),
        dir.path().join("checker.png").display()
    );
    let error = |options: LoadOptions| load_scene_with(&path, options).unwrap_err().to_string();
    assert_eq!(error(LoadOptions { shader: Some(ShaderKind::Texture), ..LoadOptions::default() }), expected);
    assert_eq!(error(LoadOptions { all_textures: true, ..LoadOptions::default() }), expected);
    std::fs::write(&path, scene("texture", "")).unwrap();
    assert_eq!(load_scene(&path).unwrap_err().to_string(), expected);
}

#[test]
fn objects_sharing_a_mesh_share_its_decoded_texture() {
    let dir = folder();
    let twice = format!("{}[[object]]\nmesh = \"quad.obj\"\n", scene("texture", ""));
    std::fs::write(dir.path().join("s.toml"), twice).unwrap();
    let scene = load_scene(&dir.path().join("s.toml")).unwrap();
    let [a, b] = &scene.objects[..] else { panic!("two objects") };
    assert!(Arc::ptr_eq(a.maps.diffuse.as_ref().unwrap(), b.maps.diffuse.as_ref().unwrap()));
    // The first object's filter key applies to its mesh texture, the second has the default.
    assert_eq!((a.maps.sampler.filter, b.maps.sampler.filter), (zpipe::Filter::Nearest, zpipe::Filter::Trilinear));
}

/// The quad's left half textured (with the texture's left column), its right half a
/// material without a texture.
const MIXED_OBJ: &str = "mtllib mixed.mtl
v -1 -1 0
v 0 -1 0
v 0 1 0
v -1 1 0
v 1 -1 0
v 1 1 0
vt 0 0
vt 0.5 0
vt 0.5 1
vt 0 1
vn 0 0 1
usemtl checker
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
usemtl blue
f 2/1/1 5/2/1 6/3/1
f 2/1/1 6/3/1 3/4/1
";

const MIXED_MTL: &str = "newmtl checker
Ka 0 0 0
Ks 0 0 0
map_Kd checker.png
newmtl blue
Ka 0 0 0
Kd 0 0 1
Ks 0 0 0
";

#[test]
fn parts_without_a_texture_keep_their_colour_under_the_texture_shader() {
    let dir = folder();
    std::fs::write(dir.path().join("quad.obj"), MIXED_OBJ).unwrap();
    std::fs::write(dir.path().join("mixed.mtl"), MIXED_MTL).unwrap();
    let [top_left, top_right, bottom_left, bottom_right] = quarters(&render(dir.path(), &scene("texture", "")));
    assert_eq!([top_left, bottom_left], [MESH_TEXELS[0], MESH_TEXELS[2]]);
    assert_eq!([top_right, bottom_right], [[0, 0, 255]; 2], "the blue part");
}

#[test]
fn the_cow_s_map_kd_draws_what_the_scene_s_texture_key_draws() {
    let spot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/spot");
    let dir = tempfile::tempdir().unwrap();
    let obj = std::fs::read_to_string(spot.join("spot_triangulated_good.obj")).unwrap();
    std::fs::write(dir.path().join("spot.obj"), format!("mtllib spot.mtl\nusemtl spot\n{obj}")).unwrap();
    std::fs::write(dir.path().join("spot.mtl"), "newmtl spot\nmap_Kd spot_texture.png\n").unwrap();
    std::fs::copy(spot.join("spot_texture.png"), dir.path().join("spot_texture.png")).unwrap();
    let cow = |material: &str| {
        format!(
            "[image]\nwidth = 128\nheight = 128\n[render]\nshader = \"texture\"\n\
             [[object]]\nmesh = \"spot.obj\"\nscale = 2.5\nrotate = {{ axis = [0.0, 1.0, 0.0], degrees = 140.0 }}\n\
             [object.material]\n{material}\n"
        )
    };
    let from_the_mtl = render(dir.path(), &cow(""));
    let from_the_scene = render(dir.path(), &cow("texture = \"spot_texture.png\""));
    assert_eq!(from_the_mtl, from_the_scene);
    let plain = render(dir.path(), &cow("").replace("\"texture\"", "\"blinn-phong\""));
    assert_ne!(from_the_mtl, plain);
}
