//! `zpipe view` for real, under Xvfb: start the viewer on a scene file, drive it with
//! xdotool (keys, a drag, the wheel, a resize), and check that
//! - the S screenshot has exactly the pixels `zpipe render` gives for the P scene file,
//! - the window, as the X server holds it (xwd), shows those pixels under the status line,
//! - the inputs did what they should (A/D turn the model 10° a press, the wheel zooms, a
//!   drag orbits, the mode keys switch modes, M turns on MSAA, W the wireframe overlay, a
//!   resize resizes the render).
//!
//! Needs `Xvfb`, `xdotool` and `xwd` (Debian: xvfb, xdotool, x11-apps). Without them the
//! test prints a note and passes, unless `ZPIPE_REQUIRE_XVFB=1` (set by `.ci/run`), when it
//! fails instead.

mod xvfb;

use std::path::Path;
use std::time::Duration;

use xvfb::{Display, Viewer, poll, xdotool};
use zpipe_view::overlay;

/// How long anything may take on a loaded machine before the test gives up.
const PATIENCE: Duration = Duration::from_secs(60);
/// How long a mouse button is held at each step of a drag: minifb samples buttons once per
/// frame, so a step shorter than a frame could go unseen.
const HOLD: &str = "0.5";

const SCENE: &str = r#"
[image]
width = 160
height = 120

[camera]
eye = [0.0, 1.0, 6.0]

[[object]]
mesh = "tetra.obj"
scale = 1.5
rotate = { axis = [0.0, 1.0, 0.0], degrees = 30.0 }

[[object]]
mesh = "builtin:sphere"
translate = [1.5, 0.0, -1.0]
"#;

/// A tetrahedron, so that a relative mesh path has to survive the saved scene file.
const TETRA: &str = "v 0 1 0\nv -1 -1 1\nv 1 -1 1\nv 0 -1 -1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";

#[test]
fn the_viewer_shows_and_saves_what_render_draws() {
    let Some(display) = Display::start() else { return };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let scenes = dir.path().join("scenes");
    std::fs::create_dir(&scenes).unwrap();
    std::fs::write(scenes.join("tetra.obj"), TETRA).unwrap();
    std::fs::write(scenes.join("scene.toml"), SCENE).unwrap();
    let (shot, saved) = (dir.path().join("shot.png"), dir.path().join("saved.toml"));

    let mut viewer = Viewer::start(&display, dir.path(), &scenes.join("scene.toml"), &shot, &saved);
    let window = viewer.window(PATIENCE);
    let d = &display;
    xdotool(d, &["mousemove", "--window", &window, "80", "60"]);
    xdotool(d, &["key", "d", "d", "a", "d"]);
    xdotool(
        d,
        &["mousedown", "1", "sleep", HOLD, "mousemove_relative", "--", "25", "10", "sleep", HOLD, "mouseup", "1"],
    );
    xdotool(d, &["click", "4", "click", "4"]);
    xdotool(d, &["key", "s", "p"]);
    viewer.wait_for_line("wrote", &shot, 1, PATIENCE);
    viewer.wait_for_line("wrote", &saved, 1, PATIENCE);

    let scene: toml::Table = std::fs::read_to_string(&saved).unwrap().parse().expect("the saved scene is TOML");
    let degrees = scene["object"][0]["rotate"]["degrees"].as_float();
    assert_eq!(degrees, Some(10.0), "30° less two turns of 10° (D, D, A, D)");
    let camera = |key: &str| -> Vec<f64> {
        scene["camera"][key].as_array().unwrap().iter().map(|v| v.as_float().unwrap()).collect()
    };
    let (eye, target) = (camera("eye"), camera("target"));
    let offset: Vec<f64> = eye.iter().zip(&target).map(|(e, t)| e - t).collect();
    let distance = offset.iter().map(|x| x * x).sum::<f64>().sqrt();
    let start = 37f64.sqrt();
    assert!((distance - start * 0.81).abs() < 1e-6, "two notches zoom in by 0.9²: {distance} vs {start}");
    assert!(offset[0] < -0.1, "dragging right turns the eye towards −x: {eye:?}");

    // Rendered from another folder, the saved scene still finds its meshes.
    let rendered = dir.path().join("render.png");
    render(&saved, &rendered);
    let screenshot = read(&shot);
    assert_eq!((screenshot.0, screenshot.1), (160, 120));
    assert_drawn(&screenshot);
    assert!(screenshot == read(&rendered), "S and `zpipe render` of the P scene differ");
    assert_screen_shows(&display, &window, &screenshot);

    // A resized window renders at its new size.
    xdotool(d, &["windowsize", &window, "200", "150"]);
    poll(PATIENCE, "the window to take its new size", || display.window_size(&window) == (200, 150));
    // And the mode keys: 2 normal shader, F phong → flat, C no culling → back, V painter,
    // M multisampling on, W the wireframe overlay on.
    xdotool(d, &["mousemove", "--window", &window, "100", "75", "key", "2", "f", "c", "v", "m", "w", "s", "p"]);
    viewer.wait_for_line("wrote", &shot, 2, PATIENCE);
    viewer.wait_for_line("wrote", &saved, 2, PATIENCE);
    let scene: toml::Table = std::fs::read_to_string(&saved).unwrap().parse().unwrap();
    let modes: Vec<&str> = ["shader", "frequency", "cull", "visibility"]
        .iter()
        .map(|key| scene["render"][*key].as_str().unwrap())
        .collect();
    assert_eq!(modes, ["normal", "flat", "back", "painter"]);
    assert_eq!(scene["image"]["samples"].as_integer(), Some(4));
    assert_eq!(scene["render"]["wireframe"].as_bool(), Some(true));
    let screenshot = read(&shot);
    assert_eq!((screenshot.0, screenshot.1), (200, 150));
    render(&saved, &rendered);
    assert_drawn(&screenshot);
    assert!(screenshot == read(&rendered), "after resizing, S and `zpipe render` differ");
    assert_screen_shows(&display, &window, &screenshot);

    xdotool(d, &["key", "q"]);
    viewer.wait_for_exit(PATIENCE);
}

fn render(scene: &Path, png: &Path) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_zpipe"))
        .args(["render".as_ref(), scene.as_os_str(), "-o".as_ref(), png.as_os_str()])
        .current_dir(std::env::temp_dir())
        .output()
        .expect("run zpipe render");
    assert!(out.status.success(), "zpipe render: {}", String::from_utf8_lossy(&out.stderr));
}

type Image = (u32, u32, Vec<u8>);

fn read(png: &Path) -> Image {
    zpipe_io::image::read_png(png).expect("a PNG")
}

/// The least share of the image the two objects cover from any of the test's views.
const MIN_COVERED: f64 = 0.05;

/// Checks that the image shows the objects, not only the black background.
fn assert_drawn((width, height, rgb): &Image) {
    let covered = rgb.chunks(3).filter(|p| *p != [0, 0, 0]).count();
    let share = covered as f64 / f64::from(width * height);
    assert!(share > MIN_COVERED, "only {covered} pixels drawn");
}

/// Waits until the window's pixels below the status line are the screenshot's.
fn assert_screen_shows(display: &Display, window: &str, (width, height, rgb): &Image) {
    let row = *width as usize * 3;
    let below_status = overlay::HEIGHT * row;
    let mut last = String::new();
    let mut same = || {
        let grab = display.grab(window);
        if (grab.0, grab.1) != (*width, *height) {
            last = format!("window is {}×{}", grab.0, grab.1);
            return false;
        }
        let differ = grab.2[below_status..].chunks(3).zip(rgb[below_status..].chunks(3)).filter(|(a, b)| a != b);
        let count = differ.count();
        last = format!("{count} pixels differ below the status line");
        count == 0
    };
    if !xvfb::poll_quietly(PATIENCE, &mut same) {
        panic!("the window never showed the screenshot's pixels: {last}");
    }
    // The status line is there too: something in its band is not the frame.
    let grab = display.grab(window);
    assert_ne!(grab.2[..below_status], rgb[..below_status], "no status line on screen");
}
