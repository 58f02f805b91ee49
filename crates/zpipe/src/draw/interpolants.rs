//! Where the fragment stage finds a visible triangle's interpolants: stored with its set-up
//! (a piece of a clipped polygon), or gathered from the shaded vertices of its mesh
//! triangle, and how to start those loads early.

use prefetch_index::prefetch_index;

use crate::fragment::Prefetch;
use crate::pass::Pass;
use crate::setup::{Interpolants, SetUp, Source, positive_order};
use crate::shader::Shader;
use crate::vertex::{self, Shaded, ShadedVertices};

/// Set-up triangles from which deferred shading prefetches the interpolants' sources,
/// indices and vertices rows ahead. A pass with fewer keeps them in cache anyway, and
/// scanning the rows ahead costs more than it saves: on the cow (5,789) it added 15 %
/// instructions; on the bunny (66,075) it saved 14 % of a one-thread frame, on Igea
/// (227,673) 11 %. Set between the two, not tuned further.
pub(super) const PREFETCH_MIN_TRIANGLES: usize = 16_384;

/// Where draw `draw`'s shaded vertices are, given what the vertex stage stored.
pub(super) fn shaded<'a, S: Shader>(
    pass: &Pass<'a, S>,
    stored: &'a [ShadedVertices<S::Varyings>],
    draw: u32,
) -> Shaded<'a, S> {
    let d = &pass.draws[draw as usize];
    let out = &stored[draw as usize];
    let stored = vertex::worth_storing(d.vertices.len(), d.triangles.len()).then_some(out);
    let shared = d.shared.map(|shared| (shared, &out.shared_screen[..]));
    Shaded { shader: d.shader, vertices: d.vertices, stored, shared }
}

/// The interpolants of set-up triangle `t`: stored with it, or gathered from the shaded
/// vertices of the mesh triangle it is.
pub(super) fn gather_interpolants<'a, S: Shader + 'a>(
    pass: &Pass<'_, S>,
    shaded: impl Fn(u32) -> Shaded<'a, S>,
    set_up: &SetUp<S::Varyings>,
    t: usize,
) -> Interpolants<S::Varyings> {
    match set_up.sources[t] {
        Source::Stored(i) => set_up.interpolants[i as usize],
        Source::Mesh { draw, triangle, front_facing } => {
            let vertices = shaded(draw);
            let indices = pass.draws[draw as usize].triangles[triangle as usize].map(|i| i as usize);
            let [a, b, c] = positive_order(indices, front_facing);
            let [a, b, c] = [vertices.interpolated(a), vertices.interpolated(b), vertices.interpolated(c)];
            Interpolants { inv_w: [a.0, b.0, c.0], varyings: [a.1, b.1, c.1], front_facing, draw }
        }
    }
}

/// Starts loading what [`gather_interpolants`] will read for set-up triangle `t`, one link
/// of its chain of dependent loads per `stage`: [`Prefetch::Source`] its source, then the
/// mesh triangle's indices (which need the source), then its vertices (which need the
/// indices). Reads only what an earlier stage loaded; a `t` out of range loads nothing.
pub(super) fn prefetch_interpolants<'a, S: Shader + 'a>(
    pass: &Pass<'_, S>,
    shaded: impl Fn(u32) -> Shaded<'a, S>,
    set_up: &SetUp<S::Varyings>,
    (t, stage): (usize, Prefetch),
) {
    if stage == Prefetch::Source {
        prefetch_index(&set_up.sources, t);
        return;
    }
    match set_up.sources.get(t) {
        Some(&Source::Stored(i)) => prefetch_index(&set_up.interpolants, i as usize),
        Some(&Source::Mesh { draw, triangle, .. }) => {
            let triangles = pass.draws[draw as usize].triangles;
            match stage {
                Prefetch::Indices => prefetch_index(triangles, triangle as usize),
                _ => {
                    let vertices = shaded(draw);
                    triangles[triangle as usize].into_iter().for_each(|i| vertices.prefetch(i as usize));
                }
            }
        }
        None => {}
    }
}
