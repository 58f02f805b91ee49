//! `zpipe`: render scenes and meshes to PNG, and time the pipeline.
//!
//! Exit codes: 0 success, 1 runtime failure (I/O, bad mesh, bad scene), 2 usage error.

mod args;
mod input;

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use zpipe::{Rasterizer, SceneRenderer};

use crate::args::{Cli, Command, RenderArgs};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let args = match cli.command {
        Some(Command::Render(args)) => args,
        None => RenderArgs::default_render(),
    };
    match render(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("zpipe: error: {message}");
            ExitCode::FAILURE
        }
    }
}

impl RenderArgs {
    /// `zpipe` alone means `zpipe render` with every default.
    fn default_render() -> Self {
        Cli::parse_from(["zpipe", "render"]).command.map_or_else(Self::default, |Command::Render(a)| a)
    }
}

/// Per-frame times in milliseconds, summarised.
struct Timings {
    median: f64,
    min: f64,
    max: f64,
}

impl Timings {
    fn of(mut ms: Vec<f64>) -> Self {
        ms.sort_by(f64::total_cmp);
        let n = ms.len();
        let median = if n % 2 == 1 { ms[n / 2] } else { (ms[n / 2 - 1] + ms[n / 2]) * 0.5 };
        Self { median, min: ms[0], max: ms[n - 1] }
    }
}

fn render(args: &RenderArgs) -> Result<(), String> {
    let threads = args.threads.map_or_else(rayon::current_num_threads, usize::from);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
    let scene = input::scene(args).map_err(|e| e.to_string())?;
    let rasterizer = if args.rasterizer == "reference" { Rasterizer::Reference } else { Rasterizer::Tiled };
    let mut renderer = SceneRenderer::with_options(&scene, rasterizer, args.tile_size).map_err(|e| e.to_string())?;

    // One warm-up frame when timing, so the numbers describe the steady state.
    let warmup = u32::from(args.frames > 1 || args.json);
    let frame_ms: Vec<f64> = pool.install(|| {
        for _ in 0..warmup {
            renderer.render();
        }
        (0..args.frames)
            .map(|_| {
                let start = Instant::now();
                renderer.render();
                start.elapsed().as_secs_f64() * 1000.0
            })
            .collect()
    });

    let mut rgb = Vec::new();
    pool.install(|| renderer.to_rgb8(&mut rgb));
    let background = renderer.background_rgb8();
    let covered = rgb.chunks_exact(3).filter(|p| *p != background).count();
    let (width, height) = (scene.image.width, scene.image.height);
    zpipe_io::image::write_png(&args.output, width, height, &rgb).map_err(|e| e.to_string())?;

    let t = Timings::of(frame_ms);
    if args.json {
        let report = serde_json::json!({
            "width": width,
            "height": height,
            "triangles": renderer.triangle_count(),
            "frames": args.frames,
            "threads": threads,
            "median_ms": t.median,
            "min_ms": t.min,
            "max_ms": t.max,
            "covered_pixels": covered,
            "output": args.output,
        });
        println!("{report}");
    } else {
        eprintln!(
            "zpipe: wrote {} ({width}×{height}, {} triangles, {covered} pixels covered, {:.2} ms per frame, {threads} threads)",
            args.output.display(),
            renderer.triangle_count(),
            t.median,
        );
    }
    Ok(())
}
