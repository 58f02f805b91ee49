//! `zpipe animate`: a turntable, frame `i` being the scene with its `[animation]` angle
//! advanced by `360° · i / frames`, rendered and written as a GIF, an APNG or a PNG sequence.
//!
//! Each frame is a fresh [`SceneRenderer`] of the scene at that angle, so frame `i` is exactly
//! what `zpipe render` draws for the scene saved at that angle. Frames are rendered a batch
//! at a time, the frames of a batch in parallel (each frame's pipeline is parallel too), and
//! written in order while the next batch renders; no pixel depends on how the work was split.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use zpipe::budget::Bytes;
use zpipe::{Animation, MemoryEstimate, Orbit, Scene, SceneRenderer};
use zpipe_io::animation::{Format, MAX_GIF_FPS, Movie, Writer};

use crate::args::AnimateArgs;
use crate::{input, pool};

/// The scene animated without an input (also in the repository as
/// `examples/turntable/cube.toml`).
const CUBE_SCENE: &str = include_str!("../../../examples/turntable/cube.toml");
/// How the built-in cube scene is named in messages.
const CUBE_SCENE_NAME: &str = "builtin:turntable-cube";
/// Frames rendered at once per worker thread. One frame per worker (frames in parallel, each
/// pipeline parallel too) and one frame at a time (only the pipeline parallel) measured within
/// a few per cent of each other on 2 cores (see ARCHITECTURE.md); more per worker was slower.
const FRAMES_PER_WORKER: usize = 1;

/// Why `zpipe animate` failed: the command line (exit 2) or the run (exit 1).
pub enum Failure {
    /// The arguments ask for something impossible.
    Usage(String),
    /// Something failed while running.
    Runtime(String),
}

/// Renders the turntable `args` describe and writes it.
///
/// # Errors
/// The one line to print, and whose fault it is.
pub fn run(args: &AnimateArgs) -> Result<(), Failure> {
    let format = Format::for_path(&args.output).map_err(Failure::Usage)?;
    let threads = args.threads.map_or_else(rayon::current_num_threads, usize::from);
    let runtime = |e: String| Failure::Runtime(e);
    let pool = pool::build(threads).map_err(|e| runtime(e.to_string()))?;
    let mut scene = input::scene_or(&args.scene, cube_scene).map_err(|e| runtime(e.to_string()))?;
    scene.animation = animation(args, scene.animation);
    let batch = u32::try_from(threads * FRAMES_PER_WORKER).unwrap_or(u32::MAX);
    check_memory(&scene, format, batch, args.scene.memory_limit).map_err(runtime)?;
    check_gif_speed(args, format, scene.animation.fps)?;
    // A scene that cannot be drawn is refused before anything is written. The other frames
    // can be drawn too: the turntable turns the camera's eye and up rigidly.
    let renderer = |i| SceneRenderer::new(&at_frame(&scene, i)).map_err(|e| e.to_string());
    renderer(0).map_err(runtime)?;

    let Animation { frames, fps, .. } = scene.animation;
    let movie = Movie { width: scene.image.width, height: scene.image.height, frames, fps };
    let background = zpipe::resolve::encode(scene.image.background, scene.render.output);
    let mut writer = Writer::create(&args.output, format, movie, background).map_err(|e| runtime(e.to_string()))?;

    let progress = progress_bar(frames);
    let start = Instant::now();
    let render_batch = |first: u32| -> Result<Vec<Vec<u8>>, String> {
        let last = frames.min(first.saturating_add(batch));
        (first..last).into_par_iter().map(|i| renderer(i).map(rgb8)).collect()
    };
    let write_batch = |writer: &mut Writer, rgb: Vec<Vec<u8>>| -> Result<(), String> {
        for frame in rgb {
            writer.push(frame).map_err(|e| e.to_string())?;
            progress.inc(1);
        }
        Ok(())
    };
    // Writing a batch (encoding, for a GIF copying) overlaps with rendering the next.
    pool.install(|| {
        let mut pending = render_batch(0)?;
        for first in (batch..frames).step_by(batch as usize) {
            let (next, written) = rayon::join(|| render_batch(first), || write_batch(&mut writer, pending));
            written?;
            pending = next?;
        }
        write_batch(&mut writer, pending)
    })
    .map_err(runtime)?;
    if format.holds_frames() {
        progress.set_message("building the palette and encoding");
    }
    let palette = pool.install(|| writer.finish()).map_err(|e| runtime(e.to_string()))?;
    progress.finish_and_clear();

    let elapsed = start.elapsed().as_secs_f64();
    let per_frame = elapsed * 1000.0 / f64::from(frames);
    let palette =
        palette.map_or_else(String::new, |e| format!(", palette error mean {:.2} max {} of 255", e.mean, e.max));
    eprintln!(
        "zpipe: wrote {} ({frames} frames of {}×{} at {fps} fps, {} triangles, {per_frame:.2} ms per frame, \
         {elapsed:.2} s in all, {threads} threads{palette})",
        args.output.display(),
        movie.width,
        movie.height,
        scene.triangle_count(),
    );
    Ok(())
}

/// The scene's `[animation]` with the flags' overrides.
fn animation(args: &AnimateArgs, scene: Animation) -> Animation {
    Animation {
        axis: args.axis.unwrap_or(scene.axis),
        orbit: args.orbit.as_deref().and_then(Orbit::from_name).unwrap_or(scene.orbit),
        frames: args.frames.unwrap_or(scene.frames),
        fps: args.fps.unwrap_or(scene.fps),
        ..scene
    }
}

/// A GIF's delays are whole hundredths of a second, and browsers slow delays under two of
/// them down: a usage error for `--fps`, an input error for the scene's `fps`.
fn check_gif_speed(args: &AnimateArgs, format: Format, fps: u32) -> Result<(), Failure> {
    if format != Format::Gif || fps <= MAX_GIF_FPS {
        return Ok(());
    }
    let source = if args.fps.is_some() { "--fps" } else { "the scene's [animation].fps" };
    let message = format!(
        "a GIF plays at most {MAX_GIF_FPS} fps (its delays are in 1/100 s), {source} asks for {fps}; \
         write .png or a folder instead"
    );
    Err(if args.fps.is_some() { Failure::Usage(message) } else { Failure::Runtime(message) })
}

/// The scene standing at frame `i` of its animation.
fn at_frame(scene: &Scene, i: u32) -> Scene {
    Scene { animation: scene.animation.at_frame(i), ..scene.clone() }
}

/// Draws the renderer's frame and returns it as RGB8.
fn rgb8(mut renderer: SceneRenderer) -> Vec<u8> {
    renderer.render();
    let mut rgb = Vec::new();
    renderer.to_rgb8(&mut rgb);
    rgb
}

fn cube_scene() -> Result<Scene, zpipe_io::Error> {
    zpipe_io::scene_file::parse_scene(CUBE_SCENE, Path::new(CUBE_SCENE_NAME), Path::new("."))
}

/// Refuses an animation whose renderers and held frames would not fit in `limit`.
fn check_memory(scene: &Scene, format: Format, batch: u32, limit: u64) -> Result<(), String> {
    let frames = u64::from(scene.animation.frames);
    let concurrent = frames.min(u64::from(batch));
    let renderers = MemoryEstimate::of(scene).total() * concurrent;
    let pixels = u64::from(scene.image.width) * u64::from(scene.image.height);
    // RGB8 frames: for a GIF all of them and their palette indices, held until the end;
    // otherwise the batch being written and the one being rendered.
    let (held_frames, per_frame) = if format.holds_frames() { (frames, 3 + 1) } else { (2 * concurrent, 3) };
    let held = held_frames * pixels * per_frame;
    let total = renderers + held;
    if total <= limit {
        return Ok(());
    }
    let (width, height) = (scene.image.width, scene.image.height);
    let hint = if format.holds_frames() { "; a .png or a folder holds only the frames in flight" } else { "" };
    Err(format!(
        "animating {frames} frames of {width}×{height} needs about {} ({concurrent} renderers {}, frames held {}), \
         over the memory limit of {}; raise it with --memory-limit, or use fewer frames or pixels{hint}",
        Bytes(total),
        Bytes(renderers),
        Bytes(held),
        Bytes(limit),
    ))
}

/// A bar with the frame count and ETA on a terminal's stderr; hidden when stderr is not a
/// terminal.
fn progress_bar(frames: u32) -> ProgressBar {
    let bar = ProgressBar::new(u64::from(frames));
    let style = ProgressStyle::with_template("{bar:40} {pos}/{len} frames, {elapsed} elapsed, ETA {eta} {msg}")
        .expect("the template is valid");
    bar.set_style(style);
    bar
}
