//! The deferred shader's queue: fragments gathered into SIMD batches per draw, and where
//! their colours go.
//!
//! Fragments for whole pixels and for some samples of a pixel (MSAA edges) wait in batches
//! of their own, so that writing a batch's colours does not branch on which each is.

use glam::Vec3;

use crate::shader::{Fragment, Shader, Varyings};
use crate::shading::real::MAX_LANES;

/// Fragments on their way to the shader `shader(draw)`.
pub(super) struct Queue<V, D> {
    shader: D,
    /// The batches of the two [`Kind`]s, indexed by it.
    batches: [Option<Batch<V>>; 2],
    /// Fragments shaded so far.
    pub(super) shaded: u64,
}

impl<V: Varyings, D> Queue<V, D> {
    /// An empty queue to the shaders `shader(draw)`.
    pub(super) fn new(shader: D) -> Self {
        Self { shader, batches: [None, None], shaded: 0 }
    }

    /// The batch for fragments of `kind` of draw `draw`, shaded first if it holds another
    /// draw's, and the draws' shaders. Built (from the fragment `first` gives) only for the
    /// first fragment: a batch is several hundred bytes to copy.
    #[inline(always)]
    pub(super) fn batch<'t, S: Shader<Varyings = V> + 't, const N: usize>(
        &mut self,
        draw: u32,
        kind: Kind,
        first: impl FnOnce() -> Fragment<V>,
        colors: &mut Colors<'_, N>,
    ) -> (&mut Batch<V>, &D)
    where
        D: Fn(u32) -> &'t S,
    {
        let b = match &mut self.batches[kind as usize] {
            Some(b) => b,
            batch => {
                batch.insert(Batch { draw, fragments: [first(); MAX_LANES], targets: [(0, 0); MAX_LANES], len: 0 })
            }
        };
        if b.draw != draw {
            self.shaded += b.flush((self.shader)(b.draw), colors, kind);
            b.draw = draw;
        }
        (b, &self.shader)
    }

    /// Shades the queued fragments and writes their colours.
    pub(super) fn flush<'t, S: Shader<Varyings = V> + 't, const N: usize>(&mut self, colors: &mut Colors<'_, N>)
    where
        D: Fn(u32) -> &'t S,
    {
        for (b, kind) in self.batches.iter_mut().zip([Kind::Whole, Kind::Part]) {
            if let Some(b) = b.as_mut() {
                self.shaded += b.flush((self.shader)(b.draw), colors, kind);
            }
        }
    }
}

/// Fragments waiting to be shaded together: same draw, up to [`MAX_LANES`] of them, each with the
/// pixel it is for and the samples of that pixel it colours.
pub(super) struct Batch<V> {
    draw: u32,
    fragments: [Fragment<V>; MAX_LANES],
    targets: [Target; MAX_LANES],
    len: usize,
}

/// What a fragment's target is: a whole pixel or a single sample, or some samples of a pixel.
/// Also the index of the batch that collects such fragments.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(super) enum Kind {
    Whole = 0,
    Part = 1,
}

/// Where a fragment's colour goes: the pixel's offset in the tile and the mask of its
/// samples, or one sample's colour index and its bit (in `u32`s, so that a target is as small
/// as a `usize`).
pub(super) type Target = (u32, u32);

impl<V: Varyings> Batch<V> {
    /// Queues `fragment` for `target`, shading the batch with `shader(self.draw)` first when
    /// it is full; returns how many fragments that shaded.
    #[inline(always)]
    pub(super) fn push<'t, S: Shader<Varyings = V> + 't, const N: usize>(
        &mut self,
        (fragment, target): (Fragment<V>, Target),
        shader: &impl Fn(u32) -> &'t S,
        colors: &mut Colors<'_, N>,
        kind: Kind,
    ) -> u64 {
        let shaded = if self.len == MAX_LANES { self.flush(shader(self.draw), colors, kind) } else { 0 };
        (self.fragments[self.len], self.targets[self.len]) = (fragment, target);
        self.len += 1;
        shaded
    }

    /// Shades the queued fragments with `shader` and writes their colours; returns how many.
    /// Always inlined: with two kinds of batch (MSAA) the compiler made it a call, and the
    /// shader's batch entry another (4×, one thread: 4.93 → 4.90 ms).
    #[inline(always)]
    fn flush<S: Shader<Varyings = V>, const N: usize>(
        &mut self,
        shader: &S,
        colors: &mut Colors<'_, N>,
        kind: Kind,
    ) -> u64 {
        let mut shaded = [Vec3::ZERO; MAX_LANES];
        shader.fragments(&self.fragments[..self.len], &mut shaded[..self.len]);
        self.targets[..self.len].iter().zip(&shaded).for_each(|(&t, &c)| colors.write(t, c, kind));
        std::mem::take(&mut self.len) as u64
    }
}

/// Where the colours of a tile's fragments go: to pixels of `N` samples, or to single
/// samples when `N` is 1 (a known count, so that a part of a pixel is written without a
/// loop).
pub(super) struct Colors<'a, const N: usize> {
    pub(super) color: &'a mut [Vec3],
    /// Colours per sample plane.
    pub(super) plane: usize,
    /// Per pixel, whether its samples all have one colour, stored once (unused when `N` is 1).
    pub(super) uniform: &'a mut [bool],
}

impl<const N: usize> Colors<'_, N> {
    /// The mask of all samples of a pixel.
    pub(super) const ALL: u32 = (1 << N) - 1;

    /// Writes `c` to every sample of the pixels (or to the single samples) at `offsets`.
    pub(super) fn fill(&mut self, offsets: std::ops::Range<usize>, c: Vec3) {
        if N > 1 {
            self.uniform[offsets.clone()].fill(true);
        }
        self.color[offsets].fill(c);
    }

    /// Writes `c` to the samples in `mask` of the pixel at `offset` (or to the sample at
    /// `offset`), a target of `kind`.
    #[inline(always)]
    pub(super) fn write(&mut self, (offset, mask): Target, c: Vec3, kind: Kind) {
        let offset = offset as usize;
        if N == 1 {
            self.color[offset] = c;
            return;
        }
        if kind == Kind::Whole {
            debug_assert_eq!(mask, Self::ALL);
            (self.color[offset], self.uniform[offset]) = (c, true);
            return;
        }
        // Every sample slot is stored, those outside the mask into the slot of the lowest
        // sample in it (which gets `c` anyway): no branch per sample.
        self.uniform[offset] = false;
        let home = mask.trailing_zeros() as usize * self.plane + offset;
        for s in 0..N {
            self.color[if mask >> s & 1 == 1 { s * self.plane + offset } else { home }] = c;
        }
    }
}
