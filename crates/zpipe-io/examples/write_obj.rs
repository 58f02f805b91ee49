//! Writes a built-in mesh as an OBJ file, so that renderers that only read files (such as the
//! llvmpipe reference) can draw exactly the same geometry:
//!
//! ```text
//! cargo run -p zpipe-io --example write_obj -- sphere sphere.obj
//! ```

use std::fmt::Write as _;
use std::path::Path;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, out] = args.as_slice() else { return Err("usage: write_obj NAME OUT.obj".into()) };
    let mesh = zpipe::shapes::builtin(name).ok_or_else(|| format!("no built-in mesh {name:?}"))?;
    let mut text = format!("# zpipe builtin:{name}, written by crates/zpipe-io/examples/write_obj.rs\n");
    // `{:?}` prints the shortest text that reads back as the same f32.
    for p in mesh.positions() {
        writeln!(text, "v {:?} {:?} {:?}", p.x, p.y, p.z).map_err(|e| e.to_string())?;
    }
    for n in mesh.normals() {
        writeln!(text, "vn {:?} {:?} {:?}", n.x, n.y, n.z).map_err(|e| e.to_string())?;
    }
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let corner = |k: usize| match mesh.normal_triangles() {
            Some(nt) => format!("{}//{}", tri[k] + 1, nt[t][k] + 1),
            None => format!("{}", tri[k] + 1),
        };
        writeln!(text, "f {} {} {}", corner(0), corner(1), corner(2)).map_err(|e| e.to_string())?;
    }
    std::fs::write(Path::new(out), text).map_err(|e| format!("{out}: {e}"))
}
