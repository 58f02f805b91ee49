//! Blinn-Phong reflection: ambient + Lambertian diffuse + half-vector specular, with the
//! `I / r²` falloff of a point light (GAMES101 lecture 7) and the constant `I` of a
//! directional light.

use glam::Vec3;

use super::Surface;
use super::real::{PowUniform, Real, V3};

/// A point light: radiant intensity `I`, falling off as `I / r²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Position in the shading space.
    pub position: Vec3,
    /// Intensity per RGB channel.
    pub intensity: Vec3,
}

impl PointLight {
    /// The two lights of GAMES101 assignment 3.
    pub const GAMES101: [Self; 2] = [
        Self { position: Vec3::new(20.0, 20.0, 20.0), intensity: Vec3::splat(500.0) },
        Self { position: Vec3::new(-20.0, 20.0, 0.0), intensity: Vec3::splat(500.0) },
    ];
}

/// A directional light: parallel rays without falloff, like the sun.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// The unit direction the light travels in, from the light towards the scene (glTF's and
    /// most engines' convention), in the shading space.
    pub direction: Vec3,
    /// Intensity per RGB channel received by a surface facing the light, at any distance.
    pub intensity: Vec3,
}

/// A light source of any kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Light {
    /// Light from a point, falling off as `I / r²`.
    Point(PointLight),
    /// Light from one direction, constant.
    Directional(DirectionalLight),
}

impl From<PointLight> for Light {
    fn from(light: PointLight) -> Self {
        Self::Point(light)
    }
}

impl From<DirectionalLight> for Light {
    fn from(light: DirectionalLight) -> Self {
        Self::Directional(light)
    }
}

impl Light {
    /// The two point lights of GAMES101 assignment 3.
    pub const GAMES101: [Self; 2] = [Self::Point(PointLight::GAMES101[0]), Self::Point(PointLight::GAMES101[1])];

    /// The unit vector from `p` towards the light and the intensity that arrives at `p`.
    #[inline(always)]
    fn arriving<R: Real>(&self, p: V3<R>) -> (V3<R>, V3<R>) {
        match self {
            Self::Point(light) => {
                let r = V3::splat(light.position) - p;
                // Intensity falls off with the square of the distance.
                (r.normalize(), V3::splat(light.intensity).scale(R::splat(1.0) / r.dot(r)))
            }
            Self::Directional(light) => (V3::splat(-light.direction), V3::splat(light.intensity)),
        }
    }
}

/// Reflection coefficients.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance `ka`.
    pub ka: Vec3,
    /// Diffuse reflectance `kd`.
    pub kd: Vec3,
    /// Specular reflectance `ks`.
    pub ks: Vec3,
    /// Specular exponent `p`.
    pub shininess: f32,
}

impl Default for Material {
    /// GAMES101 assignment 3: the cow's brown (148, 121, 92) / 255 and a sharp highlight.
    fn default() -> Self {
        Self {
            ka: Vec3::splat(0.005),
            kd: Vec3::new(148.0, 121.0, 92.0) / 255.0,
            ks: Vec3::splat(0.7937),
            shininess: 150.0,
        }
    }
}

/// The Blinn-Phong surface, with every position in one shading space.
#[derive(Clone, Debug, PartialEq)]
pub struct BlinnPhong {
    /// The surface's coefficients.
    pub material: Material,
    /// The lights.
    pub lights: Vec<Light>,
    /// Where the viewer is.
    pub viewer: Vec3,
    /// Ambient intensity `Ia`.
    pub ambient: Vec3,
    /// Add `ka · Ia` once per light (as GAMES101 solutions do) instead of once in total.
    pub ambient_per_light: bool,
}

impl Surface for BlinnPhong {
    #[inline(always)]
    fn shade<R: Real>(&self, p: V3<R>, n: V3<R>) -> V3<R> {
        self.shade_with_kd(p, n, V3::splat(self.material.kd))
    }
}

impl BlinnPhong {
    /// [`Surface::shade`] with the diffuse reflectance `kd` instead of the material's (a
    /// texture's colour, for example). Always inlined, so that it is compiled for the lanes'
    /// target features (see [`super::real::dispatch`]).
    #[inline(always)]
    pub fn shade_with_kd<R: Real>(&self, p: V3<R>, n: V3<R>, kd: V3<R>) -> V3<R> {
        let m = &self.material;
        let ambient = V3::splat(m.ka * self.ambient);
        let mut color = if self.ambient_per_light { V3::splat(Vec3::ZERO) } else { ambient };
        let (ks, specular) = (V3::splat(m.ks), PowUniform::new(m.shininess));
        let v = (V3::splat(self.viewer) - p).normalize();
        for light in &self.lights {
            let (l, received) = light.arriving(p);
            let h = (v + l).normalize();
            if self.ambient_per_light {
                color = color + ambient;
            }
            color = color + (kd * received).scale(n.dot(l).max(R::splat(0.0)));
            color = color + (ks * received).scale(specular.of(n.dot(h).max(R::splat(0.0))));
        }
        color
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lambert_only(lights: Vec<PointLight>, ambient_per_light: bool) -> BlinnPhong {
        BlinnPhong {
            material: Material { ka: Vec3::splat(0.1), kd: Vec3::splat(0.5), ks: Vec3::ZERO, shininess: 1.0 },
            lights: lights.into_iter().map(Light::from).collect(),
            viewer: Vec3::new(0.0, 0.0, 10.0),
            ambient: Vec3::ONE,
            ambient_per_light,
        }
    }

    #[test]
    fn diffuse_falls_off_with_the_square_of_the_distance_and_the_cosine() {
        let light = PointLight { position: Vec3::new(0.0, 0.0, 4.0), intensity: Vec3::splat(16.0) };
        let s = lambert_only(vec![light], false);
        // Head-on at distance 4: 0.1 + 0.5 · 16/16 · 1.
        assert!((s.shade_one(Vec3::ZERO, Vec3::Z) - Vec3::splat(0.6)).length() < 1e-6);
        // Tilted by 60°: the cosine halves the diffuse term.
        let n = Vec3::new(3f32.sqrt() / 2.0, 0.0, 0.5);
        assert!((s.shade_one(Vec3::ZERO, n) - Vec3::splat(0.35)).length() < 1e-6);
        // Facing away: ambient only.
        assert_eq!(s.shade_one(Vec3::ZERO, -Vec3::Z), Vec3::splat(0.1));
    }

    #[test]
    fn ambient_per_light_counts_once_per_light() {
        let dark = PointLight { position: Vec3::Z, intensity: Vec3::ZERO };
        assert_eq!(lambert_only(vec![dark, dark], true).shade_one(Vec3::ZERO, Vec3::Z), Vec3::splat(0.2));
        assert_eq!(lambert_only(vec![], true).shade_one(Vec3::ZERO, Vec3::Z), Vec3::ZERO);
        assert_eq!(lambert_only(vec![], false).shade_one(Vec3::ZERO, Vec3::Z), Vec3::splat(0.1));
    }

    #[test]
    fn the_highlight_peaks_where_the_half_vector_meets_the_normal() {
        let light = PointLight { position: Vec3::new(0.0, 0.0, 10.0), intensity: Vec3::splat(100.0) };
        let s = BlinnPhong {
            material: Material { ka: Vec3::ZERO, kd: Vec3::ZERO, ks: Vec3::ONE, shininess: 100.0 },
            ..lambert_only(vec![light], false)
        };
        assert!((s.shade_one(Vec3::ZERO, Vec3::Z) - Vec3::ONE).length() < 1e-6);
        let off = Vec3::new(0.3, 0.0, 1.0).normalize();
        assert!(s.shade_one(Vec3::ZERO, off).x < 0.02);
    }

    #[test]
    fn a_directional_light_gives_kd_i_cos_theta_at_any_distance() {
        let sun = DirectionalLight { direction: -Vec3::Z, intensity: Vec3::new(0.2, 0.4, 0.8) };
        let s = BlinnPhong { lights: vec![sun.into()], ..lambert_only(vec![], false) };
        for p in [Vec3::ZERO, Vec3::new(100.0, -3.0, -1e4)] {
            assert!((s.shade_one(p, Vec3::Z) - (Vec3::splat(0.1) + 0.5 * sun.intensity)).length() < 1e-6);
        }
        // cos 60° = 1/2 of the diffuse term; a surface facing away gets ambient only.
        let n = Vec3::new(0.0, 3f32.sqrt() / 2.0, 0.5);
        assert!((s.shade_one(Vec3::ZERO, n) - (Vec3::splat(0.1) + 0.25 * sun.intensity)).length() < 1e-6);
        assert_eq!(s.shade_one(Vec3::ZERO, -Vec3::Z), Vec3::splat(0.1));
    }

    #[test]
    fn a_directional_highlight_peaks_on_the_mirror_direction() {
        let sun = DirectionalLight { direction: Vec3::new(-1.0, 0.0, -1.0).normalize(), intensity: Vec3::ONE };
        let s = BlinnPhong {
            material: Material { ka: Vec3::ZERO, kd: Vec3::ZERO, ks: Vec3::ONE, shininess: 200.0 },
            lights: vec![sun.into()],
            viewer: Vec3::new(-1e6, 0.0, 1e6),
            ..lambert_only(vec![], false)
        };
        assert!((s.shade_one(Vec3::ZERO, Vec3::Z) - Vec3::ONE).length() < 1e-4);
        assert!(s.shade_one(Vec3::ZERO, Vec3::new(0.3, 0.0, 1.0).normalize()).x < 0.01);
    }
}
