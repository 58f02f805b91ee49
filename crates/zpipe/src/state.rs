//! Fixed-function state: plain `Copy` data with named presets.

/// Which triangles face-culling removes. Front faces are counter-clockwise in window space
/// (y up), the OpenGL default; in an image with row 0 at the top they appear clockwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CullMode {
    /// Draw every triangle.
    #[default]
    None,
    /// Remove triangles seen from behind.
    Back,
    /// Remove triangles seen from the front.
    Front,
}

impl CullMode {
    /// Whether a triangle with the given facing survives culling.
    #[inline]
    #[must_use]
    pub fn keeps(self, front_facing: bool) -> bool {
        match self {
            CullMode::None => true,
            CullMode::Back => front_facing,
            CullMode::Front => !front_facing,
        }
    }
}

/// Which fragments the depth test keeps, by their depth against the stored one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DepthTest {
    /// Every fragment (no test).
    Always,
    /// A fragment nearer than the stored depth (`LESS`).
    Less,
    /// A fragment exactly at the stored depth (`EQUAL`): a second pass over the triangles of
    /// a first one draws exactly on the surface the first left visible (the wireframe
    /// overlay). Passes with this test are shaded forward ([`crate::draw`]).
    Equal,
}

/// How a fragment's depth meets the depth buffer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DepthMode {
    /// Which fragments are kept.
    pub test: DepthTest,
    /// Store the depth of every fragment that is kept.
    pub write: bool,
}

impl DepthMode {
    /// The z-buffer: test `LESS`, write depth. On equal depth the earlier fragment stays.
    pub const LESS_WRITE: Self = Self { test: DepthTest::Less, write: true };
    /// No depth test and no depth writes: later fragments overwrite earlier ones.
    pub const OFF: Self = Self { test: DepthTest::Always, write: false };
    /// No depth test, depth written: the painter's algorithm that leaves each sample the
    /// depth of the fragment it shows, for a pass that tests `EQUAL` after it.
    pub const ALWAYS_WRITE: Self = Self { test: DepthTest::Always, write: true };
    /// Test `EQUAL`, write nothing: draw only where an earlier pass left this very surface.
    pub const EQUAL: Self = Self { test: DepthTest::Equal, write: false };

    /// The depth test: whether a fragment at `depth` is kept over `stored` (NaN never is,
    /// when there is a test).
    #[inline]
    #[must_use]
    pub fn passes(self, depth: f32, stored: f32) -> bool {
        match self.test {
            DepthTest::Always => true,
            DepthTest::Less => depth < stored,
            DepthTest::Equal => depth == stored,
        }
    }
}

/// How a pixel with several samples is shaded (with one sample both are the same).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Antialias {
    /// Multisampling: once per pixel for each triangle its samples show, at the pixel centre,
    /// the colour going to those samples.
    #[default]
    Msaa,
    /// Supersampling: every sample shaded at its own position. Slower; the reference MSAA is
    /// checked against (they agree wherever a triangle's colour is constant).
    Ssaa,
}

/// Everything fixed-function about a pass.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RasterState {
    /// Face culling.
    pub cull: CullMode,
    /// Depth test and write.
    pub depth: DepthMode,
    /// How multisampled pixels are shaded.
    pub antialias: Antialias,
}

impl RasterState {
    /// Visibility by z-buffer, nothing culled.
    pub const Z_BUFFER: Self = Self { cull: CullMode::None, depth: DepthMode::LESS_WRITE, antialias: Antialias::Msaa };
    /// Visibility by drawing order (the painter's algorithm), nothing culled.
    pub const PAINTER: Self = Self { cull: CullMode::None, depth: DepthMode::OFF, antialias: Antialias::Msaa };
    /// A pass over the triangles of an earlier one that drew where it left them visible
    /// (the wireframe overlay): depth `EQUAL`, nothing culled. The earlier pass must write
    /// depth; the painter's does with [`DepthMode::ALWAYS_WRITE`].
    pub const OVERLAY: Self = Self { cull: CullMode::None, depth: DepthMode::EQUAL, antialias: Antialias::Msaa };

    /// The same state with another cull mode.
    #[must_use]
    pub const fn with_cull(self, cull: CullMode) -> Self {
        Self { cull, ..self }
    }

    /// The same state with another depth mode.
    #[must_use]
    pub const fn with_depth(self, depth: DepthMode) -> Self {
        Self { depth, ..self }
    }

    /// The same state with another way of shading multisampled pixels.
    #[must_use]
    pub const fn with_antialias(self, antialias: Antialias) -> Self {
        Self { antialias, ..self }
    }
}

/// The values a pass writes into the framebuffer before its first triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clear {
    /// Linear RGB colour.
    pub color: glam::Vec3,
    /// Window depth, normally the far value 1.0.
    pub depth: f32,
}

impl Clear {
    /// Black, depth at the far plane.
    pub const BLACK: Self = Self { color: glam::Vec3::ZERO, depth: 1.0 };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_depth_test_keeps_what_it_says() {
        let cases = [(DepthMode::LESS_WRITE, [true, false, false]), (DepthMode::EQUAL, [false, true, false])];
        for (mode, [nearer, same, farther]) in cases {
            assert_eq!(
                [mode.passes(0.25, 0.5), mode.passes(0.5, 0.5), mode.passes(0.75, 0.5)],
                [nearer, same, farther]
            );
            assert!(!mode.passes(f32::NAN, 0.5) && !mode.passes(0.5, f32::NAN), "{mode:?}: NaN never passes");
        }
        assert!(DepthMode::ALWAYS_WRITE.passes(f32::NAN, 0.5) && DepthMode::OFF.passes(1.0, 0.0));
        // Equal means the same bits: the next float down is another depth.
        assert!(!DepthMode::EQUAL.passes(0.5f32.next_down(), 0.5));
    }
}
