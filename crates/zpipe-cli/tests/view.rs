//! `zpipe view` where there is no display: one clear line and exit code 1, never a panic,
//! and input errors reported as `zpipe render` reports them.

use std::process::{Command, Output};

fn view(args: &[&str], display: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_zpipe"));
    command.arg("view").args(args);
    match display {
        Some(display) => command.env("DISPLAY", display),
        None => command.env_remove("DISPLAY"),
    };
    // A Wayland socket must not stand in for X: the viewer speaks X11 only.
    command.env_remove("WAYLAND_DISPLAY").output().expect("run zpipe view")
}

/// The exit code and the single line on stderr, checking there is nothing else.
fn failure(out: &Output) -> (i32, String) {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(stderr.lines().count(), 1, "one line on stderr, got {stderr:?}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(out.stdout.is_empty(), "nothing on stdout");
    (out.status.code().expect("an exit code, not a signal"), stderr.trim_end().to_owned())
}

#[test]
fn without_display_it_fails_with_one_line() {
    let (code, line) = failure(&view(&["builtin:cube"], None));
    assert_eq!(code, 1);
    assert!(line.starts_with("zpipe: error: no display: DISPLAY is not set"), "{line}");
    let (code, line) = failure(&view(&[], Some("")));
    assert_eq!(code, 1, "an empty DISPLAY is no display");
    assert!(line.contains("DISPLAY is not set"), "{line}");
}

#[test]
fn a_display_with_no_server_fails_with_one_line() {
    // No X server listens on display 65000 (its socket would be /tmp/.X11-unix/X65000).
    let (code, line) = failure(&view(&["builtin:cube"], Some(":65000")));
    assert_eq!(code, 1);
    assert!(line.starts_with("zpipe: error: cannot open a window on display \":65000\""), "{line}");
}

#[test]
fn bad_input_is_reported_before_any_window() {
    let (code, line) = failure(&view(&["no/such/mesh.obj"], None));
    assert_eq!(code, 1);
    assert!(line.starts_with("zpipe: error: ") && line.contains("no/such/mesh.obj"), "{line}");
    let out = view(&["--width", "0"], None);
    assert_eq!(out.status.code(), Some(2), "a usage error");
}
