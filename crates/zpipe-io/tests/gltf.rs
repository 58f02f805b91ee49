//! glTF loading: the node hierarchy, materials, the camera and the lights of the small files
//! in `tests/data/gltf` (written by `make.py` there), and the same from `.gltf` and `.glb`.

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec2, Vec3};
use zpipe::{DirectionalLight, Encoding, Filter, Light, PointLight, Sampler, Wrap};
use zpipe_io::gltf::{GltfScene, load};
use zpipe_io::{TextureOrigin, TextureSource};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/gltf").join(name)
}

fn near(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-6
}

/// The corners of triangle `t` of the only part.
fn corners(scene: &GltfScene, t: usize) -> [Vec3; 3] {
    let mesh = &scene.parts[0].mesh;
    mesh.triangles()[t].map(|i| mesh.positions()[i as usize])
}

#[test]
fn the_hierarchy_places_the_mesh_in_world_space() {
    let scene = load(&data("quad.gltf")).unwrap();
    assert_eq!(scene.parts.len(), 1);
    let mesh = &scene.parts[0].mesh;
    // (-0.5, -0.5, 0) scaled by 2, rotated 90° about z, then moved by the parent to z = -1.
    assert!(near(mesh.positions()[0], Vec3::new(1.0, -1.0, -1.0)), "{}", mesh.positions()[0]);
    assert!(near(mesh.positions()[2], Vec3::new(-1.0, 1.0, -1.0)), "{}", mesh.positions()[2]);
    assert!(mesh.normals().iter().all(|&n| near(n, Vec3::Z)));
    // glTF's v points down; zpipe's (OBJ's) up.
    assert_eq!(mesh.tex_coords()[0], Vec2::new(0.0, 0.0));
    assert_eq!(mesh.tex_coords()[2], Vec2::new(1.0, 1.0));
    let [a, b, c] = corners(&scene, 0);
    assert!((b - a).cross(c - a).z > 0.0, "counter-clockwise seen from +z");
}

#[test]
fn the_material_is_blinn_phong_from_the_base_colour_and_roughness() {
    let scene = load(&data("quad.gltf")).unwrap();
    let source = scene.parts[0].material.as_ref().unwrap();
    assert_eq!(source.material.kd, Vec3::new(1.0, 0.0, 0.0));
    // Roughness 0.5: ks = 0.5, exponent 2/α² − 2 with α = 0.25.
    assert_eq!(source.material.ks, Vec3::splat(0.5));
    assert_eq!(source.material.shininess, 30.0);
    assert_eq!(source.kd_texture, None);
}

#[test]
fn the_camera_and_lights_come_from_their_nodes() {
    let scene = load(&data("quad.gltf")).unwrap();
    let camera = scene.camera.unwrap();
    assert_eq!(camera.aspect_ratio, Some(1.5));
    let c = camera.camera;
    assert_eq!((c.eye, c.target, c.up), (DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 4.0), DVec3::Y));
    assert!((c.fov_y_degrees - 60.0).abs() < 1e-4 && c.near == 0.5 && c.far == 50.0, "{c:?}");
    let [Light::Directional(sun), Light::Point(point), Light::Point(spot)] = scene.lights[..] else {
        panic!("{:?}", scene.lights)
    };
    assert!(near(sun.direction, Vec3::NEG_Y), "{sun:?}");
    assert_eq!(sun, DirectionalLight { direction: sun.direction, intensity: Vec3::new(2.0, 1.0, 0.5) });
    assert_eq!(point, PointLight { position: Vec3::new(1.0, 2.0, 3.0), intensity: Vec3::splat(30.0) });
    assert_eq!(spot.position, Vec3::new(0.0, 3.0, 0.0));
}

#[test]
fn glb_and_gltf_give_the_same_scene() {
    assert_eq!(load(&data("quad.glb")).unwrap(), load(&data("quad.gltf")).unwrap());
}

/// `quad.gltf` with `from` replaced by `to`, loaded from a temporary folder.
fn edited(from: &str, to: &str) -> Result<GltfScene, zpipe_io::Error> {
    let text = std::fs::read_to_string(data("quad.gltf")).unwrap();
    assert!(text.contains(from), "{from}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("edited.gltf");
    std::fs::write(&path, text.replace(from, to)).unwrap();
    load(&path)
}

#[test]
fn a_mirroring_transform_keeps_the_triangles_front_facing() {
    let scene = edited("\"scale\": [\n    2,\n    2,\n    2\n   ]", "\"scale\": [-2, 2, 2]").unwrap();
    let [a, b, c] = corners(&scene, 0);
    assert!((b - a).cross(c - a).z > 0.0, "the winding follows the mirror");
}

#[test]
fn textures_are_kept_as_paths_or_bytes() {
    let material = "\"materials\": [\n  {\n   \"pbrMetallicRoughness\": {";
    let with_textures = "\"textures\": [{\"source\": 0}, {\"source\": 1}],
        \"images\": [{\"uri\": \"spot.png\"}, {\"uri\": \"data:image/png;base64,AAEC\", \"mimeType\": \"image/png\"}],
        \"materials\": [{\"normalTexture\": {\"index\": 1}, \"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0},";
    let scene = edited(material, with_textures).unwrap();
    let source = scene.parts[0].material.as_ref().unwrap();
    let Some(TextureSource::File(path)) = source.kd_texture.as_ref().map(|t| &t.source) else { panic!("{source:?}") };
    assert_eq!(path.file_name().unwrap(), "spot.png");
    let normal = source.normal_texture.as_ref().map(|t| &t.source);
    let Some(TextureSource::Bytes { data, mime_type }) = normal else { panic!("{source:?}") };
    assert_eq!((&data[..], mime_type.as_deref()), (&[0u8, 1, 2][..], Some("image/png")));
    // The base colour is sRGB times the factor (red); the normal map is data. No sampler:
    // trilinear, repeating, exactly.
    let (base, normal) = (source.kd_texture.as_ref().unwrap(), source.normal_texture.as_ref().unwrap());
    assert_eq!((base.encoding, base.factor), (Encoding::Srgb, Vec3::X));
    assert_eq!((normal.encoding, normal.factor), (Encoding::Linear, Vec3::ONE));
    let file = scene_path(&scene);
    assert_eq!(base.origin, TextureOrigin::Gltf { file: file.clone(), texture: 0, image: 0 });
    assert_eq!(normal.origin, TextureOrigin::Gltf { file, texture: 1, image: 1 });
    assert_eq!((base.sampler, base.notes.len()), (Some(Sampler::TRILINEAR), 0));
}

/// The file a scene loaded by [`edited`] came from, as its textures name it.
fn scene_path(scene: &GltfScene) -> PathBuf {
    match &scene.parts[0].material.as_ref().unwrap().kd_texture.as_ref().unwrap().origin {
        TextureOrigin::Gltf { file, .. } => file.clone(),
        other => panic!("{other:?}"),
    }
}

#[test]
fn what_a_sampler_asks_that_zpipe_cannot_do_is_noted() {
    let material = "\"materials\": [\n  {\n   \"pbrMetallicRoughness\": {";
    let with_textures = "\"samplers\": [{\"magFilter\": 9728, \"minFilter\": 9987, \"wrapS\": 33071, \"wrapT\": 10497}],
        \"textures\": [{\"source\": 0, \"sampler\": 0}], \"images\": [{\"uri\": \"a.png\"}],
        \"materials\": [{\"normalTexture\": {\"index\": 0, \"scale\": 0.5}, \"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0},";
    let scene = edited(material, with_textures).unwrap();
    let source = scene.parts[0].material.as_ref().unwrap();
    let (base, normal) = (source.kd_texture.as_ref().unwrap(), source.normal_texture.as_ref().unwrap());
    assert_eq!(base.sampler, Some(Sampler { filter: Filter::Nearest, wrap: Wrap::Clamp }));
    let file = scene_path(&scene).display().to_string();
    assert_eq!(
        base.notes,
        [
            format!(
                "{file}: texture 0: magFilter NEAREST with minFilter LINEAR_MIPMAP_LINEAR has no zpipe \
                 equivalent (one filter for both, trilinear the only mipmapped one); drawn nearest"
            ),
            format!(
                "{file}: texture 0: wrapS CLAMP_TO_EDGE and wrapT REPEAT differ; zpipe wraps both axes alike, here as wrapS"
            ),
        ]
    );
    let scale = format!(
        "{file}: material 0: normalTexture: its scale 0.5 is not applied (zpipe reads normal maps as they are)"
    );
    assert_eq!(normal.notes.last(), Some(&scale));
}

#[test]
fn a_texture_on_another_coordinate_set_is_not_drawn() {
    let material = "\"materials\": [\n  {\n   \"pbrMetallicRoughness\": {";
    let with_texture = "\"textures\": [{\"source\": 0}], \"images\": [{\"uri\": \"a.png\"}],
        \"materials\": [{\"pbrMetallicRoughness\": {\"baseColorTexture\": {\"index\": 0, \"texCoord\": 1},";
    let scene = edited(material, with_texture).unwrap();
    assert_eq!(scene.parts[0].material.as_ref().unwrap().kd_texture, None);
}

#[test]
fn bad_indices_and_nodes_are_errors_naming_the_file() {
    let error = |from: &str, to: &str| edited(from, to).unwrap_err().to_string();
    let short = error("\"byteLength\": 12\n  }\n ],", "\"byteLength\": 12000\n  }\n ],");
    assert!(short.ends_with("edited.gltf: buffer view 3 reaches past the end of its buffer"), "{short}");
    let camera = error("\"znear\": 0.5", "\"znear\": 60");
    assert!(camera.contains("edited.gltf: camera:"), "{camera}");
}

#[test]
fn a_damaged_glb_is_an_error_or_a_scene_never_a_panic() {
    let original = std::fs::read(data("quad.glb")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("damaged.glb");
    let mut outcomes = [0usize; 2];
    for i in 0..original.len() {
        for value in [0x00, 0xff, original[i] ^ 0x20] {
            let mut bytes = original.clone();
            bytes[i] = value;
            std::fs::write(&path, &bytes).unwrap();
            let result = std::panic::catch_unwind(|| load(&path).is_ok());
            let ok = result.unwrap_or_else(|_| panic!("byte {i} set to {value:#x} panics"));
            outcomes[usize::from(ok)] += 1;
        }
    }
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "{outcomes:?}");
}

#[test]
fn wrongly_typed_accessors_and_cycles_are_errors() {
    let error = |from: &str, to: &str| edited(from, to).unwrap_err().to_string();
    let indices = error("\"indices\": 3", "\"indices\": 0");
    assert!(
        indices.ends_with("the indices' accessor 0 is Vec3 of F32; expected Scalar of [U8, U16, U32]"),
        "{indices}"
    );
    let cycle = error("\"mesh\": 0,", "\"mesh\": 0, \"children\": [0],");
    assert!(cycle.ends_with("node 0 is its own ancestor (glTF forbids cycles)"), "{cycle}");
}
