//! Output is atomic: a run killed with SIGKILL while it writes its PNG (or animation) leaves the file that
//! was there before, whole, and nothing under the final name that is not a complete image.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// How long to wait for zpipe to start writing before giving up.
const PATIENCE: Duration = Duration::from_secs(120);

/// Whether `dir` holds one of zpipe's temporary output files.
fn writing(dir: &Path) -> bool {
    std::fs::read_dir(dir)
        .expect("list the folder")
        .any(|e| e.expect("an entry").file_name().to_string_lossy().starts_with(".zpipe-"))
}

#[test]
fn a_run_killed_while_writing_keeps_the_old_file() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let out = dir.path().join("out.png");
    std::fs::write(&out, b"the previous image").expect("write the old file");
    // A large image: encoding it takes long enough to be caught in the middle.
    let mut child = Command::new(env!("CARGO_BIN_EXE_zpipe"))
        .args(["render", "builtin:sphere", "--width", "6000", "--height", "6000", "-o"])
        .arg(&out)
        .spawn()
        .expect("start zpipe");
    let start = Instant::now();
    while !writing(dir.path()) {
        assert!(child.try_wait().expect("poll zpipe").is_none(), "zpipe finished before it was caught writing");
        assert!(start.elapsed() < PATIENCE, "zpipe never started writing");
        std::thread::sleep(Duration::from_millis(2));
    }
    std::thread::sleep(Duration::from_millis(20));
    child.kill().expect("kill zpipe"); // SIGKILL: no chance to clean up.
    let status = child.wait().expect("reap zpipe");
    assert!(!status.success(), "killed in the middle");
    assert_eq!(std::fs::read(&out).expect("the old file is there"), b"the previous image");
}

/// Starts `zpipe animate ARGS -o out`, waits until it is writing in `dir`, and kills it.
fn kill_animate_while_writing(dir: &Path, args: &[&str], out: &Path) {
    let mut child =
        Command::new(env!("CARGO_BIN_EXE_zpipe")).arg("animate").args(args).arg("-o").arg(out).spawn().expect("start");
    let start = Instant::now();
    while !writing(dir) {
        assert!(child.try_wait().expect("poll zpipe").is_none(), "zpipe finished before it was caught writing");
        assert!(start.elapsed() < PATIENCE, "zpipe never started writing");
        std::thread::sleep(Duration::from_millis(2));
    }
    // Some frames in: the temporary output has content.
    std::thread::sleep(Duration::from_millis(300));
    child.kill().expect("kill zpipe");
    assert!(!child.wait().expect("reap zpipe").success(), "killed in the middle");
}

#[test]
fn an_animation_killed_midway_leaves_nothing_under_its_name() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    // Many frames: the run lasts far longer than the wait before the kill.
    let long = ["builtin:sphere", "--width", "400", "--height", "400", "--frames", "2000"];
    for name in ["spin.gif", "spin.png"] {
        let out = dir.path().join(name);
        std::fs::write(&out, b"the previous animation").expect("write the old file");
        kill_animate_while_writing(dir.path(), &long, &out);
        assert_eq!(std::fs::read(&out).expect("the old file is there"), b"the previous animation", "{name}");
    }
    let folder = dir.path().join("frames");
    kill_animate_while_writing(dir.path(), &long, &folder);
    assert!(!folder.exists(), "a killed sequence leaves no folder under its name");
}
