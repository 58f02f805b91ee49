//! The command line, as clap derives it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use glam::DVec3;
use zpipe::fixed::MAX_IMAGE_SIZE;
use zpipe::{Animation, Antialias, CullMode, Encoding, Frequency, Orbit, ShaderKind, Visibility};

/// A fast, correct software graphics pipeline: z-buffer, Blinn-Phong, flat / Gouraud / Phong.
///
/// With no arguments, renders the built-in default scene (GAMES101 assignment 3's spot cow)
/// to ./output.png.
#[derive(Debug, Parser)]
#[command(name = "zpipe", version, propagate_version = true)]
pub struct Cli {
    /// What to do (default: render).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a scene file or a mesh to a PNG.
    Render(RenderArgs),
    /// Show a scene file or a mesh in a window (X11), moved with the mouse and keyboard.
    View(ViewArgs),
    /// Render a turntable (one full turn of the objects or the camera) to an animated GIF,
    /// an animated PNG or a folder of numbered PNGs. Without an input: a rotating cube.
    Animate(AnimateArgs),
}

/// `zpipe animate`: the flags override the scene's `[animation]` table.
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// What to animate, and the flags that override the scene.
    #[command(flatten)]
    pub scene: SceneArgs,

    /// Where to write: NAME.gif (animated GIF), NAME.png or NAME.apng (animated PNG), or a
    /// folder (a path ending in /, an existing folder, or a name without extension) for
    /// frame_0000.png, frame_0001.png, …. Written atomically.
    #[arg(short, long, default_value = "animation.gif")]
    pub output: PathBuf,

    /// Frames in one full turn (default: the scene's, else 60).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(Animation::MAX_FRAMES)))]
    pub frames: Option<u32>,

    /// Frames per second when played (default: the scene's, else 30; a GIF plays at most 50).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(Animation::MAX_FPS)))]
    pub fps: Option<u32>,

    /// The turntable's axis as X,Y,Z, any non-zero length (default: the scene's, else 0,1,0).
    #[arg(long, value_parser = axis, allow_hyphen_values = true)]
    pub axis: Option<DVec3>,

    /// What turns: "object" (every object, about the axis through the origin) or "camera"
    /// (the eye, about the axis through the target) (default: the scene's, else object).
    #[arg(long, value_parser = names(Orbit::NAMES))]
    pub orbit: Option<String>,

    /// Worker threads (default: all cores). The frames do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,
}

/// An axis `X,Y,Z`: three finite numbers, not all zero.
fn axis(text: &str) -> Result<DVec3, String> {
    let numbers: Vec<f64> = text
        .split(',')
        .map(|n| n.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| format!("expected three numbers X,Y,Z such as 0,1,0, got {text:?}"))?;
    let [x, y, z] = numbers[..] else {
        return Err(format!("expected three numbers X,Y,Z such as 0,1,0, got {} numbers", numbers.len()));
    };
    let axis = DVec3::new(x, y, z);
    axis.try_normalize().map(|_| axis).ok_or_else(|| format!("the axis must not be zero, got {text:?}"))
}

/// `zpipe view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A scene file (.toml), a mesh (.obj, .gltf, .glb, or builtin:cube|sphere|plane|spot), or nothing for
    /// the built-in default scene, as for `zpipe render`.
    pub input: Option<PathBuf>,

    /// Initial window width (default: the scene's image width).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_IMAGE_SIZE)))]
    pub width: Option<u32>,

    /// Initial window height (default: the scene's image height).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_IMAGE_SIZE)))]
    pub height: Option<u32>,

    /// Where S writes the screenshot PNG (overwritten by each press).
    #[arg(long, default_value = "zpipe-view.png")]
    pub screenshot: PathBuf,

    /// Where P writes the scene file of the current view (overwritten by each press).
    #[arg(long, default_value = "zpipe-view.toml")]
    pub save_scene: PathBuf,

    /// Refuse a mesh file whose estimated memory is above this (as for `zpipe render`).
    #[arg(long, default_value = DEFAULT_MEMORY_LIMIT, value_parser = memory_size)]
    pub memory_limit: u64,
}

/// `zpipe render`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// What to render, and the flags that override the scene.
    #[command(flatten)]
    pub scene: SceneArgs,

    /// Where to write the PNG (written atomically).
    #[arg(short, long, default_value = "output.png")]
    pub output: PathBuf,

    /// PNG compression: "fast", "balanced" or "high" (smaller files, slower to write; the
    /// pixels are the same).
    #[arg(long, default_value = "fast", value_parser = ["fast", "balanced", "high"])]
    pub compression: String,

    /// Worker threads (default: all cores). The image does not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,

    /// Render the frame N times after one warm-up frame and report per-frame times.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub frames: u32,

    /// Print one JSON object with the image size, triangle count and timings on stdout.
    #[arg(long)]
    pub json: bool,

    /// Report the median time of each pipeline stage and its work counts (in the JSON as
    /// "stages").
    #[arg(long)]
    pub stats: bool,

    /// Rasterizer: "tiled" (fast) or "reference" (the simple oracle: slow, one thread).
    #[arg(long, default_value = "tiled", value_parser = ["tiled", "reference"])]
    pub rasterizer: String,

    /// Tile side in pixels, a power of two in 8..=1024. The image does not depend on it.
    #[arg(long, default_value_t = zpipe::framebuffer::DEFAULT_TILE_SIZE)]
    pub tile_size: u32,
}

/// The input and the scene overrides that `render` and `animate` share.
#[derive(Debug, Args)]
pub struct SceneArgs {
    /// A scene file (.toml), a mesh (.obj, .gltf, .glb, or builtin:cube|sphere|plane|spot), or nothing for
    /// the built-in default scene (for animate: a turning cube). A mesh is centred, scaled to
    /// fit the default camera's view and drawn with the default camera, lights and material.
    pub input: Option<PathBuf>,

    /// Image width in pixels (overrides the scene).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_IMAGE_SIZE)))]
    pub width: Option<u32>,

    /// Image height in pixels (overrides the scene).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=i64::from(MAX_IMAGE_SIZE)))]
    pub height: Option<u32>,

    /// Coverage samples per pixel: 1, 2, 4, 8 or 16 (overrides the scene).
    #[arg(long, value_parser = ["1", "2", "4", "8", "16"])]
    pub samples: Option<String>,

    /// How pixels with several samples are shaded: "msaa" (once per pixel and triangle) or
    /// "ssaa" (every sample) (overrides the scene).
    #[arg(long, value_parser = names(Antialias::NAMES))]
    pub antialias: Option<String>,

    /// Surface shader (overrides the scene).
    #[arg(long, value_parser = names(ShaderKind::NAMES))]
    pub shader: Option<String>,

    /// Shading frequency (overrides the scene).
    #[arg(long, value_parser = names(Frequency::NAMES))]
    pub frequency: Option<String>,

    /// Hidden-surface removal (overrides the scene).
    #[arg(long, value_parser = names(Visibility::NAMES))]
    pub visibility: Option<String>,

    /// Face culling (overrides the scene).
    #[arg(long, value_parser = names(CullMode::NAMES))]
    pub cull: Option<String>,

    /// How linear colours become 8-bit output: "linear" (`round(c · 255)`) or "srgb" (the
    /// sRGB curve first, as glTF viewers display) (overrides the scene's [render].output).
    #[arg(long, value_parser = names(Encoding::NAMES))]
    pub encoding: Option<String>,

    /// Draw the edges of every visible triangle over the shaded image, in the scene's
    /// [render].wireframe_color (default white); hidden edges stay hidden (turns on the
    /// scene's [render].wireframe).
    #[arg(long)]
    pub wireframe: bool,

    /// Refuse a job whose estimated memory (framebuffers, meshes, pipeline buffers, frames
    /// held) is above this, instead of running out of memory part-way: "4GiB", "512MiB", "2e9".
    #[arg(long, default_value = DEFAULT_MEMORY_LIMIT, value_parser = memory_size)]
    pub memory_limit: u64,
}

/// The default of `--memory-limit`.
pub const DEFAULT_MEMORY_LIMIT: &str = "4GiB";

/// A memory size such as "4GiB" or "500MB" in bytes.
fn memory_size(text: &str) -> Result<u64, String> {
    parse_size::parse_size(text).map_err(|e| format!("{e} (examples: 4GiB, 512MiB, 2e9)"))
}

/// A clap parser that accepts exactly the names of an enum's values.
fn names<T>(table: &'static [(&'static str, T)]) -> clap::builder::PossibleValuesParser {
    clap::builder::PossibleValuesParser::new(table.iter().map(|(name, _)| *name))
}
