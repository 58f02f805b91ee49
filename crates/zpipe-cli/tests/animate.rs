//! `zpipe animate`: the outputs decode to the frames asked for, the frames are the renders of
//! the scene at each turntable angle, and no thread count or bad input changes that.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A small, fast animation of an asymmetric mesh.
const SMALL: [&str; 5] = ["--width", "48", "--height", "40", "--frames"];

fn zpipe(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_zpipe")).args(args).output().expect("run zpipe")
}

/// Runs zpipe and checks that it succeeded.
fn ok(args: &[&str]) {
    let output = zpipe(args);
    assert!(output.status.success(), "{args:?}: {}", String::from_utf8_lossy(&output.stderr));
}

fn path(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

/// A GIF's frames as RGB8, with each frame's size and delay.
struct Gif {
    frames: Vec<Vec<u8>>,
    sizes: Vec<(u16, u16)>,
    delays: Vec<u16>,
}

fn read_gif(file: &Path) -> Gif {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(file).expect("open the GIF")).expect("a GIF");
    let mut gif = Gif { frames: Vec::new(), sizes: Vec::new(), delays: Vec::new() };
    while let Some(frame) = decoder.read_next_frame().expect("a GIF frame") {
        gif.frames.push(frame.buffer.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect());
        gif.sizes.push((frame.width, frame.height));
        gif.delays.push(frame.delay);
    }
    assert_eq!(decoder.repeat(), gif::Repeat::Infinite, "loops forever");
    gif
}

/// An APNG's frames as RGB8, and its frame count and plays from `acTL`.
fn read_apng(file: &Path) -> (Vec<Vec<u8>>, (u32, u32)) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(file).expect("open the PNG")));
    let mut reader = decoder.read_info().expect("a PNG");
    let control = reader.info().animation_control.expect("an animated PNG");
    let mut frames = Vec::new();
    for _ in 0..control.num_frames {
        let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
        let info = reader.next_frame(&mut buf).expect("a frame");
        let fc = reader.info().frame_control.expect("a frame control");
        assert_eq!((fc.delay_num, fc.delay_den), (1, 30), "each frame shows for 1/fps s");
        buf.truncate(info.buffer_size());
        frames.push(buf);
    }
    (frames, (control.num_frames, control.num_plays))
}

/// The RGB8 pixels of a PNG that `zpipe render` wrote.
fn read_png(file: &Path) -> Vec<u8> {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(file).expect("open the PNG")));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    buf.truncate(info.buffer_size());
    buf
}

/// The mean and largest channel difference.
fn difference(a: &[u8], b: &[u8]) -> (f64, u8) {
    assert_eq!(a.len(), b.len());
    let max = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
    let sum: u64 = a.iter().zip(b).map(|(x, y)| u64::from(x.abs_diff(*y))).sum();
    (sum as f64 / a.len() as f64, max)
}

/// A scene of the spot cow with the given `[animation]` keys, in `dir`.
fn spot_scene(dir: &Path, name: &str, animation: &str) -> PathBuf {
    let file = dir.join(name);
    let text = format!(
        "[image]\nwidth = 56\nheight = 48\n[camera]\neye = [0, 1.5, 4]\n\n[animation]\n{animation}\n\
         [[object]]\nmesh = \"builtin:spot\"\nscale = 1.5\n"
    );
    std::fs::write(&file, text).expect("write the scene");
    file
}

#[test]
fn a_gif_has_every_frame_at_its_size_and_delay() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spin.gif");
    ok(&["animate", "builtin:spot", SMALL[0], SMALL[1], SMALL[2], SMALL[3], SMALL[4], "6", "-o", path(&out)]);
    let gif = read_gif(&out);
    assert_eq!(gif.frames.len(), 6);
    assert!(gif.sizes.iter().all(|&s| s == (48, 40)), "{:?}", gif.sizes);
    // 30 fps in hundredths of a second: 3, 4, 3, … adding up to the exact 20 for 6 frames.
    assert_eq!(gif.delays, [3, 4, 3, 3, 4, 3]);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "no temporary file stays behind");
}

#[test]
fn without_a_terminal_there_is_no_progress_bar_only_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spin.png");
    let output =
        zpipe(&["animate", "builtin:cube", "--width", "16", "--height", "16", "--frames", "3", "-o", path(&out)]);
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(output.status.success(), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr:?}");
    assert!(stderr.starts_with("zpipe: wrote ") && stderr.contains("(3 frames of 16×16 at 30 fps"), "{stderr}");
    assert!(!stderr.contains('\r') && !stderr.contains('\u{1b}'), "no terminal control: {stderr:?}");
}

#[test]
fn gif_frame_0_is_the_render_within_the_palette_error_and_the_cow_turns() {
    let dir = tempfile::tempdir().unwrap();
    let (gif, png) = (dir.path().join("a.gif"), dir.path().join("r.png"));
    let size = ["--width", "64", "--height", "64"];
    ok(&[&["animate", "builtin:spot", "--frames", "8", "-o", path(&gif)], &size[..]].concat());
    ok(&[&["render", "builtin:spot", "-o", path(&png)], &size[..]].concat());
    let frames = read_gif(&gif).frames;
    let render = read_png(&png);
    let (mean, max) = difference(&frames[0], &render);
    // Measured: mean 0.78, max 9 (a 255-colour NeuQuant palette for all frames, no dither).
    eprintln!("spot palette error mean {mean:.3}, max {max}");
    assert!(mean < 1.5 && max <= 16, "palette error mean {mean:.2}, max {max}");
    let (turned, _) = difference(&frames[4], &frames[0]);
    assert!(turned > 5.0 * mean, "half a turn later the cow looks different: {turned:.2}");
}

#[test]
fn apng_frames_are_exactly_the_renders_at_each_angle() {
    let dir = tempfile::tempdir().unwrap();
    let frames = 4;
    let scene = spot_scene(dir.path(), "spin.toml", "axis = [1, 2, 0.5]\nangle = 10");
    let apng = dir.path().join("spin.png");
    ok(&["animate", path(&scene), "--frames", "4", "-o", path(&apng)]);
    let (decoded, control) = read_apng(&apng);
    assert_eq!(control, (frames, 0), "4 frames, looping forever");
    for (i, frame) in decoded.iter().enumerate() {
        // The angle animate computes for frame i, written as the shortest exact decimal.
        let angle = 10.0 + 360.0 * i as f64 / f64::from(frames);
        let single =
            spot_scene(dir.path(), &format!("frame{i}.toml"), &format!("axis = [1, 2, 0.5]\nangle = {angle:?}"));
        let png = dir.path().join(format!("frame{i}.png"));
        ok(&["render", path(&single), "-o", path(&png)]);
        assert!(*frame == read_png(&png), "frame {i} is the render at {angle}°");
    }
    assert_ne!(decoded[0], decoded[2], "the turntable turns");
}

#[test]
fn a_folder_gets_numbered_pngs_of_the_orbiting_camera() {
    let dir = tempfile::tempdir().unwrap();
    let scene = spot_scene(dir.path(), "orbit.toml", "orbit = \"camera\"\nframes = 3");
    let folder = dir.path().join("frames");
    ok(&["animate", path(&scene), "-o", &format!("{}/", path(&folder))]);
    let mut names: Vec<String> =
        std::fs::read_dir(&folder).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["frame_0000.png", "frame_0001.png", "frame_0002.png"]);
    // Frame 1 is the render with the camera turned a third of the way round.
    let single = spot_scene(dir.path(), "third.toml", &format!("orbit = \"camera\"\nangle = {:?}", 120.0));
    let png = dir.path().join("third.png");
    ok(&["render", path(&single), "-o", path(&png)]);
    assert!(read_png(&folder.join("frame_0001.png")) == read_png(&png));
    // Into an existing folder: the frames are replaced, other files are left alone.
    std::fs::write(folder.join("notes.txt"), "mine").unwrap();
    ok(&["animate", path(&scene), "--frames", "2", "-o", path(&folder)]);
    assert_eq!(std::fs::read_dir(&folder).unwrap().count(), 4, "2 new frames, 1 old one, the notes");
    assert_eq!(std::fs::read_to_string(folder.join("notes.txt")).unwrap(), "mine");
}

#[test]
fn the_scene_sets_the_defaults_and_flags_override_them() {
    let dir = tempfile::tempdir().unwrap();
    let scene = spot_scene(dir.path(), "slow.toml", "frames = 3\nfps = 10");
    let out = dir.path().join("slow.gif");
    ok(&["animate", path(&scene), "-o", path(&out)]);
    assert_eq!(read_gif(&out).delays, [10, 10, 10]);
    ok(&["animate", path(&scene), "--frames", "2", "--fps", "25", "-o", path(&out)]);
    assert_eq!(read_gif(&out).delays, [4, 4]);
}

#[test]
fn no_input_spins_the_cube_scene() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cube.gif");
    ok(&["animate", "--frames", "2", "--width", "40", "--height", "40", "-o", path(&out)]);
    let gif = read_gif(&out);
    assert_eq!(gif.frames.len(), 2);
    let cube = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/turntable/cube.toml");
    let png = dir.path().join("cube.png");
    ok(&["render", cube, "--width", "40", "--height", "40", "-o", path(&png)]);
    let (mean, max) = difference(&gif.frames[0], &read_png(&png));
    assert!(mean < 0.25 && max <= 6, "palette error mean {mean:.3}, max {max}");
}

#[test]
fn the_output_does_not_depend_on_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    for ext in ["gif", "png"] {
        let files: Vec<Vec<u8>> = ["1", "2", "3"]
            .iter()
            .map(|threads| {
                let out = dir.path().join(format!("t{threads}.{ext}"));
                ok(&["animate", "builtin:spot", "--threads", threads, "--frames", "7", "-o", path(&out)]);
                std::fs::read(&out).unwrap()
            })
            .collect();
        assert!(files[0] == files[1] && files[1] == files[2], ".{ext} differs between thread counts");
    }
}

/// Runs a failing `zpipe animate` in a fresh folder; returns its one line after checking the
/// exit code and that nothing was written.
fn failure(args: &[&str], output: &str, code: i32) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(output);
    let result = Command::new(env!("CARGO_BIN_EXE_zpipe"))
        .arg("animate")
        .args(args)
        .arg("-o")
        .arg(&out)
        .current_dir(dir.path())
        .output()
        .expect("run zpipe");
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert_eq!(result.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{args:?} left a file behind");
    stderr.lines().find(|l| l.contains("error")).unwrap_or_default().to_owned()
}

#[test]
fn bad_flags_are_usage_errors() {
    let cases: [(&[&str], &str, &str); 8] = [
        (&["--frames", "0"], "a.gif", "invalid value '0' for '--frames <FRAMES>': 0 is not in 1..=100000"),
        (&["--fps", "0"], "a.gif", "invalid value '0' for '--fps <FPS>': 0 is not in 1..=1000"),
        (&["--fps", "5000"], "a.gif", "invalid value '5000' for '--fps <FPS>': 5000 is not in 1..=1000"),
        (&["--axis", "0,0,0"], "a.gif", "the axis must not be zero, got \"0,0,0\""),
        (&["--axis", "1,2"], "a.gif", "expected three numbers X,Y,Z such as 0,1,0, got 2 numbers"),
        (&["--axis", "x,-1,0"], "a.gif", "expected three numbers X,Y,Z such as 0,1,0, got \"x,-1,0\""),
        (&["--orbit", "light"], "a.gif", "invalid value 'light' for '--orbit <ORBIT>'"),
        (&["--fps", "60"], "a.gif", "a GIF plays at most 50 fps"),
    ];
    for (args, output, expected) in cases {
        let line = failure(&[args, &["builtin:cube"]].concat(), output, 2);
        assert!(line.contains(expected), "{args:?}: {line}");
    }
    let line = failure(&["builtin:cube"], "a.jpg", 2);
    assert!(
        line.ends_with(
            "a.jpg: unknown output type \".jpg\" (use .gif, .png for an animated PNG, or a folder for a PNG sequence)"
        ),
        "{line}"
    );
}

#[test]
fn runtime_failures_leave_nothing_behind() {
    let line = failure(&["builtin:cube", "--width", "2000", "--height", "2000", "--memory-limit", "64MiB"], "a.gif", 1);
    assert!(line.starts_with("zpipe: error: animating 60 frames of 2000×2000 needs about "), "{line}");
    assert!(line.contains("over the memory limit of 64.0 MiB"), "{line}");
    let line = failure(&["missing.obj"], "a.gif", 1);
    assert!(line.contains("missing.obj"), "{line}");
    for output in ["missing/a.gif", "missing/a.png", "missing/frames/"] {
        let line = failure(&["builtin:cube", "--frames", "2", "--width", "8", "--height", "8"], output, 1);
        assert!(line.contains("cannot create a file in its folder: No such file or directory"), "{output}: {line}");
    }
    let scenes = tempfile::tempdir().unwrap();
    let fast = spot_scene(scenes.path(), "fast.toml", "fps = 60");
    let line = failure(&[path(&fast)], "a.gif", 1);
    assert!(line.contains("the scene's [animation].fps asks for 60; write .png or a folder instead"), "{line}");
}

#[test]
fn multisampled_frames_are_the_multisampled_renders() {
    let dir = tempfile::tempdir().unwrap();
    let (apng, png) = (dir.path().join("ms.png"), dir.path().join("r.png"));
    let flags = ["--samples", "4", "--width", "48", "--height", "40"];
    ok(&[&["animate", "builtin:spot", "--frames", "3", "-o", path(&apng)], &flags[..]].concat());
    ok(&[&["render", "builtin:spot", "-o", path(&png)], &flags[..]].concat());
    let (frames, _) = read_apng(&apng);
    assert!(frames[0] == read_png(&png), "frame 0 is the 4× MSAA render");
}
