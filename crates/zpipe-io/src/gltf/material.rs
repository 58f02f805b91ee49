//! glTF materials as zpipe's: Blinn-Phong coefficients from the metallic-roughness
//! parameters, and the base colour and normal textures with what their samplers ask.
//!
//! zpipe has one filter and one wrap mode per object, for both axes and for magnification
//! and minification alike, so a sampler maps exactly only where glTF asks for one of those;
//! the rest is mapped to the nearest thing with a note, said when the texture is loaded.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use ::gltf::texture::{MagFilter, MinFilter, WrappingMode};
use glam::Vec3;
use zpipe::{Encoding, Filter, Material, Sampler, Wrap};

use super::read_uri;
use crate::mtl::{MaterialSource, TextureOrigin, TextureRef, TextureSource, warn};

/// The Blinn-Phong exponents a roughness maps to: from a rough (1) to a mirror-like (0) surface.
const MIN_EXPONENT: f32 = 1.0;
const MAX_EXPONENT: f32 = 10_000.0;

/// The only texture coordinate set zpipe reads.
const TEX_COORD_SET: u32 = 0;

/// Where each image of a document is: a file, or its bytes (a buffer view, or a data URI
/// decoded once here); `None`, with a warning, for a data URI that does not decode.
pub(super) fn images(
    document: &::gltf::Document,
    buffers: &[Vec<u8>],
    file: &Path,
    dir: &Path,
) -> Vec<Option<TextureSource>> {
    let image = |image: ::gltf::Image| match image.source() {
        ::gltf::image::Source::View { view, mime_type } => {
            let (start, end) = (view.offset(), view.offset() + view.length());
            let data: Arc<[u8]> = buffers[view.buffer().index()][start..end].into();
            Some(TextureSource::Bytes { data, mime_type: Some(mime_type.to_owned()) })
        }
        ::gltf::image::Source::Uri { uri, mime_type } if uri.starts_with("data:") => match read_uri(uri, dir) {
            Ok(data) => Some(TextureSource::Bytes { data: data.into(), mime_type: mime_type.map(str::to_owned) }),
            Err(e) => {
                warn(&format!("{}: image {}: {e}; drawn without it", file.display(), image.index()));
                None
            }
        },
        ::gltf::image::Source::Uri { uri, .. } => Some(TextureSource::File(dir.join(PathBuf::from(uri)))),
    };
    document.images().map(image).collect()
}

/// Reads a document's materials, given where its images are.
pub(super) struct Materials<'a> {
    /// The glTF file, for messages.
    pub(super) file: &'a Path,
    /// [`images`].
    pub(super) images: &'a [Option<TextureSource>],
}

impl Materials<'_> {
    /// The material as Blinn-Phong: `kd` the base colour; rough surfaces lose the highlight
    /// (`ks = 1 − roughness`) and widen it (the Blinn-Phong exponent `2/α² − 2` that matches
    /// a microfacet distribution of roughness `α = roughness²`). The base colour texture is
    /// sRGB and multiplied by the base colour factor; the normal texture is data.
    pub(super) fn material(&self, m: &::gltf::Material) -> MaterialSource {
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, _] = pbr.base_color_factor();
        let roughness = pbr.roughness_factor().clamp(0.0, 1.0);
        let alpha = roughness * roughness;
        let shininess = (2.0 / (alpha * alpha).max(f32::MIN_POSITIVE) - 2.0).clamp(MIN_EXPONENT, MAX_EXPONENT);
        let kd = Vec3::new(r, g, b);
        let material = Material { kd, ks: Vec3::splat(1.0 - roughness), shininess, ..Material::default() };
        let what = |slot: &str| match m.index() {
            Some(i) => format!("{}: material {i}: {slot}", self.file.display()),
            None => format!("{}: the default material: {slot}", self.file.display()),
        };
        let base = pbr.base_color_texture().and_then(|info| {
            let (texture, set) = (info.texture(), info.tex_coord());
            self.texture(&texture, set, &what("baseColorTexture"), Encoding::Srgb, kd)
        });
        let normal = m.normal_texture().and_then(|info| {
            let what = what("normalTexture");
            let mut normal = self.texture(&info.texture(), info.tex_coord(), &what, Encoding::Linear, Vec3::ONE)?;
            if info.scale() != 1.0 {
                let scale = info.scale();
                normal
                    .notes
                    .push(format!("{what}: its scale {scale} is not applied (zpipe reads normal maps as they are)"));
            }
            Some(normal)
        });
        MaterialSource { material, kd_texture: base, normal_texture: normal }
    }

    /// The texture as zpipe reads it; `None`, with a warning, for one zpipe cannot map (on
    /// another coordinate set than `TEXCOORD_0`, or an image that did not decode).
    fn texture(
        &self,
        texture: &::gltf::Texture,
        set: u32,
        what: &str,
        encoding: Encoding,
        factor: Vec3,
    ) -> Option<TextureRef> {
        if set != TEX_COORD_SET {
            warn(&format!("{what} uses TEXCOORD_{set}; zpipe reads only TEXCOORD_{TEX_COORD_SET}, so it is not drawn"));
            return None;
        }
        let image = texture.source().index();
        let source = self.images.get(image).cloned().flatten()?;
        let origin = TextureOrigin::Gltf { file: self.file.into(), texture: texture.index(), image };
        let (sampler, notes) = sampler(&texture.sampler());
        let notes = notes.into_iter().map(|n| format!("{}: texture {}: {n}", self.file.display(), texture.index()));
        Some(TextureRef { source, origin, encoding, factor, sampler: Some(sampler), notes: notes.collect() })
    }
}

/// A glTF sampler as zpipe's, with a note on what it asks that zpipe cannot do. Absent
/// filters (glTF leaves them to the implementation) take whatever makes the pair exact.
fn sampler(s: &::gltf::texture::Sampler) -> (Sampler, Vec<String>) {
    let (filter, exact) = filter(s.mag_filter(), s.min_filter());
    let mut notes = Vec::new();
    if !exact {
        let (mag, min) = (mag_name(s.mag_filter()), min_name(s.min_filter()));
        notes.push(format!(
            "magFilter {mag} with minFilter {min} has no zpipe equivalent (one filter for both, \
             trilinear the only mipmapped one); drawn {}",
            filter_name(filter)
        ));
    }
    let wrap = wrap(s.wrap_s());
    if s.wrap_t() != s.wrap_s() {
        let (ws, wt) = (wrap_name(s.wrap_s()), wrap_name(s.wrap_t()));
        notes.push(format!("wrapS {ws} and wrapT {wt} differ; zpipe wraps both axes alike, here as wrapS"));
    }
    (Sampler { filter, wrap }, notes)
}

/// zpipe's filter for a glTF pair, and whether it is exact: `nearest` is NEAREST both ways,
/// `bilinear` LINEAR both ways, `trilinear` LINEAR magnified and LINEAR_MIPMAP_LINEAR
/// minified. Otherwise a NEAREST magnification decides (pixel art stays sharp), then
/// whether the minification is mipmapped.
fn filter(mag: Option<MagFilter>, min: Option<MinFilter>) -> (Filter, bool) {
    use MinFilter as M;
    match (mag, min) {
        (Some(MagFilter::Nearest) | None, Some(M::Nearest)) | (Some(MagFilter::Nearest), None) => {
            (Filter::Nearest, true)
        }
        (Some(MagFilter::Nearest), _) => (Filter::Nearest, false),
        (_, None | Some(M::LinearMipmapLinear)) => (Filter::Trilinear, true),
        (_, Some(M::Linear)) => (Filter::Bilinear, true),
        (_, Some(M::Nearest)) => (Filter::Bilinear, false),
        (_, Some(M::NearestMipmapNearest | M::LinearMipmapNearest | M::NearestMipmapLinear)) => {
            (Filter::Trilinear, false)
        }
    }
}

/// The names glTF gives these (OpenGL's), for messages.
fn mag_name(filter: Option<MagFilter>) -> &'static str {
    match filter {
        None => "unset",
        Some(MagFilter::Nearest) => "NEAREST",
        Some(MagFilter::Linear) => "LINEAR",
    }
}

fn min_name(filter: Option<MinFilter>) -> &'static str {
    match filter {
        None => "unset",
        Some(MinFilter::Nearest) => "NEAREST",
        Some(MinFilter::Linear) => "LINEAR",
        Some(MinFilter::NearestMipmapNearest) => "NEAREST_MIPMAP_NEAREST",
        Some(MinFilter::LinearMipmapNearest) => "LINEAR_MIPMAP_NEAREST",
        Some(MinFilter::NearestMipmapLinear) => "NEAREST_MIPMAP_LINEAR",
        Some(MinFilter::LinearMipmapLinear) => "LINEAR_MIPMAP_LINEAR",
    }
}

fn wrap_name(mode: WrappingMode) -> &'static str {
    match mode {
        WrappingMode::Repeat => "REPEAT",
        WrappingMode::ClampToEdge => "CLAMP_TO_EDGE",
        WrappingMode::MirroredRepeat => "MIRRORED_REPEAT",
    }
}

fn filter_name(filter: Filter) -> &'static str {
    Filter::NAMES.iter().find(|(_, f)| *f == filter).map_or("?", |(name, _)| name)
}

fn wrap(mode: WrappingMode) -> Wrap {
    match mode {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::ClampToEdge => Wrap::Clamp,
        WrappingMode::MirroredRepeat => Wrap::Mirror,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_filter_pairs_map_and_the_rest_say_so() {
        use MinFilter as M;
        let (l, n) = (Some(MagFilter::Linear), Some(MagFilter::Nearest));
        assert_eq!(filter(None, None), (Filter::Trilinear, true));
        assert_eq!(filter(l, Some(M::LinearMipmapLinear)), (Filter::Trilinear, true));
        assert_eq!(filter(l, Some(M::Linear)), (Filter::Bilinear, true));
        assert_eq!(filter(n, Some(M::Nearest)), (Filter::Nearest, true));
        assert_eq!(filter(n, None), (Filter::Nearest, true));
        assert_eq!(filter(None, Some(M::Nearest)), (Filter::Nearest, true));
        assert_eq!(filter(n, Some(M::LinearMipmapLinear)), (Filter::Nearest, false));
        assert_eq!(filter(l, Some(M::Nearest)), (Filter::Bilinear, false));
        for min in [M::NearestMipmapNearest, M::LinearMipmapNearest, M::NearestMipmapLinear] {
            assert_eq!(filter(l, Some(min)), (Filter::Trilinear, false), "{min:?}");
        }
    }

    #[test]
    fn wrap_modes_map_one_to_one() {
        assert_eq!(wrap(WrappingMode::Repeat), Wrap::Repeat);
        assert_eq!(wrap(WrappingMode::ClampToEdge), Wrap::Clamp);
        assert_eq!(wrap(WrappingMode::MirroredRepeat), Wrap::Mirror);
    }
}
