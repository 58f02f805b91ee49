//! Properties a trusted rasterizer promises beyond matching the oracle: closed meshes have
//! no cracks and no double hits, and a z-buffered image does not depend on the order the
//! triangles come in.

mod common;

use glam::{Mat4, Vec3, Vec4};
use proptest::prelude::*;
use zpipe::camera::Camera;
use zpipe::{CullMode, RasterState, Rasterizer, shapes};

use common::{
    ClipTriangle, RASTERIZERS, Rng, bit_difference, coverage_counts, mask_text, render_tagged, sample_counts,
};

const SIZE: (u32, u32) = (96, 72);

/// The most pixels a snapped fold may cover twice in one image: a fold is a sliver, at a
/// pole or on the silhouette.
const FOLDED_PIXELS: usize = 2;

/// The built-in sphere (a closed, convex mesh) in clip space, turned by `angle` about y
/// and `tilt` about x and scaled by `scale`, seen by the default camera.
fn sphere_in_clip_space(angle: f32, tilt: f32, scale: f32) -> Vec<ClipTriangle> {
    let camera = Camera::default();
    let aspect = f64::from(SIZE.0) / f64::from(SIZE.1);
    let model = Mat4::from_rotation_y(angle) * Mat4::from_rotation_x(tilt) * Mat4::from_scale(Vec3::splat(scale));
    let mvp = (camera.projection(aspect) * camera.view()).as_mat4() * model;
    let mesh = shapes::sphere();
    let positions = mesh.positions();
    mesh.triangles().iter().map(|t| t.map(|i| mvp * positions[i as usize].extend(1.0))).collect()
}

/// What the front, back and all faces of a closed mesh cover, counted in samples per pixel
/// (`samples` of them), must show: front and back alike (a crack or a double hit breaks
/// that), no more than [`FOLDED_PIXELS`] pixels past `samples`, and culling none drawing both.
fn check_closed_mesh([front, back, all]: [&[u32]; 3], samples: u32) -> Result<(), TestCaseError> {
    prop_assert_eq!(front, back, "a crack or a double hit: front and back differ\n{}", mask_text(front, SIZE.0));
    let folded = front.iter().filter(|&&n| n > samples).count();
    prop_assert!(
        folded <= FOLDED_PIXELS,
        "{} pixels hit twice by the front layer:\n{}",
        folded,
        mask_text(front, SIZE.0)
    );
    let sums: Vec<u32> = front.iter().zip(back).map(|(f, b)| f + b).collect();
    prop_assert_eq!(all, &sums[..], "culling none draws front and back");
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Front and back faces of a closed mesh cover every pixel equally often: a ray through a
    /// pixel centre enters the mesh as often as it leaves. That is exact, not approximate,
    /// because shared vertices snap alike and the fill rule gives every point on an edge to
    /// one side, so a crack or a double hit shows as front ≠ back. The front layer alone covers
    /// a pixel twice only where f32 transforms and snapping to 1/256 px turn a nearly edge-on
    /// sliver, back-facing by a hair, to the front, folding it over its neighbour; the back
    /// layer then covers that pixel twice too. So a few such pixels are all that is allowed
    /// beyond once (the sphere's poles, seen end-on, and its silhouette fold).
    #[test]
    fn a_closed_convex_mesh_covers_each_pixel_once_from_the_front_and_twice_in_all(
        angle in 0.0f32..6.3,
        tilt in -1.5f32..1.5,
        scale in 0.5f32..4.0,
        tile_size in prop::sample::select(vec![8u32, 16, 64]),
    ) {
        let triangles = sphere_in_clip_space(angle, tilt, scale);
        for rasterizer in RASTERIZERS {
            let front = coverage_counts(&triangles, SIZE, tile_size, rasterizer, CullMode::Back);
            let back = coverage_counts(&triangles, SIZE, tile_size, rasterizer, CullMode::Front);
            let all = coverage_counts(&triangles, SIZE, tile_size, rasterizer, CullMode::None);
            check_closed_mesh([&front, &back, &all], 1)?;
            prop_assert!(front.contains(&1), "the sphere is in view");
        }
    }

    /// The same with 4 samples per pixel: each pixel counts the samples the front faces
    /// cover, the back faces cover the same, and only a fold (as above) takes a pixel's
    /// count past 4.
    #[test]
    fn a_closed_convex_mesh_covers_each_sample_once_from_the_front(
        angle in 0.0f32..6.3,
        tilt in -1.5f32..1.5,
        scale in 0.5f32..4.0,
    ) {
        const SAMPLES: u32 = 4;
        let triangles = sphere_in_clip_space(angle, tilt, scale);
        for rasterizer in RASTERIZERS {
            let counts = |cull| sample_counts(&triangles, SIZE, (16, SAMPLES), rasterizer, cull);
            let (front, back, all) = (counts(CullMode::Back), counts(CullMode::Front), counts(CullMode::None));
            check_closed_mesh([&front, &back, &all], SAMPLES)?;
            prop_assert!(front.contains(&SAMPLES) && front.iter().any(|&n| n > 0 && n < SAMPLES), "edges blend");
        }
    }

    /// Shuffling the triangles of a z-buffered scene changes nothing, as long as no two
    /// triangles have the same depth at a pixel (random triangles never do).
    #[test]
    fn a_z_buffered_image_does_not_depend_on_triangle_order(seed in any::<u64>(), count in 2usize..60) {
        let mut rng = Rng::new(seed);
        let triangles: Vec<ClipTriangle> = (0..count)
            .map(|_| {
                let centre = Vec4::new(rng.range(-0.8, 0.8), rng.range(-0.8, 0.8), rng.range(-0.9, 0.9), 1.0);
                [0; 3].map(|_| centre + Vec4::new(rng.range(-0.5, 0.5), rng.range(-0.5, 0.5), rng.range(-0.3, 0.3), 0.0))
            })
            .collect();
        let mut shuffled: Vec<(usize, ClipTriangle)> = triangles.iter().copied().enumerate().collect();
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        // The tag shader colours each fragment with its triangle's index: keep the ids.
        let reordered: Vec<ClipTriangle> = shuffled.iter().map(|&(_, t)| t).collect();
        let state = RasterState::Z_BUFFER;
        let a = render_tagged(&triangles, SIZE, 16, Rasterizer::Tiled, state);
        let b = render_tagged(&reordered, SIZE, 16, Rasterizer::Tiled, state);
        for y in 0..SIZE.1 {
            for x in 0..SIZE.0 {
                prop_assert_eq!(a.depth(x, y).to_bits(), b.depth(x, y).to_bits(), "depth at ({}, {})", x, y);
                let (ida, idb) = (a.color(x, y).x.abs(), b.color(x, y).x.abs());
                let expected = if ida == 0.0 { 0.0 } else { (shuffled.iter().position(|&(i, _)| i + 1 == ida as usize).unwrap() + 1) as f32 };
                prop_assert_eq!(idb, expected, "the same triangle shows at ({}, {})", x, y);
            }
        }
        // Drawn in the same order again, it is the same frame, bit for bit.
        let again = render_tagged(&triangles, SIZE, 16, Rasterizer::Tiled, state);
        prop_assert!(bit_difference(&a, &again).is_none());
    }
}
