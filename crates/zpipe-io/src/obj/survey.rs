//! The passes over an OBJ file that `tobj` does not make: the survey, which counts the
//! elements that the memory limit is checked against and checks every face before `tobj`
//! reads it (and finds the `mtllib` and `usemtl` lines), and the search for the line of a
//! vertex that is not finite.

use std::io::BufRead;

use zpipe::budget::MAX_BYTES_PER_TRIANGLE;

use super::lines::{Failure, for_each_line, statement_words, text};

/// What the survey counts.
#[derive(Clone, Copy)]
pub(super) struct Counts {
    /// `v`, `vt` and `vn` statements.
    pub(super) elements: [usize; 3],
    /// Triangles the faces fan into.
    pub(super) triangles: usize,
}

/// Bytes a mesh of these elements and triangles takes, loaded (`tobj`'s arrays, then the
/// mesh's own) and drawn (the pipeline's per-triangle data, at most).
pub(super) fn memory_needed([positions, tex_coords, normals]: [usize; 3], triangles: usize) -> u64 {
    const LOADED: u64 = 2; // tobj's copy and the mesh's
    let elements = (12 * positions + 8 * tex_coords + 12 * normals) as u64;
    let indices = triangles as u64 * 3 * 3 * size_of::<u32>() as u64;
    LOADED * (elements + indices) + triangles as u64 * MAX_BYTES_PER_TRIANGLE
}

/// What the face survey learned.
pub(super) struct Survey {
    /// The elements and triangles.
    pub(super) counts: Counts,
    pub(super) every_face_has_normals: bool,
    pub(super) every_face_has_tex_coords: bool,
    /// The line of each `mtllib`.
    pub(super) library_lines: Vec<usize>,
    /// The line and material name of each `usemtl`.
    pub(super) material_uses: Vec<(usize, String)>,
    /// The first wrong face: its line, and what is wrong.
    pub(super) error: Option<(usize, String)>,
    /// Whether a face names an element defined only further on, which a survey without the
    /// file's totals leaves unchecked.
    pub(super) forward_refs: bool,
}

/// Counts the `v`, `vt` and `vn` statements and the triangles of the faces, and checks every
/// `f` statement: at least three vertices, and every index in range (OBJ indices start at 1;
/// negative ones count back from the last element defined so far) — of the `total` elements
/// of each kind in the file if they are known, else of those defined so far, an index beyond
/// them setting `forward_refs` (then a second survey with the totals decides). `tobj` reads an
/// `l` statement exactly as an `f`, and keeps one of three or more points as a polygon, so
/// those are checked the same way. The survey reads to the end, keeping the first error.
pub(super) fn survey_faces(reader: impl BufRead, total: Option<[usize; 3]>) -> Result<Survey, Failure> {
    let mut survey = Survey {
        counts: Counts { elements: [0; 3], triangles: 0 },
        every_face_has_normals: true,
        every_face_has_tex_coords: true,
        library_lines: Vec::new(),
        material_uses: Vec::new(),
        error: None,
        forward_refs: false,
    };
    for_each_line(reader, |number, line| {
        let line = text(line);
        if let Err(message) = survey.statement(number, &line, total)
            && survey.error.is_none()
        {
            survey.error = Some((number, message));
        }
        Ok(())
    })?;
    Ok(survey)
}

impl Survey {
    /// Surveys the statement on line `number`.
    fn statement(&mut self, number: usize, line: &str, total: Option<[usize; 3]>) -> Result<(), String> {
        let mut words = statement_words(line);
        let seen = &mut self.counts.elements;
        match words.next() {
            Some("mtllib") => self.library_lines.push(number),
            // The name as `tobj` reads it: the rest of the line.
            Some("usemtl") => {
                self.material_uses.push((number, line.trim().split_once(' ').unwrap_or_default().1.trim().to_owned()));
            }
            Some("v") => seen[0] += 1,
            Some("vt") => seen[1] += 1,
            Some("vn") => seen[2] += 1,
            Some(keyword @ ("f" | "l")) => {
                let corners = words.clone().count();
                if keyword == "f" {
                    self.counts.triangles += corners.saturating_sub(2);
                }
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
                    // `v`, `v/vt`, `v//vn` or `v/vt/vn` (anything after a third `/` is ignored).
                    let mut split = corner.split('/');
                    let parts = [split.next(), split.next(), split.next()];
                    self.every_face_has_tex_coords &= parts[1].is_some_and(|p| !p.is_empty());
                    self.every_face_has_normals &= parts[2].is_some_and(|p| !p.is_empty());
                    for (kind, part) in parts.into_iter().enumerate() {
                        if let Some(part) = part.filter(|p| !p.is_empty()) {
                            let checked = check_index(part, kind, seen[kind], total.map(|t| t[kind]))?;
                            self.forward_refs |= !checked;
                        }
                    }
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// The most vertices a face may have. Meshes are made of triangles and quads; a polygon
/// beyond this is a broken or hostile file, and would fan into as many triangles piled on
/// each other (a face of 10⁷ vertices took nine minutes to draw).
const MAX_FACE_VERTICES: usize = 1 << 16;

const ELEMENT_NAMES: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Checks one index of kind `kind` (0: v, 1: vt, 2: vn) against the elements defined so far
/// (`seen`) and in the whole file (`total`); `Ok(false)` when it names an element beyond
/// `seen` (or is 0) and `total` is not known: the error would name the total.
fn check_index(shown: &str, kind: usize, seen: usize, total: Option<usize>) -> Result<bool, String> {
    let name = ELEMENT_NAMES[kind];
    let index: i64 = shown.parse().map_err(|_| format!("bad {name} index {shown:?} in a face"))?;
    let valid = match (index, total) {
        (i, _) if i < 0 => i.unsigned_abs() <= seen as u64,
        (i, _) if i > 0 && i as u64 <= seen as u64 => true,
        (_, None) => return Ok(false),
        (i, Some(total)) => i > 0 && i as u64 <= total as u64,
    };
    if valid {
        return Ok(true);
    }
    let range = match total {
        Some(total) if index >= 0 => format!("{total} in the file"),
        _ => format!("{seen} defined so far"),
    };
    Err(format!("{name} index {index} is out of range ({range}; OBJ indices start at 1)"))
}

/// The first `v` line with a coordinate that parses as NaN or infinity.
pub(super) fn first_non_finite_vertex_line(reader: impl BufRead) -> Option<usize> {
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
