//! `zpipe render MODEL` for models with textures: an OBJ whose `.mtl` has `map_Kd`, and
//! `.glb` files with an embedded base colour or normal texture (built here), drawn with the
//! shader that shows them when no `--shader` is given.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::json;
use zpipe::resolve::srgb_encode;
use zpipe::texture::srgb_decode;

/// Runs `zpipe render ARGS` in `dir`, expecting success; returns the image and stderr.
fn render(dir: &Path, args: &[&str]) -> ((u32, u32, Vec<u8>), String) {
    let out = Command::new(env!("CARGO_BIN_EXE_zpipe")).arg("render").args(args).current_dir(dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {stderr}");
    let output = args.iter().position(|a| *a == "-o").map_or("output.png", |i| args[i + 1]);
    (zpipe_io::image::read_png(&dir.join(output)).unwrap(), stderr)
}

fn pixel((width, _, rgb): &(u32, u32, Vec<u8>), x: u32, y: u32) -> [u8; 3] {
    let i = 3 * (y * width + x) as usize;
    rgb[i..i + 3].try_into().unwrap()
}

/// An RGB image's PNG bytes.
fn png(width: u32, height: u32, rgb: &[u8]) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.png");
    zpipe_io::image::write_png(&path, width, height, rgb).unwrap();
    std::fs::read(path).unwrap()
}

/// A 16 × 16 texture of four 8 × 8 cells (row 0 at the top): red, green / blue, white.
fn four_cells() -> Vec<u8> {
    let cell = |x: usize, y: usize| match (x < 8, y < 8) {
        (true, true) => [255, 0, 0],
        (false, true) => [0, 255, 0],
        (true, false) => [0, 0, 255],
        (false, false) => [255, 255, 255],
    };
    (0..16 * 16).flat_map(|i| cell(i % 16, i / 16)).collect()
}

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
usemtl cells
f 1/1/1 2/2/1 3/3/1
f 1/1/1 3/3/1 4/4/1
";

#[test]
fn an_obj_with_map_kd_is_drawn_with_its_texture() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("quad.obj"), QUAD_OBJ).unwrap();
    // White, no ambient or highlight: a pixel is its texel times the lights' white diffuse.
    std::fs::write(dir.path().join("quad.mtl"), "newmtl cells\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nmap_Kd cells.png\n")
        .unwrap();
    std::fs::write(dir.path().join("cells.png"), png(16, 16, &four_cells())).unwrap();
    let size = ["--width", "64", "--height", "64"];
    let (image, _) = render(dir.path(), &[&["quad.obj", "-o", "auto.png"][..], &size].concat());
    // The fitted quad spans about pixels 16..48; each cell's middle (away from where the
    // bilinear filter reaches the next cell) shows only its colour's channels.
    let [red, green, blue, white] = [(24, 24), (40, 24), (24, 40), (40, 40)].map(|(x, y)| pixel(&image, x, y));
    assert!(red[0] > 0 && red[1..] == [0, 0], "{red:?}");
    assert!(green[1] > 0 && [green[0], green[2]] == [0, 0], "{green:?}");
    assert!(blue[2] > 0 && blue[..2] == [0, 0], "{blue:?}");
    assert!(white[0] > 0 && white == [white[0]; 3], "{white:?}");
    let (explicit, _) = render(dir.path(), &[&["quad.obj", "--shader", "texture", "-o", "t.png"][..], &size].concat());
    assert_eq!(image, explicit, "no --shader is --shader texture");
    let (plain, _) = render(dir.path(), &[&["quad.obj", "--shader", "blinn-phong", "-o", "b.png"][..], &size].concat());
    assert_eq!(pixel(&plain, 24, 24), [pixel(&plain, 24, 24)[0]; 3], "Blinn-Phong shows the white kd");
}

#[test]
fn a_map_kd_on_a_mesh_without_texture_coordinates_is_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let no_uvs: String = QUAD_OBJ
        .lines()
        .filter(|l| !l.starts_with("vt"))
        .map(|l| l.replace("/1/", "//").replace("/2/", "//").replace("/3/", "//").replace("/4/", "//") + "\n")
        .collect();
    std::fs::write(dir.path().join("quad.obj"), no_uvs).unwrap();
    std::fs::write(dir.path().join("quad.mtl"), "newmtl cells\nmap_Kd cells.png\n").unwrap();
    let (_, stderr) = render(dir.path(), &["quad.obj", "--width", "16", "--height", "16"]);
    assert_eq!(
        stderr.lines().next(),
        Some("zpipe: warning: quad.mtl:2: map_Kd \"cells.png\": not drawn: the mesh has no texture coordinates")
    );
}

/// A quad from (−1, −1) to (1, 1) facing +z, its texture coordinates glTF's (v down) times
/// `uv_scale`, seen through a 90° camera from z = 2 (so it fills the middle half of a square
/// image) and lit by one white directional light along the node rotation's −z. Its material
/// is rough (no highlight), with `material` (a glTF material) over that.
struct Model {
    material: serde_json::Value,
    images: Vec<Vec<u8>>,
    sampler: serde_json::Value,
    uv_scale: f32,
    light_rotation: [f32; 4],
}

impl Model {
    fn new(material: serde_json::Value, images: Vec<Vec<u8>>) -> Self {
        let sampler = json!({"magFilter": 9728, "minFilter": 9728});
        Self { material, images, sampler, uv_scale: 1.0, light_rotation: [0.0, 0.0, 0.0, 1.0] }
    }

    /// The model as a `.glb` file: JSON chunk, then the binary chunk with the quad and images.
    fn glb(&self) -> Vec<u8> {
        let floats = |values: &[f32]| values.iter().flat_map(|f| f.to_le_bytes()).collect::<Vec<u8>>();
        let s = self.uv_scale;
        let mut bin = floats(&[-1.0, -1.0, 0.0, 1.0, -1.0, 0.0, 1.0, 1.0, 0.0, -1.0, 1.0, 0.0]);
        bin.extend(floats(&[0.0, 0.0, 1.0].repeat(4)));
        bin.extend(floats(&[0.0, s, s, s, s, 0.0, 0.0, 0.0]));
        bin.extend([0u16, 1, 2, 0, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
        let mut views = vec![
            json!({"buffer": 0, "byteOffset": 0, "byteLength": 48}),
            json!({"buffer": 0, "byteOffset": 48, "byteLength": 48}),
            json!({"buffer": 0, "byteOffset": 96, "byteLength": 32}),
            json!({"buffer": 0, "byteOffset": 128, "byteLength": 12}),
        ];
        let mut images = Vec::new();
        for image in &self.images {
            bin.resize(bin.len().next_multiple_of(4), 0);
            images.push(json!({"bufferView": views.len(), "mimeType": "image/png"}));
            views.push(json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": image.len()}));
            bin.extend(image);
        }
        bin.resize(bin.len().next_multiple_of(4), 0);
        let mut material = json!({"pbrMetallicRoughness": {"roughnessFactor": 1.0}});
        merge(&mut material, &self.material);
        let document = json!({
            "asset": {"version": "2.0"},
            "extensionsUsed": ["KHR_lights_punctual"],
            "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional", "color": [1, 1, 1], "intensity": 1}]}},
            "scene": 0,
            "scenes": [{"nodes": [0, 1, 2]}],
            "nodes": [
                {"mesh": 0},
                {"camera": 0, "translation": [0, 0, 2]},
                {"rotation": self.light_rotation, "extensions": {"KHR_lights_punctual": {"light": 0}}},
            ],
            "cameras": [{"type": "perspective", "perspective": {"yfov": std::f64::consts::FRAC_PI_2, "znear": 0.1, "zfar": 10, "aspectRatio": 1}}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3, "material": 0}]}],
            "materials": [material],
            "textures": (0..self.images.len()).map(|i| json!({"source": i, "sampler": 0})).collect::<Vec<_>>(),
            "samplers": [self.sampler],
            "images": images,
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
                {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"},
            ],
            "bufferViews": views,
            "buffers": [{"byteLength": bin.len()}],
        });
        let mut text = document.to_string().into_bytes();
        text.resize(text.len().next_multiple_of(4), b' ');
        let total = 12 + 8 + text.len() + 8 + bin.len();
        let mut glb = b"glTF".to_vec();
        for word in [2, total as u32, text.len() as u32, 0x4E4F_534A] {
            glb.extend(word.to_le_bytes());
        }
        glb.extend(text);
        for word in [bin.len() as u32, 0x004E_4942] {
            glb.extend(word.to_le_bytes());
        }
        glb.extend(bin);
        glb
    }

    /// Renders the model as a 64 × 64 image (no `--shader`).
    fn render(&self) -> (u32, u32, Vec<u8>) {
        self.render_with(&[])
    }

    /// [`Model::render`] with more flags.
    fn render_with(&self, flags: &[&str]) -> (u32, u32, Vec<u8>) {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("model.glb"), self.glb()).unwrap();
        render(dir.path(), &[&["model.glb", "--height", "64", "-o", "out.png"], flags].concat()).0
    }
}

/// `to`'s objects with `from`'s keys merged in, recursively.
fn merge(to: &mut serde_json::Value, from: &serde_json::Value) {
    match (to, from) {
        (serde_json::Value::Object(to), serde_json::Value::Object(from)) => {
            for (key, value) in from {
                merge(to.entry(key.clone()).or_insert(serde_json::Value::Null), value);
            }
        }
        (to, from) => *to = from.clone(),
    }
}

/// The pixels in the middle of the quad's four quarters, in texel order (top row first).
fn quarters(image: &(u32, u32, Vec<u8>)) -> [[u8; 3]; 4] {
    [(24, 24), (40, 24), (24, 40), (40, 40)].map(|(x, y)| pixel(image, x, y))
}

/// The default ambient term: `ka · Ia` = 0.005 · 10.
const AMBIENT: f64 = 0.05;

fn byte(linear: f64) -> u8 {
    (linear.clamp(0.0, 1.0) * 255.0).round() as u8
}

const SRGB_TEXELS: [[u8; 3]; 4] = [[200, 100, 50], [255, 255, 255], [10, 60, 120], [30, 180, 90]];

#[test]
fn a_glb_s_base_colour_texture_is_srgb_decoded_and_multiplied_by_its_factor() {
    let texture = png(2, 2, SRGB_TEXELS.as_flattened());
    let factor = [1.0, 0.5, 1.0];
    let material =
        json!({"pbrMetallicRoughness": {"baseColorFactor": [1.0, 0.5, 1.0, 1.0], "baseColorTexture": {"index": 0}}});
    let drawn = quarters(&Model::new(material, vec![texture]).render());
    // Lit straight on by a light of intensity 1: the linear texel times the factor, plus ambient.
    let expected = SRGB_TEXELS
        .map(|t| [0, 1, 2].map(|c| byte(f64::from(srgb_decode(f32::from(t[c]) / 255.0)) * factor[c] + AMBIENT)));
    assert_eq!(drawn, expected);
    assert_eq!(expected[0], [160, 29, 21], "sRGB (200, 100, 50) is linear (0.578, 0.127, 0.032)");
}

#[test]
fn encoding_srgb_applies_the_srgb_curve_to_a_glb_s_linear_colours() {
    let texture = png(2, 2, SRGB_TEXELS.as_flattened());
    let material = json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}});
    let model = Model::new(material, vec![texture]);
    let linear = quarters(&model.render());
    let srgb = quarters(&model.render_with(&["--encoding", "srgb"]));
    assert_eq!(quarters(&model.render_with(&["--encoding", "linear"])), linear, "linear is the default");
    for (q, texel) in SRGB_TEXELS.iter().enumerate() {
        for c in 0..3 {
            let lit = (f64::from(srgb_decode(f32::from(texel[c]) / 255.0)) + AMBIENT).min(1.0);
            let want = byte(f64::from(srgb_encode(lit as f32)));
            assert!(srgb[q][c].abs_diff(want) <= 1, "quarter {q} channel {c}: {} vs {want}", srgb[q][c]);
        }
    }
    // Dark linear values come out much brighter: (10, 60, 120) is linear (0.003, 0.045, 0.188).
    assert!(srgb[2].iter().zip(linear[2]).all(|(s, l)| *s > l + 30), "{:?} vs {:?}", srgb[2], linear[2]);
}

#[test]
fn a_glb_s_sampler_wrap_mode_is_followed() {
    let texture = png(2, 2, SRGB_TEXELS.as_flattened());
    let material = json!({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}});
    let columns = |wrap: u32| {
        let mut model = Model::new(material.clone(), vec![texture.clone()]);
        model.uv_scale = 2.0;
        model.sampler = json!({"magFilter": 9728, "minFilter": 9728, "wrapS": wrap, "wrapT": wrap});
        let image = model.render();
        // u = 0.25, 0.75, 1.25, 1.75 on the top row: texel columns 0, 1, then as the mode says.
        [20, 28, 36, 44].map(|x| pixel(&image, x, 20) == pixel(&image, 20, 20))
    };
    assert_eq!(columns(10497), [true, false, true, false], "REPEAT");
    assert_eq!(columns(33648), [true, false, false, true], "MIRRORED_REPEAT");
    assert_eq!(columns(33071), [true, false, false, false], "CLAMP_TO_EDGE");
}

/// One texel of a normal map for the normal `n` (unit, tangent space).
fn normal_texel(n: [f64; 3]) -> [u8; 3] {
    n.map(|c| ((c + 1.0) / 2.0 * 255.0).round() as u8)
}

/// The colour a white rough surface with the normal `n` (tangent space, the quad's tangent
/// frame is x, y, z) shows under a light arriving from `towards_light`.
fn lit(n: [f64; 3], towards_light: [f64; 3]) -> u8 {
    let length = n.iter().map(|c| c * c).sum::<f64>().sqrt();
    let cos = (0..3).map(|i| n[i] / length * towards_light[i]).sum::<f64>();
    byte(cos.max(0.0) + AMBIENT)
}

/// The normal a normal map's texel holds, `2 · rgb − 1`.
fn decoded(texel: [u8; 3]) -> [f64; 3] {
    texel.map(|b| 2.0 * f64::from(b) / 255.0 - 1.0)
}

#[test]
fn a_glb_s_normal_texture_tilts_the_normal_in_the_tangent_frame() {
    let (s, c) = (0.3, (1.0f64 - 0.09).sqrt());
    let half = std::f32::consts::FRAC_PI_8;
    // The light travels along (−1, 0, −1) (turned 45° about y) or (0, −1, −1) (−45° about x).
    let from_x = ([0.0, half.sin(), 0.0, half.cos()], [1.0, 0.0, 1.0].map(|v: f64| v / 2f64.sqrt()));
    let from_y = ([-half.sin(), 0.0, 0.0, half.cos()], [0.0, 1.0, 1.0].map(|v: f64| v / 2f64.sqrt()));
    for ((rotation, towards_light), tilt) in
        [(from_x, [s, 0.0, c]), (from_x, [-s, 0.0, c]), (from_y, [0.0, s, c]), (from_y, [0.0, -s, c])]
    {
        let texel = normal_texel(tilt);
        let material = json!({"normalTexture": {"index": 0}});
        let mut model = Model::new(material, vec![png(1, 1, &texel)]);
        model.light_rotation = rotation;
        let drawn = quarters(&model.render());
        let expected = lit(decoded(texel), towards_light);
        assert_eq!(drawn, [[expected; 3]; 4], "normal {tilt:?}");
        // Flat, the light is 45° off the normal: towards the light is brighter, away darker.
        let flat = lit([0.0, 0.0, 1.0], towards_light);
        let towards = tilt[0] * towards_light[0] + tilt[1] * towards_light[1] > 0.0;
        assert_eq!(expected > flat, towards, "normal {tilt:?}: {expected} vs flat {flat}");
        let mut plain = Model::new(json!({}), Vec::new());
        plain.light_rotation = rotation;
        assert_eq!(quarters(&plain.render())[0], [flat; 3], "without a normal map");
    }
}

/// The GAMES101 cow with a `.mtl` naming its texture, in a temporary folder.
fn spot_folder() -> tempfile::TempDir {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/spot");
    let dir = tempfile::tempdir().unwrap();
    let obj = std::fs::read_to_string(assets.join("spot_triangulated_good.obj")).unwrap();
    std::fs::write(dir.path().join("spot.obj"), format!("mtllib spot.mtl\nusemtl spot\n{obj}")).unwrap();
    std::fs::write(dir.path().join("spot.mtl"), "newmtl spot\nmap_Kd spot_texture.png\n").unwrap();
    std::fs::copy(assets.join("spot_texture.png"), dir.path().join("spot_texture.png")).unwrap();
    dir
}

#[test]
fn the_cow_with_its_mtl_just_works() {
    let dir = spot_folder();
    let size = ["--width", "128", "--height", "128"];
    let (auto, stderr) = render(dir.path(), &[&["spot.obj", "-o", "auto.png"][..], &size].concat());
    assert!(!stderr.contains("warning"), "{stderr}");
    let (texture, _) = render(dir.path(), &[&["spot.obj", "--shader", "texture", "-o", "t.png"][..], &size].concat());
    assert_eq!(auto, texture);
    let (plain, _) = render(dir.path(), &[&["spot.obj", "--shader", "blinn-phong", "-o", "b.png"][..], &size].concat());
    assert_ne!(auto, plain);
}
