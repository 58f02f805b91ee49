//! Three-vectors of [`Real`]s, and the moves of eight of them in and out of [`Lanes`].

use std::ops::{Add, Mul, Sub};

use super::{LANES, Lanes, Real};

/// A 3-vector of [`Real`]s: one point or direction, or eight of them.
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
    /// The vectors `f(item)` of up to eight items into one of eight lanes (missing ones are
    /// zero), read straight from the items.
    #[inline(always)]
    #[must_use]
    pub fn gather<T>(items: &[T], f: impl Fn(&T) -> glam::Vec3) -> Self {
        let mut lanes = [[0.0; LANES]; 3];
        for (i, item) in items.iter().take(LANES).enumerate() {
            let v = f(item);
            (lanes[0][i], lanes[1][i], lanes[2][i]) = (v.x, v.y, v.z);
        }
        let [x, y, z] = lanes.map(L::from_array);
        Self { x, y, z }
    }

    /// Two vectors of each of a full batch of items, `f(item)` = the six floats of both, into
    /// eight lanes each.
    #[inline(always)]
    #[must_use]
    pub fn gather_pairs<T>(items: &[T; LANES], f: impl Fn(&T) -> [f32; 6]) -> (Self, Self) {
        L::gather_pairs(items, f)
    }

    /// The first `out.len()` lanes (at most eight) as vectors.
    #[inline(always)]
    pub fn scatter(&self, out: &mut [glam::Vec3]) {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        for (i, c) in out.iter_mut().take(LANES).enumerate() {
            *c = glam::Vec3::new(x[i], y[i], z[i]);
        }
    }

    /// [`V3::scatter`] of all eight lanes.
    #[inline(always)]
    pub fn scatter_lanes(&self, out: &mut [glam::Vec3; LANES]) {
        L::scatter_lanes(self, out);
    }
}
