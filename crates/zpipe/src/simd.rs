//! What the x86 lane modules (`shading::real::lanes::{avx2, avx512}`, `raster::lanes::avx2`)
//! share: the CPU checks their dispatch asks, and the macros that wrap their intrinsics.
//!
//! Each module keeps its lane types private and makes them only inside its own
//! `#[target_feature(enable = ...)]` function, run after the check for that feature: that is
//! what makes the `unsafe` in [`intrinsic!`] sound where it expands (only those modules allow
//! `unsafe_code`).

/// Whether the CPU has AVX2 (a load of a flag the standard library sets at its first check).
pub(crate) fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

/// Whether the CPU has AVX-512 Foundation (with it, also AVX2), likewise.
pub(crate) fn has_avx512() -> bool {
    std::arch::is_x86_feature_detected!("avx512f") && has_avx2()
}

/// Runs an intrinsic of a module's target feature on the module's lane values.
macro_rules! intrinsic {
    ($e:expr) => {
        // SAFETY: a lane value exists only within its module's `#[target_feature]` function
        // (the lane types are private to it, and nothing there returns one out of it), which
        // runs only on a CPU with that feature (`crate::simd::has_avx2`, `has_avx512`).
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
                Self(intrinsic!($intrinsic(self.0, o.0)))
            }
        }
    };
}

pub(crate) use {binary, intrinsic};
