//! Where meshes come from: OBJ files, the core's built-in shapes, and the spot cow embedded
//! in the binary (so the default scene needs no files).

use std::path::Path;
use std::sync::Arc;

use zpipe::shading::TextureMaps;
use zpipe::{Mesh, MeshError, Object, Rotation, Scene, Transform, shapes};

use crate::mtl::MaterialSource;
use crate::{Error, gltf, obj};

/// A piece of a mesh file with one material: its triangles as a mesh of their own, and what
/// the file says about their surface (`None` when it says nothing).
#[derive(Clone, Debug, PartialEq)]
pub struct MeshPart {
    /// The triangles.
    pub mesh: Mesh,
    /// Their material, from the file.
    pub material: Option<MaterialSource>,
}

/// Whether `path` names a glTF file (`.gltf` or `.glb`), by its extension.
#[must_use]
pub fn is_gltf(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The mesh a scene or the command line names, split by material: an OBJ file with its
/// `.mtl` materials ([`obj::load_parts_within`]), a glTF file's meshes placed by its node
/// hierarchy ([`gltf::load`]), or a built-in (one part, no material).
///
/// # Errors
/// As [`load_mesh_within`], [`obj::load_parts_within`] and [`gltf::load`].
pub fn load_parts_within(spec: &str, base_dir: &Path, memory_limit: u64) -> Result<Vec<MeshPart>, Error> {
    let path = base_dir.join(spec);
    if spec.starts_with(BUILTIN_PREFIX) {
        return Ok(vec![MeshPart { mesh: load_mesh_within(spec, base_dir, memory_limit)?, material: None }]);
    }
    if is_gltf(&path) {
        return Ok(gltf::load(&path)?.parts);
    }
    obj::load_parts_within(&path, memory_limit)
}

/// The triangles `triangles` of `mesh` as a mesh of their own, with only the positions,
/// normals and texture coordinates they use.
pub(crate) fn submesh(mesh: &Mesh, triangles: &[usize]) -> Result<Mesh, MeshError> {
    fn compact<T: Copy>(values: &[T], all: &[[u32; 3]], triangles: &[usize]) -> (Vec<T>, Vec<[u32; 3]>) {
        let mut new_index = vec![u32::MAX; values.len()];
        let mut kept = Vec::new();
        let remapped = triangles
            .iter()
            .map(|&t| {
                all[t].map(|i| {
                    let slot = &mut new_index[i as usize];
                    if *slot == u32::MAX {
                        *slot = kept.len() as u32;
                        kept.push(values[i as usize]);
                    }
                    *slot
                })
            })
            .collect();
        (kept, remapped)
    }
    let (positions, position_triangles) = compact(mesh.positions(), mesh.triangles(), triangles);
    let mut part = Mesh::new(positions, position_triangles)?;
    if let Some(normal_triangles) = mesh.normal_triangles() {
        let (normals, normal_triangles) = compact(mesh.normals(), normal_triangles, triangles);
        part = part.with_normals(normals, normal_triangles)?;
    }
    if let Some(uv_triangles) = mesh.tex_coord_triangles() {
        let (uvs, uv_triangles) = compact(mesh.tex_coords(), uv_triangles, triangles);
        part = part.with_tex_coords(uvs, uv_triangles)?;
    }
    Ok(part)
}

/// The prefix that names a built-in mesh instead of a file.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// The GAMES101 spot cow (Keenan Crane, public domain), compiled into the binary.
const SPOT_OBJ: &[u8] = include_bytes!("../../../assets/spot/spot_triangulated_good.obj");

/// The names `builtin:NAME` accepts.
pub const BUILTIN_MESHES: [&str; 4] = ["cube", "sphere", "plane", "spot"];

/// Loads the mesh a scene or the command line names: `builtin:NAME`, or an OBJ path relative
/// to `base_dir`.
///
/// # Errors
/// [`Error::Mesh`] for an unknown built-in, and whatever [`obj::load`] reports for files.
pub fn load_mesh(spec: &str, base_dir: &Path) -> Result<zpipe::Mesh, Error> {
    load_mesh_within(spec, base_dir, u64::MAX)
}

/// [`load_mesh`], refusing an OBJ file that would need more than `memory_limit` bytes
/// ([`obj::load_within`]).
///
/// # Errors
/// As [`load_mesh`], and [`Error::Mesh`] for a mesh over the limit.
pub fn load_mesh_within(spec: &str, base_dir: &Path, memory_limit: u64) -> Result<zpipe::Mesh, Error> {
    match spec.strip_prefix(BUILTIN_PREFIX) {
        Some("spot") => obj::parse(SPOT_OBJ, Path::new(spec)),
        Some(name) => shapes::builtin(name).ok_or_else(|| Error::Mesh {
            file: spec.into(),
            message: format!("no such built-in mesh (built-ins: {})", BUILTIN_MESHES.join(", ")),
        }),
        None => obj::load_within(&base_dir.join(spec), memory_limit),
    }
}

/// The built-in default scene: GAMES101 assignment 3's spot cow at 700 × 700, lit in view
/// space with the ambient term once per light (`lighting = "games101"`,
/// `ambient_per_light = true`); every other value is the scene format's default.
///
/// # Panics
/// Never: the embedded mesh is checked by the tests.
#[must_use]
pub fn default_scene() -> Scene {
    let spot = load_mesh("builtin:spot", Path::new(".")).expect("the embedded spot mesh parses");
    let cow = Object {
        transform: Transform {
            scale: glam::DVec3::splat(2.5),
            rotation: Rotation { axis: glam::DVec3::Y, degrees: 140.0 },
            ..Transform::default()
        },
        ..Object::new(Arc::new(spot))
    };
    let mut scene = Scene::new(vec![cow]);
    scene.render.lighting = zpipe::Lighting::Games101;
    scene.render.ambient_per_light = true;
    scene
}

/// The default scene's textures, for the texture-mapping shaders: the cow's colour texture
/// and the GAMES101 height map, read like the assignment's `Texture::getColor` (nearest
/// texel, 8-bit values divided by 255).
///
/// # Errors
/// Never in practice: the embedded images are checked by the tests.
pub fn default_scene_maps() -> Result<TextureMaps, Error> {
    let load = |name: &str| crate::load_texture(name, Path::new("."), zpipe::Encoding::Linear).map(Arc::new);
    Ok(TextureMaps {
        diffuse: Some(load("builtin:spot_texture")?),
        height: Some(load("builtin:spot_hmap")?),
        normal: None,
        sampler: zpipe::Sampler::NEAREST,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_submesh_keeps_only_what_its_triangles_use() {
        let cube = shapes::builtin("cube").unwrap();
        let part = submesh(&cube, &[2, 3]).unwrap();
        assert_eq!(part.triangles().len(), 2);
        assert!(part.positions().len() <= 6);
        for (k, &t) in [2, 3].iter().enumerate() {
            let corners = |m: &Mesh, t: usize| m.triangles()[t].map(|i| m.positions()[i as usize]);
            assert_eq!(corners(&part, k), corners(&cube, t));
        }
        assert_eq!(part.has_normals(), cube.has_normals());
    }

    #[test]
    fn every_builtin_loads() {
        for name in BUILTIN_MESHES {
            assert!(load_mesh(&format!("builtin:{name}"), Path::new(".")).is_ok(), "{name}");
        }
        let err = load_mesh("builtin:teapot", Path::new(".")).unwrap_err().to_string();
        assert_eq!(err, "builtin:teapot: no such built-in mesh (built-ins: cube, sphere, plane, spot)");
    }

    #[test]
    fn the_embedded_cow_is_the_games101_mesh() {
        let spot = load_mesh("builtin:spot", Path::new(".")).unwrap();
        assert_eq!(spot.triangles().len(), 5856);
        assert!(spot.has_normals());
        assert_eq!(spot.tex_coords().len(), 3225);
        assert_eq!(default_scene().triangle_count(), 5856);
    }
}
