//! Materials that come with meshes: Wavefront `.mtl` libraries (through `tobj`), and the
//! texture references of mesh files, kept as paths or bytes for whoever decodes textures
//! ([`crate::mesh_maps`]), each with where the file names it so that errors can say so.
//!
//! An `.mtl` statement zpipe uses is checked here, before `tobj` sees the file, so that an
//! error names its line (and `tobj` would panic on a colour of fewer than three numbers).
//! The same pass notes the line of each material's texture statements, which `tobj` drops.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::Vec3;
use zpipe::{Encoding, Material, Sampler};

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

/// Where a mesh file names a texture, for messages.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum TextureOrigin {
    /// A statement of a `.mtl` library.
    Mtl {
        /// The library.
        library: PathBuf,
        /// The statement's 1-based line.
        line: usize,
        /// Its keyword, e.g. `map_Kd`.
        keyword: String,
        /// The file name it gives, as written.
        name: String,
    },
    /// An image of a glTF file, used through one of its textures.
    Gltf {
        /// The glTF file.
        file: PathBuf,
        /// The texture's index.
        texture: usize,
        /// The image's index.
        image: usize,
    },
}

impl TextureOrigin {
    /// Whether the file says the image is a tangent-space normal map (glTF's `normalTexture`,
    /// `.mtl`'s `norm`) rather than a bump map, which exporters also use for heights (`bump`,
    /// `map_Bump`).
    #[must_use]
    pub fn is_surely_normal_map(&self) -> bool {
        match self {
            Self::Mtl { keyword, .. } => keyword == NORM,
            Self::Gltf { .. } => true,
        }
    }
}

/// A texture a mesh file names: its image, and how the file says to read it.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRef {
    /// Where the encoded image is.
    pub source: TextureSource,
    /// Where the file names it.
    pub origin: TextureOrigin,
    /// How its 8-bit values become linear: glTF base colours are sRGB; everything else is
    /// read as data (`byte / 255`, which is also what GAMES101 does with `map_Kd`).
    pub encoding: Encoding,
    /// What every texel is multiplied by: glTF's `baseColorFactor` for its base colour, else 1.
    pub factor: Vec3,
    /// The file's sampler (glTF), or `None` where the file has none (`.mtl`).
    pub sampler: Option<Sampler>,
    /// What the file asks of the texture that zpipe cannot do, each a whole message naming
    /// the file, said when the texture is loaded.
    pub notes: Vec<String>,
}

/// What a mesh file says about a surface: its coefficients and its textures, not loaded.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialSource {
    /// The coefficients (each absent value at [`Material::default`]).
    pub material: Material,
    /// The diffuse colour texture (`map_Kd`, glTF `baseColorTexture`), whose colour is `kd`.
    pub kd_texture: Option<TextureRef>,
    /// The tangent-space normal map (`norm`, else `bump` / `map_Bump`; glTF `normalTexture`).
    pub normal_texture: Option<TextureRef>,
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

/// `.mtl`'s normal-map statement (from the PBR extension), which `tobj` keeps as an unknown one.
const NORM: &str = "norm";

/// Reads the library `name` that line `line` of `obj` names (resolved against `obj`'s
/// folder): a missing file is a warning and `None`; a malformed one is an error. The
/// materials come as `tobj` gives them and as zpipe's, in the same order.
pub(crate) fn load_library(
    obj: &Path,
    line: usize,
    name: &Path,
) -> Result<Option<(Library, Vec<MaterialSource>)>, Error> {
    let path = obj.parent().unwrap_or(Path::new("")).join(name);
    let open = || File::open(&path).map(BufReader::new);
    if !path.is_file() {
        let shown = name.display();
        warn(&format!("{}:{line}: material library {shown:?} not found; using the default material", obj.display()));
        return Ok(None);
    }
    let lines = check_statements(open().map_err(|e| Error::io(&path, e))?, &path)?;
    let mut input = LineCounter::new(open().map_err(|e| Error::io(&path, e))?);
    let library = tobj::load_mtl_buf(&mut input).map_err(|e| Error::Syntax {
        file: path.clone(),
        line: input.line(),
        message: describe(e),
    })?;
    let no_lines = TextureLines::default();
    let materials = library.0.iter().enumerate().map(|(i, m)| convert(m, &path, lines.get(i).unwrap_or(&no_lines)));
    let materials = materials.collect();
    Ok(Some((library, materials)))
}

/// The lines of one material's texture statements (the last of each, as `tobj` keeps) and
/// their keywords.
#[derive(Clone, Debug, Default)]
struct TextureLines {
    kd: Option<(usize, &'static str)>,
    /// `bump` or `map_Bump` (`tobj` keeps whichever comes last).
    bump: Option<(usize, &'static str)>,
    norm: Option<(usize, &'static str)>,
}

/// Checks the colours and exponents zpipe reads: `Ka`, `Kd`, `Ks`, `Ke` take three finite
/// numbers ≥ 0, `Ns` one. Returns where each material (in `newmtl` order) names its textures.
fn check_statements(reader: impl BufRead, path: &Path) -> Result<Vec<TextureLines>, Error> {
    let mut materials: Vec<TextureLines> = Vec::new();
    let mut line = 0;
    for_each_line_of(reader, path, |words| {
        line += 1;
        let Some(keyword) = words.first() else { return Ok(()) };
        let texture = match *keyword {
            "newmtl" => {
                materials.push(TextureLines::default());
                return Ok(());
            }
            "map_Kd" => materials.last_mut().map(|m| (&mut m.kd, "map_Kd")),
            "bump" => materials.last_mut().map(|m| (&mut m.bump, "bump")),
            "map_Bump" | "map_bump" => materials.last_mut().map(|m| (&mut m.bump, "map_Bump")),
            NORM => materials.last_mut().map(|m| (&mut m.norm, NORM)),
            _ => None,
        };
        if let Some((slot, name)) = texture {
            *slot = Some((line, name));
        }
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
    })?;
    Ok(materials)
}

fn describe(e: tobj::LoadError) -> String {
    match e {
        tobj::LoadError::ReadError => "not a text file (invalid UTF-8)".into(),
        tobj::LoadError::InvalidObjectName => "newmtl without a name".into(),
        tobj::LoadError::MaterialParseError => "bad material statement (expected a number or a file name)".into(),
        other => other.to_string(),
    }
}

/// A `tobj` material of `library` as zpipe's: each coefficient the file gives, the rest at
/// the default; texture paths resolved against the library's folder. The normal map is
/// `norm` when the material has one, else `bump` / `map_Bump`.
fn convert(m: &tobj::Material, library: &Path, lines: &TextureLines) -> MaterialSource {
    let d = Material::default();
    let color = |c: Option<[f32; 3]>, default: Vec3| c.map_or(default, Vec3::from_array);
    let material = Material {
        ka: color(m.ambient, d.ka),
        kd: color(m.diffuse, d.kd),
        ks: color(m.specular, d.ks),
        shininess: m.shininess.map_or(d.shininess, |ns| ns.max(MIN_SHININESS)),
    };
    let base_dir = library.parent().unwrap_or(Path::new(""));
    let texture = |statement: Option<&String>, at: Option<(usize, &str)>| {
        let (name, (line, keyword)) = (texture_file(statement?), at?);
        let origin = TextureOrigin::Mtl { library: library.into(), line, keyword: keyword.into(), name: name.into() };
        Some(TextureRef {
            source: TextureSource::File(base_dir.join(name)),
            origin,
            encoding: Encoding::Linear,
            factor: Vec3::ONE,
            sampler: None,
            notes: Vec::new(),
        })
    };
    let norm = texture(m.unknown_param.get(NORM), lines.norm);
    MaterialSource {
        material,
        kd_texture: texture(m.diffuse_texture.as_ref(), lines.kd),
        normal_texture: norm.or_else(|| texture(m.normal_texture.as_ref(), lines.bump)),
    }
}

/// The file name of a `map_*` statement, without its options (`-bm 0.5 file.png`): the last
/// word. (Names with spaces lose their first words; options are far more common.)
fn texture_file(statement: &str) -> &str {
    if statement.starts_with('-') { statement.split_whitespace().last().unwrap_or(statement) } else { statement }
}
