//! Wavefront OBJ meshes, parsed by `tobj`.
//!
//! Polygons are fan-triangulated, relative (negative) indices resolved, points and lines
//! (`p`, `l`) ignored. Normals and texture coordinates are kept only when *every* face has
//! them, which is what `normals = "auto"` and `"file"` ask.
//!
//! `tobj` reports what went wrong but not where, so two things give errors their line: the
//! reader given to `tobj` counts the lines it hands out (tobj stops at the first bad line,
//! so the count is that line), and a face survey checks every face's arity and indices
//! before `tobj` runs.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use glam::{Vec2, Vec3};
use zpipe::budget::{Bytes, MAX_BYTES_PER_TRIANGLE};
use zpipe::{Mesh, MeshError};

use crate::Error;
use crate::meshes::{MeshPart, submesh};
use crate::mtl::{self, MaterialSource};

/// Loads the OBJ file at `path`, streaming it: whatever the file holds, memory stays bounded
/// by the mesh it describes (and one line, at most [`MAX_LINE_BYTES`]). Material libraries
/// are not read: every triangle is in the one mesh.
///
/// # Errors
/// [`Error::Io`] if it cannot be read, [`Error::Syntax`] with the line of the first bad
/// statement, [`Error::Mesh`] for a mesh without triangles or with non-finite coordinates.
pub fn load(path: &Path) -> Result<Mesh, Error> {
    load_within(path, u64::MAX)
}

/// [`load`], refusing — after counting its elements, before holding any of them — a mesh
/// that would need more than `memory_limit` bytes, loaded and drawn.
///
/// # Errors
/// As [`load`], and [`Error::Mesh`] with the estimate for a mesh over the limit.
pub fn load_within(path: &Path, memory_limit: u64) -> Result<Mesh, Error> {
    parse_from(|| open_buffered(path), path, memory_limit, false).map(|parsed| parsed.mesh)
}

/// [`load_within`] with the materials of the file's `.mtl` libraries (`mtllib`, resolved
/// against the OBJ's folder): one part per material the faces use (`usemtl`), in order of
/// first use. A library that does not exist, or a `usemtl` of a material no library
/// defines, is a warning on stderr; those faces get no material (`None`).
///
/// # Errors
/// As [`load_within`], and [`Error::Syntax`] for a malformed library, at its line.
pub fn load_parts_within(path: &Path, memory_limit: u64) -> Result<Vec<MeshPart>, Error> {
    parse_from(|| open_buffered(path), path, memory_limit, true)?.into_parts()
}

fn open_buffered(path: &Path) -> std::io::Result<BufReader<File>> {
    File::open(path).map(|f| BufReader::with_capacity(READ_BUFFER_BYTES, f))
}

/// Parses OBJ text; `file` names it in errors. Material libraries are not read.
///
/// # Errors
/// As [`load`], without the I/O.
pub fn parse(bytes: &[u8], file: &Path) -> Result<Mesh, Error> {
    parse_from(|| Ok(bytes), file, u64::MAX, false).map(|parsed| parsed.mesh)
}

/// A parsed file: all its triangles, and the material of each.
struct Parsed {
    mesh: Mesh,
    triangle_materials: Vec<Option<usize>>,
    materials: Vec<MaterialSource>,
}

impl Parsed {
    /// The mesh split by material.
    fn into_parts(self) -> Result<Vec<MeshPart>, Error> {
        let mut order: Vec<Option<usize>> = Vec::new();
        for &m in &self.triangle_materials {
            if !order.contains(&m) {
                order.push(m);
            }
        }
        let material = |m: Option<usize>| m.and_then(|i| self.materials.get(i).cloned());
        if let [only] = order[..] {
            return Ok(vec![MeshPart { mesh: self.mesh, material: material(only) }]);
        }
        let part = |m: Option<usize>| {
            let triangles: Vec<usize> =
                (0..self.triangle_materials.len()).filter(|&t| self.triangle_materials[t] == m).collect();
            let mesh = submesh(&self.mesh, &triangles).expect("a part of a valid mesh is valid");
            MeshPart { mesh, material: material(m) }
        };
        Ok(order.into_iter().map(part).collect())
    }
}

/// What the material loader called by `tobj` keeps between libraries.
struct Libraries {
    /// The lines of the `mtllib` statements not read yet (`tobj` reads them in order).
    lines: VecDeque<usize>,
    /// Every library's materials, in `tobj`'s numbering.
    materials: Vec<MaterialSource>,
    /// The first library that failed.
    error: Option<Error>,
    /// Whether a library was not found (then its materials' `usemtl`s are not warned about).
    missing: bool,
}

impl Libraries {
    /// Reads the library `name` that `file` names next, if `read` says so.
    fn load(&mut self, file: &Path, name: &Path, read: bool) -> tobj::MTLLoadResult {
        let line = self.lines.pop_front().unwrap_or(0);
        if !read || self.error.is_some() {
            return Err(tobj::LoadError::OpenFileFailed);
        }
        match mtl::load_library(file, line, name) {
            Ok(None) => {
                self.missing = true;
                Err(tobj::LoadError::OpenFileFailed)
            }
            Ok(Some((library, materials))) => {
                self.materials.extend(materials);
                Ok(library)
            }
            Err(e) => {
                self.error = Some(e);
                Err(tobj::LoadError::MaterialParseError)
            }
        }
    }
}

/// Parses the OBJ text that `open` reads, afresh for each of the passes: element counts,
/// the face survey, then `tobj` itself (and, for an error, a search for its line).
fn parse_from<R: BufRead>(
    open: impl Fn() -> std::io::Result<R>,
    file: &Path,
    memory_limit: u64,
    read_libraries: bool,
) -> Result<Parsed, Error> {
    let fail = |failure: Failure| match failure {
        Failure::Io(e) => Error::io(file, e),
        Failure::Syntax(line, message) => Error::Syntax { file: file.into(), line, message },
    };
    let reader = || open().map_err(Failure::Io).map_err(fail);
    let Counts { elements: total, triangles } = count_elements(reader()?).map_err(fail)?;
    let needed = memory_needed(total, triangles);
    if needed > memory_limit {
        let message = format!(
            "{triangles} triangles need about {} loaded and drawn, over the memory limit of {}",
            Bytes(needed),
            Bytes(memory_limit)
        );
        return Err(Error::Mesh { file: file.into(), message });
    }
    let survey = survey_faces(reader()?, total).map_err(fail)?;
    let options =
        tobj::LoadOptions { triangulate: true, ignore_points: true, ignore_lines: true, ..Default::default() };
    let mut input = LineCounter::obj(reader()?);
    let libraries = RefCell::new(Libraries {
        lines: survey.library_lines.iter().copied().collect(),
        materials: Vec::new(),
        error: None,
        missing: false,
    });
    let loaded =
        tobj::load_obj_buf(&mut input, &options, |name| libraries.borrow_mut().load(file, name, read_libraries));
    let Libraries { materials, error, missing, .. } = libraries.into_inner();
    let (models, library) =
        loaded.map_err(|e| Error::Syntax { file: file.into(), line: input.line(), message: describe(e) })?;
    if let Some(e) = error {
        return Err(e);
    }
    if read_libraries && !missing {
        warn_unknown_materials(file, &survey.material_uses, &library.unwrap_or_default());
    }
    let mesh_error = |e: MeshError| mesh_error(reader(), file, e);

    let mut mesh = Merged::default();
    for model in &models {
        mesh.append(&model.mesh, &survey);
    }
    let mut result = Mesh::new(mesh.positions, mesh.triangles).map_err(mesh_error)?;
    if survey.every_face_has_normals {
        result = result.with_normals(mesh.normals, mesh.normal_triangles).map_err(mesh_error)?;
    }
    if survey.every_face_has_tex_coords {
        result = result.with_tex_coords(mesh.tex_coords, mesh.tex_coord_triangles).map_err(mesh_error)?;
    }
    Ok(Parsed { mesh: result, triangle_materials: mesh.materials, materials })
}

/// Warns about each `usemtl` of a material that no library defines.
fn warn_unknown_materials(file: &Path, uses: &[(usize, String)], library: &[tobj::Material]) {
    for (line, name) in uses {
        if !library.iter().any(|m| &m.name == name) {
            mtl::warn(&format!(
                "{}:{line}: no material {name:?} in the material libraries; using the default",
                file.display()
            ));
        }
    }
}

/// Bytes read from a file at a time.
const READ_BUFFER_BYTES: usize = 1 << 16;

/// The longest line read. OBJ lines are short — a vertex, a face of a few corners; a longer
/// one is a broken or hostile file, refused before it is held in memory.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// Why a pass over the lines stopped.
enum Failure {
    /// Reading failed.
    Io(std::io::Error),
    /// Line `.0` is wrong: `.1`.
    Syntax(usize, String),
}

/// Calls `f` with every line of `reader` (without its newline) and its 1-based number, until
/// `f` fails; refuses a line longer than [`MAX_LINE_BYTES`] without reading all of it.
fn for_each_line<R: BufRead>(
    mut reader: R,
    mut f: impl FnMut(usize, &[u8]) -> Result<(), String>,
) -> Result<(), Failure> {
    let mut buf = Vec::new();
    for number in 1.. {
        buf.clear();
        let limit = MAX_LINE_BYTES as u64 + 1;
        if (&mut reader).take(limit).read_until(b'\n', &mut buf).map_err(Failure::Io)? == 0 {
            break;
        }
        let line = buf.strip_suffix(b"\n").unwrap_or(&buf);
        if line.len() > MAX_LINE_BYTES {
            return Err(Failure::Syntax(number, format!("line longer than {} MiB", MAX_LINE_BYTES >> 20)));
        }
        f(number, line).map_err(|message| Failure::Syntax(number, message))?;
    }
    Ok(())
}

/// Calls `f` with the words of every line of the text file `path` that `reader` reads; its
/// error becomes an [`Error::Syntax`] at that line.
pub(crate) fn for_each_line_of(
    reader: impl BufRead,
    path: &Path,
    mut f: impl FnMut(&[&str]) -> Result<(), String>,
) -> Result<(), Error> {
    for_each_line(reader, |_, line| f(&statement_words(&String::from_utf8_lossy(line)).collect::<Vec<_>>())).map_err(
        |failure| match failure {
            Failure::Io(e) => Error::io(path, e),
            Failure::Syntax(line, message) => Error::Syntax { file: path.into(), line, message },
        },
    )
}

/// The models (`o` and `g` groups) of a file, appended into one mesh.
#[derive(Default)]
struct Merged {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    normals: Vec<Vec3>,
    normal_triangles: Vec<[u32; 3]>,
    tex_coords: Vec<Vec2>,
    tex_coord_triangles: Vec<[u32; 3]>,
    /// The material of each triangle, as `tobj` numbers them.
    materials: Vec<Option<usize>>,
}

impl Merged {
    /// Appends one of tobj's models, its indices offset past what is already there; normals
    /// and texture coordinates only when every face of the file has them.
    fn append(&mut self, m: &tobj::Mesh, survey: &Survey) {
        self.materials.extend(std::iter::repeat_n(m.material_id, m.indices.len() / 3));
        append_indexed(&mut self.positions, &mut self.triangles, (&m.positions, 3, Vec3::from_slice), &m.indices);
        if survey.every_face_has_normals {
            append_indexed(
                &mut self.normals,
                &mut self.normal_triangles,
                (&m.normals, 3, Vec3::from_slice),
                &m.normal_indices,
            );
        }
        if survey.every_face_has_tex_coords {
            let (uvs, uv_triangles) = (&mut self.tex_coords, &mut self.tex_coord_triangles);
            append_indexed(uvs, uv_triangles, (&m.texcoords, 2, Vec2::from_slice), &m.texcoord_indices);
        }
    }
}

/// tobj's flat floats, how many make one value, and how to make it.
type FlatValues<'a, T> = (&'a [f32], usize, fn(&[f32]) -> T);

/// Appends tobj's values and their triangle `indices`, offset past the values already there.
fn append_indexed<T>(
    values: &mut Vec<T>,
    triangles: &mut Vec<[u32; 3]>,
    (new_values, width, from_slice): FlatValues<'_, T>,
    indices: &[u32],
) {
    let base = values.len() as u32;
    values.extend(new_values.chunks_exact(width).map(from_slice));
    triangles.extend(indices.chunks_exact(3).map(|t| [t[0] + base, t[1] + base, t[2] + base]));
}

/// What the face survey learned.
struct Survey {
    every_face_has_normals: bool,
    every_face_has_tex_coords: bool,
    /// The line of each `mtllib`.
    library_lines: Vec<usize>,
    /// The line and material name of each `usemtl`.
    material_uses: Vec<(usize, String)>,
}

/// Checks every `f` statement: at least three vertices, and every index in range (OBJ
/// indices start at 1; negative ones count back from the last element defined so far) of
/// the `total` elements of each kind. `tobj` reads an `l` statement exactly as an `f`, and
/// keeps one of three or more points as a polygon, so those are checked the same way.
fn survey_faces(reader: impl BufRead, total: [usize; 3]) -> Result<Survey, Failure> {
    let mut seen = [0usize; 3];
    let (mut every_face_has_normals, mut every_face_has_tex_coords) = (true, true);
    let (mut library_lines, mut material_uses) = (Vec::new(), Vec::new());
    for_each_line(reader, |number, line| {
        let line = String::from_utf8_lossy(line);
        let mut words = statement_words(&line);
        match words.next() {
            Some("mtllib") => library_lines.push(number),
            // The name as `tobj` reads it: the rest of the line.
            Some("usemtl") => {
                material_uses.push((number, line.trim().split_once(' ').unwrap_or_default().1.trim().to_owned()))
            }
            Some("v") => seen[0] += 1,
            Some("vt") => seen[1] += 1,
            Some("vn") => seen[2] += 1,
            Some(keyword @ ("f" | "l")) => {
                let corners = words.clone().count();
                if corners < 3 {
                    if keyword == "l" {
                        return Ok(()); // a point or a line: tobj ignores it
                    }
                    return Err(format!("a face needs at least 3 vertices, this one has {corners}"));
                }
                if corners > MAX_FACE_VERTICES {
                    let what = if keyword == "f" { "face" } else { "line" };
                    return Err(format!("a {what} with {corners} vertices; at most {MAX_FACE_VERTICES} are supported"));
                }
                for corner in words {
                    let parts: Vec<&str> = corner.split('/').collect();
                    every_face_has_tex_coords &= parts.get(1).is_some_and(|p| !p.is_empty());
                    every_face_has_normals &= parts.get(2).is_some_and(|p| !p.is_empty());
                    for (kind, part) in parts.iter().enumerate().take(3).filter(|(_, p)| !p.is_empty()) {
                        check_index(part.as_bytes(), kind, seen[kind], total[kind])?;
                    }
                }
            }
            _ => {}
        }
        Ok(())
    })?;
    Ok(Survey { every_face_has_normals, every_face_has_tex_coords, library_lines, material_uses })
}

/// The most vertices a face may have. Meshes are made of triangles and quads; a polygon
/// beyond this is a broken or hostile file, and would fan into as many triangles piled on
/// each other (a face of 10⁷ vertices took nine minutes to draw).
const MAX_FACE_VERTICES: usize = 1 << 16;

const ELEMENT_NAMES: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Checks one index of kind `kind` (0: v, 1: vt, 2: vn) against the elements defined so far
/// (`seen`) and in the whole file (`total`).
fn check_index(text: &[u8], kind: usize, seen: usize, total: usize) -> Result<(), String> {
    let name = ELEMENT_NAMES[kind];
    let shown = String::from_utf8_lossy(text);
    let index: i64 = shown.parse().map_err(|_| format!("bad {name} index {shown:?} in a face"))?;
    let valid = match index {
        0 => false,
        i if i > 0 => i as u64 <= total as u64,
        i => i.unsigned_abs() <= seen as u64,
    };
    if valid {
        return Ok(());
    }
    let range = if index < 0 { format!("{seen} defined so far") } else { format!("{total} in the file") };
    Err(format!("{name} index {index} is out of range ({range}; OBJ indices start at 1)"))
}

/// What the first pass counts.
struct Counts {
    /// `v`, `vt` and `vn` statements.
    elements: [usize; 3],
    /// Triangles the faces fan into.
    triangles: usize,
}

/// Counts the `v`, `vt` and `vn` statements and the triangles of the faces.
fn count_elements(reader: impl BufRead) -> Result<Counts, Failure> {
    let mut counts = Counts { elements: [0; 3], triangles: 0 };
    for_each_line(reader, |_, line| {
        let line = String::from_utf8_lossy(line);
        let mut words = statement_words(&line);
        match words.next() {
            Some("v") => counts.elements[0] += 1,
            Some("vt") => counts.elements[1] += 1,
            Some("vn") => counts.elements[2] += 1,
            Some("f") => counts.triangles += words.count().saturating_sub(2),
            _ => {}
        }
        Ok(())
    })?;
    Ok(counts)
}

/// Bytes a mesh of these elements and triangles takes, loaded (`tobj`'s arrays, then the
/// mesh's own) and drawn (the pipeline's per-triangle data, at most).
fn memory_needed([positions, tex_coords, normals]: [usize; 3], triangles: usize) -> u64 {
    const LOADED: u64 = 2; // tobj's copy and the mesh's
    let elements = (12 * positions + 8 * tex_coords + 12 * normals) as u64;
    let indices = triangles as u64 * 3 * 3 * size_of::<u32>() as u64;
    LOADED * (elements + indices) + triangles as u64 * MAX_BYTES_PER_TRIANGLE
}

/// The words of a statement, split as `tobj` splits them (at any Unicode whitespace, which
/// includes vertical tabs and no-break spaces), so that the passes see the statements it sees.
fn statement_words(line: &str) -> std::str::SplitWhitespace<'_> {
    line.split_whitespace()
}

/// The first `v` line with a coordinate that parses as NaN or infinity.
fn first_non_finite_vertex_line(reader: impl BufRead) -> Option<usize> {
    let mut found = None;
    // The pass stops at the first such line, through its one "error".
    let _ = for_each_line(reader, |number, line| {
        let text = std::str::from_utf8(line).unwrap_or("");
        let mut words = text.split_whitespace();
        let bad = words.next() == Some("v") && words.take(3).any(|w| w.parse::<f32>().is_ok_and(|x| !x.is_finite()));
        if bad {
            found = Some(number);
            return Err(String::new());
        }
        Ok(())
    });
    found
}

/// A mesh-level error, with a line where one can be found (in the text `reader` reads).
fn mesh_error<R: BufRead>(reader: Result<R, Error>, file: &Path, e: MeshError) -> Error {
    let line = match (&e, reader) {
        (MeshError::NonFinitePosition { .. }, Ok(reader)) => first_non_finite_vertex_line(reader),
        _ => None,
    };
    match (line, e) {
        (Some(line), _) => {
            Error::Syntax { file: file.into(), line, message: "vertex coordinate is not a finite number".into() }
        }
        (None, MeshError::NoTriangles) => {
            Error::Mesh { file: file.into(), message: "no triangles (no face has 3 or more vertices)".into() }
        }
        (None, e) => Error::Mesh { file: file.into(), message: e.to_string() },
    }
}

fn describe(e: tobj::LoadError) -> String {
    use tobj::LoadError as E;
    match e {
        E::ReadError => "not a text file (invalid UTF-8)".into(),
        E::PositionParseError => "bad vertex: expected `v x y z` with 3 numbers".into(),
        E::NormalParseError => "bad normal: expected `vn x y z` with 3 numbers".into(),
        E::TexcoordParseError => "bad texture coordinate: expected `vt u v` with numbers".into(),
        E::FaceParseError => "bad face: expected vertex references like 1, 1/2, 1//3 or 1/2/3".into(),
        E::ScalingByZeroError => "vertex weight w is 0".into(),
        E::ColorParseError => "bad vertex: expected `v x y z` or `v x y z r g b`".into(),
        other => other.to_string(),
    }
}

/// What `tobj` reads: the file a line at a time, the lines counted, to say where `tobj`
/// stopped; for OBJ files, with `l` (polyline) statements turned into comments — `tobj`
/// would fan a polyline of three or more points into triangles, and lines are not drawn.
pub(crate) struct LineCounter<R> {
    inner: R,
    line: Vec<u8>,
    at: usize,
    lines: usize,
    polylines_as_comments: bool,
}

impl<R: BufRead> LineCounter<R> {
    /// Counts the lines of `inner` and changes nothing (for `.mtl` files).
    pub(crate) fn new(inner: R) -> Self {
        Self { inner, line: Vec::new(), at: 0, lines: 0, polylines_as_comments: false }
    }

    /// Counts the lines of an OBJ file and comments out its polylines.
    fn obj(inner: R) -> Self {
        Self { polylines_as_comments: true, ..Self::new(inner) }
    }

    /// The 1-based number of the last line read (the one a parse error is on: `tobj` reads a
    /// line to its end before it parses it, and no further).
    pub(crate) fn line(&self) -> usize {
        self.lines
    }
}

impl<R: BufRead> Read for LineCounter<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for LineCounter<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        if self.at == self.line.len() {
            // The survey has seen every line, so none is longer than MAX_LINE_BYTES.
            self.line.clear();
            self.at = 0;
            if self.inner.read_until(b'\n', &mut self.line)? > 0 {
                self.lines += 1;
            }
            let polyline = || statement_words(&String::from_utf8_lossy(&self.line)).next() == Some("l");
            if self.polylines_as_comments && polyline() {
                let start = self.line.iter().position(|&b| b == b'l').unwrap_or(0);
                self.line[start] = b'#';
            }
        }
        Ok(&self.line[self.at..])
    }

    fn consume(&mut self, amount: usize) {
        self.at = (self.at + amount).min(self.line.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(text: &str) -> Result<Mesh, Error> {
        parse(text.as_bytes(), Path::new("m.obj"))
    }

    fn error_of(text: &str) -> String {
        parse_str(text).unwrap_err().to_string()
    }

    #[test]
    fn polygons_are_fanned_and_relative_indices_resolved() {
        let mesh = parse_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n").unwrap();
        assert_eq!(mesh.triangles().len(), 2);
        assert!(!mesh.has_normals());
    }

    #[test]
    fn normals_count_only_when_every_face_has_them() {
        let with = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
        assert!(parse_str(with).unwrap().has_normals());
        let partly = format!("{with}v 0 0 1\nf 1 2 4\n");
        assert!(!parse_str(&partly).unwrap().has_normals());
    }

    #[test]
    fn texture_coordinates_count_only_when_every_face_has_them() {
        let with = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0.5 1\nf 1/1 2/2 3/3\n";
        let mesh = parse_str(with).unwrap();
        assert_eq!(mesh.tex_coords()[2], Vec2::new(0.5, 1.0));
        assert_eq!(mesh.tex_coord_triangles(), Some(&[[0, 1, 2]][..]));
        assert!(parse_str(&format!("{with}f 1 2 3\n")).unwrap().tex_coord_triangles().is_none());
    }

    #[test]
    fn polylines_are_ignored_even_with_three_points() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n  l 3 2 1\nf 1 2 3\n";
        assert_eq!(parse_str(text).unwrap().triangles().len(), 1);
        assert_eq!(
            error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n"),
            "m.obj: no triangles (no face has 3 or more vertices)"
        );
        // Lines still count for the line numbers of errors after them.
        let after = "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\nv 1 0 q\n";
        assert_eq!(error_of(after), "m.obj:5: bad vertex: expected `v x y z` with 3 numbers");
    }

    #[test]
    fn groups_are_merged_into_one_mesh() {
        let text = "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no b\nv 0 0 1\nf 1 2 4\n";
        let mesh = parse_str(text).unwrap();
        assert_eq!(mesh.triangles().len(), 2);
        let [a, b, c] = mesh.triangles()[1].map(|i| mesh.positions()[i as usize]);
        assert_eq!([a, b, c], [Vec3::ZERO, Vec3::X, Vec3::Z]);
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(error_of("v 0 0 0\nv 1 0 zero\n"), "m.obj:2: bad vertex: expected `v x y z` with 3 numbers");
        assert_eq!(
            error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
            "m.obj:4: vertex index 4 is out of range (3 in the file; OBJ indices start at 1)"
        );
        assert_eq!(
            error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 0 1 2\n"),
            "m.obj:5: vertex index 0 is out of range (3 in the file; OBJ indices start at 1)"
        );
        assert_eq!(
            error_of("v 0 0 0\nf -2 -1 -1\nv 1 0 0\n"),
            "m.obj:2: vertex index -2 is out of range (1 defined so far; OBJ indices start at 1)"
        );
        assert_eq!(error_of("v 0 0 0\nv 1 0 0\nf 1 2\n"), "m.obj:3: a face needs at least 3 vertices, this one has 2");
        assert_eq!(
            error_of("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"),
            "m.obj:2: vertex coordinate is not a finite number"
        );
        assert_eq!(error_of("# nothing\nv 0 0 0\n"), "m.obj: no triangles (no face has 3 or more vertices)");
        assert_eq!(error_of("v 0 0 0\nf 1/x 1 1\n"), "m.obj:2: bad texture coordinate index \"x\" in a face");
    }

    #[test]
    fn a_last_line_without_newline_is_counted() {
        assert_eq!(error_of("v 0 0 0\nv 1 0 0\nv 1 x"), "m.obj:3: bad vertex: expected `v x y z` with 3 numbers");
    }
}
