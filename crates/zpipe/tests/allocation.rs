//! Steady-state frames allocate nothing: every buffer, bin and vertex cache is kept from the
//! frame before. (Its own test binary: the counting allocator is process-wide.)

use std::sync::Arc;

use zpipe::{Frequency, NormalsMode, Object, Scene, SceneRenderer, Visibility, shapes};

#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

/// Heap blocks allocated while rendering `frames` frames after two warm-up frames.
///
/// On one worker thread: with several, rayon's work-stealing deques grow (allocate) when a
/// worker falls behind, which depends on the machine's load, not on zpipe; zpipe's own
/// buffers do not depend on the thread count. One pool for every scene: a pool dropped
/// before would still be stopping its thread, which allocates, while the next one counts.
fn allocations_in_steady_state(pool: &rayon::ThreadPool, scene: &Scene, frames: usize) -> u64 {
    pool.install(|| {
        let mut renderer = SceneRenderer::new(scene).expect("a valid scene");
        renderer.render();
        renderer.render();
        let before = dhat::HeapStats::get().total_blocks;
        for _ in 0..frames {
            renderer.render();
        }
        dhat::HeapStats::get().total_blocks - before
    })
}

#[test]
fn steady_state_frames_do_not_allocate() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let mut sphere = Object::new(Arc::new(shapes::sphere()));
    sphere.normals = NormalsMode::Face;
    let mut scene = Scene::new(vec![sphere, Object::new(Arc::new(shapes::cube()))]);
    (scene.image.width, scene.image.height) = (320, 200);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a thread pool");
    for (samples, wireframe) in [(1, false), (4, false), (1, true), (4, true)] {
        (scene.image.samples, scene.render.wireframe) = (samples, wireframe);
        for_every_mode(&pool, &mut scene);
    }
}

/// Checks every frequency and visibility of `scene`.
fn for_every_mode(pool: &rayon::ThreadPool, scene: &mut Scene) {
    for frequency in [Frequency::Phong, Frequency::Gouraud, Frequency::Flat] {
        for visibility in [Visibility::ZBuffer, Visibility::Painter] {
            (scene.render.frequency, scene.render.visibility) = (frequency, visibility);
            let blocks = allocations_in_steady_state(pool, scene, 3);
            let (samples, overlay) = (scene.image.samples, scene.render.wireframe);
            let name = format!("{frequency:?} {visibility:?}, {samples} samples, overlay {overlay}");
            assert_eq!(blocks, 0, "{name}: {blocks} allocations in 3 frames");
        }
    }
}
