//! What `tobj` gives back, made ours: its models merged into one mesh, the material
//! libraries it asks for read by [`mtl`], and its errors said in words.

use std::collections::VecDeque;
use std::path::Path;

use glam::{Vec2, Vec3};

use super::survey::Survey;
use crate::Error;
use crate::mtl::{self, MaterialSource};

/// What the material loader called by `tobj` keeps between libraries.
pub(super) struct Libraries {
    /// The lines of the `mtllib` statements not read yet (`tobj` reads them in order).
    pub(super) lines: VecDeque<usize>,
    /// Every library's materials, in `tobj`'s numbering.
    pub(super) materials: Vec<MaterialSource>,
    /// The first library that failed.
    pub(super) error: Option<Error>,
    /// Whether a library was not found (then its materials' `usemtl`s are not warned about).
    pub(super) missing: bool,
}

impl Libraries {
    /// Reads the library `name` that `file` names next, if `read` says so.
    pub(super) fn load(&mut self, file: &Path, name: &Path, read: bool) -> tobj::MTLLoadResult {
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

/// Warns about each `usemtl` of a material that no library defines.
pub(super) fn warn_unknown_materials(file: &Path, uses: &[(usize, String)], library: &[tobj::Material]) {
    for (line, name) in uses {
        if !library.iter().any(|m| &m.name == name) {
            mtl::warn(&format!(
                "{}:{line}: no material {name:?} in the material libraries; using the default",
                file.display()
            ));
        }
    }
}

/// The models (`o` and `g` groups) of a file, appended into one mesh.
#[derive(Default)]
pub(super) struct Merged {
    pub(super) positions: Vec<Vec3>,
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) normals: Vec<Vec3>,
    pub(super) normal_triangles: Vec<[u32; 3]>,
    pub(super) tex_coords: Vec<Vec2>,
    pub(super) tex_coord_triangles: Vec<[u32; 3]>,
    /// The material of each triangle, as `tobj` numbers them.
    pub(super) materials: Vec<Option<usize>>,
}

impl Merged {
    /// Appends one of tobj's models, its indices offset past what is already there; normals
    /// and texture coordinates only when every face of the file has them.
    pub(super) fn append(&mut self, m: &tobj::Mesh, survey: &Survey) {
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

pub(super) fn describe(e: tobj::LoadError) -> String {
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
