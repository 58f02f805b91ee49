//! Three-vectors of [`Real`]s, and the moves of a batch of them in and out of [`Lanes`].

use std::ops::{Add, Mul, Sub};

use wide::f32x4;

use super::{Lanes, MAX_LANES, MAX_QUADS, Real};

/// A 3-vector of [`Real`]s: one point or direction, or a lane's worth of them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct V3<R> {
    /// x component(s).
    pub x: R,
    /// y component(s).
    pub y: R,
    /// z component(s).
    pub z: R,
}

impl<R: Real> V3<R> {
    /// `v` in every lane.
    #[inline(always)]
    #[must_use]
    pub fn splat(v: glam::Vec3) -> Self {
        Self { x: R::splat(v.x), y: R::splat(v.y), z: R::splat(v.z) }
    }

    /// The dot product.
    #[inline(always)]
    #[must_use]
    pub fn dot(self, o: Self) -> R {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Scaled to unit length, as `glam`'s `normalize` (times the reciprocal of the length).
    #[inline(always)]
    #[must_use]
    pub fn normalize(self) -> Self {
        self.scale(R::splat(1.0) / self.dot(self).sqrt())
    }

    /// Every component times `s`.
    #[inline(always)]
    #[must_use]
    pub fn scale(self, s: R) -> Self {
        Self { x: self.x * s, y: self.y * s, z: self.z * s }
    }

    /// Every component clamped to [0, 1].
    #[inline(always)]
    #[must_use]
    pub fn saturate(self) -> Self {
        Self { x: self.x.clamp(0.0, 1.0), y: self.y.clamp(0.0, 1.0), z: self.z.clamp(0.0, 1.0) }
    }
}

impl<R: Real> Add for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl<R: Real> Sub for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

/// Component-wise product (colour times colour), as `glam`'s `Vec3 * Vec3`.
impl<R: Real> Mul for V3<R> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self { x: self.x * o.x, y: self.y * o.y, z: self.z * o.z }
    }
}

impl From<glam::Vec3> for V3<f32> {
    fn from(v: glam::Vec3) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

impl From<V3<f32>> for glam::Vec3 {
    fn from(v: V3<f32>) -> Self {
        glam::Vec3::new(v.x, v.y, v.z)
    }
}

impl<L: Lanes> V3<L> {
    /// The vectors `f(item)` of up to [`Lanes::WIDTH`] items into lanes (missing ones are
    /// zero), read straight from the items.
    #[inline(always)]
    #[must_use]
    pub fn gather<T>(items: &[T], f: impl Fn(&T) -> glam::Vec3) -> Self {
        let mut lanes = [[0.0; MAX_LANES]; 3];
        for (i, item) in items.iter().take(L::WIDTH).enumerate() {
            let v = f(item);
            (lanes[0][i], lanes[1][i], lanes[2][i]) = (v.x, v.y, v.z);
        }
        Self { x: L::load(&lanes[0]), y: L::load(&lanes[1]), z: L::load(&lanes[2]) }
    }

    /// Two vectors of each of a full batch of items ([`Lanes::WIDTH`] of them), `f(item)` =
    /// the six floats of both: read four items at a time and transposed in registers, with
    /// no test per lane.
    #[inline(always)]
    #[must_use]
    pub fn gather_pairs<T>(items: &[T], f: impl Fn(&T) -> [f32; 6]) -> (Self, Self) {
        debug_assert_eq!(items.len(), L::WIDTH, "a full batch");
        // Written out quad by quad, not as a loop: a loop was kept, its quads stored and
        // read back as whole registers (a stall each: stores cannot forward to a wider load).
        let quad =
            |q: usize| if 4 * q < L::WIDTH { transpose_pairs(&items[4 * q..4 * q + 4], &f) } else { [f32x4::ZERO; 6] };
        let (a, b, c, d) = (quad(0), quad(1), quad(2), quad(3));
        let lanes = |k: usize| L::from_quads([a[k], b[k], c[k], d[k]]);
        (V3 { x: lanes(0), y: lanes(1), z: lanes(2) }, V3 { x: lanes(3), y: lanes(4), z: lanes(5) })
    }

    /// The first `out.len()` lanes (at most [`Lanes::WIDTH`]) as vectors.
    #[inline(always)]
    pub fn scatter(&self, out: &mut [glam::Vec3]) {
        let mut lanes = [[0.0; MAX_LANES]; 3];
        for (lane, v) in lanes.iter_mut().zip([self.x, self.y, self.z]) {
            v.store(lane);
        }
        for (i, c) in out.iter_mut().take(L::WIDTH).enumerate() {
            *c = glam::Vec3::new(lanes[0][i], lanes[1][i], lanes[2][i]);
        }
    }

    /// All the lanes as vectors, into `out` ([`Lanes::WIDTH`] of them): transposed four
    /// lanes at a time in registers.
    #[inline(always)]
    pub fn scatter_lanes(&self, out: &mut [glam::Vec3]) {
        debug_assert_eq!(out.len(), L::WIDTH, "a full batch");
        let (x, y, z) = (self.x.to_quads(), self.y.to_quads(), self.z.to_quads());
        // Quad by quad, as in `gather_pairs`.
        let mut quad = |q: usize| {
            if 4 * q < L::WIDTH {
                let rows = f32x4::transpose([x[q], y[q], z[q], f32x4::ZERO]);
                let out = &mut out[4 * q..4 * q + 4];
                out.iter_mut().zip(rows).for_each(|(o, r)| *o = glam::Vec3::from_slice(&r.to_array()[..3]));
            }
        };
        quad(0);
        quad(1);
        quad(2);
        quad(3);
    }
}

// `gather_pairs` and `scatter_lanes` write out four quads, the widest lanes' number.
const _: () = assert!(MAX_QUADS == 4, "four quads written out");

/// The six floats `f(item)` of four items as six columns of four: the first four of each
/// item and the last two (with two zeros) transposed, straight from the registers they are
/// read into.
#[inline(always)]
fn transpose_pairs<T>(items: &[T], f: &impl Fn(&T) -> [f32; 6]) -> [f32x4; 6] {
    let rows = [f(&items[0]), f(&items[1]), f(&items[2]), f(&items[3])];
    let [x, y, z, u] = f32x4::transpose(rows.map(|r| f32x4::from([r[0], r[1], r[2], r[3]])));
    let [v, w, _, _] = f32x4::transpose(rows.map(|r| f32x4::from([r[4], r[5], 0.0, 0.0])));
    [x, y, z, u, v, w]
}
