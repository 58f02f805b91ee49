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
//!
//! Here are the entry points and the order of the passes; `lines` holds the line reader,
//! `survey` the passes `tobj` does not make, and `convert` what turns `tobj`'s models,
//! material libraries and errors into ours.

use std::cell::RefCell;
use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use zpipe::budget::Bytes;
use zpipe::{Mesh, MeshError};

use self::convert::{Libraries, Merged, describe, warn_unknown_materials};
use self::lines::{Failure, READ_BUFFER_BYTES};
use self::survey::{Counts, first_non_finite_vertex_line, memory_needed, survey_faces};
use crate::Error;
use crate::meshes::{MeshPart, submesh};
use crate::mtl::MaterialSource;

mod convert;
mod lines;
mod survey;

pub use self::lines::MAX_LINE_BYTES;
pub(crate) use self::lines::{LineCounter, for_each_line_of};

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
    let first = survey_faces(reader()?, None).map_err(fail)?;
    let Counts { elements: total, triangles } = first.counts;
    let needed = memory_needed(total, triangles);
    if needed > memory_limit {
        let message = format!(
            "{triangles} triangles need about {} loaded and drawn, over the memory limit of {}",
            Bytes(needed),
            Bytes(memory_limit)
        );
        return Err(Error::Mesh { file: file.into(), message });
    }
    // A face naming an element defined only further on is checked with the file's totals,
    // in a second survey (most files never do it).
    let survey = if first.forward_refs { survey_faces(reader()?, Some(total)).map_err(fail)? } else { first };
    if let Some((line, message)) = &survey.error {
        return Err(fail(Failure::Syntax(*line, message.clone())));
    }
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

#[cfg(test)]
mod tests {
    use glam::{Vec2, Vec3};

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

    /// A face may name vertices defined further on (the survey then checks it against the
    /// file's totals, in a second pass), and the first wrong face is the one reported,
    /// whichever pass could decide it.
    #[test]
    fn forward_references_are_checked_against_the_whole_file() {
        assert_eq!(parse_str("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n").unwrap().triangles().len(), 1);
        let vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        assert_eq!(
            error_of(&format!("{vertices}f 1 2 9\nf 1 2\n")),
            "m.obj:4: vertex index 9 is out of range (3 in the file; OBJ indices start at 1)"
        );
        assert_eq!(
            error_of(&format!("{vertices}f 1 2\nf 1 2 9\n")),
            "m.obj:4: a face needs at least 3 vertices, this one has 2"
        );
        assert_eq!(
            error_of(&format!("{vertices}f 1 2 0\nf -9 1 2\n")),
            "m.obj:4: vertex index 0 is out of range (3 in the file; OBJ indices start at 1)"
        );
    }

    #[test]
    fn a_last_line_without_newline_is_counted() {
        assert_eq!(error_of("v 0 0 0\nv 1 0 0\nv 1 x"), "m.obj:3: bad vertex: expected `v x y z` with 3 numbers");
    }
}
