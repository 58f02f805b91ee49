//! The programmable stages: a vertex shader and a fragment shader, as one trait.
//!
//! A shader is a plain struct whose fields are its uniforms. The pipeline is generic over it,
//! so every shader is monomorphised into its own rasterizer loop: no virtual calls per pixel.

use glam::{Vec2, Vec3, Vec4};

/// Values that the rasterizer interpolates across a triangle.
///
/// Interpolation is linear in clip space: the clipper calls [`Varyings::lerp`] on clip-space
/// vertices, and the fragment stage calls [`Varyings::interpolate`] with perspective-correct
/// weights, so a shader never sees screen-space (affine) interpolation.
pub trait Varyings: Copy + Send + Sync {
    /// The value at `a + (b − a) · t`.
    fn lerp(a: Self, b: Self, t: f32) -> Self;
    /// `v[0] · w[0] + v[1] · w[1] + v[2] · w[2]`, for weights that sum to one.
    fn interpolate(v: &[Self; 3], w: [f32; 3]) -> Self;

    /// Whether the fragment stage should call [`Varyings::with_derivatives`]. Texture
    /// coordinates say yes: their rate of change across the screen picks the mip level.
    const DERIVATIVES: bool = false;

    /// The interpolated value `self`, told its rate of change across the screen: `dw[0]` and
    /// `dw[1]` are the derivatives of the perspective-correct weights per pixel to the right
    /// and per row down, exact for the triangle's plane (so `Σ v[i] · dw[0][i]` is `∂v/∂x`).
    /// Only called when [`Varyings::DERIVATIVES`] is true; the default ignores it.
    #[inline]
    #[must_use]
    fn with_derivatives(self, _vertices: &[Self; 3], _dw: [[f32; 3]; 2]) -> Self {
        self
    }
}

/// Every `f32` vector type interpolates component-wise.
macro_rules! linear_varyings {
    ($($t:ty),*) => {$(
        impl Varyings for $t {
            #[inline]
            fn lerp(a: Self, b: Self, t: f32) -> Self {
                a + (b - a) * t
            }
            #[inline]
            fn interpolate(v: &[Self; 3], w: [f32; 3]) -> Self {
                v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
            }
        }
    )*};
}
linear_varyings!(f32, Vec2, Vec3, Vec4);

impl Varyings for () {
    #[inline]
    fn lerp((): Self, (): Self, _: f32) -> Self {}
    #[inline]
    fn interpolate(_: &[Self; 3], _: [f32; 3]) -> Self {}
}

impl<A: Varyings, B: Varyings> Varyings for (A, B) {
    #[inline]
    fn lerp(a: Self, b: Self, t: f32) -> Self {
        (A::lerp(a.0, b.0, t), B::lerp(a.1, b.1, t))
    }
    #[inline]
    fn interpolate(v: &[Self; 3], w: [f32; 3]) -> Self {
        (A::interpolate(&[v[0].0, v[1].0, v[2].0], w), B::interpolate(&[v[0].1, v[1].1, v[2].1], w))
    }
    const DERIVATIVES: bool = A::DERIVATIVES || B::DERIVATIVES;
    #[inline]
    fn with_derivatives(self, v: &[Self; 3], dw: [[f32; 3]; 2]) -> Self {
        (self.0.with_derivatives(&[v[0].0, v[1].0, v[2].0], dw), self.1.with_derivatives(&[v[0].1, v[1].1, v[2].1], dw))
    }
}

/// A value that is not interpolated (GLSL `flat`): every fragment of a triangle gets the value
/// of its first vertex, exactly, and so do vertices the clipper creates.
///
/// Flat shading gives the three vertices of a triangle the same value, so which vertex is
/// "first" never shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flat<T>(pub T);

impl<T: Copy + Send + Sync> Varyings for Flat<T> {
    #[inline]
    fn lerp(a: Self, _: Self, _: f32) -> Self {
        a
    }
    #[inline]
    fn interpolate(v: &[Self; 3], _: [f32; 3]) -> Self {
        v[0]
    }
}

/// A vertex after vertex processing: its clip-space position and its varyings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex<V> {
    /// Homogeneous clip-space position (before the perspective divide).
    pub position: Vec4,
    /// The values to interpolate.
    pub varyings: V,
}

/// What the fragment shader sees of one covered pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fragment<V> {
    /// Pixel column, 0 at the left.
    pub x: u32,
    /// Pixel row, 0 at the top.
    pub y: u32,
    /// Window depth in [0, 1], interpolated linearly in screen space; `NaN` for a shader
    /// that says it does not read it ([`Shader::READS_DEPTH`]).
    pub depth: f32,
    /// Whether the triangle is counter-clockwise in window space.
    pub front_facing: bool,
    /// The samples of the pixel the fragment colours, bit `s` for sample `s` (GLSL's
    /// `gl_SampleMaskIn` after the depth test): 1 without multisampling; with MSAA the
    /// pixel's samples that the triangle covers and that pass the depth test, for which the
    /// shader runs once; with SSAA the one sample it runs for.
    pub coverage: u32,
    /// Perspective-correct interpolated varyings.
    pub varyings: V,
}

/// The programmable stages of the pipeline. Uniforms are the implementing struct's fields.
pub trait Shader: Sync {
    /// One element of the vertex buffer.
    type Vertex: Sync;
    /// The values passed from the vertex shader to the fragment shader.
    type Varyings: Varyings;

    /// Vertex processing: the clip-space position and varyings of one vertex.
    fn vertex(&self, vertex: &Self::Vertex) -> ClipVertex<Self::Varyings>;

    /// Whether [`Shader::fragment`] may return `None`. A shader that never discards should say
    /// `false`: the pipeline then resolves visibility first and shades every pixel once, in
    /// batches, instead of shading every fragment that passes the depth test. (A shader that
    /// says `false` and still returns `None` leaves the pixel at the clear colour.)
    const DISCARDS: bool = true;

    /// Whether the clip-space position [`Shader::vertex`] returns depends on nothing but the
    /// vertex's position, so that vertices a buffer says share a position
    /// ([`crate::VertexBuffer::with_shared_positions`]) are projected once for all of them.
    const POSITION_ONLY: bool = false;

    /// Whether [`Shader::fragment`] reads [`Fragment::depth`]. A shader that does not should
    /// say `false`: its fragments then skip interpolating depth (two products, two sums and
    /// a clamp per pixel) and carry `NaN` instead. The depth test never uses this value.
    const READS_DEPTH: bool = true;

    /// Fragment processing: the linear RGB colour of one fragment, or `None` to discard it
    /// (no colour and no depth are written).
    fn fragment(&self, fragment: &Fragment<Self::Varyings>) -> Option<Vec3>;

    /// Fragment processing for many fragments at once: `colors[i]` for `fragments[i]`. The
    /// pipeline passes batches of up to [`crate::shading::real::MAX_LANES`]; a shader can override
    /// this with SIMD code that gives the same results as [`Shader::fragment`]. A discarded
    /// fragment leaves its colour as it was.
    fn fragments(&self, fragments: &[Fragment<Self::Varyings>], colors: &mut [Vec3]) {
        for (fragment, color) in fragments.iter().zip(colors) {
            if let Some(c) = self.fragment(fragment) {
                *color = c;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tuples_interpolate_each_member() {
        let v = [(1.0_f32, Vec2::ZERO), (0.0, Vec2::X), (0.0, Vec2::Y)];
        let (a, b) = <(f32, Vec2)>::interpolate(&v, [0.5, 0.25, 0.25]);
        assert_eq!(a, 0.5);
        assert_eq!(b, Vec2::new(0.25, 0.25));
        assert_eq!(<(f32, Vec2)>::lerp(v[0], v[1], 0.5), (0.5, Vec2::new(0.5, 0.0)));
    }

    #[test]
    fn flat_values_are_never_blended() {
        let v = [Flat(0.3_f32), Flat(0.7), Flat(0.9)];
        assert_eq!(Flat::interpolate(&v, [0.2, 0.3, 0.5]), Flat(0.3));
        assert_eq!(Flat::lerp(v[1], v[2], 0.5), Flat(0.7));
    }
}
