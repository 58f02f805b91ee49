//! The lane types a batch of [`LANES`] pixels is shaded in, and the choice between them at
//! run time.
//!
//! The default build targets the x86-64 baseline, SSE2, where [`f32x8`] is two 128-bit
//! registers. On a CPU with AVX2, [`dispatch`] runs a batch in one 256-bit register instead,
//! inside a function compiled for AVX2 (the kernel's code is inlined into it): half the
//! instructions for the same work. Both give the same bits lane by lane: they do the same
//! exactly rounded IEEE operations in the same order (Rust never fuses a multiply and an
//! add on its own), so an image does not depend on the CPU either.

use glam::Vec3;
use wide::bytemuck::cast;
use wide::{f32x4, f32x8};

use super::{LANES, Real, V3};

/// A [`Real`] of [`LANES`] values, with the moves of a batch in and out of it.
pub trait Lanes: Real {
    /// The lanes from an array.
    fn from_array(values: [f32; LANES]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f32; LANES];
    /// Two vectors of each of a full batch of items, `f(item)` = the six floats of both.
    #[inline(always)]
    fn gather_pairs<T>(items: &[T; LANES], f: impl Fn(&T) -> [f32; 6]) -> (V3<Self>, V3<Self>) {
        let rows = items.each_ref().map(f);
        let lane = |k: usize| Self::from_array(std::array::from_fn(|i| rows[i][k]));
        (V3 { x: lane(0), y: lane(1), z: lane(2) }, V3 { x: lane(3), y: lane(4), z: lane(5) })
    }
    /// All the lanes of `v` as vectors.
    #[inline(always)]
    fn scatter_lanes(v: &V3<Self>, out: &mut [Vec3; LANES]) {
        v.scatter(out);
    }
}

impl Lanes for f32x8 {
    #[inline(always)]
    fn from_array(values: [f32; LANES]) -> Self {
        f32x8::from(values)
    }
    #[inline(always)]
    fn to_array(self) -> [f32; LANES] {
        f32x8::to_array(self)
    }
    /// Read as two rows of four (the first four floats and the last four) and transposed
    /// four lanes at a time, with no test per lane.
    #[inline(always)]
    fn gather_pairs<T>(items: &[T; LANES], f: impl Fn(&T) -> [f32; 6]) -> (V3<Self>, V3<Self>) {
        let rows = items.each_ref().map(f);
        let half = |h: usize, from: usize| {
            f32x4::transpose(std::array::from_fn(|i| f32x4::from(std::array::from_fn(|k| rows[4 * h + i][from + k]))))
        };
        let ([a0, a1, a2, _], [b0, b1, b2, _]) = (half(0, 0), half(1, 0));
        let ([_, c0, c1, c2], [_, d0, d1, d2]) = (half(0, 2), half(1, 2));
        let join = |lo, hi| cast::<[f32x4; 2], f32x8>([lo, hi]);
        (
            V3 { x: join(a0, b0), y: join(a1, b1), z: join(a2, b2) },
            V3 { x: join(c0, d0), y: join(c1, d1), z: join(c2, d2) },
        )
    }
    /// Transposed four lanes at a time.
    #[inline(always)]
    fn scatter_lanes(v: &V3<Self>, out: &mut [Vec3; LANES]) {
        let [x, y, z] = [v.x, v.y, v.z].map(cast::<f32x8, [f32x4; 2]>);
        for (h, out) in out.chunks_exact_mut(4).enumerate() {
            let rows = f32x4::transpose([x[h], y[h], z[h], f32x4::ZERO]);
            out.iter_mut().zip(rows).for_each(|(o, r)| *o = Vec3::from_slice(&r.to_array()[..3]));
        }
    }
}

/// A computation on a batch, generic over its lane type, run by [`dispatch`].
pub trait LaneKernel {
    /// What it gives.
    type Output;
    /// Runs it in lanes `L`. Implementations are `#[inline(always)]`, so that the whole
    /// computation is compiled for the target features `dispatch` chose.
    fn run<L: Lanes>(self) -> Self::Output;
}

/// Runs `kernel` in the best lanes the CPU has: eight in one register compiled for AVX2
/// where it has AVX2, else [`f32x8`] (SSE2). The same bits either way.
#[inline(always)]
pub fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    return avx2::dispatch(kernel);
    #[cfg(not(target_arch = "x86_64"))]
    kernel.run::<f32x8>()
}

/// The name of the lanes [`dispatch`] runs kernels in on this CPU: "avx2" or "sse2" (on
/// x86-64), or "portable".
#[must_use]
pub fn dispatched_lanes() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    return if crate::avx2::available() { "avx2" } else { "sse2" };
    #[cfg(not(target_arch = "x86_64"))]
    "portable"
}

#[cfg(target_arch = "x86_64")]
mod avx2;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::real::{PowUniform, exp2, log2, pow};
    use crate::shading::{BlinnPhong, Light, Material};

    /// Every lane operation, the functions made of them and Blinn-Phong, on lanes `a` and
    /// `b`: the bits of each result.
    struct Everything {
        a: [f32; LANES],
        b: [f32; LANES],
    }

    impl LaneKernel for Everything {
        type Output = Vec<[u32; LANES]>;

        #[inline(always)]
        fn run<L: Lanes>(self) -> Self::Output {
            let (a, b) = (L::from_array(self.a), L::from_array(self.b));
            let positive = L::from_array(self.a.map(|x| x.abs().max(f32::MIN_POSITIVE)));
            let (mantissa, exponent) = positive.mantissa_exponent();
            let whole = L::from_array(self.a.map(|x| (x.round() % 127.0).max(-126.0)));
            let unit = L::from_array(self.a.map(|x| x.abs().fract()));
            let flag = |all: bool| L::splat(if all { 1.0 } else { 0.0 });
            let mut results = vec![
                a + b,
                a - b,
                a * b,
                a / b,
                a.sqrt(),
                Real::max(a, b),
                Real::min(a, b),
                a.select_lt(b, a + a, b * b),
                a.clamp(-1.0, 1.0),
                mantissa,
                exponent,
                L::exp2_integer(whole),
                log2(positive),
                exp2(a),
                pow(unit, L::splat(150.0)),
                PowUniform::new(150.0).of(unit),
                flag(a.all_lt(0.5)),
                flag(unit.all_lt(1.0)),
            ];
            let lighting = BlinnPhong {
                material: Material::default(),
                lights: Light::GAMES101.to_vec(),
                viewer: glam::Vec3::new(0.0, 0.0, 10.0),
                ambient: glam::Vec3::splat(10.0),
                ambient_per_light: true,
            };
            let (p, n) = (V3 { x: a, y: b, z: a * b }, V3 { x: b, y: a, z: unit }.normalize());
            let lit = lighting.shade_with_kd(p, n, V3 { x: unit, y: unit, z: unit });
            results.extend([lit.x, lit.y, lit.z]);
            let mut out = [Vec3::ZERO; LANES];
            let items: [[f32; 6]; LANES] = std::array::from_fn(|i| std::array::from_fn(|k| self.a[i] * k as f32));
            let (u, v) = V3::<L>::gather_pairs(&items, |&item| item);
            (u + v).scatter_lanes(&mut out);
            results.extend([0, 1, 2].map(|k| L::from_array(out.map(|o| o[k]))));
            results.into_iter().map(|r| r.to_array().map(f32::to_bits)).collect()
        }
    }

    /// Zeros of both signs, NaNs, infinities, subnormals, and numbers of every size.
    fn inputs() -> impl Iterator<Item = [f32; LANES]> {
        let special = [0.0, -0.0, f32::NAN, -f32::NAN, f32::INFINITY, -1e-40, f32::MIN_POSITIVE, 1.0];
        let mut state = 0x2545_f491_u32;
        let random = std::iter::repeat_with(move || {
            std::array::from_fn(|_| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                (state as f32 / u32::MAX as f32 - 0.5) * [1.0, 4.0, 300.0, 1e6][state as usize % 4]
            })
        });
        std::iter::once(special).chain(random.take(2000))
    }

    /// The lanes `dispatch` picks (AVX2 on a CPU that has it) give the bits of SSE2's
    /// `f32x8`, so the image does not depend on the CPU.
    #[test]
    fn dispatched_lanes_have_the_bits_of_sse2_lanes() {
        if dispatched_lanes() != "avx2" {
            eprintln!("this CPU runs SSE2 lanes only: the AVX2 ones are not tested here");
        }
        let all: Vec<_> = inputs().collect();
        for (a, b) in all.iter().zip(all.iter().rev()) {
            let (want, got) = (Everything { a: *a, b: *b }.run::<f32x8>(), dispatch(Everything { a: *a, b: *b }));
            for (k, (w, g)) in want.iter().zip(&got).enumerate() {
                assert_eq!(w, g, "result {k} of a = {a:?}, b = {b:?}");
            }
        }
    }
}
