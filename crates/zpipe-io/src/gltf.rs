//! glTF 2.0 files (`.gltf` with its buffers, or `.glb`), read by the `gltf` crate: the
//! triangle meshes of the default scene placed by the node hierarchy, their materials, the
//! first perspective camera, and `KHR_lights_punctual` lights.
//!
//! Every node's world matrix (the product of the matrices or TRS down the tree) is baked into
//! its meshes, so the parts come out in world space: a hierarchy may shear, which zpipe's
//! T·R·S transform cannot. A negative determinant reverses the winding, as glTF says.
//! Texture coordinates are flipped to OBJ's convention (v up): `v = 1 − v_glTF`.
//!
//! Buffers are checked against every buffer view and accessor before any is read, so a
//! truncated or inconsistent file is an error, never an out-of-bounds read.

use std::path::Path;

use ::gltf::khr_lights_punctual::Kind;
use ::gltf::mesh::Mode;
use base64::Engine;
use glam::{DMat3, DMat4, DVec3, Vec2, Vec3};
use zpipe::{Camera, DirectionalLight, Light, Mesh, PointLight};

use self::material::Materials;
use crate::Error;
use crate::meshes::MeshPart;
use crate::mtl::{MaterialSource, warn};

mod material;

/// What a glTF file holds that zpipe draws.
#[derive(Clone, Debug, PartialEq)]
pub struct GltfScene {
    /// One part per triangle primitive, in world space.
    pub parts: Vec<MeshPart>,
    /// The first perspective camera of the scene's nodes.
    pub camera: Option<GltfCamera>,
    /// The scene's `KHR_lights_punctual` lights, in world space.
    pub lights: Vec<Light>,
}

/// A glTF perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GltfCamera {
    /// Eye, target and up from the node's world matrix; `yfov`, `znear` and `zfar` (or a far
    /// plane behind the whole scene when the camera has none).
    pub camera: Camera,
    /// The width / height the camera was made for, when the file says.
    pub aspect_ratio: Option<f64>,
}

/// Nodes nested deeper than this are refused, so that a hostile file cannot exhaust the stack.
const MAX_DEPTH: usize = 256;

/// How far behind the farthest point of the scene the far plane of a camera without `zfar`
/// goes, as a factor of that point's distance.
const FAR_MARGIN: f64 = 2.0;

/// Reads the glTF file at `path`.
///
/// # Errors
/// [`Error::Io`] if it cannot be read, [`Error::Mesh`] naming the file for anything wrong in
/// it: invalid JSON or GLB, a buffer that is missing or shorter than it says, an accessor out
/// of its buffer, sparse accessors, indices out of range, non-finite coordinates, no
/// triangles at all.
pub fn load(path: &Path) -> Result<GltfScene, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    parse(&bytes, path)
}

/// Reads `bytes` as the glTF file at `path` (external buffers are relative to its folder).
///
/// # Errors
/// As [`load`], except for reading the file itself.
pub fn parse(bytes: &[u8], path: &Path) -> Result<GltfScene, Error> {
    let fail = |message: String| Error::Mesh { file: path.into(), message };
    check_glb_length(bytes).map_err(fail)?;
    let invalid = |e: ::gltf::Error| fail(format!("not a valid glTF file: {e}"));
    let unchecked = ::gltf::Gltf::from_slice_without_validation(bytes).map_err(invalid)?;
    let json = unchecked.document.into_json();
    check_positions_exist(&json).map_err(fail)?;
    let gltf = ::gltf::Gltf { document: ::gltf::Document::from_json(json).map_err(invalid)?, blob: unchecked.blob };
    let dir = path.parent().unwrap_or(Path::new(""));
    let buffers = read_buffers(&gltf, dir).map_err(fail)?;
    check_accessors(&gltf.document, &buffers).map_err(fail)?;
    let scene = gltf.document.default_scene().or_else(|| gltf.document.scenes().next());
    let scene = scene.ok_or_else(|| fail("no scene".into()))?;
    let images = material::images(&gltf.document, &buffers, path, dir);
    let reader = Materials { file: path, images: &images };
    let materials: Vec<MaterialSource> = gltf.document.materials().map(|m| reader.material(&m)).collect();
    let mut walk = Walk {
        buffers: &buffers,
        materials: &materials,
        reader: &reader,
        parts: Vec::new(),
        skipped: 0,
        camera: None,
        lights: Vec::new(),
    };
    for node in scene.nodes() {
        walk.node(&node, DMat4::IDENTITY, &mut Vec::new()).map_err(fail)?;
    }
    let skipped = match walk.skipped {
        0 => String::new(),
        n => format!("{n} primitives of points or lines skipped; only triangles are drawn"),
    };
    if walk.parts.is_empty() {
        let why = if skipped.is_empty() { "the scene has no mesh".into() } else { skipped };
        return Err(fail(format!("no triangles ({why})")));
    }
    if !skipped.is_empty() {
        warn(&format!("{}: {skipped}", path.display()));
    }
    let camera = walk.camera.map(|camera| finish_camera(camera, &walk.parts)).transpose().map_err(fail)?;
    Ok(GltfScene { parts: walk.parts, camera, lights: walk.lights })
}

/// The first bytes of a GLB file, and where its header says how long the file is.
const GLB_MAGIC: &[u8; 4] = b"glTF";
const GLB_LENGTH_FIELD: std::ops::Range<usize> = 8..12;
/// Bytes of the GLB header (magic, version, length).
const GLB_HEADER_BYTES: usize = 12;

/// Refuses a GLB file shorter than its header says, with both lengths (the `gltf` crate only
/// says it "could not completely read the object").
fn check_glb_length(bytes: &[u8]) -> Result<(), String> {
    let (Some(magic), Some(field)) = (bytes.get(..4), bytes.get(GLB_LENGTH_FIELD)) else { return Ok(()) };
    let declared = u32::from_le_bytes(field.try_into().expect("4 bytes")) as usize;
    if magic != GLB_MAGIC {
        return Ok(());
    }
    if declared > bytes.len() {
        return Err(format!("truncated GLB: its header says {declared} bytes, the file has {}", bytes.len()));
    }
    // The `gltf` crate subtracts the header's size from this length unchecked.
    if declared < GLB_HEADER_BYTES {
        return Err(format!(
            "invalid GLB: its header says {declared} bytes, less than the {GLB_HEADER_BYTES}-byte header"
        ));
    }
    Ok(())
}

/// Checks that every primitive's `POSITION` accessor exists: the `gltf` crate's validation
/// looks it up without checking (and panics) before it checks the indices.
fn check_positions_exist(json: &::gltf::json::Root) -> Result<(), String> {
    let positions = ::gltf::json::validation::Checked::Valid(::gltf::Semantic::Positions);
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            if primitive.attributes.get(&positions).is_some_and(|a| a.value() >= json.accessors.len()) {
                return Err(format!("mesh {m} primitive {p}: the POSITION accessor does not exist"));
            }
        }
    }
    Ok(())
}

/// Every buffer's bytes: the GLB's binary chunk, a data URI, or a file next to the glTF.
fn read_buffers(gltf: &::gltf::Gltf, dir: &Path) -> Result<Vec<Vec<u8>>, String> {
    let read = |buffer: ::gltf::Buffer| -> Result<Vec<u8>, String> {
        let i = buffer.index();
        let data = match buffer.source() {
            ::gltf::buffer::Source::Bin => {
                gltf.blob.clone().ok_or(format!("buffer {i}: the GLB has no binary chunk"))?
            }
            ::gltf::buffer::Source::Uri(uri) => read_uri(uri, dir).map_err(|e| format!("buffer {i}: {e}"))?,
        };
        if data.len() < buffer.length() {
            return Err(format!("buffer {i} has {} bytes, fewer than its byteLength {}", data.len(), buffer.length()));
        }
        Ok(data)
    };
    gltf.document.buffers().map(read).collect()
}

/// The bytes of a data URI, or of a file relative to `dir`.
fn read_uri(uri: &str, dir: &Path) -> Result<Vec<u8>, String> {
    if let Some(data) = uri.strip_prefix("data:") {
        let (_, encoded) = data.split_once(";base64,").ok_or("a data URI that is not base64")?;
        return base64::engine::general_purpose::STANDARD.decode(encoded).map_err(|e| format!("bad base64: {e}"));
    }
    let file = dir.join(uri);
    std::fs::read(&file).map_err(|e| format!("cannot read {}: {e}", file.display()))
}

/// Checks that every buffer view lies in its buffer and every accessor in its view, so that
/// reading them cannot go out of bounds.
fn check_accessors(document: &::gltf::Document, buffers: &[Vec<u8>]) -> Result<(), String> {
    for view in document.views() {
        let end = view.offset().checked_add(view.length());
        if end.is_none_or(|end| end > buffers[view.buffer().index()].len()) {
            return Err(format!("buffer view {} reaches past the end of its buffer", view.index()));
        }
    }
    for accessor in document.accessors() {
        let i = accessor.index();
        if accessor.sparse().is_some() {
            return Err(format!("accessor {i} is sparse; sparse accessors are not supported"));
        }
        // The `gltf` crate's reader subtracts 1 from the count and assumes the stride holds
        // an element, unchecked; the format requires both anyway.
        if accessor.count() == 0 {
            return Err(format!("accessor {i} has no elements (count 0)"));
        }
        let Some(view) = accessor.view() else { continue };
        let element = accessor.size();
        let stride = view.stride().unwrap_or(element);
        if stride < element {
            return Err(format!(
                "buffer view {} has a stride of {stride} bytes, less than accessor {i}'s {element}-byte elements",
                view.index()
            ));
        }
        let needed = (accessor.count() - 1).checked_mul(stride).and_then(|b| b.checked_add(element));
        if needed.and_then(|n| n.checked_add(accessor.offset())).is_none_or(|end| end > view.length()) {
            return Err(format!("accessor {i} reaches past the end of its buffer view {}", view.index()));
        }
    }
    Ok(())
}

/// The walk down the node tree, collecting what it finds.
struct Walk<'a> {
    buffers: &'a [Vec<u8>],
    /// The document's materials, read once.
    materials: &'a [MaterialSource],
    /// Reads the default material, of primitives without one.
    reader: &'a Materials<'a>,
    parts: Vec<MeshPart>,
    /// Primitives of points or lines, not drawn.
    skipped: usize,
    /// The first camera, its `zfar` and its aspect ratio.
    camera: Option<(Camera, Option<f64>, Option<f64>)>,
    lights: Vec<Light>,
}

impl Walk<'_> {
    /// Walks `node` and its children; `ancestors` are the nodes above it.
    fn node(&mut self, node: &::gltf::Node, parent: DMat4, ancestors: &mut Vec<usize>) -> Result<(), String> {
        if ancestors.contains(&node.index()) {
            return Err(format!("node {} is its own ancestor (glTF forbids cycles)", node.index()));
        }
        if ancestors.len() > MAX_DEPTH {
            return Err(format!("nodes nested more than {MAX_DEPTH} deep"));
        }
        let local = glam::Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
        let world = parent * local;
        if let Some(mesh) = node.mesh() {
            for primitive in mesh.primitives() {
                let what = format!("mesh {} primitive {}", mesh.index(), primitive.index());
                match self.primitive(&primitive, world).map_err(|e| format!("{what}: {e}"))? {
                    Some(part) => self.parts.push(part),
                    None => self.skipped += 1,
                }
            }
        }
        if let Some(camera) = node.camera() {
            self.camera(&camera, world);
        }
        if let Some(light) = node.light() {
            self.lights.push(light_at(&light, world));
        }
        ancestors.push(node.index());
        for child in node.children() {
            self.node(&child, world, ancestors)?;
        }
        ancestors.pop();
        Ok(())
    }

    /// A primitive as a part in world space; `None` for points and lines.
    fn primitive(&self, primitive: &::gltf::Primitive, world: DMat4) -> Result<Option<MeshPart>, String> {
        check_attributes(primitive)?;
        let reader = primitive.reader(|buffer| self.buffers.get(buffer.index()).map(Vec::as_slice));
        let positions: Vec<Vec3> = match reader.read_positions() {
            Some(p) => p.map(|p| world.transform_point3(DVec3::from(p.map(f64::from))).as_vec3()).collect(),
            None => return Err("no POSITION attribute".into()),
        };
        let indices: Vec<u32> = match reader.read_indices() {
            Some(indices) => indices.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        let Some(mut triangles) = triangles(primitive.mode(), &indices) else { return Ok(None) };
        if world.determinant() < 0.0 {
            triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        let mut mesh = Mesh::new(positions, triangles.clone()).map_err(|e| e.to_string())?;
        if let Some(normals) = reader.read_normals() {
            let to_world = DMat3::from_mat4(world).inverse().transpose();
            let normals =
                normals.map(|n| (to_world * DVec3::from(n.map(f64::from))).normalize_or_zero().as_vec3()).collect();
            mesh = mesh.with_normals(normals, triangles.clone()).map_err(|e| e.to_string())?;
        }
        if let Some(uvs) = reader.read_tex_coords(0) {
            let uvs = uvs.into_f32().map(|[u, v]| Vec2::new(u, 1.0 - v)).collect();
            mesh = mesh.with_tex_coords(uvs, triangles).map_err(|e| e.to_string())?;
        }
        let material = match primitive.material().index() {
            Some(i) => self.materials[i].clone(),
            None => self.reader.material(&primitive.material()),
        };
        Ok(Some(MeshPart { mesh, material: Some(material) }))
    }

    /// Keeps the first perspective camera; an orthographic one is skipped with a warning.
    fn camera(&mut self, camera: &::gltf::Camera, world: DMat4) {
        if self.camera.is_some() {
            return;
        }
        let ::gltf::camera::Projection::Perspective(p) = camera.projection() else {
            warn(&format!(
                "camera {} is orthographic; zpipe's camera is perspective only, so it is skipped",
                camera.index()
            ));
            return;
        };
        let eye = world.transform_point3(DVec3::ZERO);
        let forward = world.transform_vector3(DVec3::NEG_Z).normalize_or_zero();
        let camera = Camera {
            eye,
            target: eye + forward,
            up: world.transform_vector3(DVec3::Y),
            fov_y_degrees: f64::from(p.yfov()).to_degrees(),
            near: f64::from(p.znear()),
            far: f64::INFINITY,
        };
        self.camera = Some((camera, p.zfar().map(f64::from), p.aspect_ratio().map(f64::from)));
    }
}

/// Checks that the accessors zpipe reads have the types glTF allows for them (the `gltf`
/// crate's reader assumes it and panics on, say, float indices).
fn check_attributes(primitive: &::gltf::Primitive) -> Result<(), String> {
    use ::gltf::Semantic;
    use ::gltf::accessor::{DataType as T, Dimensions as D};
    let check = |what: &str, accessor: Option<::gltf::Accessor>, dimensions: D, types: &[T]| match accessor {
        Some(a) if a.dimensions() != dimensions || !types.contains(&a.data_type()) => Err(format!(
            "{what} accessor {} is {:?} of {:?}; expected {dimensions:?} of {types:?}",
            a.index(),
            a.dimensions(),
            a.data_type()
        )),
        _ => Ok(()),
    };
    check("the indices'", primitive.indices(), D::Scalar, &[T::U8, T::U16, T::U32])?;
    check("the POSITION", primitive.get(&Semantic::Positions), D::Vec3, &[T::F32])?;
    check("the NORMAL", primitive.get(&Semantic::Normals), D::Vec3, &[T::F32])?;
    check("the TEXCOORD_0", primitive.get(&Semantic::TexCoords(0)), D::Vec2, &[T::F32, T::U8, T::U16])
}

/// The triangles of a primitive's indices; `None` for points and lines.
fn triangles(mode: Mode, indices: &[u32]) -> Option<Vec<[u32; 3]>> {
    let triangles = match mode {
        Mode::Triangles => indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        // Every other triangle of a strip is wound the other way round.
        Mode::TriangleStrip => (2..indices.len())
            .map(|i| {
                let (a, b, c) = (indices[i - 2], indices[i - 1], indices[i]);
                if i % 2 == 0 { [a, b, c] } else { [b, a, c] }
            })
            .collect(),
        Mode::TriangleFan => (2..indices.len()).map(|i| [indices[0], indices[i - 1], indices[i]]).collect(),
        Mode::Points | Mode::Lines | Mode::LineLoop | Mode::LineStrip => return None,
    };
    Some(triangles)
}

/// A `KHR_lights_punctual` light placed by its node: its colour times its intensity, used
/// as zpipe's intensity (zpipe has no exposure: candela and lux are taken as they are).
/// A spot light is a point light here (with a warning): zpipe has no cones. `range` is
/// ignored.
fn light_at(light: &::gltf::khr_lights_punctual::Light, world: DMat4) -> Light {
    let intensity = Vec3::from(light.color()) * light.intensity();
    let position = world.transform_point3(DVec3::ZERO).as_vec3();
    match light.kind() {
        Kind::Directional => {
            let direction = world.transform_vector3(DVec3::NEG_Z).normalize_or(DVec3::NEG_Z).as_vec3();
            Light::Directional(DirectionalLight { direction, intensity })
        }
        Kind::Point => Light::Point(PointLight { position, intensity }),
        Kind::Spot { .. } => {
            warn(&format!("light {} is a spot light; drawn as a point light (zpipe has no cones)", light.index()));
            Light::Point(PointLight { position, intensity })
        }
    }
}

/// The camera with its far plane: `zfar`, or behind the farthest point of the scene.
fn finish_camera(
    (mut camera, zfar, aspect_ratio): (Camera, Option<f64>, Option<f64>),
    parts: &[MeshPart],
) -> Result<GltfCamera, String> {
    camera.far = zfar.unwrap_or_else(|| {
        let farthest = parts
            .iter()
            .flat_map(|part| part.mesh.positions())
            .map(|p| p.as_dvec3().distance(camera.eye))
            .fold(0.0, f64::max);
        (farthest * FAR_MARGIN).max(camera.near * FAR_MARGIN)
    });
    camera.validate().map_err(|e| format!("camera: {e}"))?;
    Ok(GltfCamera { camera, aspect_ratio })
}
