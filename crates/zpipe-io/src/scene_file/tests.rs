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

#[test]
fn unknown_keys_and_tables_list_the_allowed_keys() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("foo = 1", "top level: unknown key \"foo\" (allowed: image, camera, render, light, object, animation)"),
        ("[foo]", "top level: unknown table \"foo\" (allowed: image, camera, render, light, object, animation)"),
        ("[image]\ndepth = 8", "[image]: unknown key \"depth\" (allowed: width, height, samples, background)"),
        ("[camera]\nzoom = 2", "[camera]: unknown key \"zoom\" (allowed: eye, target, up, fov_y, near, far)"),
        (
            "[render]\nshadows = true",
            "[render]: unknown key \"shadows\" (allowed: visibility, shader, frequency, cull, lighting, \
             ambient, ambient_per_light, output, antialias, wireframe, wireframe_color)",
        ),
        ("[[light]]\ncolor = 1", "[[light]] #1: unknown key \"color\" (allowed: type, position, direction, intensity)"),
        (
            &format!("{obj}\ncolor = 1"),
            "[[object]] #1: unknown key \"color\" (allowed: mesh, scale, rotate, translate, normals, material)",
        ),
        (
            &format!("{obj}\n[object.texture]"),
            "[[object]] #1: unknown table \"texture\" (allowed: mesh, scale, rotate, translate, normals, material)",
        ),
        (
            &format!("{obj}\nrotate = {{ angle = 9 }}"),
            "[[object]] #1.rotate: unknown key \"angle\" (allowed: axis, degrees)",
        ),
        (
            &format!("{obj}\n[object.material]\nroughness = 1"),
            "[[object]] #1.material: unknown key \"roughness\" (allowed: ka, kd, ks, shininess, texture, height_map, \
             normal_map, filter, wrap, texture_encoding)",
        ),
    ]);
}

#[test]
fn wrong_types_say_what_was_found() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("image = 5", "[image]: expected a table, got an integer (5)"),
        ("[[camera]]", "[camera]: expected a table, got an array of 1 element"),
        ("[image]\nwidth = 700.5", "[image].width: expected an integer, got a float (700.5)"),
        ("[image]\nwidth = 700.0", "[image].width: expected an integer, got a float (700.0)"),
        ("[image]\nheight = \"700\"", "[image].height: expected an integer, got \"700\""),
        ("[image]\nsamples = true", "[image].samples: expected an integer, got a boolean (true)"),
        ("[camera]\nfov_y = true", "[camera].fov_y: expected a number, got a boolean (true)"),
        ("[camera]\neye = [0, false, 10]", "[camera].eye[1]: expected a number, got a boolean (false)"),
        ("[camera]\nnear = 1979-05-27", "[camera].near: expected a number, got a date-time (1979-05-27)"),
        ("[camera]\ntarget = \"origin\"", "[camera].target: expected an array of 3 numbers, got \"origin\""),
        ("[render]\nambient_per_light = 1", "[render].ambient_per_light: expected true or false, got an integer (1)"),
        ("[render]\nwireframe = \"yes\"", "[render].wireframe: expected true or false, got \"yes\""),
        (
            "[render]\nwireframe_color = \"red\"",
            "[render].wireframe_color: expected an array of 3 numbers, got \"red\"",
        ),
        ("[render]\ncull = 1", "[render].cull: expected one of \"none\", \"back\", \"front\", got an integer (1)"),
        (
            "[render]\nshader = \"phong\"",
            "[render].shader: expected one of \"blinn-phong\", \"normal\", \"depth\", \"unlit\", \"wireframe\", \
             \"texture\", \"bump\", \"displacement\", \"normal-map\", got \"phong\"",
        ),
        (
            "[render]\nvisibility = \"painters\"",
            "[render].visibility: expected one of \"z-buffer\", \"painter\", got \"painters\"",
        ),
        (
            "[render]\nfrequency = \"smooth\"",
            "[render].frequency: expected one of \"flat\", \"gouraud\", \"phong\", got \"smooth\"",
        ),
        ("[render]\nlighting = \"view\"", "[render].lighting: expected one of \"world\", \"games101\", got \"view\""),
        ("[render]\noutput = \"gamma\"", "[render].output: expected one of \"linear\", \"srgb\", got \"gamma\""),
        (
            &format!("{obj}\nnormals = \"vertex\""),
            "[[object]] #1.normals: expected one of \"auto\", \"file\", \"face\", \"smooth\", got \"vertex\"",
        ),
        (
            &format!("{obj}\nscale = \"big\""),
            "[[object]] #1.scale: expected a number or an array of 3 numbers, got \"big\"",
        ),
        (
            &format!("{obj}\nscale = true"),
            "[[object]] #1.scale: expected a number or an array of 3 numbers, got a boolean (true)",
        ),
        (&format!("{obj}\nrotate = 90"), "[[object]] #1.rotate: expected a table, got an integer (90)"),
        (
            &format!("{obj}\nrotate = {{ degrees = \"90\" }}"),
            "[[object]] #1.rotate.degrees: expected a number, got \"90\"",
        ),
        (&format!("{obj}\nmaterial = [1]"), "[[object]] #1.material: expected a table, got an array of 1 element"),
        (
            &format!("{obj}\nmaterial = {{ kd = 0.5 }}"),
            "[[object]] #1.material.kd: expected an array of 3 numbers, got a float (0.5)",
        ),
    ]);
}

#[test]
fn numbers_must_be_finite_and_fit_in_an_f32() {
    check_errors(&[
        ("[camera]\nfov_y = nan", "[camera].fov_y: must be finite, got nan"),
        ("[camera]\neye = [inf, 0, 10]", "[camera].eye[0]: must be finite, got inf"),
        (
            "[[object]]\nmesh = \"builtin:cube\"\ntranslate = [0, -inf, 0]",
            "[[object]] #1.translate[1]: must be finite, got -inf",
        ),
        (
            "[[light]]\nintensity = [1e39, 1, 1]",
            "[[light]] #1.intensity[0]: too large for a 32-bit float (at most 3.4e38), got 1e39",
        ),
    ]);
}

#[test]
fn out_of_range_values_say_the_range() {
    let obj = "[[object]]\nmesh = \"builtin:cube\"";
    check_errors(&[
        ("[image]\nwidth = 0", "[image].width: expected an integer in 1..=16384, got 0"),
        ("[image]\nwidth = -700", "[image].width: expected an integer in 1..=16384, got -700"),
        ("[image]\nheight = 16385", "[image].height: expected an integer in 1..=16384, got 16385"),
        ("[image]\nsamples = 3", "[image].samples: must be 1, 2, 4, 8 or 16, got 3"),
        ("[image]\nsamples = 0", "[image].samples: must be 1, 2, 4, 8 or 16, got 0"),
        ("[image]\nsamples = 32", "[image].samples: must be 1, 2, 4, 8 or 16, got 32"),
        ("[image]\nbackground = [0, 1.5, 0]", "[image].background[1]: expected a number in [0, 1], got 1.5"),
        ("[image]\nbackground = [-0.1, 0, 0]", "[image].background[0]: expected a number in [0, 1], got -0.1"),
        ("[camera]\nfov_y = 200", "[camera].fov_y: expected a number in (0, 180), got 200"),
        ("[camera]\nfov_y = 180.0", "[camera].fov_y: expected a number in (0, 180), got 180"),
        ("[camera]\nfov_y = 0", "[camera].fov_y: expected a number in (0, 180), got 0"),
        ("[camera]\nnear = 0", "[camera].near: expected a number > 0, got 0"),
        ("[camera]\nnear = -1.5", "[camera].near: expected a number > 0, got -1.5"),
        ("[camera]\nfar = 0.05", "[camera].far: expected a number greater than near (0.1), got 0.05"),
        ("[camera]\nfar = 0.1", "[camera].far: expected a number greater than near (0.1), got 0.1"),
        ("[camera]\nnear = 2\nfar = 1", "[camera].far: expected a number greater than near (2), got 1"),
        ("[camera]\nnear = 100", "[camera]: far (50) must be greater than near (100)"),
        ("[render]\nambient = [-1, 0, 0]", "[render].ambient[0]: expected a number >= 0, got -1"),
        ("[render]\nwireframe_color = [0, 0, 2]", "[render].wireframe_color[2]: expected a number in [0, 1], got 2"),
        (
            "[[light]]\n[[light]]\nintensity = [1, 1, -0.5]",
            "[[light]] #2.intensity[2]: expected a number >= 0, got -0.5",
        ),
        (&format!("{obj}\nmaterial.ka = [-1, 0, 0]"), "[[object]] #1.material.ka[0]: expected a number >= 0, got -1"),
        (&format!("{obj}\nmaterial.ks = [0, 0, -1]"), "[[object]] #1.material.ks[2]: expected a number >= 0, got -1"),
        (&format!("{obj}\nmaterial.shininess = 0"), "[[object]] #1.material.shininess: expected a number > 0, got 0"),
        (
            &format!("{CUBE}{CUBE}{obj}\n[object.material]\nkd = [0, -0.25, 0]"),
            "[[object]] #3.material.kd[1]: expected a number >= 0, got -0.25",
        ),
        (&format!("{obj}\nscale = 0"), "[[object]] #1.scale: expected a non-zero number, got 0"),
        (&format!("{obj}\nscale = [1, 0.0, 1]"), "[[object]] #1.scale[1]: expected a non-zero number, got 0"),
        (
            &format!("{obj}\nrotate.axis = [0, 0, 0]"),
            "[[object]] #1.rotate.axis: expected a non-zero axis, got [0, 0, 0]",
        ),
    ]);
}

#[test]
fn arrays_must_have_3_elements() {
    check_errors(&[
        ("[camera]\neye = [0, 0]", "[camera].eye: expected an array of 3 numbers, got an array of 2 elements"),
        ("[camera]\nup = [0, 1, 0, 0]", "[camera].up: expected an array of 3 numbers, got an array of 4 elements"),
        ("[image]\nbackground = []", "[image].background: expected an array of 3 numbers, got an array of 0 elements"),
        (
            "[[object]]\nmesh = \"builtin:cube\"\ntranslate = [1]",
            "[[object]] #1.translate: expected an array of 3 numbers, got an array of 1 element",
        ),
    ]);
}

#[test]
fn the_wireframe_overlay_needs_a_shaded_surface() {
    check_errors(&[(
        "[render]\nshader = \"wireframe\"\nwireframe = true",
        "[render].wireframe: the overlay draws on a shaded surface, and shader \"wireframe\" draws only edges",
    )]);
    let colour_alone = parse(&format!("[render]\nwireframe_color = [1, 1, 1]\n{CUBE}")).unwrap();
    assert!(!colour_alone.render.wireframe, "a colour alone sets the colour, for --wireframe, and no overlay");
    assert_eq!(colour_alone.render.wireframe_color, Vec3::ONE);
}

#[test]
fn the_camera_must_see_something() {
    check_errors(&[
        ("[camera]\neye = [1, 2, 3]\ntarget = [1, 2, 3]", "[camera]: eye and target are the same point [1, 2, 3]"),
        (
            "[camera]\nup = [0, 0, 1]",
            "[camera]: up [0, 0, 1] is zero or parallel to the view direction target - eye = [0, 0, -10]",
        ),
        (
            "[camera]\nup = [0, 0, 0]",
            "[camera]: up [0, 0, 0] is zero or parallel to the view direction target - eye = [0, 0, -10]",
        ),
    ]);
}

#[test]
fn lights_are_an_array_of_at_most_256_tables() {
    let most = "[[light]]\n".repeat(MAX_LIGHTS);
    assert_eq!(parse(&format!("{most}{CUBE}")).unwrap().lights.len(), MAX_LIGHTS);
    check_errors(&[
        (&format!("{most}[[light]]"), "[[light]]: expected at most 256 tables, got 257"),
        ("[light]\nposition = [0, 0, 0]", "[[light]]: write [[light]] (an array of tables), not [light]"),
        ("light = 3", "[[light]]: expected an array of tables, got an integer (3)"),
        ("light = [1]", "[[light]] #1: expected a table, got an integer (1)"),
    ]);
}

#[test]
fn every_object_names_an_existing_mesh() {
    let none = "scene.toml: [[object]]: a scene needs at least one [[object]] with a mesh";
    assert_eq!(error(""), none);
    assert_eq!(error("object = []"), none);
    assert_eq!(
        error("[object]\nmesh = \"builtin:cube\""),
        "scene.toml: [[object]]: write [[object]] (an array of tables), not [object]"
    );
    let missing = "missing (every object names its mesh: an OBJ path or builtin:NAME)";
    let string = "expected a non-empty string (an OBJ path or builtin:NAME)";
    check_errors(&[
        ("[[object]]\nscale = 2", &format!("[[object]] #1.mesh: {missing}")),
        (&format!("{CUBE}[[object]]"), &format!("[[object]] #2.mesh: {missing}")),
        ("[[object]]\nmesh = \"\"", &format!("[[object]] #1.mesh: {string}, got \"\"")),
        ("[[object]]\nmesh = 3", &format!("[[object]] #1.mesh: {string}, got an integer (3)")),
        (
            "[[object]]\nmesh = \"builtin:teapot\"",
            "[[object]] #1.mesh: no such built-in mesh \"builtin:teapot\" (built-ins: cube, sphere, plane, spot)",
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

#[test]
fn bad_animation_values_name_the_key() {
    check_errors(&[
        ("[animation]\nspeed = 2", "[animation]: unknown key \"speed\" (allowed: axis, orbit, angle, frames, fps)"),
        ("[animation]\naxis = [0, 0, 0]", "[animation].axis: expected a non-zero axis, got [0, 0, 0]"),
        ("[animation]\naxis = [0, 1]", "[animation].axis: expected an array of 3 numbers, got an array of 2 elements"),
        ("[animation]\nframes = 0", "[animation].frames: expected an integer in 1..=100000, got 0"),
        ("[animation]\nframes = 2.5", "[animation].frames: expected an integer, got a float (2.5)"),
        ("[animation]\nfps = 0", "[animation].fps: expected an integer in 1..=1000, got 0"),
        ("[animation]\nfps = 1001", "[animation].fps: expected an integer in 1..=1000, got 1001"),
        ("[animation]\nangle = \"90\"", "[animation].angle: expected a number, got \"90\""),
        ("[animation]\norbit = \"light\"", "[animation].orbit: expected one of \"object\", \"camera\", got \"light\""),
        ("animation = 1", "[animation]: expected a table, got an integer (1)"),
    ]);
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
