//! Texture files: PNG and JPEG (recognised by their first bytes, not their names), decoded
//! with the `image` crate into a [`zpipe::Texture`] with its mip chain.
//!
//! Alpha is dropped and grey images become RGB. 16-bit PNGs are rounded to 8 bits first.
//! The textures of the GAMES101 cow are compiled in as `builtin:spot_texture` and
//! `builtin:spot_hmap`.

use std::io::Cursor;
use std::path::Path;

use glam::Vec3;
use image::{ImageFormat, ImageReader};
use zpipe::Encoding;
use zpipe::texture::{MAX_TEXTURE_SIZE, Texture, srgb_decode};

use crate::Error;
use crate::meshes::BUILTIN_PREFIX;

/// The spot cow's colour texture (Keenan Crane, public domain), 1024 × 1024 PNG.
const SPOT_TEXTURE: &[u8] = include_bytes!("../../../assets/spot/spot_texture.png");
/// The GAMES101 height map for the cow, 800 × 800 JPEG.
const SPOT_HMAP: &[u8] = include_bytes!("../../../assets/spot/hmap.jpg");

/// The names `builtin:NAME` accepts for textures.
pub const BUILTIN_TEXTURES: [&str; 2] = ["spot_texture", "spot_hmap"];

/// The first bytes of every PNG file.
const PNG_SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
/// The first bytes of every JPEG file (start of image, then a marker).
const JPEG_SIGNATURE: &[u8] = b"\xff\xd8\xff";

/// Bytes per texel while loading: the 8-bit RGB image, and the float texels of the image and
/// its mip chain (a third more).
const LOAD_BYTES_PER_TEXEL: u64 = 3 + 16;

/// Loads the texture `spec` names: `builtin:NAME`, or a PNG or JPEG path relative to
/// `base_dir`; 8-bit values are decoded as `encoding` says.
///
/// # Errors
/// As [`load_texture_within`].
pub fn load_texture(spec: &str, base_dir: &Path, encoding: Encoding) -> Result<Texture, Error> {
    load_texture_within(spec, base_dir, encoding, u64::MAX)
}

/// [`load_texture`], refusing an image that would need more than `memory_limit` bytes
/// (checked from its header, before it is decoded).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read; [`Error::Texture`] for an unknown built-in, a
/// file that is not PNG or JPEG, corrupt data, a side of 0 or over the limit, or too little
/// memory.
pub fn load_texture_within(
    spec: &str,
    base_dir: &Path,
    encoding: Encoding,
    memory_limit: u64,
) -> Result<Texture, Error> {
    let (bytes, file) = match spec.strip_prefix(BUILTIN_PREFIX) {
        Some("spot_texture") => (SPOT_TEXTURE.to_vec(), Path::new(spec).to_path_buf()),
        Some("spot_hmap") => (SPOT_HMAP.to_vec(), Path::new(spec).to_path_buf()),
        Some(_) => {
            let message = format!("no such built-in texture (built-ins: {})", BUILTIN_TEXTURES.join(", "));
            return Err(Error::Texture { file: spec.into(), message });
        }
        None => {
            let path = base_dir.join(spec);
            (std::fs::read(&path).map_err(|e| Error::io(&path, e))?, path)
        }
    };
    decode(&bytes, encoding, memory_limit).map_err(|message| Error::Texture { file, message })
}

/// A texture from the bytes of a PNG or JPEG file, or what is wrong with them.
fn decode(bytes: &[u8], encoding: Encoding, memory_limit: u64) -> Result<Texture, String> {
    let image = decode_rgb8(bytes, memory_limit)?;
    Texture::from_rgb8(image.width(), image.height(), image.as_raw(), encoding).map_err(|e| e.to_string())
}

/// [`decode`] with every texel multiplied by `factor` (glTF's `baseColorFactor`); the same
/// texels as [`decode`] for a factor of 1.
pub(crate) fn decode_scaled(
    bytes: &[u8],
    encoding: Encoding,
    factor: Vec3,
    memory_limit: u64,
) -> Result<Texture, String> {
    if factor == Vec3::ONE {
        return decode(bytes, encoding, memory_limit);
    }
    let image = decode_rgb8(bytes, memory_limit)?;
    let channel = |b: u8| match encoding {
        Encoding::Linear => f32::from(b) / 255.0,
        Encoding::Srgb => srgb_decode(f32::from(b) / 255.0),
    };
    let texels =
        image.as_raw().chunks_exact(3).map(|c| Vec3::new(channel(c[0]), channel(c[1]), channel(c[2])) * factor);
    let texels = texels.collect();
    Texture::new(image.width(), image.height(), texels).map_err(|e| e.to_string())
}

/// The 8-bit RGB image in the bytes of a PNG or JPEG file, or what is wrong with them.
fn decode_rgb8(bytes: &[u8], memory_limit: u64) -> Result<image::RgbImage, String> {
    let format = if bytes.starts_with(PNG_SIGNATURE) {
        ImageFormat::Png
    } else if bytes.starts_with(JPEG_SIGNATURE) {
        ImageFormat::Jpeg
    } else {
        return Err(format!("not a PNG or JPEG file ({})", describe_start(bytes)));
    };
    let name = if format == ImageFormat::Png { "PNG" } else { "JPEG" };
    let reader = || ImageReader::with_format(Cursor::new(bytes), format);
    let (width, height) = match reader().into_dimensions() {
        Ok(size) => size,
        // The decoder refuses a zero side without saying so; the header says it plainly.
        Err(_) if format == ImageFormat::Png && png_header_size(bytes).is_some_and(|(w, h)| w == 0 || h == 0) => {
            png_header_size(bytes).unwrap_or_default()
        }
        Err(e) => return Err(format!("cannot read the {name} header: {}", one_line(&e))),
    };
    if width == 0 || height == 0 || width > MAX_TEXTURE_SIZE || height > MAX_TEXTURE_SIZE {
        return Err(format!("the image is {width}×{height}; texture sides must be in 1..={MAX_TEXTURE_SIZE}"));
    }
    let needed = u64::from(width) * u64::from(height) * LOAD_BYTES_PER_TEXEL;
    if needed > memory_limit {
        let (needed, limit) = (zpipe::budget::Bytes(needed), zpipe::budget::Bytes(memory_limit));
        return Err(format!("a {width}×{height} texture needs about {needed}, over the memory limit of {limit}"));
    }
    let image = reader().decode().map_err(|e| format!("cannot decode the {name} data: {}", one_line(&e)))?;
    Ok(image.to_rgb8())
}

/// The width and height in a PNG's header chunk (`IHDR`, which must come first).
fn png_header_size(bytes: &[u8]) -> Option<(u32, u32)> {
    let ihdr = bytes.get(PNG_SIGNATURE.len()..PNG_SIGNATURE.len() + 16)?;
    (&ihdr[4..8] == b"IHDR").then(|| {
        let field = |at: usize| u32::from_be_bytes([ihdr[at], ihdr[at + 1], ihdr[at + 2], ihdr[at + 3]]);
        (field(8), field(12))
    })
}

/// A decoder's message on one line (some end in a newline or span several).
fn one_line(e: &image::ImageError) -> String {
    e.to_string().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// What a file that is not an image starts with, for the error message.
fn describe_start(bytes: &[u8]) -> String {
    match bytes {
        [] => "the file is empty".into(),
        [b'B', b'M', ..] => "it looks like a BMP image".into(),
        [b'G', b'I', b'F', ..] => "it looks like a GIF image".into(),
        _ if std::str::from_utf8(&bytes[..bytes.len().min(64)]).is_ok() => "it looks like text".into(),
        _ => "unrecognised data".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_builtin_textures_are_the_games101_images() {
        let spot = load_texture("builtin:spot_texture", Path::new("."), Encoding::Linear).unwrap();
        assert_eq!((spot.width(), spot.height(), spot.level_count()), (1024, 1024, 11));
        let hmap = load_texture("builtin:spot_hmap", Path::new("."), Encoding::Linear).unwrap();
        assert_eq!((hmap.width(), hmap.height()), (800, 800));
        let err = load_texture("builtin:teapot", Path::new("."), Encoding::Linear).unwrap_err().to_string();
        assert_eq!(err, "builtin:teapot: no such built-in texture (built-ins: spot_texture, spot_hmap)");
    }

    #[test]
    fn bad_bytes_say_what_they_are() {
        let bad = |bytes: &[u8]| decode(bytes, Encoding::Linear, u64::MAX).unwrap_err();
        assert_eq!(bad(b""), "not a PNG or JPEG file (the file is empty)");
        assert_eq!(bad(b"BM\x36\x00\x00\x00"), "not a PNG or JPEG file (it looks like a BMP image)");
        assert_eq!(bad(b"hello, I am a PNG"), "not a PNG or JPEG file (it looks like text)");
        assert!(bad(&SPOT_TEXTURE[..200]).starts_with("cannot decode the PNG data"), "{}", bad(&SPOT_TEXTURE[..200]));
        assert!(bad(&SPOT_TEXTURE[..20]).starts_with("cannot read the PNG header"), "{}", bad(&SPOT_TEXTURE[..20]));
    }

    #[test]
    fn an_image_over_the_memory_limit_is_refused_before_decoding() {
        let err = decode(SPOT_TEXTURE, Encoding::Linear, 1 << 20).unwrap_err();
        assert!(err.starts_with("a 1024×1024 texture needs about 19.0 MiB, over the memory limit of 1.0 MiB"), "{err}");
    }
}
