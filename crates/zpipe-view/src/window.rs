//! The window's thread: input in, frames out, the status line on top.

use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;
use std::sync::Arc;

use minifb::{InputCallback, Key, MouseButton, MouseMode, ScaleMode, Window, WindowOptions};
use zpipe::{ImageSettings, Scene};

use crate::modes::{self, Action, SPIN_STEP_DEGREES};
use crate::worker::{Frame, Reply, Request, Worker};
use crate::{Error, orbit, overlay, save, state::ViewState};

/// The window's title (the Xvfb test finds the window by it).
pub const TITLE: &str = "zpipe view";
/// Input is polled and the window redrawn at most this often.
const TARGET_FPS: usize = 60;
/// What minifb's scroll value grows by per wheel notch: on X11 it adds 1 for the button
/// press of the notch and 1 for its release.
const SCROLL_PER_NOTCH: f32 = 2.0;
/// The largest initial window side; a larger scene image is shown scaled down to it.
const MAX_WINDOW_SIDE: u32 = 1280;

/// Where the viewer writes what S and P save.
#[derive(Clone, Debug)]
pub struct Options {
    /// The screenshot PNG (S).
    pub screenshot: PathBuf,
    /// The scene file of the current view (P).
    pub scene_file: PathBuf,
}

/// Shows `scene` in a window until it is closed; `meshes` names each object's mesh for
/// saved scene files ([`crate::source::Source::mesh_names`]).
///
/// # Errors
/// [`Error::NoDisplay`] without `DISPLAY`, [`Error::Window`] if the window cannot be opened.
pub fn run(scene: Scene, meshes: Vec<String>, options: &Options) -> Result<(), Error> {
    let display = std::env::var("DISPLAY").unwrap_or_default();
    if display.is_empty() {
        return Err(Error::NoDisplay);
    }
    let (width, height) = window_size(&scene.image);
    let window_options = WindowOptions { resize: true, scale_mode: ScaleMode::UpperLeft, ..WindowOptions::default() };
    let mut window = Window::new(TITLE, width as usize, height as usize, window_options)
        .map_err(|e| Error::Window { display, reason: e.to_string() })?;
    window.set_target_fps(TARGET_FPS);
    let keys = Rc::new(RefCell::new(Vec::new()));
    window.set_input_callback(Box::new(KeyQueue(Rc::clone(&keys))));

    let scene = Arc::new(scene);
    let initial = ViewState::initial(&scene, width, height);
    let mut viewer = Viewer { state: initial, initial, scene: Arc::clone(&scene), meshes, options: options.clone() };
    let worker = Worker::spawn(scene);
    eprintln!("zpipe: {}", modes::help());
    let mut sent = None;
    let mut shown: Option<Frame> = None;
    let mut screen = Vec::new();
    let mut shown_line = String::new();
    let mut mouse = None;
    while window.is_open() {
        // Size and mouse first, so that a key (S, P) sees everything that came before it.
        mouse = viewer.follow_mouse(&window, mouse);
        if let Some((_, notches)) = window.get_scroll_wheel() {
            viewer.state.camera = orbit::zoom(&viewer.state.camera, f64::from(notches / SCROLL_PER_NOTCH));
        }
        let (w, h) = window.get_size();
        if let (Ok(w @ 1..), Ok(h @ 1..)) = (u32::try_from(w), u32::try_from(h)) {
            (viewer.state.width, viewer.state.height) = (w, h);
        }
        let pressed: Vec<Key> = keys.borrow_mut().drain(..).collect();
        for action in pressed.into_iter().filter_map(modes::action) {
            match action {
                Action::Quit => return Ok(()),
                Action::Screenshot => {
                    worker.send(Request::Screenshot(viewer.state, viewer.options.screenshot.clone()));
                }
                other => viewer.act(other),
            }
        }
        if sent != Some(viewer.state) && worker.send(Request::Draw(viewer.state)) {
            sent = Some(viewer.state);
        }
        let mut changed = false;
        while let Ok(reply) = worker.replies.try_recv() {
            match reply {
                Reply::Frame(frame) => (shown, changed) = (Some(frame), true),
                Reply::Saved(Ok(line)) => eprintln!("zpipe: {line}"),
                Reply::Saved(Err(e)) | Reply::Failed(e) => eprintln!("zpipe: error: {e}"),
            }
        }
        let Some(frame) = &shown else {
            window.update();
            continue;
        };
        let (fw, fh) = (frame.state.width as usize, frame.state.height as usize);
        let line = status(frame, &viewer.state);
        if changed || line != shown_line {
            screen.clone_from(&frame.pixels);
            overlay::draw(&mut screen, fw, &line);
            shown_line = line;
        }
        if let Err(e) = window.update_with_buffer(&screen, fw, fh) {
            eprintln!("zpipe: error: showing a frame: {e}");
        }
    }
    Ok(())
}

/// The window state besides the window itself.
struct Viewer {
    state: ViewState,
    initial: ViewState,
    scene: Arc<Scene>,
    meshes: Vec<String>,
    options: Options,
}

impl Viewer {
    /// Carries out a key's action (all but quitting and screenshots, which need the loop).
    fn act(&mut self, action: Action) {
        let state = &mut self.state;
        match action {
            Action::SpinLeft => state.spin_degrees += SPIN_STEP_DEGREES,
            Action::SpinRight => state.spin_degrees -= SPIN_STEP_DEGREES,
            Action::Reset => (state.camera, state.spin_degrees) = (self.initial.camera, self.initial.spin_degrees),
            Action::SaveScene => self.save_scene(),
            _ => state.modes = state.modes.after(action),
        }
    }

    /// Prints the camera and modes, and writes the whole view as a scene file.
    fn save_scene(&self) {
        let scene = self.state.scene(&self.scene);
        println!("{}", save::view_snippet(&scene.camera, &scene.render));
        let text = save::scene_toml(&scene, &self.meshes);
        match save::write_atomic(&self.options.scene_file, &text) {
            Ok(()) => eprintln!("zpipe: wrote {}", self.options.scene_file.display()),
            Err(e) => eprintln!("zpipe: error: {e}"),
        }
    }

    /// Orbits with the left button down, pans with the right; returns the mouse position.
    fn follow_mouse(&mut self, window: &Window, last: Option<(f32, f32)>) -> Option<(f32, f32)> {
        let now = window.get_mouse_pos(MouseMode::Pass);
        if let (Some((x, y)), Some((lx, ly))) = (now, last) {
            let (dx, dy) = (f64::from(x - lx), f64::from(y - ly));
            let camera = &mut self.state.camera;
            let moved = (dx, dy) != (0.0, 0.0);
            if moved && window.get_mouse_down(MouseButton::Left) {
                *camera = orbit::orbit(camera, dx, dy);
            } else if moved && window.get_mouse_down(MouseButton::Right) {
                *camera = orbit::pan(camera, dx, dy, self.state.height);
            }
        }
        now
    }
}

/// The status line: frame time and rate, triangles, modes, size (and `*` while the frame
/// shown is not yet the current state).
fn status(frame: &Frame, current: &ViewState) -> String {
    let ms = frame.elapsed.as_secs_f64() * 1000.0;
    let pending = if frame.state == *current { "" } else { " *" };
    format!(
        "{ms:.1} ms {:.0} fps | {} tris | {} | {}x{}{pending}",
        1000.0 / ms.max(f64::MIN_POSITIVE),
        frame.triangles,
        frame.state.modes.describe(),
        frame.state.width,
        frame.state.height
    )
}

/// The scene's image size, scaled down to fit [`MAX_WINDOW_SIDE`].
fn window_size(image: &ImageSettings) -> (u32, u32) {
    let longest = image.width.max(image.height);
    if longest <= MAX_WINDOW_SIDE {
        return (image.width, image.height);
    }
    let scale = |side: u32| (u64::from(side) * u64::from(MAX_WINDOW_SIDE) / u64::from(longest)).max(1) as u32;
    (scale(image.width), scale(image.height))
}

/// Key presses as events, so a tap shorter than a frame is not lost (minifb's own key
/// state is polled once per frame).
struct KeyQueue(Rc<RefCell<Vec<Key>>>);

impl InputCallback for KeyQueue {
    fn add_char(&mut self, _: u32) {}

    fn set_key_state(&mut self, key: Key, down: bool) {
        if down {
            self.0.borrow_mut().push(key);
        }
    }
}
