//! What the two AVX2 lane modules (`shading::real::lanes::avx2`, `raster::lanes::avx2`)
//! share: the CPU check their dispatch asks, and the macros that wrap their intrinsics.
//!
//! Each module keeps its lane types private and makes them only inside its own
//! `#[target_feature(enable = "avx2")]` function, run after [`available`]: that is what makes
//! the `unsafe` in [`avx2!`] sound where it expands (only those modules allow `unsafe_code`).

/// Whether the CPU has AVX2 (a load of a flag the standard library sets at its first check).
pub(crate) fn available() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

/// Runs an AVX2 intrinsic on a module's lane values.
macro_rules! avx2 {
    ($e:expr) => {
        // SAFETY: a lane value exists only within its module's `with_avx2` (the lane types
        // are private to it, and nothing there returns one out of it), which runs only on a
        // CPU with AVX2 (`crate::avx2::available`).
        unsafe { $e }
    };
}

/// `impl $trait for $lanes` by the intrinsic of the lanewise operation.
macro_rules! binary {
    ($lanes:ident, $trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for $lanes {
            type Output = Self;
            #[inline(always)]
            fn $method(self, o: Self) -> Self {
                Self(avx2!($intrinsic(self.0, o.0)))
            }
        }
    };
}

pub(crate) use {avx2, binary};
