//! Writing what the viewer shows as a scene file that `zpipe render` draws with the same
//! pixels: every setting is written out, each number exactly (TOML floats round-trip).

use std::io::Write;
use std::path::Path;

use glam::{DVec3, Vec3};
use toml::{Table, Value};
use zpipe::{Camera, Light, RenderSettings, Scene};

/// The first line of a written scene file.
const HEADER: &str = "# Written by `zpipe view` (P). Render it with `zpipe render THIS.toml`.\n";

/// `scene` as scene-file text; `meshes` names each object's mesh (`builtin:NAME` or a path
/// that does not depend on where the file is written, e.g. an absolute one). An empty name
/// marks another part of the previous object's mesh file (a file with several materials is
/// one object per material): the parts are written as one `[[object]]` without a material,
/// so that the file's materials come back when it is read.
///
/// # Panics
/// If `meshes` does not have one entry per object.
#[must_use]
pub fn scene_toml(scene: &Scene, meshes: &[String]) -> String {
    assert_eq!(meshes.len(), scene.objects.len(), "one mesh name per object");
    let image = &scene.image;
    let render = &scene.render;
    let mut doc = Table::new();
    doc.insert(
        "image".into(),
        table([
            ("width", Value::Integer(image.width.into())),
            ("height", Value::Integer(image.height.into())),
            ("samples", Value::Integer(image.samples.into())),
            ("background", vec3_f32(image.background)),
        ]),
    );
    doc.insert("camera".into(), camera(&scene.camera));
    doc.insert(
        "render".into(),
        table([
            ("visibility", name(render.visibility.name())),
            ("shader", name(render.shader.name())),
            ("frequency", name(render.frequency.name())),
            ("cull", name(render.cull.name())),
            ("lighting", name(render.lighting.name())),
            ("ambient", vec3_f32(render.ambient)),
            ("ambient_per_light", Value::Boolean(render.ambient_per_light)),
            ("output", name(render.output.name())),
            ("antialias", name(render.antialias.name())),
            ("wireframe", Value::Boolean(render.wireframe)),
            ("wireframe_color", vec3_f32(render.wireframe_color)),
        ]),
    );
    // The turntable too: the viewer draws its angle, so the saved file must carry it.
    let turntable = &scene.animation;
    doc.insert(
        "animation".into(),
        table([
            ("axis", vec3(turntable.axis)),
            ("orbit", name(turntable.orbit.name())),
            ("angle", Value::Float(turntable.degrees)),
            ("frames", Value::Integer(turntable.frames.into())),
            ("fps", Value::Integer(turntable.fps.into())),
        ]),
    );
    let lights = scene.lights.iter().map(|light| match light {
        Light::Point(l) => table([("position", vec3_f32(l.position)), ("intensity", vec3_f32(l.intensity))]),
        Light::Directional(l) => table([
            ("type", name("directional")),
            ("direction", vec3_f32(l.direction)),
            ("intensity", vec3_f32(l.intensity)),
        ]),
    });
    doc.insert("light".into(), Value::Array(lights.collect()));
    let starts = (0..scene.objects.len()).filter(|&i| !meshes[i].is_empty());
    let objects = starts.map(|i| {
        let (o, mesh) = (&scene.objects[i], &meshes[i]);
        let parts = meshes.get(i + 1).is_some_and(String::is_empty);
        let (t, m) = (&o.transform, &o.material);
        let mut object = table([
            ("mesh", Value::String(mesh.clone())),
            ("scale", vec3(t.scale)),
            ("rotate", table([("axis", vec3(t.rotation.axis)), ("degrees", Value::Float(t.rotation.degrees))])),
            ("translate", vec3(t.translation)),
            ("normals", name(o.normals.name())),
            (
                "material",
                table([
                    ("ka", vec3_f32(m.ka)),
                    ("kd", vec3_f32(m.kd)),
                    ("ks", vec3_f32(m.ks)),
                    ("shininess", Value::Float(f32_as_f64(m.shininess))),
                ]),
            ),
        ]);
        if let (true, Value::Table(t)) = (parts, &mut object) {
            t.remove("material");
        }
        object
    });
    doc.insert("object".into(), Value::Array(objects.collect()));
    format!("{HEADER}{doc}")
}

/// The `[camera]` table and the modes of `[render]`, for printing: a snippet to paste into
/// a scene file.
#[must_use]
pub fn view_snippet(camera: &Camera, render: &RenderSettings) -> String {
    let mut doc = Table::new();
    doc.insert("camera".into(), self::camera(camera));
    doc.insert(
        "render".into(),
        table([
            ("shader", name(render.shader.name())),
            ("frequency", name(render.frequency.name())),
            ("visibility", name(render.visibility.name())),
            ("cull", name(render.cull.name())),
            ("wireframe", Value::Boolean(render.wireframe)),
        ]),
    );
    doc.to_string()
}

/// Writes `text` to `path` atomically: a temporary file in the same folder, renamed over
/// `path` once complete.
///
/// # Errors
/// The I/O error, with `path` in its message.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("{}: {e}", path.display());
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut builder = tempfile::Builder::new();
    builder.prefix(".zpipe-").suffix(".toml.tmp");
    // The permissions `File::create` would give, not tempfile's private 0o600.
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| fail(std::io::Error::new(e.kind(), "cannot create a file in its folder")))?;
    tmp.write_all(text.as_bytes()).map_err(fail)?;
    tmp.as_file().sync_all().map_err(fail)?;
    tmp.persist(path).map_err(|e| fail(e.error))?;
    Ok(())
}

fn camera(c: &Camera) -> Value {
    table([
        ("eye", vec3(c.eye)),
        ("target", vec3(c.target)),
        ("up", vec3(c.up)),
        ("fov_y", Value::Float(c.fov_y_degrees)),
        ("near", Value::Float(c.near)),
        ("far", Value::Float(c.far)),
    ])
}

fn table<const N: usize>(entries: [(&str, Value); N]) -> Value {
    Value::Table(entries.into_iter().map(|(k, v)| (k.to_owned(), v)).collect())
}

fn name(name: &str) -> Value {
    Value::String(name.to_owned())
}

fn vec3(v: DVec3) -> Value {
    Value::Array(v.to_array().into_iter().map(Value::Float).collect())
}

/// An `f32` vector, each component written so that the reader's narrowing gives it back.
fn vec3_f32(v: Vec3) -> Value {
    Value::Array(v.to_array().into_iter().map(|x| Value::Float(f32_as_f64(x))).collect())
}

/// `x` as the `f64` of its shortest decimal form (`0.005`, not `0.004999999888241291`) when
/// that narrows back to `x`, else widened exactly.
fn f32_as_f64(x: f32) -> f64 {
    let short: f64 = x.to_string().parse().unwrap_or(f64::NAN);
    if short as f32 == x { short } else { f64::from(x) }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use zpipe::{CullMode, Object, Rotation, Transform};
    use zpipe_io::scene_file::parse_scene;

    use super::*;
    use crate::modes::Modes;
    use crate::orbit;
    use crate::state::ViewState;

    fn reparse(text: &str) -> Scene {
        parse_scene(text, Path::new("view.toml"), Path::new("/nonexistent")).expect("the written scene parses")
    }

    #[test]
    fn the_default_scene_round_trips_after_moves() {
        let base = zpipe_io::default_scene();
        let mut state = ViewState::initial(&base, 321, 123);
        state.camera = orbit::zoom(&orbit::pan(&orbit::orbit(&state.camera, 37.0, -11.0), 5.0, 3.0, 123), 1.5);
        state.spin_degrees = -30.0;
        state.modes = Modes { cull: CullMode::Back, samples: 4, wireframe: true, ..state.modes };
        let mut scene = state.scene(&base);
        scene.render.antialias = zpipe::Antialias::Ssaa;
        scene.render.wireframe_color = Vec3::new(0.25, 1.0, 0.1);
        scene.animation =
            zpipe::Animation { axis: DVec3::Z, orbit: zpipe::Orbit::Camera, degrees: 12.5, frames: 7, fps: 24 };
        assert_eq!(reparse(&scene_toml(&scene, &["builtin:spot".into()])), scene);
    }

    #[test]
    fn an_odd_rotation_axis_round_trips_after_a_spin() {
        let cube = Arc::new(zpipe_io::load_mesh("builtin:cube", Path::new(".")).unwrap());
        let object = Object {
            transform: Transform {
                scale: DVec3::new(0.1, 2.0, 3.3),
                rotation: Rotation { axis: DVec3::new(0.3, -0.4, 1.7).normalize(), degrees: 21.0 },
                translation: DVec3::new(0.25, 1.0 / 3.0, -7.0),
            },
            ..Object::new(cube)
        };
        let base = Scene::new(vec![object.clone(), object]);
        let mut state = ViewState::initial(&base, 10, 10);
        for spin in [10.0, 20.0, 250.0] {
            state.spin_degrees = spin;
            let scene = state.scene(&base);
            let text = scene_toml(&scene, &["builtin:cube".into(), "builtin:cube".into()]);
            assert_eq!(reparse(&text), scene, "{text}");
        }
    }

    #[test]
    fn the_snippet_parses_as_a_scene_with_that_camera_and_those_modes() {
        let base = zpipe_io::default_scene();
        let mut state = ViewState::initial(&base, 700, 700);
        state.camera = orbit::orbit(&state.camera, 12.0, 34.0);
        state.modes = Modes { cull: CullMode::Front, wireframe: true, ..state.modes };
        let scene = state.scene(&base);
        let text = format!("{}\n[[object]]\nmesh = \"builtin:cube\"\n", view_snippet(&scene.camera, &scene.render));
        let parsed = reparse(&text);
        assert_eq!(parsed.camera, state.camera);
        assert_eq!(Modes::of(&Scene { image: scene.image, ..parsed }), state.modes, "samples are in [image]");
    }

    #[test]
    fn the_parts_of_a_file_with_several_materials_are_written_as_one_object() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("two.mtl"), "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 0 1\n").unwrap();
        let obj = "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\nusemtl b\nf 3 2 1\n";
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let text = "[[object]]\nmesh = \"m.obj\"\nscale = 2\n[[object]]\nmesh = \"builtin:cube\"\n";
        let scene = parse_scene(text, Path::new("s.toml"), dir.path()).unwrap();
        assert_eq!(scene.objects.len(), 3);
        let path = dir.path().join("m.obj").to_string_lossy().into_owned();
        let written = scene_toml(&scene, &[path, String::new(), "builtin:cube".into()]);
        let again = parse_scene(&written, Path::new("view.toml"), dir.path()).unwrap();
        assert_eq!(again.objects, scene.objects, "the materials come from the file again");
    }

    #[test]
    fn writing_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("v.toml");
        write_atomic(&path, "a = 1\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a = 1\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        assert!(write_atomic(&dir.path().join("missing/v.toml"), "").is_err());
    }
}
