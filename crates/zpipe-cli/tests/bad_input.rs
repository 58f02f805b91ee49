//! The bad-input corpus (`tests/bad/`): every file there, rendered, must fail with exactly the
//! one line `tests/bad/cases.txt` gives, exit code 1, no panic and no output file; and the
//! inputs too big to keep in the repository are made here.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad")
}

/// Runs `zpipe render ARGS` in `dir`, writing to a fresh temporary folder; returns the output
/// and whether an output file appeared.
fn render(dir: &Path, args: &[&str]) -> (Output, bool) {
    let out_dir = tempfile::tempdir().expect("a temporary folder");
    let out = out_dir.path().join("out.png");
    let output = Command::new(env!("CARGO_BIN_EXE_zpipe"))
        .arg("render")
        .args(args)
        .arg("-o")
        .arg(&out)
        .current_dir(dir)
        .output()
        .expect("run zpipe");
    (output, out.exists() || std::fs::read_dir(out_dir.path()).expect("list").next().is_some())
}

/// The single line a failed run printed, after checking how it failed.
fn failure(args: &[&str], (output, wrote): (Output, bool)) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert_eq!(output.status.code(), Some(1), "{args:?}: {stderr}");
    assert!(!wrote, "{args:?} left a file behind");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "{args:?}: one line, got {stderr}");
    stderr.trim_end().to_owned()
}

#[test]
fn every_corpus_file_fails_with_its_documented_line() {
    let dir = corpus();
    let cases = std::fs::read_to_string(dir.join("cases.txt")).expect("tests/bad/cases.txt");
    let mut inputs = Vec::new();
    for line in cases.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let (input, expected) = line.split_once(" => ").unwrap_or_else(|| panic!("bad case line: {line}"));
        let expected = expected.replace("{dir}", &dir.display().to_string());
        assert_eq!(failure(&[input], render(&dir, &[input])), expected, "{input}");
        inputs.push(input.to_owned());
    }
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("list tests/bad")
        .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
        .filter(|name| name != "cases.txt")
        .collect();
    // `missing.obj` is a case precisely because it is not there.
    files.push("missing.obj".to_owned());
    files.sort();
    inputs.sort();
    assert_eq!(inputs, files, "every file in tests/bad has a line in cases.txt, and only those");
}

#[test]
fn output_paths_that_cannot_be_written_fail_cleanly() {
    let sandbox = tempfile::tempdir().expect("a temporary folder");
    let folder = sandbox.path().join("folder");
    std::fs::create_dir(&folder).expect("a folder");
    for (target, reason) in [
        (folder.clone(), "Is a directory (os error 21)".to_owned()),
        (
            sandbox.path().join("missing/out.png"),
            "cannot create a file in its folder: No such file or directory (os error 2)".to_owned(),
        ),
    ] {
        let target = target.display().to_string();
        let output = Command::new(env!("CARGO_BIN_EXE_zpipe"))
            .args(["render", "builtin:cube", "--width", "16", "--height", "16", "-o", &target])
            .output()
            .expect("run zpipe");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(1), "{stderr}");
        assert_eq!(stderr.trim_end(), format!("zpipe: error: {target}: {reason}"));
    }
    assert_eq!(std::fs::read_dir(sandbox.path()).expect("list").count(), 1, "only the folder is left");
}

/// Writes a fresh OBJ file `name` in `dir` with `write`.
fn write_obj(dir: &Path, name: &str, write: impl FnOnce(&mut dyn Write)) -> PathBuf {
    let path = dir.join(name);
    let mut file = std::io::BufWriter::new(std::fs::File::create(&path).expect("create"));
    write(&mut file);
    file.flush().expect("flush");
    path
}

/// A face line of `corners` one-digit indices into three vertices.
fn huge_face(dir: &Path, name: &str, corners: u32) {
    write_obj(dir, name, |f| {
        f.write_all(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf").expect("write");
        for i in 0..corners {
            write!(f, " {}", i % 3 + 1).expect("write");
        }
        f.write_all(b"\n").expect("write");
    });
}

#[test]
fn faces_with_too_many_vertices_are_refused() {
    let dir = tempfile::tempdir().expect("a temporary folder");
    huge_face(dir.path(), "big_face.obj", 100_000);
    huge_face(dir.path(), "huge_face.obj", 10_000_000);
    let expected = [
        ("big_face.obj", "big_face.obj:4: a face with 100000 vertices; at most 65536 are supported"),
        // 20 MB on one line: refused before it is held in memory.
        ("huge_face.obj", "huge_face.obj:4: line longer than 16 MiB"),
    ];
    for (name, message) in expected {
        assert_eq!(failure(&[name], render(dir.path(), &[name])), format!("zpipe: error: {message}"));
    }
}

/// Peak resident memory of `zpipe render ARGS` in `dir`, in KiB, and its stderr, if GNU time
/// is there to measure it (it is on the Debian machines this runs on).
fn peak_memory_kib(dir: &Path, args: &[&str]) -> Option<(u64, String)> {
    let time = Path::new("/usr/bin/time");
    if !time.exists() {
        eprintln!("no /usr/bin/time: peak memory not checked");
        return None;
    }
    let out = Command::new(time)
        .args(["-f", "peak %M"])
        .arg(env!("CARGO_BIN_EXE_zpipe"))
        .arg("render")
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run zpipe under time");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let peak = stderr.lines().find_map(|l| l.strip_prefix("peak ")).and_then(|n| n.trim().parse().ok())?;
    Some((peak, stderr))
}

#[test]
fn a_gigabyte_of_whitespace_is_streamed_in_bounded_memory() {
    const GIB: usize = 1 << 30;
    let dir = tempfile::tempdir().expect("a temporary folder");
    // Blank lines of 4 KiB, and the same gigabyte as one line.
    let line = [vec![b' '; 4095], vec![b'\n']].concat();
    write_obj(dir.path(), "blank_lines.obj", |f| {
        (0..GIB / line.len()).for_each(|_| f.write_all(&line).expect("write"))
    });
    let spaces = vec![b' '; 1 << 20];
    write_obj(dir.path(), "one_line.obj", |f| {
        (0..GIB / spaces.len()).for_each(|_| f.write_all(&spaces).expect("write"))
    });
    for (name, message) in [
        ("blank_lines.obj", "blank_lines.obj: no triangles (no face has 3 or more vertices)"),
        ("one_line.obj", "one_line.obj:1: line longer than 16 MiB"),
    ] {
        let args = [name, "-o", "out.png"];
        assert_eq!(failure(&[name], render(dir.path(), &[name])), format!("zpipe: error: {message}"));
        if let Some((peak, stderr)) = peak_memory_kib(dir.path(), &args) {
            assert!(peak < 128 * 1024, "{name}: {peak} KiB at peak for a 1 GiB file: {stderr}");
        }
    }
}
