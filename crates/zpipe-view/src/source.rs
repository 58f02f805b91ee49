//! Where the viewed scene came from, so that a saved scene file names the same meshes.

use std::path::{Path, PathBuf};

use zpipe_io::meshes::BUILTIN_PREFIX;

/// The viewer's input.
#[derive(Clone, Copy, Debug)]
pub enum Source<'a> {
    /// The built-in default scene (the spot cow).
    Default,
    /// A scene file.
    SceneFile(&'a Path),
    /// One mesh, `builtin:NAME` or an OBJ path.
    Mesh(&'a Path),
}

/// The mesh of the default scene.
const DEFAULT_MESH: &str = "builtin:spot";

impl Source<'_> {
    /// One mesh name per object of the scene this source gives, as a saved scene file should
    /// spell it wherever it is written: built-ins as they are, files as absolute paths.
    ///
    /// # Errors
    /// The line to print if a scene file cannot be read again or names no meshes.
    pub fn mesh_names(self) -> Result<Vec<String>, String> {
        match self {
            Source::Default => Ok(vec![DEFAULT_MESH.into()]),
            Source::Mesh(path) => Ok(vec![absolute(&path.to_string_lossy(), Path::new(""))]),
            Source::SceneFile(path) => scene_file_meshes(path),
        }
    }
}

/// The `mesh` of each `[[object]]` of a scene file that has already loaded once.
fn scene_file_meshes(path: &Path) -> Result<Vec<String>, String> {
    let fail = |what: String| format!("{}: {what}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| fail(e.to_string()))?;
    let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| fail(e.message().to_owned()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let objects = doc.get("object").and_then(toml::Value::as_array).ok_or_else(|| fail("no [[object]]".into()))?;
    objects
        .iter()
        .map(|o| o.get("mesh").and_then(toml::Value::as_str).map(|m| absolute(m, base)))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| fail("an [[object]] without a mesh".into()))
}

/// `spec` as a name that means the same from any folder.
fn absolute(spec: &str, base: &Path) -> String {
    if spec.starts_with(BUILTIN_PREFIX) {
        return spec.to_owned();
    }
    let path = base.join(spec);
    let path: PathBuf = std::fs::canonicalize(&path).or_else(|_| std::path::absolute(&path)).unwrap_or(path);
    path.to_string_lossy().into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scene_file_meshes_become_absolute() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.obj"), "v 0 0 0\n").unwrap();
        let scene = dir.path().join("s.toml");
        std::fs::write(&scene, "[[object]]\nmesh = \"m.obj\"\n[[object]]\nmesh = \"builtin:cube\"\n").unwrap();
        let names = Source::SceneFile(&scene).mesh_names().unwrap();
        let expected = std::fs::canonicalize(dir.path().join("m.obj")).unwrap();
        assert_eq!(names, [expected.to_string_lossy().into_owned(), "builtin:cube".into()]);
        assert_eq!(Source::Default.mesh_names().unwrap(), [DEFAULT_MESH]);
    }
}
