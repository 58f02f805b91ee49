//! The texture-mapped surfaces: colour from a texture (GAMES101 A3's `texture` shader), the
//! assignment's `bump` and `displacement` shaders with their height map, and tangent-space
//! normal mapping.
//!
//! A surface whose map is missing behaves as if the map were neutral: no texture keeps the
//! material's `kd`, no height map is a flat height, no normal map the interpolated normal.

use std::sync::Arc;

use glam::{Mat3, Vec2, Vec3};

use super::BlinnPhong;
use super::textured::{TexturedPoint, TexturedSurface, lit_many, lit_one};
use crate::texture::{Filter, Sampler, Texture};

/// GAMES101's bump scale `kh`.
pub const GAMES101_KH: f32 = 0.2;
/// GAMES101's bump and displacement scale `kn`.
pub const GAMES101_KN: f32 = 0.1;
/// GAMES101 reads a height as the length of the texel's RGB in 8-bit units
/// (`getColor(u, v).norm()`, each channel 0..255); texels here are 0..1.
pub const GAMES101_HEIGHT_SCALE: f32 = 255.0;

/// The textures an object's surface may use, and how they are sampled.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureMaps {
    /// Diffuse colour: `kd` for the `texture` and `normal-map` shaders.
    pub diffuse: Option<Arc<Texture>>,
    /// Height, for `bump` and `displacement`.
    pub height: Option<Arc<Texture>>,
    /// Tangent-space normals (RGB = (n + 1) / 2), for `normal-map`.
    pub normal: Option<Arc<Texture>>,
    /// How all of them are sampled.
    pub sampler: Sampler,
}

impl TextureMaps {
    /// Whether any texture is set (then the mesh needs texture coordinates).
    #[must_use]
    pub fn any(&self) -> bool {
        self.diffuse.is_some() || self.height.is_some() || self.normal.is_some()
    }
}

/// Blinn-Phong with `kd` from a texture (GAMES101 `texture_fragment_shader`).
#[derive(Clone, Debug)]
pub struct TextureColor {
    /// Lights and the material's other coefficients.
    pub lighting: BlinnPhong,
    /// The diffuse texture, or the material's `kd`.
    pub diffuse: Option<Arc<Texture>>,
    /// How it is sampled.
    pub sampler: Sampler,
}

/// The diffuse colour at `p`: the texture's, or `fallback`.
fn diffuse_at(texture: Option<&Texture>, sampler: Sampler, p: &TexturedPoint, fallback: Vec3) -> Vec3 {
    texture.map_or(fallback, |t| t.sample(sampler, p.uv, p.duv))
}

impl TextureColor {
    fn inputs(&self, p: &TexturedPoint) -> (Vec3, Vec3, Vec3) {
        (p.position, p.normal, diffuse_at(self.diffuse.as_deref(), self.sampler, p, self.lighting.material.kd))
    }
}

impl TexturedSurface for TextureColor {
    fn shade(&self, p: &TexturedPoint) -> Vec3 {
        lit_one(&self.lighting, self.inputs(p))
    }

    fn shade_many(&self, points: &[TexturedPoint], colors: &mut [Vec3]) {
        lit_many(&self.lighting, points, |p| self.inputs(p), colors);
    }
}

/// A height map read the GAMES101 way.
#[derive(Clone, Debug)]
pub struct HeightMap {
    /// The heights (the length of each texel's RGB), or a flat surface.
    pub texture: Option<Arc<Texture>>,
    /// How it is sampled. The finite differences step one texel of the full-size image, so
    /// the full-size image is always read: nearest, or bilinear for any other filter.
    pub sampler: Sampler,
}

impl HeightMap {
    /// `h(u, v) = |texel| · 255`.
    fn height(&self, t: &Texture, uv: Vec2) -> f32 {
        let filter = if self.sampler.filter == Filter::Nearest { Filter::Nearest } else { Filter::Bilinear };
        t.sample_level(0, self.sampler.wrap, uv, filter).length() * GAMES101_HEIGHT_SCALE
    }

    /// The assignment's perturbed normal and the height at `p`:
    /// `t = (x·y/√(x²+z²), √(x²+z²), z·y/√(x²+z²))`, `b = n × t`, `TBN = [t b n]`,
    /// `dU = kh·kn·(h(u+1/w, v) − h(u, v))`, `dV = kh·kn·(h(u, v+1/h) − h(u, v))`,
    /// `n' = normalize(TBN · (−dU, −dV, 1))`.
    fn perturb(&self, p: &TexturedPoint) -> (Vec3, f32) {
        let Some(t) = self.texture.as_deref() else { return (p.normal, 0.0) };
        let (u, v) = (p.uv.x, p.uv.y);
        let (w, h) = (t.width() as f32, t.height() as f32);
        let here = self.height(t, p.uv);
        let du = GAMES101_KH * GAMES101_KN * (self.height(t, Vec2::new(u + 1.0 / w, v)) - here);
        let dv = GAMES101_KH * GAMES101_KN * (self.height(t, Vec2::new(u, v + 1.0 / h)) - here);
        let n = (games101_tbn(p.normal) * Vec3::new(-du, -dv, 1.0)).normalize();
        (n, here)
    }
}

/// GAMES101's tangent frame, built from the normal alone. Where the normal is ±y the formula
/// divides by zero; there the tangent is taken as +x instead of NaN.
fn games101_tbn(n: Vec3) -> Mat3 {
    let r = (n.x * n.x + n.z * n.z).sqrt();
    let t = if r > 0.0 { Vec3::new(n.x * n.y / r, r, n.z * n.y / r) } else { Vec3::X };
    Mat3::from_cols(t, n.cross(t), n)
}

/// GAMES101 `bump_fragment_shader`: the bumped normal itself as the colour (negative
/// components clamp to black).
#[derive(Clone, Debug)]
pub struct Bump {
    /// The height map.
    pub height: HeightMap,
}

impl TexturedSurface for Bump {
    fn shade(&self, p: &TexturedPoint) -> Vec3 {
        self.height.perturb(p).0
    }
}

/// GAMES101 `displacement_fragment_shader`: the point moved by `kn · n · h(u, v)` along the
/// interpolated normal, then Blinn-Phong with the bumped normal.
#[derive(Clone, Debug)]
pub struct Displacement {
    /// The height map.
    pub height: HeightMap,
    /// Lights and material.
    pub lighting: BlinnPhong,
}

impl Displacement {
    fn inputs(&self, p: &TexturedPoint) -> (Vec3, Vec3, Vec3) {
        let (n, h) = self.height.perturb(p);
        (p.position + GAMES101_KN * p.normal * h, n, self.lighting.material.kd)
    }
}

impl TexturedSurface for Displacement {
    fn shade(&self, p: &TexturedPoint) -> Vec3 {
        lit_one(&self.lighting, self.inputs(p))
    }

    fn shade_many(&self, points: &[TexturedPoint], colors: &mut [Vec3]) {
        lit_many(&self.lighting, points, |p| self.inputs(p), colors);
    }
}

/// Tangent-space normal mapping: the normal from the map (`n = 2 · rgb − 1` in the frame
/// `[t b n]` of the per-vertex tangents), then Blinn-Phong with `kd` from the diffuse texture
/// if there is one.
#[derive(Clone, Debug)]
pub struct NormalMapped {
    /// Lights and material.
    pub lighting: BlinnPhong,
    /// The normal map, or the interpolated normal.
    pub normal: Option<Arc<Texture>>,
    /// The diffuse texture, or the material's `kd`.
    pub diffuse: Option<Arc<Texture>>,
    /// How both are sampled.
    pub sampler: Sampler,
}

impl NormalMapped {
    fn inputs(&self, p: &TexturedPoint) -> (Vec3, Vec3, Vec3) {
        let n = self.normal.as_deref().map_or(p.normal, |map| {
            let texel = map.sample(self.sampler, p.uv, p.duv) * 2.0 - Vec3::ONE;
            (p.tangent_frame() * texel).try_normalize().unwrap_or(p.normal)
        });
        (p.position, n, diffuse_at(self.diffuse.as_deref(), self.sampler, p, self.lighting.material.kd))
    }
}

impl TexturedSurface for NormalMapped {
    fn shade(&self, p: &TexturedPoint) -> Vec3 {
        lit_one(&self.lighting, self.inputs(p))
    }

    fn shade_many(&self, points: &[TexturedPoint], colors: &mut [Vec3]) {
        lit_many(&self.lighting, points, |p| self.inputs(p), colors);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::real::V3;
    use crate::texture::Wrap;

    fn point(normal: Vec3, uv: Vec2) -> TexturedPoint {
        let tangent = Vec3::X.extend(1.0);
        TexturedPoint { position: Vec3::ZERO, normal, uv, tangent, duv: [Vec2::ZERO; 2] }
    }

    fn grey(values: &[f32], width: u32) -> Arc<Texture> {
        let texels = values.iter().map(|&v| Vec3::splat(v)).collect();
        Arc::new(Texture::new(width, values.len() as u32 / width, texels).unwrap())
    }

    #[test]
    fn a_flat_height_map_leaves_the_normal_alone() {
        let bump = Bump { height: HeightMap { texture: Some(grey(&[0.4; 4], 2)), sampler: Sampler::NEAREST } };
        let n = Vec3::new(0.6, 0.0, 0.8);
        assert!((bump.shade(&point(n, Vec2::splat(0.3))) - n).length() < 1e-6);
    }

    #[test]
    fn a_height_step_tilts_the_normal_by_the_games101_formula() {
        // Grey texels whose RGB length, in 8-bit units, steps from 0 to exactly 10 to the right.
        let step = 10.0 / GAMES101_HEIGHT_SCALE / 3f32.sqrt();
        let map = grey(&[0.0, step, 0.0, step], 2);
        let bump = Bump { height: HeightMap { texture: Some(map), sampler: Sampler::NEAREST.with_wrap(Wrap::Clamp) } };
        // n = +z: r = 1, t = (0, 1, 0), b = z × y = −x; dV = 0 (both rows are the same).
        let got = bump.shade(&point(Vec3::Z, Vec2::new(0.25, 0.25)));
        let du = GAMES101_KH * GAMES101_KN * 10.0;
        // TBN · (−dU, 0, 1) = −dU · (0, 1, 0) + (0, 0, 1).
        let want = Vec3::new(0.0, -du, 1.0).normalize();
        assert!((got - want).length() < 1e-4, "{got} vs {want}");
    }

    #[test]
    fn the_games101_frame_has_no_nan_where_the_normal_is_vertical() {
        for n in [Vec3::Y, -Vec3::Y] {
            let m = games101_tbn(n);
            assert!(m.is_finite());
        }
    }

    fn games101_lighting() -> BlinnPhong {
        BlinnPhong {
            material: crate::Material::default(),
            lights: crate::Light::GAMES101.to_vec(),
            viewer: Vec3::new(0.0, 0.0, 10.0),
            ambient: Vec3::splat(10.0),
            ambient_per_light: true,
        }
    }

    #[test]
    fn eight_at_a_time_gives_the_bits_of_one_at_a_time() {
        let map = grey(&[0.1, 0.9, 0.4, 0.7, 0.3, 0.5, 0.8, 0.2, 0.6], 3);
        let sampler = Sampler::BILINEAR;
        let lighting = games101_lighting();
        let points: Vec<TexturedPoint> = (0..13)
            .map(|i| {
                let t = i as f32 / 13.0;
                let mut p = point(Vec3::new(t - 0.5, 0.6, 0.7).normalize(), Vec2::new(t, 1.0 - t * t));
                p.position = Vec3::new(t, -t, 2.0 * t);
                p
            })
            .collect();
        // Each shades `points` many at a time into the buffer and returns them one at a time.
        type Both<'a> = &'a dyn Fn(&[TexturedPoint], &mut [Vec3]) -> Vec<Vec3>;
        let surfaces: [Both; 3] = [
            &|ps, out| {
                let s = TextureColor { lighting: lighting.clone(), diffuse: Some(map.clone()), sampler };
                s.shade_many(ps, out);
                ps.iter().map(|p| s.shade(p)).collect()
            },
            &|ps, out| {
                let height = HeightMap { texture: Some(map.clone()), sampler };
                let s = Displacement { height, lighting: lighting.clone() };
                s.shade_many(ps, out);
                ps.iter().map(|p| s.shade(p)).collect()
            },
            &|ps, out| {
                let (normal, diffuse) = (Some(map.clone()), Some(map.clone()));
                let s = NormalMapped { lighting: lighting.clone(), normal, diffuse, sampler };
                s.shade_many(ps, out);
                ps.iter().map(|p| s.shade(p)).collect()
            },
        ];
        for (k, surface) in surfaces.iter().enumerate() {
            let mut many = vec![Vec3::ZERO; points.len()];
            let one = surface(&points, &mut many);
            let bits = |v: &[Vec3]| v.iter().flat_map(|c| c.to_array().map(f32::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&many), bits(&one), "surface {k}");
        }
    }

    #[test]
    fn a_flat_normal_map_reproduces_the_interpolated_normal() {
        let flat = Arc::new(Texture::new(1, 1, vec![Vec3::new(0.5, 0.5, 1.0)]).unwrap());
        let lighting = games101_lighting();
        let mapped =
            NormalMapped { lighting: lighting.clone(), normal: Some(flat), diffuse: None, sampler: Sampler::NEAREST };
        let p = point(Vec3::new(0.0, 0.6, 0.8), Vec2::splat(0.5));
        let plain = lighting.shade_with_kd(V3::from(p.position), V3::from(p.normal), V3::from(lighting.material.kd));
        assert!((mapped.shade(&p) - Vec3::from(plain)).length() < 1e-5);
    }
}
