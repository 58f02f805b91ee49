//! The tables that set up the whole image rather than one object: `[image]`, `[camera]`,
//! `[render]`, `[[light]]` and `[animation]`. A key the table leaves out keeps its default.

use glam::{DVec3, Vec3};
use zpipe::samples::SAMPLE_COUNTS;
use zpipe::{
    Animation, Antialias, Camera, CameraError, CullMode, DirectionalLight, Encoding, Frequency, ImageSettings, Light,
    Lighting, Orbit, PointLight, RenderSettings, ShaderKind, Visibility,
};

use super::Result;
use super::fields::{Field, Range, Section, show_vec};

pub(super) const IMAGE_KEYS: &[&str] = &["width", "height", "samples", "background"];
pub(super) const CAMERA_KEYS: &[&str] = &["eye", "target", "up", "fov_y", "near", "far"];
pub(super) const RENDER_KEYS: &[&str] = &[
    "visibility",
    "shader",
    "frequency",
    "cull",
    "lighting",
    "ambient",
    "ambient_per_light",
    "output",
    "antialias",
    "wireframe",
    "wireframe_color",
];
const LIGHT_KEYS: &[&str] = &["type", "position", "direction", "intensity"];
/// The `type` of a `[[light]]`.
const LIGHT_TYPES: &[(&str, LightType)] = &[("point", LightType::Point), ("directional", LightType::Directional)];
pub(super) const ANIMATION_KEYS: &[&str] = &["axis", "orbit", "angle", "frames", "fps"];

/// The largest image side, the pipeline's limit.
const MAX_SIZE: u32 = zpipe::fixed::MAX_IMAGE_SIZE;
/// The most lights a scene may have. Every light costs every shaded pixel a few dozen
/// operations, so this is far more than a useful scene has; the llvmpipe reference renderer
/// takes at most 16.
pub const MAX_LIGHTS: usize = 256;

pub(super) fn image(s: &Section, d: ImageSettings) -> Result<ImageSettings> {
    let size = |f: &Field| {
        let i = f.integer()?;
        let size = u32::try_from(i).ok().filter(|n| (1..=MAX_SIZE).contains(n));
        size.ok_or_else(|| f.error(format!("expected an integer in 1..={MAX_SIZE}, got {i}")))
    };
    let samples = |f: &Field| {
        let n = f.integer()?;
        let count = u32::try_from(n).ok().filter(|n| SAMPLE_COUNTS.contains(n));
        count.ok_or_else(|| f.error(format!("must be 1, 2, 4, 8 or 16, got {n}")))
    };
    Ok(ImageSettings {
        width: s.read("width", d.width, size)?,
        height: s.read("height", d.height, size)?,
        samples: s.read("samples", d.samples, samples)?,
        background: s.read("background", d.background, |f| f.vec3_f32(Range::Unit))?,
    })
}

pub(super) fn camera(s: &Section, d: Camera) -> Result<Camera> {
    let near = s.read("near", d.near, |f| f.number(Range::Positive))?;
    let camera = Camera {
        eye: s.read("eye", d.eye, |f| f.vec3(Range::Any))?,
        target: s.read("target", d.target, |f| f.vec3(Range::Any))?,
        up: s.read("up", d.up, |f| f.vec3(Range::Any))?,
        fov_y_degrees: s.read("fov_y", d.fov_y_degrees, |f| f.number(Range::FieldOfView))?,
        near,
        far: s.read("far", d.far, |f| f.number(Range::Above("near", near)))?,
    };
    // The per-key checks leave what involves several keys (and a default far behind an
    // explicit near) to the camera's own validation.
    camera.validate().map_err(|e| s.cx.error(s.path.as_str(), camera_problem(&camera, e)))?;
    Ok(camera)
}

fn camera_problem(camera: &Camera, e: CameraError) -> String {
    match e {
        CameraError::EyeIsTarget => format!("eye and target are the same point {}", show_vec(camera.eye)),
        CameraError::UpParallel => format!(
            "up {} is zero or parallel to the view direction target - eye = {}",
            show_vec(camera.up),
            show_vec(camera.target - camera.eye)
        ),
        other => other.to_string(),
    }
}

pub(super) fn render(s: &Section, d: RenderSettings) -> Result<RenderSettings> {
    let render = RenderSettings {
        visibility: s.read("visibility", d.visibility, |f| f.choice(Visibility::NAMES))?,
        shader: s.read("shader", d.shader, |f| f.choice(ShaderKind::NAMES))?,
        frequency: s.read("frequency", d.frequency, |f| f.choice(Frequency::NAMES))?,
        cull: s.read("cull", d.cull, |f| f.choice(CullMode::NAMES))?,
        lighting: s.read("lighting", d.lighting, |f| f.choice(Lighting::NAMES))?,
        ambient: s.read("ambient", d.ambient, |f| f.vec3_f32(Range::NonNegative))?,
        ambient_per_light: s.read("ambient_per_light", d.ambient_per_light, Field::boolean)?,
        output: s.read("output", d.output, |f| f.choice(Encoding::NAMES))?,
        antialias: s.read("antialias", d.antialias, |f| f.choice(Antialias::NAMES))?,
        wireframe: s.read("wireframe", d.wireframe, Field::boolean)?,
        wireframe_color: s.read("wireframe_color", d.wireframe_color, |f| f.vec3_f32(Range::Unit))?,
    };
    if render.wireframe && render.shader == ShaderKind::Wireframe {
        let problem = "the overlay draws on a shaded surface, and shader \"wireframe\" draws only edges";
        return Err(s.cx.error(s.key_path("wireframe"), problem));
    }
    Ok(render)
}

/// The `[[light]]` tables, `None` without a `light` key (so the defaults stay).
pub(super) fn lights(top: &Section) -> Result<Option<Vec<Light>>> {
    let Some(tables) = top.tables("light", LIGHT_KEYS, MAX_LIGHTS)? else { return Ok(None) };
    tables.iter().map(light).collect::<Result<_>>().map(Some)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum LightType {
    Point,
    Directional,
}

/// One `[[light]]`. Each key defaults separately: a point light to the first GAMES101 light,
/// a directional light to [`DEFAULT_DIRECTIONAL`].
fn light(s: &Section) -> Result<Light> {
    let kind = s.read("type", LightType::Point, |f| f.choice(LIGHT_TYPES))?;
    let (wrong, name) = match kind {
        LightType::Point => ("direction", "point"),
        LightType::Directional => ("position", "directional"),
    };
    if s.field(wrong).is_some() {
        return Err(s.cx.error(s.key_path(wrong), format!("a {name} light has no {wrong}")));
    }
    Ok(match kind {
        LightType::Point => {
            let d = PointLight::GAMES101[0];
            Light::Point(PointLight {
                position: s.read("position", d.position, |f| f.vec3_f32(Range::Any))?,
                intensity: s.read("intensity", d.intensity, |f| f.vec3_f32(Range::NonNegative))?,
            })
        }
        LightType::Directional => {
            let d = DEFAULT_DIRECTIONAL;
            Light::Directional(DirectionalLight {
                direction: s.read("direction", d.direction, |f| f.direction())?,
                intensity: s.read("intensity", d.intensity, |f| f.vec3_f32(Range::NonNegative))?,
            })
        }
    })
}

/// A directional light's defaults: white, shining straight down.
const DEFAULT_DIRECTIONAL: DirectionalLight = DirectionalLight { direction: Vec3::NEG_Y, intensity: Vec3::ONE };

pub(super) fn animation(s: &Section, d: Animation) -> Result<Animation> {
    let count = |max: u32| {
        move |f: &Field| {
            let i = f.integer()?;
            let n = u32::try_from(i).ok().filter(|n| (1..=max).contains(n));
            n.ok_or_else(|| f.error(format!("expected an integer in 1..={max}, got {i}")))
        }
    };
    Ok(Animation {
        axis: s.read("axis", d.axis, axis)?,
        orbit: s.read("orbit", d.orbit, |f| f.choice(Orbit::NAMES))?,
        degrees: s.read("angle", d.degrees, |f| f.number(Range::Any))?,
        frames: s.read("frames", d.frames, count(Animation::MAX_FRAMES))?,
        fps: s.read("fps", d.fps, count(Animation::MAX_FPS))?,
    })
}

/// A rotation axis, normalised; `try_normalize` also refuses axes so short that their length
/// underflows.
fn axis(f: &Field) -> Result<DVec3> {
    let axis = f.vec3(Range::Any)?;
    axis.try_normalize().ok_or_else(|| f.error(format!("expected a non-zero axis, got {}", show_vec(axis))))
}
