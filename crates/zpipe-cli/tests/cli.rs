//! The `zpipe` command end to end: outputs, the JSON report, exit codes and, for every kind of
//! bad input, the exact one-line message — with no output file left behind.

use std::path::PathBuf;
use std::process::{Command, Output};

/// A scratch folder with a scene, meshes and an output path, removed when dropped.
struct Sandbox {
    dir: tempfile::TempDir,
}

impl Sandbox {
    fn new() -> Self {
        Self { dir: tempfile::tempdir().expect("create a temporary folder") }
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.path(name);
        std::fs::write(&path, text).expect("write a test file");
        path
    }

    /// Runs `zpipe ARGS` in the sandbox.
    fn run(&self, args: &[&str]) -> Output {
        Command::new(env!("CARGO_BIN_EXE_zpipe")).args(args).current_dir(self.dir.path()).output().expect("run zpipe")
    }

    /// Runs `zpipe render ARGS -o out.png`, expecting failure: returns the exit code and the
    /// single line on stderr, and checks that no output file appeared.
    fn fail(&self, args: &[&str]) -> (i32, String) {
        let mut all = vec!["render"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["-o", "out.png"]);
        let out = self.run(&all);
        assert!(!out.status.success(), "zpipe {all:?} succeeded");
        assert!(!self.path("out.png").exists(), "zpipe {all:?} left an output file");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        (out.status.code().expect("an exit code"), stderr)
    }
}

const TRIANGLE_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

fn scene_with(extra: &str) -> String {
    format!("{extra}\n[[object]]\nmesh = \"builtin:cube\"\n")
}

/// The one error line for input that is wrong at run time (exit 1).
fn runtime_error(sandbox: &Sandbox, args: &[&str]) -> String {
    let (code, stderr) = sandbox.fail(args);
    assert_eq!(code, 1, "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    stderr.trim_end().strip_prefix("zpipe: error: ").unwrap_or_else(|| panic!("no prefix: {stderr}")).to_owned()
}

#[test]
fn no_arguments_renders_the_default_scene_to_output_png() {
    let sandbox = Sandbox::new();
    let out = sandbox.run(&[]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (width, height, rgb) = zpipe_io::image::read_png(&sandbox.path("output.png")).unwrap();
    assert_eq!((width, height), (700, 700));
    let covered = rgb.chunks_exact(3).filter(|p| p != &[0, 0, 0]).count();
    assert_eq!(covered, 60768, "the cow covers what it covers in llvmpipe");
}

#[test]
fn every_png_compression_writes_the_same_pixels_and_harder_ones_smaller_files() {
    let sandbox = Sandbox::new();
    let written = ["fast", "balanced", "high"].map(|level| {
        let output = format!("{level}.png");
        let out = sandbox.run(&["render", "--width", "200", "--height", "200", "--compression", level, "-o", &output]);
        assert!(out.status.success(), "{level}: {}", String::from_utf8_lossy(&out.stderr));
        let path = sandbox.path(&output);
        let size = std::fs::metadata(&path).expect("the PNG was written").len();
        (zpipe_io::image::read_png(&path).unwrap(), size)
    });
    let [(fast, fast_size), (balanced, balanced_size), (high, high_size)] = written;
    assert!(fast == balanced && balanced == high, "the same pixels at every level");
    assert!(balanced_size < fast_size && high_size <= balanced_size, "{fast_size} {balanced_size} {high_size}");
}

/// GAMES101's `./Rasterizer output.png texture` (or `bump`, `displacement`) is
/// `zpipe render --shader texture`: the default scene brings the cow's textures, and the image
/// is the A3 example's.
#[test]
fn the_default_scene_maps_the_cows_textures_for_the_a3_shaders() {
    let sandbox = Sandbox::new();
    let examples = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/games101/a3");
    for shader in ["texture", "bump", "displacement"] {
        let output = format!("{shader}.png");
        let out = sandbox.run(&["render", "--shader", shader, "-o", &output]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let actual = zpipe_io::image::read_png(&sandbox.path(&output)).unwrap();
        let expected = zpipe_io::image::read_png(&examples.join(format!("{shader}.png"))).unwrap();
        assert!(actual == expected, "--shader {shader} differs from examples/games101/a3/{shader}.png");
    }
    let (code, stderr) = sandbox.fail(&["--shader", "normal-map"]);
    assert_eq!(
        (code, stderr.trim_end()),
        (1, "zpipe: error: object 0: shader \"normal-map\" needs material.normal_map")
    );
}

#[test]
fn json_reports_one_object_with_the_documented_fields() {
    let sandbox = Sandbox::new();
    let out = sandbox.run(&["render", "builtin:sphere", "--width", "64", "--height", "32", "--frames", "3", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    let report: serde_json::Value = serde_json::from_str(&stdout).expect("valid JSON");
    for key in [
        "width",
        "height",
        "triangles",
        "frames",
        "threads",
        "lanes",
        "median_ms",
        "min_ms",
        "max_ms",
        "first_ms",
        "covered_pixels",
        "output",
    ] {
        assert!(report.get(key).is_some(), "missing {key} in {stdout}");
    }
    assert_eq!(report["width"], 64);
    assert_eq!(report["height"], 32);
    assert_eq!(report["frames"], 3);
    assert_eq!(report["triangles"], 3968);
    assert_eq!(report["output"], "output.png");
    assert!(["avx512", "avx2", "sse2", "portable"].contains(&report["lanes"].as_str().unwrap()), "{stdout}");
    assert!(report["min_ms"].as_f64() <= report["median_ms"].as_f64());
    // Radius 3/√3 seen from distance 10 at 45°: about 6.7 pixels in a 32-pixel-high image.
    assert!(report["covered_pixels"].as_u64().unwrap() > 100, "the fitted sphere fills the middle");
}

#[test]
fn the_image_does_not_depend_on_threads_or_tile_size() {
    let sandbox = Sandbox::new();
    let render = |extra: &[&str], out: &str| {
        let mut args = vec!["render", "--width", "300", "--height", "200", "-o", out];
        args.extend_from_slice(extra);
        assert!(sandbox.run(&args).status.success());
        std::fs::read(sandbox.path(out)).unwrap()
    };
    let one = render(&["--threads", "1"], "1.png");
    assert_eq!(one, render(&["--threads", "2", "--tile-size", "16"], "2.png"));
    assert_eq!(one, render(&["--threads", "3", "--tile-size", "128"], "3.png"));
    // As many workers as CPUs, each pinned to one of them.
    assert_eq!(one, render(&[], "all.png"));
    assert_eq!(one, render(&["--rasterizer", "reference"], "ref.png"));
}

#[test]
fn flags_override_the_scene() {
    let sandbox = Sandbox::new();
    let scene = sandbox.write("s.toml", &scene_with("[image]\nwidth = 50\nheight = 40\n"));
    let args = ["render", scene.to_str().unwrap(), "--width", "20", "--shader", "depth", "--json"];
    let out = sandbox.run(&args);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!((report["width"].as_u64(), report["height"].as_u64()), (Some(20), Some(40)));
}

/// `--wireframe` turns on the scene's overlay, for `render` and `animate` alike, in the
/// scene's line colour; over the wireframe shader it is refused.
#[test]
fn the_wireframe_flag_turns_the_overlay_on() {
    let sandbox = Sandbox::new();
    let colour = "[render]\nwireframe_color = [1, 0, 0]";
    let plain = sandbox.write("plain.toml", &scene_with(&format!("[image]\nwidth = 64\nheight = 48\n{colour}")));
    let overlay = sandbox
        .write("overlay.toml", &scene_with(&format!("[image]\nwidth = 64\nheight = 48\n{colour}\nwireframe = true")));
    let render = |args: &[&str], out: &str| {
        let out_path = sandbox.path(out);
        let mut all = args.to_vec();
        all.extend_from_slice(&["-o", out_path.to_str().unwrap()]);
        let output = sandbox.run(&all);
        assert!(output.status.success(), "{all:?}: {}", String::from_utf8_lossy(&output.stderr));
        std::fs::read(out_path).unwrap()
    };
    let flagged = render(&["render", plain.to_str().unwrap(), "--wireframe"], "flag.png");
    assert_eq!(flagged, render(&["render", overlay.to_str().unwrap()], "key.png"));
    assert_ne!(flagged, render(&["render", plain.to_str().unwrap()], "plain.png"), "the overlay draws lines");
    let animate = |scene: &PathBuf, flag: &[&str], out: &str| {
        let mut args = vec!["animate", scene.to_str().unwrap(), "--frames", "2"];
        args.extend_from_slice(flag);
        render(&args, out)
    };
    assert_eq!(animate(&plain, &["--wireframe"], "flag.gif"), animate(&overlay, &[], "key.gif"));
    assert_eq!(
        runtime_error(&sandbox, &["builtin:cube", "--shader", "wireframe", "--wireframe"]),
        "the wireframe overlay draws on a shaded surface, and shader \"wireframe\" draws only edges"
    );
}

#[test]
fn degenerate_triangles_are_skipped_silently() {
    let sandbox = Sandbox::new();
    sandbox.write("m.obj", &format!("{TRIANGLE_OBJ}v 2 2 0\nf 1 1 2\nf 1 4 4\n"));
    let out = sandbox.run(&["render", "m.obj", "-o", "out.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(sandbox.path("out.png").exists());
}

#[test]
fn a_failed_run_keeps_an_existing_output() {
    let sandbox = Sandbox::new();
    std::fs::write(sandbox.path("keep.png"), b"precious").unwrap();
    let out = sandbox.run(&["render", "missing.toml", "-o", "keep.png"]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(std::fs::read(sandbox.path("keep.png")).unwrap(), b"precious");
}

#[test]
fn missing_files_are_runtime_errors() {
    let sandbox = Sandbox::new();
    assert_eq!(runtime_error(&sandbox, &["missing.toml"]), "missing.toml: No such file or directory (os error 2)");
    assert_eq!(runtime_error(&sandbox, &["missing.obj"]), "missing.obj: No such file or directory (os error 2)");
    std::fs::create_dir(sandbox.path("folder.obj")).unwrap();
    assert!(runtime_error(&sandbox, &["folder.obj"]).starts_with("folder.obj: "));
}

#[test]
fn bad_meshes_name_file_and_line() {
    let sandbox = Sandbox::new();
    let cases = [
        ("number.obj", "v 0 0 0\nv 1 0.5.0 0\n", "number.obj:2: bad vertex: expected `v x y z` with 3 numbers"),
        (
            "range.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n",
            "range.obj:5: vertex index 9 is out of range (3 in the file; OBJ indices start at 1)",
        ),
        ("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n", "nan.obj:3: vertex coordinate is not a finite number"),
        ("empty.obj", "# nothing here\n", "empty.obj: no triangles (no face has 3 or more vertices)"),
    ];
    for (name, text, message) in cases {
        sandbox.write(name, text);
        assert_eq!(runtime_error(&sandbox, &[name]), message);
    }
}

#[test]
fn bad_scenes_name_the_key() {
    let sandbox = Sandbox::new();
    let cases = [
        ("[camera]\nfov_y = 200\n", "[camera].fov_y"),
        ("[camera]\nnear = 0.0\n", "[camera].near"),
        ("[camera]\nnear = 2.0\nfar = 1.0\n", "[camera].far"),
        ("[image]\nwidth = 0\n", "[image].width"),
        ("[image]\nheight = 16385\n", "[image].height"),
        ("[render]\nshadows = true\n", "[render]"),
        ("[render]\ncull = 3\n", "[render].cull"),
    ];
    for (text, key) in cases {
        sandbox.write("s.toml", &scene_with(text));
        let message = runtime_error(&sandbox, &["s.toml"]);
        assert!(message.starts_with(&format!("s.toml: {key}: ")), "{text:?} gave {message:?}");
    }
    sandbox.write("m.toml", "[[object]]\nmesh = \"nowhere.obj\"\n");
    assert!(runtime_error(&sandbox, &["m.toml"]).starts_with("m.toml: [[object]] #1.mesh: no such file"));
}

#[test]
fn usage_errors_exit_with_2() {
    let sandbox = Sandbox::new();
    for args in [
        &["--width", "0"][..],
        &["--height", "16385"],
        &["--shader", "toon"],
        &["--threads", "0"],
        &["--bogus"],
        &["--memory-limit", "4XB"],
        &["--compression", "9"],
    ] {
        let (code, stderr) = sandbox.fail(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
    }
}

#[test]
fn help_is_there_for_every_subcommand() {
    let sandbox = Sandbox::new();
    for args in [&["--help"][..], &["render", "--help"]] {
        let out = sandbox.run(args);
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage: zpipe"));
    }
}

#[test]
fn a_render_over_the_memory_limit_is_refused_before_it_starts() {
    let sandbox = Sandbox::new();
    assert_eq!(
        runtime_error(&sandbox, &["--width", "16384", "--height", "16384"]),
        "rendering 16384×16384 (5856 triangles) needs about 5.8 GiB (image 5.8 GiB, geometry 1.9 MiB), over the \
         memory limit of 4.0 GiB; raise it with --memory-limit"
    );
    let message = runtime_error(&sandbox, &["--width", "1920", "--height", "1080", "--memory-limit", "20MiB"]);
    assert!(message.ends_with("over the memory limit of 20.0 MiB; raise it with --memory-limit"), "{message}");
    let out = sandbox.run(&["render", "--width", "1920", "--height", "1080", "--memory-limit", "1GiB", "-o", "a.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_scene_of_more_objects_than_a_frame_can_number_is_refused_before_it_starts() {
    let sandbox = Sandbox::new();
    sandbox.write("triangle.obj", TRIANGLE_OBJ);
    // One chunk of triangles per object of one triangle: one too many.
    let (max, n) = (zpipe::draw::MAX_CHUNKS, zpipe::draw::MAX_CHUNKS + 1);
    sandbox.write("many.toml", &"[[object]]\nmesh = \"triangle.obj\"\n".repeat(n));
    assert_eq!(
        runtime_error(&sandbox, &["many.toml"]),
        format!(
            "the scene's {n} objects ({n} triangles) take {n} chunks of triangles, over the {max} that a frame can \
             number; merge objects into fewer meshes"
        )
    );
}

#[test]
fn a_mesh_over_the_memory_limit_is_refused_before_it_is_loaded() {
    let sandbox = Sandbox::new();
    let mut grid = String::new();
    let n = 100;
    for j in 0..=n {
        for i in 0..=n {
            grid.push_str(&format!("v {i} {j} 0\n"));
        }
    }
    for a in (0..n).flat_map(|j| (0..n).map(move |i| j * (n + 1) + i + 1)) {
        grid.push_str(&format!("f {a} {} {}\nf {a} {} {}\n", a + 1, a + n + 2, a + n + 2, a + n + 1));
    }
    sandbox.write("grid.obj", &grid);
    assert_eq!(
        runtime_error(&sandbox, &["grid.obj", "--memory-limit", "1MiB"]),
        "grid.obj: 20000 triangles need about 11.6 MiB loaded and drawn, over the memory limit of 1.0 MiB"
    );
    sandbox.write("grid.toml", "[[object]]\nmesh = \"grid.obj\"\n");
    let message = runtime_error(&sandbox, &["grid.toml", "--memory-limit", "1MiB"]);
    assert!(message.starts_with("grid.obj: 20000 triangles need about"), "{message}");
    let out = sandbox.run(&["render", "grid.obj", "--memory-limit", "64MiB", "-o", "a.png"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_glb_renders_through_its_own_camera_and_aspect_ratio() {
    let sandbox = Sandbox::new();
    let glb = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../zpipe-io/tests/data/gltf/quad.glb");
    let out = sandbox.run(&["render", &glb.to_string_lossy(), "-o", "out.png"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // The camera's aspect ratio 1.5 at the default height of 700.
    assert!(stderr.contains("(1050×700, 2 triangles"), "{stderr}");
    assert!(stderr.contains("warning: light 2 is a spot light"), "{stderr}");
    let out = sandbox.run(&["render", &glb.to_string_lossy(), "-o", "out.png", "--height", "100"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("(150×100, 2 triangles"), "the width follows the height");
}

#[test]
fn a_missing_material_library_is_one_warning_naming_the_mtllib_line() {
    let sandbox = Sandbox::new();
    sandbox.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib gone.mtl\nusemtl red\nf 1 2 3\n");
    let out = sandbox.run(&["render", "m.obj", "-o", "out.png"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let warnings: Vec<&str> = stderr.lines().filter(|l| l.contains("warning")).collect();
    assert_eq!(
        warnings,
        ["zpipe: warning: m.obj:4: material library \"gone.mtl\" not found; using the default material"]
    );
    assert!(sandbox.path("out.png").exists());
}
