//! Materials that come with meshes: Wavefront `.mtl` libraries (through `tobj`), and the
//! texture references of mesh files, kept as paths or bytes for whoever decodes textures.
//!
//! An `.mtl` statement zpipe uses is checked here, before `tobj` sees the file, so that an
//! error names its line (and `tobj` would panic on a colour of fewer than three numbers).

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Vec3;
use zpipe::Material;

use crate::Error;
use crate::obj::{LineCounter, for_each_line_of};

/// Where a texture's encoded image is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextureSource {
    /// An image file (the path resolved against the file that names it).
    File(PathBuf),
    /// An image inside the mesh file (a glTF buffer view or data URI), still encoded.
    Bytes {
        /// The encoded image.
        data: Arc<[u8]>,
        /// Its MIME type when the file says, e.g. `image/png`.
        mime_type: Option<String>,
    },
}

/// What a mesh file says about a surface: its coefficients and its textures, not loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSource {
    /// The coefficients (each absent value at [`Material::default`]).
    pub material: Material,
    /// The diffuse colour texture (`map_Kd`, glTF `baseColorTexture`), whose colour is `kd`.
    pub kd_texture: Option<TextureSource>,
    /// The tangent-space normal map (`bump` / `map_Bump`, glTF `normalTexture`).
    pub normal_texture: Option<TextureSource>,
}

impl MaterialSource {
    /// Coefficients only, no textures.
    #[must_use]
    pub fn plain(material: Material) -> Self {
        Self { material, kd_texture: None, normal_texture: None }
    }
}

/// The smallest `Ns` used: `Ns 0` (which exporters write for "no highlight") would make the
/// specular lobe constant, so exponents below this are raised to it.
pub const MIN_SHININESS: f32 = 1.0;

/// Prints a warning about the input on stderr, in the format of the command's errors.
pub(crate) fn warn(message: &str) {
    eprintln!("zpipe: warning: {message}");
}

/// The materials of the libraries an OBJ file names, by name, as `tobj` numbers them.
pub(crate) type Library = (Vec<tobj::Material>, HashMap<String, usize>);

/// Reads the library `name` that line `line` of `obj` names (resolved against `obj`'s
/// folder): a missing file is a warning and `None`; a malformed one is an error.
pub(crate) fn load_library(obj: &Path, line: usize, name: &Path) -> Result<Option<Library>, Error> {
    let path = obj.parent().unwrap_or(Path::new("")).join(name);
    let open = || File::open(&path).map(BufReader::new);
    if !path.is_file() {
        let shown = name.display();
        warn(&format!("{}:{line}: material library {shown:?} not found; using the default material", obj.display()));
        return Ok(None);
    }
    check_statements(open().map_err(|e| Error::io(&path, e))?, &path)?;
    let mut input = LineCounter::new(open().map_err(|e| Error::io(&path, e))?);
    let library = tobj::load_mtl_buf(&mut input);
    library.map(Some).map_err(|e| Error::Syntax { file: path.clone(), line: input.line(), message: describe(e) })
}

/// Checks the colours and exponents zpipe reads: `Ka`, `Kd`, `Ks`, `Ke` take three finite
/// numbers ≥ 0, `Ns` one.
fn check_statements(reader: impl BufRead, path: &Path) -> Result<(), Error> {
    for_each_line_of(reader, path, |words| {
        let Some(keyword) = words.first() else { return Ok(()) };
        let count = match *keyword {
            "Ka" | "Kd" | "Ks" | "Ke" => 3,
            "Ns" => 1,
            _ => return Ok(()),
        };
        let numbers: Vec<f32> = words[1..].iter().take(count).filter_map(|w| w.parse().ok()).collect();
        if numbers.len() < count || numbers.iter().any(|x| !x.is_finite() || *x < 0.0) {
            let what = if count == 3 { "3 numbers >= 0 (r g b)" } else { "a number >= 0" };
            return Err(format!("bad {keyword}: expected {what}"));
        }
        Ok(())
    })
}

fn describe(e: tobj::LoadError) -> String {
    match e {
        tobj::LoadError::ReadError => "not a text file (invalid UTF-8)".into(),
        tobj::LoadError::InvalidObjectName => "newmtl without a name".into(),
        tobj::LoadError::MaterialParseError => "bad material statement (expected a number or a file name)".into(),
        other => other.to_string(),
    }
}

/// A `tobj` material as zpipe's: each coefficient the file gives, the rest at the default;
/// texture paths resolved against the library's folder (`base_dir`).
pub(crate) fn convert(m: &tobj::Material, base_dir: &Path) -> MaterialSource {
    let d = Material::default();
    let color = |c: Option<[f32; 3]>, default: Vec3| c.map_or(default, Vec3::from_array);
    let material = Material {
        ka: color(m.ambient, d.ka),
        kd: color(m.diffuse, d.kd),
        ks: color(m.specular, d.ks),
        shininess: m.shininess.map_or(d.shininess, |ns| ns.max(MIN_SHININESS)),
    };
    let texture = |t: &Option<String>| t.as_ref().map(|name| TextureSource::File(base_dir.join(texture_file(name))));
    MaterialSource { material, kd_texture: texture(&m.diffuse_texture), normal_texture: texture(&m.normal_texture) }
}

/// The file name of a `map_*` statement, without its options (`-bm 0.5 file.png`): the last
/// word. (Names with spaces lose their first words; options are far more common.)
fn texture_file(statement: &str) -> &str {
    if statement.starts_with('-') { statement.split_whitespace().last().unwrap_or(statement) } else { statement }
}
