//! Full frames (clear + every stage) of the benchmark scenes, at the machine's thread count;
//! the default scene also with 4× MSAA, 4× SSAA and 16× MSAA.
//!
//! `cargo bench -p zpipe-io --bench frames`. The bunny and Igea are research-use meshes kept
//! outside the repository (`../shared/models`); their scenes are skipped, with a note, when
//! the files are not there. BENCHMARKS.md has the numbers and how they compare with llvmpipe.

use std::path::{Path, PathBuf};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use zpipe::{Antialias, Scene, SceneRenderer};
use zpipe_io::load_scene;

/// The bench scene files, relative to the repository root.
const SCENES: [&str; 4] = ["bunny_1080p", "bunny_2160p", "igea_1080p", "igea_2160p"];

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bench_scene(c: &mut Criterion, name: &str, scene: &Scene) {
    let mut renderer = SceneRenderer::new(scene).expect("a valid bench scene");
    let mut group = c.benchmark_group("frame");
    group.sample_size(20);
    group.throughput(Throughput::Elements(renderer.triangle_count() as u64));
    group.bench_function(BenchmarkId::from_parameter(name), |b| b.iter(|| renderer.render().width()));
    group.finish();
}

fn frames(c: &mut Criterion) {
    let mut default = zpipe_io::default_scene();
    bench_scene(c, "games101_700", &default);
    for (samples, antialias) in [(4, Antialias::Msaa), (4, Antialias::Ssaa), (16, Antialias::Msaa)] {
        let mut scene = default.clone();
        (scene.image.samples, scene.render.antialias) = (samples, antialias);
        bench_scene(c, &format!("games101_700_{}{samples}", antialias.name()), &scene);
    }
    (default.image.width, default.image.height) = (1920, 1080);
    bench_scene(c, "games101_1080p", &default);
    for name in SCENES {
        let path = repo_root().join("bench/scenes").join(format!("{name}.toml"));
        match load_scene(&path) {
            Ok(scene) => bench_scene(c, name, &scene),
            Err(e) => eprintln!("skipping {name}: {e}"),
        }
    }
}

criterion_group!(benches, frames);
criterion_main!(benches);
