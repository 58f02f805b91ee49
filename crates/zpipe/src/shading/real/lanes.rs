//! The lane types a batch of pixels is shaded in, and the choice between them at run time.
//!
//! The default build targets the x86-64 baseline, SSE2, where [`f32x8`] is two 128-bit
//! registers. On a CPU with AVX2, [`dispatch`] runs a batch in 256-bit registers instead, and
//! on one with AVX-512 in 512-bit registers of sixteen lanes, inside a function compiled for
//! that feature (the kernel's code is inlined into it): a half or a quarter of the
//! instructions for the same work. All give the same bits lane by lane: they do the same
//! exactly rounded IEEE operations in the same order (Rust never fuses a multiply and an
//! add on its own), so an image does not depend on the CPU either.

use wide::bytemuck::cast;
use wide::{f32x4, f32x8};

use super::{MAX_LANES, Real};

/// Groups of four lanes in the widest lane type.
pub const MAX_QUADS: usize = MAX_LANES / 4;

/// A [`Real`] of [`Lanes::WIDTH`] values, with the moves of a batch in and out of it.
pub trait Lanes: Real {
    /// How many lanes: a multiple of four that divides [`MAX_LANES`].
    const WIDTH: usize;
    /// The lanes from the first [`Lanes::WIDTH`] of `values`.
    fn load(values: &[f32; MAX_LANES]) -> Self;
    /// The lanes into the first [`Lanes::WIDTH`] of `out`.
    fn store(self, out: &mut [f32; MAX_LANES]);
    /// The lanes from groups of four, lanes `4q..4q + 4` from `quads[q]` (the first
    /// `WIDTH / 4`): registers joined, where [`Lanes::load`] would go through memory.
    fn from_quads(quads: [f32x4; MAX_QUADS]) -> Self;
    /// [`Lanes::from_quads`] backwards (the quads past the width are zero).
    fn to_quads(self) -> [f32x4; MAX_QUADS];
}

impl Lanes for f32x8 {
    const WIDTH: usize = 8;
    #[inline(always)]
    fn load(values: &[f32; MAX_LANES]) -> Self {
        f32x8::from(*values.first_chunk().expect("eight of sixteen"))
    }
    #[inline(always)]
    fn store(self, out: &mut [f32; MAX_LANES]) {
        *out.first_chunk_mut().expect("eight of sixteen") = self.to_array();
    }
    #[inline(always)]
    fn from_quads([a, b, ..]: [f32x4; MAX_QUADS]) -> Self {
        cast([a, b])
    }
    #[inline(always)]
    fn to_quads(self) -> [f32x4; MAX_QUADS] {
        let [a, b] = cast::<f32x8, [f32x4; 2]>(self);
        [a, b, f32x4::ZERO, f32x4::ZERO]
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

/// Runs `kernel` in the best lanes the CPU has: sixteen in one register compiled for
/// AVX-512 where it has AVX-512, else eight compiled for AVX2 where it has AVX2, else
/// [`f32x8`] (SSE2). The same bits either way.
#[inline(always)]
pub fn dispatch<K: LaneKernel>(kernel: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    return avx512::dispatch(kernel);
    #[cfg(not(target_arch = "x86_64"))]
    kernel.run::<f32x8>()
}

/// The name of the lanes [`dispatch`] runs kernels in on this CPU: "avx512", "avx2" or
/// "sse2" (on x86-64), or "portable".
#[must_use]
pub fn dispatched_lanes() -> &'static str {
    #[cfg(target_arch = "x86_64")]
    return if crate::simd::has_avx512() {
        "avx512"
    } else if crate::simd::has_avx2() {
        "avx2"
    } else {
        "sse2"
    };
    #[cfg(not(target_arch = "x86_64"))]
    "portable"
}

#[cfg(target_arch = "x86_64")]
mod avx2;
#[cfg(target_arch = "x86_64")]
mod avx512;

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::shading::real::{PowUniform, V3, exp2, log2, pow};
    use crate::shading::{BlinnPhong, Light, Material};

    /// Every lane operation, the functions made of them and Blinn-Phong, on lanes `a` and
    /// `b` (a batch of [`MAX_LANES`], in as many registers as the lanes need): the bits of
    /// each result.
    struct Everything {
        a: [f32; MAX_LANES],
        b: [f32; MAX_LANES],
    }

    impl LaneKernel for Everything {
        type Output = Vec<[u32; MAX_LANES]>;

        #[inline(always)]
        fn run<L: Lanes>(self) -> Self::Output {
            let mut bits = Vec::new();
            for first in (0..MAX_LANES).step_by(L::WIDTH) {
                let results = self.results::<L>(first);
                bits.resize(results.len(), [0; MAX_LANES]);
                for (bits, r) in bits.iter_mut().zip(results) {
                    let mut values = [0.0; MAX_LANES];
                    r.store(&mut values);
                    for (b, v) in bits[first..first + L::WIDTH].iter_mut().zip(values) {
                        *b = v.to_bits();
                    }
                }
            }
            bits
        }
    }

    impl Everything {
        /// The results for the lanes from `first` on.
        #[inline(always)]
        fn results<L: Lanes>(&self, first: usize) -> Vec<L> {
            let width = first..first + L::WIDTH;
            let lanes = |values: &[f32; MAX_LANES], f: fn(f32) -> f32| {
                let mut chunk = [0.0; MAX_LANES];
                chunk.iter_mut().zip(&values[width.clone()]).for_each(|(c, &v)| *c = f(v));
                L::load(&chunk)
            };
            let (a, b) = (lanes(&self.a, |x| x), lanes(&self.b, |x| x));
            let positive = lanes(&self.a, |x| x.abs().max(f32::MIN_POSITIVE));
            let (mantissa, exponent) = positive.mantissa_exponent();
            let whole = lanes(&self.a, |x| (x.round() % 127.0).max(-126.0));
            let unit = lanes(&self.a, |x| x.abs().fract());
            // Whether `all_lt` says what the lanes of this register say (1 if so).
            let all_lt_right = |v: L, f: fn(f32) -> f32, bound: f32| {
                let want = self.a[width.clone()].iter().all(|&x| f(x) < bound);
                L::splat(if v.all_lt(bound) == want { 1.0 } else { 0.0 })
            };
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
                all_lt_right(a, |x| x, 0.5),
                all_lt_right(unit, |x| x.abs().fract(), 1.0),
            ];
            let lighting = BlinnPhong {
                material: Material::default(),
                lights: Light::GAMES101.to_vec(),
                viewer: Vec3::new(0.0, 0.0, 10.0),
                ambient: Vec3::splat(10.0),
                ambient_per_light: true,
            };
            let (p, n) = (V3 { x: a, y: b, z: a * b }, V3 { x: b, y: a, z: unit }.normalize());
            let lit = lighting.shade_with_kd(p, n, V3 { x: unit, y: unit, z: unit });
            results.extend([lit.x, lit.y, lit.z]);
            let items: Vec<[f32; 6]> = self.a[width].iter().map(|&a| std::array::from_fn(|k| a * k as f32)).collect();
            let (u, v) = V3::<L>::gather_pairs(&items, |&item| item);
            let mut out = vec![Vec3::ZERO; L::WIDTH];
            (u + v).scatter_lanes(&mut out);
            let mut gathered = [[0.0; MAX_LANES]; 3];
            for (i, o) in out.iter().enumerate() {
                (gathered[0][i], gathered[1][i], gathered[2][i]) = (o.x, o.y, o.z);
            }
            results.extend(gathered.iter().map(L::load));
            results
        }
    }

    /// Zeros of both signs, NaNs, infinities, subnormals, and numbers of every size.
    fn inputs() -> impl Iterator<Item = [f32; MAX_LANES]> {
        let special = [0.0, -0.0, f32::NAN, -f32::NAN, f32::INFINITY, -1e-40, f32::MIN_POSITIVE, 1.0];
        let special = std::array::from_fn(|i| if i < special.len() { special[i] } else { -special[i % 8] });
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

    /// A batch into lanes and back: whether every float reached its lane (`gather_pairs`,
    /// read back with `store`) and its item again (`scatter_lanes`). The lane types share
    /// that code, so it is checked against the items, not against another lane type.
    struct RoundTrip;

    impl LaneKernel for RoundTrip {
        type Output = bool;

        #[inline(always)]
        fn run<L: Lanes>(self) -> bool {
            let items: Vec<[f32; 6]> = (0..L::WIDTH).map(|i| std::array::from_fn(|k| (10 * i + k) as f32)).collect();
            let (p, n) = V3::<L>::gather_pairs(&items, |&item| item);
            let mut lanes = [[0.0; MAX_LANES]; 6];
            for (lane, v) in lanes.iter_mut().zip([p.x, p.y, p.z, n.x, n.y, n.z]) {
                v.store(lane);
            }
            let gathered = items.iter().enumerate().all(|(i, item)| (0..6).all(|k| lanes[k][i] == item[k]));
            let (mut positions, mut normals) = (vec![Vec3::ZERO; L::WIDTH], vec![Vec3::ZERO; L::WIDTH]);
            p.scatter_lanes(&mut positions);
            n.scatter_lanes(&mut normals);
            let scattered = items
                .iter()
                .zip(positions.iter().zip(&normals))
                .all(|(item, (p, n))| (*p, *n) == (Vec3::from_slice(&item[..3]), Vec3::from_slice(&item[3..])));
            gathered && scattered
        }
    }

    #[test]
    #[cfg(target_arch = "x86_64")]
    fn a_batch_goes_into_every_lane_type_and_back_unchanged() {
        assert!(RoundTrip.run::<f32x8>(), "sse2");
        assert!(avx2::dispatch(RoundTrip), "avx2 (or sse2 without it)");
        assert!(avx512::dispatch(RoundTrip), "avx512 (or the next best without it)");
    }

    /// The bits of a lane, every NaN as one: an operation on two NaNs returns one of them,
    /// which one depending on the operand order the compiler picks for an operation that
    /// commutes, so that only the sign of a NaN may differ between lane types (and no pixel:
    /// the clamp to [0, 1] returns a bound for any NaN).
    fn any_nan(bits: u32) -> u32 {
        if f32::from_bits(bits).is_nan() { f32::NAN.to_bits() } else { bits }
    }

    /// The AVX-512 and AVX2 lanes (each where the CPU has it, else the next best) give the
    /// bits of SSE2's `f32x8`, so the image does not depend on the CPU.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn every_dispatched_lane_type_has_the_bits_of_sse2_lanes() {
        for (name, has) in [("avx512", crate::simd::has_avx512()), ("avx2", crate::simd::has_avx2())] {
            if !has {
                eprintln!("this CPU has no {name}: its lanes are not tested here");
            }
        }
        let all: Vec<_> = inputs().collect();
        for (a, b) in all.iter().zip(all.iter().rev()) {
            let want = Everything { a: *a, b: *b }.run::<f32x8>();
            let got = [avx512::dispatch(Everything { a: *a, b: *b }), avx2::dispatch(Everything { a: *a, b: *b })];
            for (lanes, got) in ["avx512", "avx2"].iter().zip(got) {
                for (k, (w, g)) in want.iter().zip(&got).enumerate() {
                    assert_eq!(w.map(any_nan), g.map(any_nan), "{lanes}: result {k} of a = {a:?}, b = {b:?}");
                }
            }
        }
    }
}
