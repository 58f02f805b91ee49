//! `zpipe render`: load, render (and time) frames, write the PNG, report.

use std::time::Instant;

use zpipe::budget::Bytes;
use zpipe::{MemoryEstimate, Rasterizer, SceneRenderer};
use zpipe_io::image::Compression;

use crate::args::RenderArgs;
use crate::report::{FrameSample, Report};
use crate::{input, pool};

/// Renders what `args` describe; the error is the one line to print.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    let threads = args.threads.map_or_else(rayon::current_num_threads, usize::from);
    let pool = pool::build(threads).map_err(|e| e.to_string())?;
    let scene = input::scene(&args.scene).map_err(|e| e.to_string())?;
    check_memory(&scene, args.scene.memory_limit)?;
    let rasterizer = if args.rasterizer == "reference" { Rasterizer::Reference } else { Rasterizer::Tiled };
    let mut renderer = SceneRenderer::with_options(&scene, rasterizer, args.tile_size).map_err(|e| e.to_string())?;

    // One warm-up frame when timing, so the numbers describe the steady state.
    let warmup = u32::from(args.frames > 1 || args.json || args.stats);
    let frames: Vec<FrameSample> = pool.install(|| {
        for _ in 0..warmup {
            renderer.render();
        }
        (0..args.frames)
            .map(|_| {
                let start = Instant::now();
                renderer.render();
                FrameSample { elapsed: start.elapsed(), stats: renderer.stats() }
            })
            .collect()
    });

    let mut rgb = Vec::new();
    let start = Instant::now();
    pool.install(|| renderer.to_rgb8(&mut rgb));
    let resolve = start.elapsed();
    let background = renderer.background_rgb8();
    let covered = rgb.chunks_exact(3).filter(|p| *p != background).count();
    let (width, height) = (scene.image.width, scene.image.height);
    let compression = match args.compression.as_str() {
        "balanced" => Compression::Balanced,
        "high" => Compression::High,
        _ => zpipe_io::image::DEFAULT_COMPRESSION,
    };
    zpipe_io::image::write_png_compressed(&args.output, (width, height, &rgb), compression)
        .map_err(|e| e.to_string())?;

    let report =
        Report { args, width, height, threads, triangles: renderer.triangle_count(), covered, frames, resolve };
    report.print();
    Ok(())
}

/// Refuses a scene whose estimated memory is above `limit`, saying what takes it.
pub fn check_memory(scene: &zpipe::Scene, limit: u64) -> Result<(), String> {
    let estimate = MemoryEstimate::of(scene);
    if estimate.total() <= limit {
        return Ok(());
    }
    let (width, height) = (scene.image.width, scene.image.height);
    let textures =
        if estimate.textures > 0 { format!(", textures {}", Bytes(estimate.textures)) } else { String::new() };
    Err(format!(
        "rendering {width}×{height} ({} triangles) needs about {} (image {}, geometry {}{textures}), over the memory \
         limit of {}; raise it with --memory-limit",
        scene.triangle_count(),
        Bytes(estimate.total()),
        Bytes(estimate.image),
        Bytes(estimate.geometry),
        Bytes(limit),
    ))
}
