//! Texture-mapped shading, per pixel: a [`TexturedSurface`] sees the interpolated texture
//! coordinate, its screen-space derivatives (for the mip level) and the tangent frame.
//!
//! Texture fetches are scalar (a gather, which eight SIMD lanes cannot do faster than eight
//! scalar loads); the lighting after them runs a batch of pixels at a time ([`lit_many`]), in
//! the best [`Lanes`] the CPU has.

use super::real::{self, LaneKernel, Lanes, MAX_LANES, V3};
use super::{BlinnPhong, Spaces, clamp01};
use crate::mesh::TexturedVertex;
use crate::shader::{ClipVertex, Fragment, Shader, Varyings};
use glam::{Mat3, Vec2, Vec3, Vec4};

/// A point of a texture-mapped surface in shading space: the varyings of [`Textured`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexturedPoint {
    /// Position in shading space.
    pub position: Vec3,
    /// Normal in shading space (unit length when a surface sees it).
    pub normal: Vec3,
    /// Texture coordinate.
    pub uv: Vec2,
    /// Tangent in shading space, handedness in `w` (see [`TexturedVertex::tangent`]).
    pub tangent: Vec4,
    /// `∂uv/∂x` per pixel and `∂uv/∂y` per row, exact for the triangle's plane.
    pub duv: [Vec2; 2],
}

impl Varyings for TexturedPoint {
    #[inline]
    fn lerp(a: Self, b: Self, t: f32) -> Self {
        Self {
            position: a.position.lerp(b.position, t),
            normal: a.normal.lerp(b.normal, t),
            uv: a.uv.lerp(b.uv, t),
            tangent: a.tangent.lerp(b.tangent, t),
            duv: a.duv,
        }
    }

    #[inline]
    fn interpolate(v: &[Self; 3], w: [f32; 3]) -> Self {
        Self {
            position: v[0].position * w[0] + v[1].position * w[1] + v[2].position * w[2],
            normal: v[0].normal * w[0] + v[1].normal * w[1] + v[2].normal * w[2],
            uv: v[0].uv * w[0] + v[1].uv * w[1] + v[2].uv * w[2],
            tangent: v[0].tangent * w[0] + v[1].tangent * w[1] + v[2].tangent * w[2],
            duv: [Vec2::ZERO; 2],
        }
    }

    const DERIVATIVES: bool = true;

    #[inline]
    fn with_derivatives(self, v: &[Self; 3], dw: [[f32; 3]; 2]) -> Self {
        let duv = dw.map(|d| v[0].uv * d[0] + v[1].uv * d[1] + v[2].uv * d[2]);
        Self { duv, ..self }
    }
}

impl TexturedPoint {
    /// The tangent frame `[t b n]` of the interpolated tangent and normal (Gram-Schmidt
    /// again, since interpolation bends them apart); `n` must be unit length.
    #[must_use]
    pub fn tangent_frame(&self) -> Mat3 {
        let n = self.normal;
        let t = self.tangent.truncate();
        let t = (t - n * n.dot(t)).try_normalize().unwrap_or_else(|| n.any_orthonormal_vector());
        let handedness = if self.tangent.w < 0.0 { -1.0 } else { 1.0 };
        Mat3::from_cols(t, n.cross(t) * handedness, n)
    }
}

/// A shading function of a texture-mapped point.
pub trait TexturedSurface: Sync {
    /// The linear RGB colour at `point` (unit normal), before clamping.
    fn shade(&self, point: &TexturedPoint) -> Vec3;

    /// [`TexturedSurface::shade`] for many points: `colors[i]` for `points[i]`. An override
    /// (fetch texels one by one, light a batch at a time) must give the same bits.
    fn shade_many(&self, points: &[TexturedPoint], colors: &mut [Vec3]) {
        points.iter().zip(colors).for_each(|(p, c)| *c = self.shade(p));
    }
}

/// Blinn-Phong for many points at once, a batch of lanes at a time: `colors[i]` is
/// `lighting.shade_with_kd` of `inputs(points[i])` = (position, unit normal, kd), with the
/// bits of the scalar call.
pub(super) fn lit_many(
    lighting: &BlinnPhong,
    points: &[TexturedPoint],
    inputs: impl Fn(&TexturedPoint) -> (Vec3, Vec3, Vec3),
    colors: &mut [Vec3],
) {
    for (batch, out) in points.chunks(MAX_LANES).zip(colors.chunks_mut(MAX_LANES)) {
        let mut columns = [[Vec3::ZERO; MAX_LANES]; 3];
        for (i, p) in batch.iter().enumerate() {
            (columns[0][i], columns[1][i], columns[2][i]) = inputs(p);
        }
        real::dispatch(LitBatch { lighting, inputs: &columns, out });
    }
}

/// One batch of [`lit_many`] in some lanes: the positions, normals and kds in, colours out.
struct LitBatch<'a> {
    lighting: &'a BlinnPhong,
    inputs: &'a [[Vec3; MAX_LANES]; 3],
    out: &'a mut [Vec3],
}

impl LaneKernel for LitBatch<'_> {
    type Output = ();

    #[inline(always)]
    fn run<L: Lanes>(self) {
        for (k, out) in self.out.chunks_mut(L::WIDTH).enumerate() {
            let gather = |v: &[Vec3; MAX_LANES]| V3::<L>::gather(&v[k * L::WIDTH..], |&v| v);
            let [p, n, kd] = self.inputs;
            let (p, n, kd) = (gather(p), gather(n), gather(kd));
            self.lighting.shade_with_kd(p, n, kd).scatter(out);
        }
    }
}

/// [`lit_many`] for one point.
pub(super) fn lit_one(lighting: &BlinnPhong, (position, normal, kd): (Vec3, Vec3, Vec3)) -> Vec3 {
    lighting.shade_with_kd(V3::from(position), V3::from(normal), V3::from(kd)).into()
}

/// Texture-mapped shading: position, normal, texture coordinate and tangent interpolated,
/// the surface evaluated for every fragment.
#[derive(Clone, Debug)]
pub struct Textured<S> {
    /// The transforms.
    pub spaces: Spaces,
    /// What to evaluate.
    pub surface: S,
}

impl<S: TexturedSurface> Shader for Textured<S> {
    type Vertex = TexturedVertex;
    type Varyings = TexturedPoint;
    const DISCARDS: bool = false;
    // The clip position is `spaces.clip · position`.
    const POSITION_ONLY: bool = true;
    const READS_DEPTH: bool = false;

    fn vertex(&self, v: &TexturedVertex) -> ClipVertex<TexturedPoint> {
        let linear = Mat3::from_mat4(self.spaces.shading);
        // A mirroring transform flips `n × t`, so the handedness flips with it.
        let handedness = if linear.determinant() < 0.0 { -v.tangent.w } else { v.tangent.w };
        ClipVertex {
            position: self.spaces.clip_position(v.position),
            varyings: TexturedPoint {
                position: self.spaces.shading_position(v.position),
                normal: self.spaces.normal * v.normal,
                uv: v.uv,
                tangent: (linear * v.tangent.truncate()).extend(handedness),
                duv: [Vec2::ZERO; 2],
            },
        }
    }

    fn fragment(&self, f: &Fragment<TexturedPoint>) -> Option<Vec3> {
        Some(clamp01(self.surface.shade(&surface_point(f))))
    }

    /// A batch of lanes at a time; the same bits as [`Textured::fragment`] per fragment.
    fn fragments(&self, fragments: &[Fragment<TexturedPoint>], colors: &mut [Vec3]) {
        let mut points = [surface_point(&fragments[0]); MAX_LANES];
        for (batch, out) in fragments.chunks(MAX_LANES).zip(colors.chunks_mut(MAX_LANES)) {
            batch.iter().zip(&mut points).for_each(|(f, p)| *p = surface_point(f));
            self.surface.shade_many(&points[..batch.len()], out);
            out.iter_mut().for_each(|c| *c = clamp01(*c));
        }
    }
}

/// What a surface sees of a fragment: its varyings with the normal made unit length.
#[inline]
fn surface_point(f: &Fragment<TexturedPoint>) -> TexturedPoint {
    TexturedPoint { normal: f.varyings.normal.normalize(), ..f.varyings }
}
