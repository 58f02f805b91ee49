//! The command line, as clap derives it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use zpipe::fixed::MAX_IMAGE_SIZE;
use zpipe::{Antialias, CullMode, Frequency, ShaderKind, Visibility};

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
}

/// `zpipe view`.
#[derive(Debug, Args)]
pub struct ViewArgs {
    /// A scene file (.toml), a mesh (.obj, or builtin:cube|sphere|plane|spot), or nothing for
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
    /// A scene file (.toml), a mesh (.obj, .gltf, .glb, or builtin:cube|sphere|plane|spot), or nothing for
    /// the built-in default scene. A mesh is centred, scaled to fit the default camera's view
    /// and drawn with the default camera, lights and material.
    pub input: Option<PathBuf>,

    /// Where to write the PNG (written atomically).
    #[arg(short, long, default_value = "output.png")]
    pub output: PathBuf,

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

    /// Refuse a render whose estimated memory (framebuffer, meshes, pipeline buffers) is
    /// above this, instead of running out of memory part-way: "4GiB", "512MiB", "2e9".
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
