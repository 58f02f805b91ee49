//! Running programs under Xvfb for the viewer's test: the server on a free display, the
//! viewer, xdotool and xwd, each process killed when its guard is dropped.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// How often a wait looks again.
const POLL_EVERY: Duration = Duration::from_millis(100);
/// How long Xvfb may take to answer its first client.
const SERVER_PATIENCE: Duration = Duration::from_secs(30);

/// An Xvfb server, killed on drop.
pub struct Display {
    server: Child,
    name: String,
}

impl Display {
    /// A new Xvfb on a free display, or `None` (with a note) if the tools are missing and
    /// `ZPIPE_REQUIRE_XVFB` is not `1`.
    pub fn start() -> Option<Self> {
        let missing: Vec<&str> = ["Xvfb", "xdotool", "xwd"].into_iter().filter(|tool| !on_path(tool)).collect();
        if !missing.is_empty() {
            let note = format!("needs {} (Debian: xvfb, xdotool, x11-apps)", missing.join(", "));
            assert!(
                std::env::var("ZPIPE_REQUIRE_XVFB").as_deref() != Ok("1"),
                "ZPIPE_REQUIRE_XVFB=1 but this test {note}"
            );
            // Straight to stderr: the test harness would swallow `eprintln!` of a passing test.
            let _ = writeln!(std::io::stderr(), "SKIPPED the Xvfb test of `zpipe view`: it {note}");
            return None;
        }
        // -displayfd: the server picks a free display and writes its number to stdout.
        let mut server = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("start Xvfb");
        let mut line = String::new();
        let read = BufReader::new(server.stdout.take().expect("piped")).read_line(&mut line);
        let number = line.trim().to_owned();
        if read.is_err() || number.is_empty() {
            let _ = server.kill();
            panic!("Xvfb did not report its display");
        }
        let display = Self { server, name: format!(":{number}") };
        // The number comes once the server listens; a client's first query confirms it.
        let answers =
            || display.command("xdotool").arg("getdisplaygeometry").output().is_ok_and(|o| o.status.success());
        poll(SERVER_PATIENCE, "Xvfb to answer", answers);
        Some(display)
    }

    /// A command run against this display.
    fn command(&self, program: &str) -> Command {
        let mut command = Command::new(program);
        command.env("DISPLAY", &self.name).env_remove("WAYLAND_DISPLAY");
        command
    }

    /// The window's pixels as the server has them: `(width, height, RGB8)`.
    pub fn grab(&self, window: &str) -> (u32, u32, Vec<u8>) {
        let out = self.command("xwd").args(["-silent", "-id", window]).output().expect("run xwd");
        assert!(out.status.success(), "xwd: {}", String::from_utf8_lossy(&out.stderr));
        parse_xwd(&out.stdout)
    }

    /// The window's size.
    pub fn window_size(&self, window: &str) -> (u32, u32) {
        let out = self.command("xdotool").args(["getwindowgeometry", "--shell", window]).output().expect("xdotool");
        let text = String::from_utf8_lossy(&out.stdout);
        let value = |key: &str| text.lines().find_map(|l| l.strip_prefix(key)).and_then(|v| v.parse().ok());
        (value("WIDTH=").unwrap_or(0), value("HEIGHT=").unwrap_or(0))
    }
}

impl Drop for Display {
    fn drop(&mut self) {
        let _ = self.server.kill();
        let _ = self.server.wait();
    }
}

/// Runs `xdotool ARGS` on `display`, expecting success.
pub fn xdotool(display: &Display, args: &[&str]) {
    let out = display.command("xdotool").args(args).output().expect("run xdotool");
    assert!(out.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// `zpipe view` on a display, killed on drop; its output goes to files in `dir`.
pub struct Viewer {
    child: Child,
    stderr: PathBuf,
    display: String,
}

impl Viewer {
    pub fn start(display: &Display, dir: &Path, scene: &Path, shot: &Path, saved: &Path) -> Self {
        let stderr = dir.join("viewer.stderr");
        let child = display
            .command(env!("CARGO_BIN_EXE_zpipe"))
            .arg("view")
            .arg(scene)
            .arg("--screenshot")
            .arg(shot)
            .arg("--save-scene")
            .arg(saved)
            .current_dir(dir)
            .stdin(Stdio::null())
            .stdout(std::fs::File::create(dir.join("viewer.stdout")).unwrap())
            .stderr(std::fs::File::create(&stderr).unwrap())
            .spawn()
            .expect("start zpipe view");
        Self { child, stderr, display: display.name.clone() }
    }

    /// The id of the viewer's window, once it is mapped.
    pub fn window(&mut self, patience: Duration) -> String {
        let mut id = String::new();
        let display = self.display.clone();
        poll(patience, "the viewer's window", || {
            self.assert_running();
            let out = Command::new("xdotool")
                .env("DISPLAY", &display)
                .args(["search", "--onlyvisible", "--name", "^zpipe view$"])
                .output()
                .expect("run xdotool");
            id = String::from_utf8_lossy(&out.stdout).lines().next().unwrap_or("").to_owned();
            !id.is_empty()
        });
        id
    }

    /// Waits until stderr has `count` lines containing `word` and `path`.
    pub fn wait_for_line(&mut self, word: &str, path: &Path, count: usize, patience: Duration) {
        let what = format!("{count} lines \"{word} {}\"", path.display());
        let stderr = self.stderr.clone();
        poll(patience, &what, || {
            self.assert_running();
            let text = std::fs::read_to_string(&stderr).unwrap_or_default();
            let wanted = format!("{word} {}", path.display());
            text.lines().filter(|l| l.contains(&wanted)).count() >= count
        });
    }

    /// Waits for a clean exit.
    pub fn wait_for_exit(&mut self, patience: Duration) {
        let mut status = None;
        poll(patience, "the viewer to quit", || {
            status = self.child.try_wait().expect("wait for the viewer");
            status.is_some()
        });
        assert!(status.is_some_and(|s| s.success()), "the viewer exited with {status:?}: {}", self.log());
    }

    fn assert_running(&mut self) {
        if let Ok(Some(status)) = self.child.try_wait() {
            panic!("the viewer exited early with {status}: {}", self.log());
        }
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.stderr).unwrap_or_default()
    }
}

impl Drop for Viewer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Calls `done` until it says yes, failing the test after `patience`.
pub fn poll(patience: Duration, what: &str, mut done: impl FnMut() -> bool) {
    assert!(poll_quietly(patience, &mut done), "gave up waiting for {what} after {patience:?}");
}

/// Calls `done` until it says yes; false after `patience`.
pub fn poll_quietly(patience: Duration, done: &mut impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    loop {
        if done() {
            return true;
        }
        if start.elapsed() > patience {
            return false;
        }
        std::thread::sleep(POLL_EVERY);
    }
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| std::env::split_paths(&paths).any(|dir| dir.join(program).is_file()))
}

/// The XWD header: 25 big-endian 32-bit fields.
const XWD_HEADER_FIELDS: usize = 25;
/// Bytes per colour-map entry after the header.
const XWD_COLOR_BYTES: usize = 12;

/// A 32-bit ZPixmap XWD dump (what `xwd` writes for a 24-bit TrueColor window) as RGB8.
fn parse_xwd(data: &[u8]) -> (u32, u32, Vec<u8>) {
    let field = |i: usize| u32::from_be_bytes(data[i * 4..i * 4 + 4].try_into().expect("4 bytes"));
    assert!(data.len() >= XWD_HEADER_FIELDS * 4, "xwd output too short");
    let (header_size, width, height) = (field(0) as usize, field(4), field(5));
    let (byte_order, bits_per_pixel, bytes_per_line) = (field(7), field(11), field(12) as usize);
    let (red, green, blue, colors) = (field(14), field(15), field(16), field(19) as usize);
    assert_eq!(bits_per_pixel, 32, "expected a 32-bit XWD");
    assert_eq!((red, green, blue), (0xff0000, 0xff00, 0xff), "expected 8-bit RGB masks");
    let pixels = &data[header_size + colors * XWD_COLOR_BYTES..];
    let mut rgb = Vec::with_capacity(width as usize * height as usize * 3);
    for y in 0..height as usize {
        for x in 0..width as usize {
            let p: [u8; 4] = pixels[y * bytes_per_line + x * 4..][..4].try_into().unwrap();
            let v = if byte_order == 0 { u32::from_le_bytes(p) } else { u32::from_be_bytes(p) };
            rgb.extend_from_slice(&[(v >> 16) as u8, (v >> 8) as u8, v as u8]);
        }
    }
    (width, height, rgb)
}
