//! Scene-file tests: every key, every default, every kind of error and its exact message.

use std::fs;
use std::path::PathBuf;
use std::sync::Arc;

use glam::{DVec3, Vec3};
use zpipe::{
    Animation, Antialias, Camera, CullMode, DirectionalLight, Encoding, Frequency, ImageSettings, Light, Lighting,
    Material, Mesh, NormalsMode, Object, Orbit, PointLight, RenderSettings, Rotation, Transform, Visibility,
};

use super::*;
use crate::load_mesh;

mod errors;

const CUBE: &str = "[[object]]\nmesh = \"builtin:cube\"\n";
const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

fn parse(text: &str) -> Result<Scene> {
    parse_scene(text, Path::new("scene.toml"), Path::new("."))
}

fn error(text: &str) -> String {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Each case's text, followed by a valid object, gives `scene.toml: {message}`.
fn check_errors(cases: &[(&str, &str)]) {
    for (text, expected) in cases {
        let text = format!("{text}\n{CUBE}");
        assert_eq!(error(&text), format!("scene.toml: {expected}"), "for:\n{text}");
    }
}

fn builtin(name: &str) -> Arc<Mesh> {
    Arc::new(load_mesh(&format!("builtin:{name}"), Path::new(".")).unwrap())
}

/// A temporary folder holding `files` (paths relative to it); the scene goes to
/// `scenes/scene.toml`, whose path is returned with the folder.
fn folder_with(scene: &str, files: &[(&str, &str)]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files.iter().chain([&("scenes/scene.toml", scene)]) {
        let path = dir.path().join(name);
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }
    let scene = dir.path().join("scenes/scene.toml");
    (dir, scene)
}

const FULL: &str = r#"
[image]
width = 320
height = 240
samples = 4
background = [0.25, 0.5, 1]

[camera]
eye = [1, 2, 3]
target = [0.0, 0.5, 0.0]
up = [0, 0, 1]
fov_y = 60
near = 0.5
far = 100.0

[render]
visibility = "painter"
shader = "normal"
frequency = "gouraud"
cull = "back"
lighting = "games101"
ambient = [1, 2, 3]
ambient_per_light = true
output = "srgb"
antialias = "ssaa"
wireframe = true
wireframe_color = [1, 0.5, 0]

[[light]]
position = [1, 2, 3]
intensity = [4, 5, 6]

[[light]]
intensity = [7, 8, 9]

[[light]]
type = "directional"
direction = [0, 0, -2]
intensity = [0.5, 0.25, 1]

[[object]]
mesh = "builtin:sphere"
scale = [1, 2, 3]
rotate = { axis = [0, 0, 2], degrees = 90 }
translate = [-1, 0, 1.5]
normals = "smooth"
[object.material]
ka = [0.1, 0.2, 0.3]
kd = [0.4, 0.5, 0.6]
ks = [0.7, 0.8, 0.9]
shininess = 32

[[object]]
mesh = "builtin:cube"
scale = 2.5
"#;

#[test]
fn a_full_file_sets_every_value() {
    let scene = parse(FULL).unwrap();
    assert_eq!(
        scene.image,
        ImageSettings { width: 320, height: 240, samples: 4, background: Vec3::new(0.25, 0.5, 1.0) }
    );
    let camera = Camera {
        eye: DVec3::new(1.0, 2.0, 3.0),
        target: DVec3::new(0.0, 0.5, 0.0),
        up: DVec3::Z,
        fov_y_degrees: 60.0,
        near: 0.5,
        far: 100.0,
    };
    assert_eq!(scene.camera, camera);
    let render = RenderSettings {
        visibility: Visibility::Painter,
        shader: ShaderKind::Normal,
        frequency: Frequency::Gouraud,
        cull: CullMode::Back,
        lighting: Lighting::Games101,
        ambient: Vec3::new(1.0, 2.0, 3.0),
        ambient_per_light: true,
        output: Encoding::Srgb,
        antialias: Antialias::Ssaa,
        wireframe: true,
        wireframe_color: Vec3::new(1.0, 0.5, 0.0),
    };
    assert_eq!(scene.render, render);
    let lights = [
        Light::Point(PointLight { position: Vec3::new(1.0, 2.0, 3.0), intensity: Vec3::new(4.0, 5.0, 6.0) }),
        Light::Point(PointLight { position: Vec3::splat(20.0), intensity: Vec3::new(7.0, 8.0, 9.0) }),
        Light::Directional(DirectionalLight { direction: Vec3::NEG_Z, intensity: Vec3::new(0.5, 0.25, 1.0) }),
    ];
    assert_eq!(scene.lights, lights, "each key of a light defaults separately");

    let [sphere, cube] = scene.objects.as_slice() else { panic!("two objects") };
    assert_eq!(sphere.mesh, builtin("sphere"));
    let transform = Transform {
        scale: DVec3::new(1.0, 2.0, 3.0),
        rotation: Rotation { axis: DVec3::Z, degrees: 90.0 },
        translation: DVec3::new(-1.0, 0.0, 1.5),
    };
    assert_eq!(sphere.transform, transform);
    assert_eq!(sphere.normals, NormalsMode::Smooth);
    let material = Material {
        ka: Vec3::new(0.1, 0.2, 0.3),
        kd: Vec3::new(0.4, 0.5, 0.6),
        ks: Vec3::new(0.7, 0.8, 0.9),
        shininess: 32.0,
    };
    assert_eq!(sphere.material, material);
    assert_eq!(cube.transform, Transform { scale: DVec3::splat(2.5), ..Transform::default() });
    assert_eq!(cube.material, Material::default());
}

#[test]
fn a_minimal_file_gives_the_defaults() {
    let expected = Scene::new(vec![Object::new(builtin("cube"))]);
    let scene = parse(CUBE).unwrap();
    assert_eq!(scene, expected);
    assert_eq!(scene.lights, Light::GAMES101);
    assert_eq!(scene.objects[0].transform, Transform::default());
    // Empty tables are as good as absent ones.
    let empty = format!("[image]\n[camera]\n[render]\n{CUBE}rotate = {{}}\n[object.material]\n");
    assert_eq!(parse(&empty).unwrap(), expected);
}

#[test]
fn an_empty_light_array_means_no_lights() {
    assert_eq!(parse(&format!("light = []\n{CUBE}")).unwrap().lights, []);
}

#[test]
fn objects_naming_one_builtin_share_its_mesh() {
    let text = format!("{CUBE}{CUBE}[[object]]\nmesh = \"builtin:plane\"\n");
    let scene = parse(&text).unwrap();
    let [a, b, c] = scene.objects.as_slice() else { panic!("three objects") };
    assert!(Arc::ptr_eq(&a.mesh, &b.mesh));
    assert!(!Arc::ptr_eq(&a.mesh, &c.mesh));
}

#[test]
fn relative_mesh_paths_start_at_the_scene_files_folder() {
    let scene = "[[object]]\nmesh = \"tri.obj\"\n[[object]]\nmesh = \"../models/tri.obj\"\n\
                 [[object]]\nmesh = \"./tri.obj\"\n[[object]]\nmesh = \"../scenes/tri.obj\"\n";
    let files = [("scenes/tri.obj", TRIANGLE_OBJ), ("models/tri.obj", TRIANGLE_OBJ)];
    let (_dir, path) = folder_with(scene, &files);
    let scene = load_scene(&path).unwrap();
    let [a, b, c, d] = scene.objects.as_slice() else { panic!("four objects") };
    assert_eq!(a.mesh.triangles().len(), 1);
    assert!(!Arc::ptr_eq(&a.mesh, &b.mesh), "two files, even with the same contents");
    assert!(Arc::ptr_eq(&a.mesh, &c.mesh) && Arc::ptr_eq(&a.mesh, &d.mesh), "one file, three spellings");
}

#[test]
fn missing_mesh_files_and_folders_say_where_the_path_led() {
    let hint = "relative paths start at the scene file's folder";
    let cases = [
        ("nope.obj", "no such file \"nope.obj\"", "scenes/nope.obj"),
        ("../gone/./x.obj", "no such file \"../gone/./x.obj\"", "gone/x.obj"),
        ("../models", "\"../models\" is a directory, not an OBJ file", "models"),
    ];
    for (mesh, problem, resolved) in cases {
        let (dir, path) = folder_with(&format!("[[object]]\nmesh = {mesh:?}\n"), &[("models/a.obj", TRIANGLE_OBJ)]);
        let resolved = dir.path().join(resolved);
        let expected =
            format!("{}: [[object]] #1.mesh: {problem} (resolved to {}; {hint})", path.display(), resolved.display());
        assert_eq!(load_scene(&path).unwrap_err().to_string(), expected);
    }
}

#[test]
fn mesh_errors_come_back_unchanged() {
    let (dir, path) = folder_with("[[object]]\nmesh = \"bad.obj\"\n", &[("scenes/bad.obj", "v 0 0 0\nf 1 2 3\n")]);
    let err = load_scene(&path).unwrap_err();
    assert!(matches!(&err, Error::Syntax { file, line: 2, .. } if *file == dir.path().join("scenes/bad.obj")), "{err}");
}

#[test]
fn an_unreadable_scene_file_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("none.toml");
    assert!(matches!(load_scene(&path), Err(Error::Io { path: p, .. }) if p == path));
}

#[test]
fn toml_syntax_errors_give_their_line() {
    for (text, line) in [("[image]\nwidth = 1\n\nscale = \n", 4), ("[image]\nwidth = 1\nwidth = 2\n", 3)] {
        match parse(text) {
            Err(Error::Syntax { file, line: l, message }) => {
                assert_eq!((file.as_path(), l), (Path::new("scene.toml"), line), "{message}");
                assert!(!message.is_empty() && !message.contains('\n'), "{message:?}");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn no_prefix_of_a_valid_file_panics() {
    let mut end = 0;
    for line in FULL.split_inclusive('\n') {
        end += line.len();
        let _ = parse(&FULL[..end]);
    }
}

const SPOT: &str = "[[object]]\nmesh = \"builtin:spot\"\n";

#[test]
fn texture_keys_load_each_image_once_and_set_the_sampler() {
    let text = format!(
        "[render]\nshader = \"displacement\"\n{SPOT}[object.material]\ntexture = \"builtin:spot_texture\"\n\
         height_map = \"builtin:spot_hmap\"\nfilter = \"bilinear\"\nwrap = \"mirror\"\n\
         {SPOT}[object.material]\nheight_map = \"builtin:spot_hmap\"\n"
    );
    let scene = parse(&text).unwrap();
    let (a, b) = (&scene.objects[0].maps, &scene.objects[1].maps);
    assert_eq!(a.sampler, zpipe::Sampler::BILINEAR.with_wrap(zpipe::Wrap::Mirror));
    assert_eq!(b.sampler, zpipe::Sampler::TRILINEAR, "the default");
    assert_eq!(a.diffuse.as_ref().map(|t| (t.width(), t.height())), Some((1024, 1024)));
    assert!(Arc::ptr_eq(a.height.as_ref().unwrap(), b.height.as_ref().unwrap()), "one image, loaded once");
    assert!(b.diffuse.is_none() && b.normal.is_none());
}

#[test]
fn texture_paths_start_at_the_scene_files_folder_and_srgb_decodes() {
    // A 1 × 1 PNG of grey 188, written by zpipe's own encoder.
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("grey.png");
    crate::image::write_png(&png, 1, 1, &[188, 188, 188]).unwrap();
    let bytes = fs::read(&png).unwrap();
    let scene_text = format!("{SPOT}[object.material]\ntexture = \"../grey.png\"\ntexture_encoding = \"srgb\"\n");
    let (_keep, scene) = folder_with(&scene_text, &[]);
    fs::write(scene.parent().unwrap().parent().unwrap().join("grey.png"), bytes).unwrap();
    let loaded = load_scene(&scene).unwrap();
    let texel = loaded.objects[0].maps.diffuse.as_ref().unwrap().texel(0, 0, 0);
    assert!((texel - Vec3::splat(0.5)).abs().max_element() < 3e-3, "{texel}");
}

#[test]
fn bad_texture_keys_name_the_key() {
    check_errors(&[
        (
            &format!("{SPOT}[object.material]\ntexture = 3"),
            "[[object]] #1.material.texture: expected a non-empty string (a PNG or JPEG path, or builtin:NAME), \
             got an integer (3)",
        ),
        (
            &format!("{SPOT}[object.material]\nnormal_map = \"builtin:bricks\""),
            "[[object]] #1.material.normal_map: no such built-in texture \"builtin:bricks\" (built-ins: spot_texture, \
             spot_hmap)",
        ),
        (
            &format!("{SPOT}[object.material]\nwrap = \"tile\""),
            "[[object]] #1.material.wrap: expected one of \"repeat\", \"clamp\", \"mirror\", got \"tile\"",
        ),
        (
            &format!("[render]\nshader = \"texture\"\n{SPOT}"),
            "[[object]] #1.material.texture: missing (shader \"texture\" maps it)",
        ),
    ]);
}

#[test]
fn a_directional_light_defaults_to_white_from_above_and_has_no_position() {
    let scene = parse(&format!("[[light]]\ntype = \"directional\"\n{CUBE}")).unwrap();
    assert_eq!(scene.lights, [Light::Directional(DirectionalLight { direction: Vec3::NEG_Y, intensity: Vec3::ONE })]);
    check_errors(&[
        (
            "[[light]]\ntype = \"directional\"\nposition = [0, 0, 1]",
            "[[light]] #1.position: a directional light has no position",
        ),
        ("[[light]]\ndirection = [0, 0, 1]", "[[light]] #1.direction: a point light has no direction"),
        (
            "[[light]]\ntype = \"directional\"\ndirection = [0, 0, 0]",
            "[[light]] #1.direction: expected a non-zero direction, got [0, 0, 0]",
        ),
        ("[[light]]\ntype = \"spot\"", "[[light]] #1.type: expected one of \"point\", \"directional\", got \"spot\""),
    ]);
}

#[test]
fn the_animation_table_sets_the_turntable() {
    let text =
        format!("[animation]\naxis = [0, 0, 2]\norbit = \"camera\"\nangle = -30.5\nframes = 12\nfps = 24\n{CUBE}");
    let animation = parse(&text).unwrap().animation;
    let expected = Animation { axis: DVec3::Z, orbit: Orbit::Camera, degrees: -30.5, frames: 12, fps: 24 };
    assert_eq!(animation, expected);
    assert_eq!(parse(CUBE).unwrap().animation, Animation::DEFAULT);
}
