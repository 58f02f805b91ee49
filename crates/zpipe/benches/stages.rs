//! Stage micro-benchmarks: vertex processing, setup and binning, and rasterization of small
//! and large triangles, each on its own, one thread.
//!
//! `cargo bench -p zpipe --bench stages`

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{Mat3, Vec3, Vec4};
use zpipe::bin::{Bins, TileGrid};
use zpipe::camera::Camera;
use zpipe::clip::ClipVolume;
use zpipe::framebuffer::{Framebuffer, MIN_TRIANGLE_ID, PixelRect, Tile};
use zpipe::mesh::Vertex;
use zpipe::raster;
use zpipe::samples::SamplePattern;
use zpipe::setup::{ScreenVertex, SetUp, TriangleSetup, setup_mesh_triangle};
use zpipe::shading::{NormalColor, PerPixel, Spaces};
use zpipe::vertex::{self, ShadedVertices};
use zpipe::{CullMode, DepthMode};

const WIDTH: u32 = 1920;
const HEIGHT: u32 = 1080;

/// A grid of `n × n` quads (two triangles each) filling the view at the camera's distance.
fn grid(n: u32) -> (Vec<Vertex>, Vec<[u32; 3]>) {
    let vertices = (0..=n)
        .flat_map(|j| (0..=n).map(move |i| (i, j)))
        .map(|(i, j)| {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            Vertex { position: Vec3::new(u * 7.0 - 3.5, v * 4.0 - 2.0, (u * 9.0).sin() * 0.1), normal: Vec3::Z }
        })
        .collect();
    let at = |i: u32, j: u32| j * (n + 1) + i;
    let triangles = (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j)))
        .flat_map(|(i, j)| [[at(i, j), at(i + 1, j), at(i + 1, j + 1)], [at(i, j), at(i + 1, j + 1), at(i, j + 1)]])
        .collect();
    (vertices, triangles)
}

fn shader() -> PerPixel<NormalColor> {
    let camera = Camera::default();
    let view = camera.view().as_mat4();
    let clip = camera.projection(f64::from(WIDTH) / f64::from(HEIGHT)).as_mat4() * view;
    PerPixel { spaces: Spaces { clip, shading: view, normal: Mat3::from_mat4(view) }, surface: NormalColor }
}

const VIEWPORT: PixelRect = PixelRect { x0: 0, y0: 0, x1: WIDTH, y1: HEIGHT };

fn vertices(c: &mut Criterion) {
    let (vertices, _) = grid(500);
    let shader = shader();
    let volume = ClipVolume::new(WIDTH, HEIGHT);
    let mut out = ShadedVertices::default();
    let mut group = c.benchmark_group("vertex");
    group.throughput(Throughput::Elements(vertices.len() as u64));
    group.bench_function("process 251k", |b| {
        b.iter(|| vertex::process(&shader, black_box(&vertices), (&volume, VIEWPORT.into()), &mut out));
    });
    group.finish();
}

fn setup_and_bin(c: &mut Criterion) {
    let (vertices, triangles) = grid(500);
    let volume = ClipVolume::new(WIDTH, HEIGHT);
    let mut shaded = ShadedVertices::default();
    vertex::process(&shader(), &vertices, (&volume, VIEWPORT.into()), &mut shaded);
    let framebuffer = Framebuffer::new(WIDTH, HEIGHT).expect("a valid size");
    let grid = TileGrid::of(&framebuffer);
    let (mut set_up, mut bins) = (SetUp::<()>::default(), Bins::default());
    let mut group = c.benchmark_group("triangle");
    group.throughput(Throughput::Elements(triangles.len() as u64));
    group.bench_function("setup 500k", |b| {
        b.iter(|| {
            set_up.clear();
            for (t, &[i, j, k]) in triangles.iter().enumerate() {
                let s = [shaded.screen[i as usize], shaded.screen[j as usize], shaded.screen[k as usize]];
                setup_mesh_triangle(s, VIEWPORT.into(), CullMode::None, (0, t as u32), &mut set_up);
            }
        });
    });
    group.bench_function("bin 500k", |b| b.iter(|| bins.fill(grid, black_box(&set_up.triangles))));
    group.finish();
}

/// Set-up triangles of a grid of `cell`-pixel right triangles covering a `side`-pixel square.
fn raster_triangles(cell: u32, side: u32) -> Vec<TriangleSetup> {
    let volume = ClipVolume::new(side, side);
    let viewport = PixelRect { x0: 0, y0: 0, x1: side, y1: side };
    let screen = |x: u32, y: u32| {
        let ndc = |p: u32, n: u32| 2.0 * p as f32 / n as f32 - 1.0;
        ScreenVertex::new(Vec4::new(ndc(x, side), -ndc(y, side), 0.5, 1.0), &volume, viewport)
    };
    let mut out = SetUp::<()>::default();
    for y in (0..side).step_by(cell as usize) {
        for x in (0..side).step_by(cell as usize) {
            let (a, b, c, d) = (screen(x, y), screen(x + cell, y), screen(x + cell, y + cell), screen(x, y + cell));
            setup_mesh_triangle([a, c, b], viewport.into(), CullMode::None, (0, 0), &mut out);
            setup_mesh_triangle([a, d, c], viewport.into(), CullMode::None, (0, 0), &mut out);
        }
    }
    out.triangles
}

fn rasterize(c: &mut Criterion) {
    let side = 256;
    let mut framebuffer = Framebuffer::with_tile_size(side, side, side).expect("a valid size");
    let mut group = c.benchmark_group("raster");
    // 2 px: pixel by pixel; 8 and 32 px: i32 lanes; 128 px: too large for them, i64 scalar.
    for cell in [2, 8, 32, 128] {
        let triangles = raster_triangles(cell, side);
        group.throughput(Throughput::Elements(triangles.len() as u64));
        group.bench_with_input(BenchmarkId::new("visibility", format!("{cell}px")), &triangles, |b, tris| {
            use rayon::prelude::*;
            let mut tiles: Vec<Tile<'_>> = framebuffer.tiles_mut().collect();
            let tile = &mut tiles[0];
            b.iter(|| {
                tile.clear_visibility(Some(1.0));
                for (id, tri) in tris.iter().enumerate() {
                    raster::resolve_sample_visibility(
                        tri,
                        MIN_TRIANGLE_ID + id as u32,
                        DepthMode::LESS_WRITE,
                        SamplePattern::SINGLE,
                        tile,
                    );
                }
            });
        });
    }
    group.finish();
}

criterion_group!(benches, vertices, setup_and_bin, rasterize);
criterion_main!(benches);
