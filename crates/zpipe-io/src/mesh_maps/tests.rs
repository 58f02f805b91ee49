use std::path::PathBuf;

use zpipe::{Material, Scene, SceneRenderer};

use super::*;

/// A 2 × 2 PNG's bytes, row 0 at the top.
fn png(texels: [[u8; 3]; 4]) -> Arc<[u8]> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.png");
    crate::image::write_png(&path, 2, 2, texels.as_flattened()).unwrap();
    std::fs::read(path).unwrap().into()
}

/// A texture embedded in a glTF file as bytes.
fn embedded(data: Arc<[u8]>, image: usize) -> TextureRef {
    TextureRef {
        source: TextureSource::Bytes { data, mime_type: Some("image/png".into()) },
        origin: TextureOrigin::Gltf { file: PathBuf::from("model.glb"), texture: image, image },
        encoding: Encoding::Linear,
        factor: Vec3::ONE,
        sampler: None,
        notes: Vec::new(),
    }
}

/// A quad with texture coordinates, or without.
fn quad(uvs: bool) -> Mesh {
    let positions =
        vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::ONE.with_z(0.0), Vec3::Y - Vec3::X];
    let triangles = vec![[0, 1, 2], [0, 2, 3]];
    let mesh = Mesh::new(positions, triangles.clone()).unwrap();
    if !uvs {
        return mesh;
    }
    mesh.with_tex_coords(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y], triangles).unwrap()
}

fn part(uvs: bool, kd: Option<TextureRef>, normal: Option<TextureRef>) -> MeshPart {
    let material = MaterialSource { material: Material::default(), kd_texture: kd, normal_texture: normal };
    MeshPart { mesh: quad(uvs), material: Some(material) }
}

fn objects_of(parts: &[MeshPart]) -> (Vec<Object>, Vec<Option<MaterialSource>>) {
    let objects = parts.iter().map(|p| Object::new(Arc::new(p.mesh.clone()))).collect();
    (objects, parts.iter().map(|p| p.material.clone()).collect())
}

const TEXELS: [[u8; 3]; 4] = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255]];

#[test]
fn the_shader_that_shows_a_model_s_textures() {
    let texture = || Some(embedded(png(TEXELS), 0));
    let mtl_bump = TextureRef {
        origin: TextureOrigin::Mtl { library: "m.mtl".into(), line: 3, keyword: "bump".into(), name: "b.png".into() },
        ..embedded(png(TEXELS), 0)
    };
    assert_eq!(textured_shader(&[part(true, None, None)]), None);
    assert_eq!(textured_shader(&[part(true, texture(), None)]), Some(ShaderKind::Texture));
    assert_eq!(textured_shader(&[part(false, texture(), None)]), None, "nothing to map it with");
    assert_eq!(
        textured_shader(&[part(true, texture(), Some(mtl_bump))]),
        Some(ShaderKind::Texture),
        "bump may be heights"
    );
    let models = [vec![part(true, None, texture())], vec![part(true, texture(), None), part(true, None, texture())]];
    for model in models {
        assert_eq!(textured_shader(&model), Some(ShaderKind::NormalMap));
    }
}

#[test]
fn an_embedded_texture_is_decoded_with_its_factor_and_encoding() {
    let texture =
        TextureRef { encoding: Encoding::Srgb, factor: Vec3::new(1.0, 0.5, 0.25), ..embedded(png(TEXELS), 0) };
    let (mut objects, sources) = objects_of(&[part(true, Some(texture), None)]);
    MeshMaps::new(u64::MAX).attach(&mut objects, &sources, Wanted::ALL, MapKeys::default()).unwrap();
    let diffuse = objects[0].maps.diffuse.as_ref().unwrap();
    assert_eq!(diffuse.texel(0, 0, 0), Vec3::new(1.0, 0.0, 0.0));
    assert_eq!(diffuse.texel(0, 1, 0), Vec3::new(0.0, 0.5, 0.0));
    assert_eq!(diffuse.texel(0, 0, 1), Vec3::new(0.0, 0.0, 0.25));
    // sRGB 128 is linear 0.2158605.
    let grey = TextureRef { encoding: Encoding::Srgb, ..embedded(png([[128; 3]; 4]), 1) };
    let (mut objects, sources) = objects_of(&[part(true, Some(grey), None)]);
    MeshMaps::new(u64::MAX).attach(&mut objects, &sources, Wanted::ALL, MapKeys::default()).unwrap();
    let texel = objects[0].maps.diffuse.as_ref().unwrap().texel(0, 1, 1);
    assert!((texel - Vec3::splat(0.215_860_5)).abs().max_element() < 1e-6, "{texel}");
}

#[test]
fn parts_without_a_map_get_a_neutral_one_and_coordinates_to_map_it() {
    let parts = [part(true, Some(embedded(png(TEXELS), 0)), None), part(false, Some(embedded(png(TEXELS), 0)), None)];
    let (mut objects, sources) = objects_of(&parts);
    objects[1].material.kd = Vec3::new(0.25, 0.5, 1.0);
    MeshMaps::new(u64::MAX)
        .attach(&mut objects, &sources, Wanted::for_shader(ShaderKind::Texture), MapKeys::default())
        .unwrap();
    assert_eq!(objects[0].maps.diffuse.as_ref().unwrap().width(), 2);
    // The second part's texture cannot be mapped without coordinates: it is drawn in its kd.
    let neutral = objects[1].maps.diffuse.as_ref().unwrap();
    assert_eq!((neutral.width(), neutral.texel(0, 0, 0)), (1, Vec3::new(0.25, 0.5, 1.0)));
    assert!(objects[1].mesh.tex_coord_triangles().is_some());
    assert_eq!(objects[0].maps.normal, None, "no normal map was wanted");
    let mut scene = Scene::new(objects);
    scene.render.shader = ShaderKind::Texture;
    assert!(SceneRenderer::new(&scene).is_ok());
}

#[test]
fn a_neutral_normal_map_is_flat() {
    let parts = [part(true, None, Some(embedded(png(TEXELS), 0))), part(true, None, None)];
    let (mut objects, sources) = objects_of(&parts);
    MeshMaps::new(u64::MAX)
        .attach(&mut objects, &sources, Wanted::for_shader(ShaderKind::NormalMap), MapKeys::default())
        .unwrap();
    let flat = objects[1].maps.normal.as_ref().unwrap();
    assert_eq!(flat.texel(0, 0, 0) * 2.0 - Vec3::ONE, Vec3::Z);
    assert_eq!((objects[0].maps.diffuse.as_ref(), objects[1].maps.diffuse.as_ref()), (None, None), "kd stays");
}

#[test]
fn the_file_s_sampler_applies_where_the_scene_gives_no_keys() {
    let clamped = Sampler { filter: Filter::Nearest, wrap: Wrap::Clamp };
    let texture = TextureRef { sampler: Some(clamped), ..embedded(png(TEXELS), 0) };
    let sampler = |keys: MapKeys| {
        let (mut objects, sources) = objects_of(&[part(true, Some(texture.clone()), None)]);
        MeshMaps::new(u64::MAX).attach(&mut objects, &sources, Wanted::ALL, keys).unwrap();
        objects[0].maps.sampler
    };
    assert_eq!(sampler(MapKeys::default()), clamped);
    let keys = MapKeys { wrap: Some(Wrap::Mirror), ..MapKeys::default() };
    assert_eq!(sampler(keys), Sampler { filter: Filter::Nearest, wrap: Wrap::Mirror });
}

#[test]
fn a_texture_over_the_memory_limit_is_refused_naming_the_image() {
    let (mut objects, sources) = objects_of(&[part(true, Some(embedded(png(TEXELS), 3)), None)]);
    let error = MeshMaps::new(10).attach(&mut objects, &sources, Wanted::ALL, MapKeys::default()).unwrap_err();
    let message = error.to_string();
    assert!(message.starts_with("model.glb: image 3 (image/png): a 2×2 texture needs about"), "{message}");
}
