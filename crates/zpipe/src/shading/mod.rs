//! Built-in shaders: a surface function evaluated at one of three shading frequencies.
//!
//! A [`Surface`] says what colour a point with a given normal has (Blinn-Phong, the normal
//! as a colour, the depth as grey, or a constant). Where it is evaluated is the frequency:
//!
//! * [`PerPixel`] (Phong shading): position and normal are interpolated, the normal is
//!   renormalised, and the surface is evaluated for every fragment;
//! * [`PerVertex`] (Gouraud shading): the surface is evaluated at the vertices and the clamped
//!   colour is interpolated;
//! * [`PerTriangle`] (flat shading): the surface is evaluated once per triangle, at its
//!   centroid with its face normal, and the colour is constant over the triangle.
//!
//! Each frequency is a [`Shader`] generic over the surface, so every combination compiles to
//! its own monomorphised pipeline.

mod blinn_phong;
mod debug;
mod maps;
pub mod real;
mod textured;
mod wireframe;

use glam::{Mat3, Mat4, Vec3};

pub use blinn_phong::{BlinnPhong, DirectionalLight, Light, Material, PointLight};
pub use debug::{DepthGrey, NormalColor, Unlit};
pub use maps::{
    Bump, Displacement, GAMES101_HEIGHT_SCALE, GAMES101_KH, GAMES101_KN, HeightMap, NormalMapped, TextureColor,
    TextureMaps,
};
pub use textured::{Textured, TexturedPoint, TexturedSurface};
pub use wireframe::{EDGE_WIDTH, WireVertex, Wireframe, wire_vertex_buffer};

use self::real::{LaneKernel, Lanes, Real, V3};
use crate::mesh::{FlatVertex, Vertex};
use crate::shader::{ClipVertex, Flat, Fragment, Shader, Varyings};

/// A shading function: the linear RGB colour of a surface point, before clamping.
///
/// It is generic over [`Real`] so that one body serves a single point (per vertex or per
/// triangle) and eight pixels at once, with identical results lane by lane.
pub trait Surface: Sync {
    /// The colour at `position` with unit `normal`, both in the shading space.
    fn shade<R: Real>(&self, position: V3<R>, normal: V3<R>) -> V3<R>;

    /// [`Surface::shade`] for one point, as `glam` vectors.
    fn shade_one(&self, position: Vec3, normal: Vec3) -> Vec3 {
        self.shade(V3::from(position), V3::from(normal)).into()
    }
}

/// The matrices that take object space to clip space and to the shading space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spaces {
    /// Object → clip space: projection · view · model.
    pub clip: Mat4,
    /// Object → shading space, for positions.
    pub shading: Mat4,
    /// Object → shading space, for normals: the inverse-transpose of `shading`'s 3 × 3 part.
    pub normal: Mat3,
}

impl Spaces {
    fn clip_position(&self, p: Vec3) -> glam::Vec4 {
        self.clip * p.extend(1.0)
    }

    fn shading_position(&self, p: Vec3) -> Vec3 {
        (self.shading * p.extend(1.0)).truncate()
    }
}

/// A point on a surface in shading space: the varyings of Phong shading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Position in shading space.
    pub position: Vec3,
    /// Normal in shading space (not normalised: interpolation shortens it).
    pub normal: Vec3,
}

impl Varyings for SurfacePoint {
    #[inline]
    fn lerp(a: Self, b: Self, t: f32) -> Self {
        Self { position: Vec3::lerp(a.position, b.position, t), normal: Vec3::lerp(a.normal, b.normal, t) }
    }
    #[inline]
    fn interpolate(v: &[Self; 3], w: [f32; 3]) -> Self {
        Self {
            position: Vec3::interpolate(&[v[0].position, v[1].position, v[2].position], w),
            normal: Vec3::interpolate(&[v[0].normal, v[1].normal, v[2].normal], w),
        }
    }
}

fn clamp01(c: Vec3) -> Vec3 {
    c.clamp(Vec3::ZERO, Vec3::ONE)
}

/// Phong shading: the surface evaluated per pixel.
#[derive(Clone, Debug)]
pub struct PerPixel<S> {
    /// The transforms.
    pub spaces: Spaces,
    /// What to evaluate.
    pub surface: S,
}

impl<S: Surface> Shader for PerPixel<S> {
    type Vertex = Vertex;
    type Varyings = SurfacePoint;
    const DISCARDS: bool = false;
    // The clip position is `spaces.clip · position`.
    const POSITION_ONLY: bool = true;
    const READS_DEPTH: bool = false;

    fn vertex(&self, v: &Vertex) -> ClipVertex<SurfacePoint> {
        ClipVertex {
            position: self.spaces.clip_position(v.position),
            varyings: SurfacePoint {
                position: self.spaces.shading_position(v.position),
                normal: self.spaces.normal * v.normal,
            },
        }
    }

    fn fragment(&self, f: &Fragment<SurfacePoint>) -> Option<Vec3> {
        let p = f.varyings;
        let normal = V3::from(p.normal).normalize();
        Some(self.surface.shade(V3::from(p.position), normal).saturate().into())
    }

    /// Eight or sixteen pixels at a time, in the best [`Lanes`] the CPU has; the same bits
    /// as [`PerPixel::fragment`] per pixel.
    fn fragments(&self, fragments: &[Fragment<SurfacePoint>], colors: &mut [Vec3]) {
        real::dispatch(PixelBatch { surface: &self.surface, fragments, colors });
    }
}

/// [`PerPixel::fragments`] in some lanes.
struct PixelBatch<'a, S> {
    surface: &'a S,
    fragments: &'a [Fragment<SurfacePoint>],
    colors: &'a mut [Vec3],
}

impl<S: Surface> LaneKernel for PixelBatch<'_, S> {
    type Output = ();

    #[inline(always)]
    fn run<L: Lanes>(self) {
        let (mut full, mut out) = (self.fragments.chunks_exact(L::WIDTH), self.colors.chunks_exact_mut(L::WIDTH));
        for (batch, out) in (&mut full).zip(&mut out) {
            let (p, n) = V3::<L>::gather_pairs(batch, |f| {
                let (p, n) = (f.varyings.position, f.varyings.normal);
                [p.x, p.y, p.z, n.x, n.y, n.z]
            });
            shade_pixels(self.surface, p, n).scatter_lanes(out);
        }
        let (rest, rest_out) = (full.remainder(), out.into_remainder());
        if !rest.is_empty() {
            let (p, n) = (V3::<L>::gather(rest, |f| f.varyings.position), V3::gather(rest, |f| f.varyings.normal));
            shade_pixels(self.surface, p, n).scatter(rest_out);
        }
    }
}

/// The colours of `surface` at the points `p` with normals `n` (not unit length), clamped.
/// A function rather than a closure, so that it is always inlined (a closure called twice
/// was not, and so was compiled for SSE2).
#[inline(always)]
fn shade_pixels<L: Lanes, S: Surface>(surface: &S, p: V3<L>, n: V3<L>) -> V3<L> {
    surface.shade(p, n.normalize()).saturate()
}

/// Gouraud shading: the surface evaluated per vertex, the colour interpolated.
#[derive(Clone, Debug)]
pub struct PerVertex<S> {
    /// The transforms.
    pub spaces: Spaces,
    /// What to evaluate.
    pub surface: S,
}

impl<S: Surface> Shader for PerVertex<S> {
    type Vertex = Vertex;
    type Varyings = Vec3;
    const DISCARDS: bool = false;
    // The clip position is `spaces.clip · position`.
    const POSITION_ONLY: bool = true;
    const READS_DEPTH: bool = false;

    fn vertex(&self, v: &Vertex) -> ClipVertex<Vec3> {
        let normal = V3::from(self.spaces.normal * v.normal).normalize();
        let position = V3::from(self.spaces.shading_position(v.position));
        let color = self.surface.shade(position, normal).saturate().into();
        ClipVertex { position: self.spaces.clip_position(v.position), varyings: color }
    }

    fn fragment(&self, f: &Fragment<Vec3>) -> Option<Vec3> {
        Some(clamp01(f.varyings))
    }
}

/// Flat shading: the surface evaluated once per triangle, at its centroid.
#[derive(Clone, Debug)]
pub struct PerTriangle<S> {
    /// The transforms.
    pub spaces: Spaces,
    /// What to evaluate.
    pub surface: S,
}

impl<S: Surface> Shader for PerTriangle<S> {
    type Vertex = FlatVertex;
    type Varyings = Flat<Vec3>;
    const DISCARDS: bool = false;
    // The clip position is `spaces.clip · position`.
    const POSITION_ONLY: bool = true;
    const READS_DEPTH: bool = false;

    /// The three vertices of a triangle carry the same centroid and face normal, so they
    /// compute the same colour; `Flat` hands it to every fragment unchanged.
    fn vertex(&self, v: &FlatVertex) -> ClipVertex<Flat<Vec3>> {
        let normal = V3::from(self.spaces.normal * v.normal).normalize();
        let centroid = V3::from(self.spaces.shading_position(v.centroid));
        let color = self.surface.shade(centroid, normal).saturate().into();
        ClipVertex { position: self.spaces.clip_position(v.position), varyings: Flat(color) }
    }

    fn fragment(&self, f: &Fragment<Flat<Vec3>>) -> Option<Vec3> {
        Some(f.varyings.0)
    }
}
