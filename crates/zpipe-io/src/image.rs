//! PNG output, written atomically: a temporary file in the target folder, renamed over the
//! final name only once it is complete. A failed or interrupted run never leaves a partial
//! file under the final name and never destroys an existing one.

use std::io::Write;
use std::path::Path;

use crate::Error;

/// PNG compression levels, as the `png` crate names them.
pub use png::Compression;

/// How PNG output is compressed unless asked otherwise: `Fast` (fdeflate) encodes the
/// default scene's 700 × 700 image in about a tenth of the time of `Balanced` (zlib's
/// default level), which took ten times as long as rendering it, for a file about a quarter
/// larger.
pub const DEFAULT_COMPRESSION: png::Compression = png::Compression::Fast;

/// Writes `rgb` (row-major RGB8, row 0 at the top) as an 8-bit PNG at `path`, compressed
/// with [`DEFAULT_COMPRESSION`].
///
/// # Errors
/// As [`write_png_compressed`].
///
/// # Panics
/// If `rgb` does not hold `width · height · 3` bytes.
pub fn write_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), Error> {
    write_png_compressed(path, (width, height, rgb), DEFAULT_COMPRESSION)
}

/// Writes the `width × height` image `rgb` (row-major RGB8, row 0 at the top) as an 8-bit
/// PNG at `path`, compressed with `compression` (the pixels are the same at every level).
///
/// # Errors
/// [`Error::Io`] if the folder cannot be written or the rename fails, [`Error::Png`] if
/// encoding fails. On error, nothing exists under `path` that was not there before.
///
/// # Panics
/// If `rgb` does not hold `width · height · 3` bytes.
pub fn write_png_compressed(
    path: &Path,
    (width, height, rgb): (u32, u32, &[u8]),
    compression: png::Compression,
) -> Result<(), Error> {
    assert_eq!(rgb.len(), width as usize * height as usize * 3, "RGB8 buffer size");
    let io = |e| Error::io(path, e);
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        // A device or pipe (`-o /dev/null`): renaming over it would replace it with a file.
        let file = std::fs::OpenOptions::new().write(true).open(path).map_err(io)?;
        return encode(path, std::io::BufWriter::new(file), width, height, rgb, compression);
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    // tempfile's error names its random temporary file; the user wants the folder's reason.
    let mut tmp = temp_builder(".png.tmp", FILE_MODE).tempfile_in(dir).map_err(|e| io(cannot_create(&e)))?;
    encode(path, std::io::BufWriter::new(tmp.as_file_mut()), width, height, rgb, compression)?;
    tmp.as_file_mut().flush().map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// Why the output's folder takes no new file, without tempfile's path of the attempt.
pub(crate) fn cannot_create(e: &std::io::Error) -> std::io::Error {
    // tempfile appends ` at path "…/.zpipe-XXXXXX.png.tmp"` to the system's reason.
    let message = e.to_string();
    let reason = message.split(" at path ").next().unwrap_or(&message);
    std::io::Error::new(e.kind(), format!("cannot create a file in its folder: {reason}"))
}

/// Encodes `rgb` as an 8-bit RGB PNG into `out`; `path` names it in errors.
pub(crate) fn encode(
    path: &Path,
    mut out: impl Write,
    width: u32,
    height: u32,
    rgb: &[u8],
    compression: png::Compression,
) -> Result<(), Error> {
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_compression(compression);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let png_error = |source| Error::Png { path: path.into(), source };
    let mut writer = encoder.write_header().map_err(png_error)?;
    writer.write_image_data(rgb).map_err(png_error)?;
    writer.finish().map_err(png_error)?;
    out.flush().map_err(|e| Error::io(path, e))
}

/// The mode `File::create` gives a new file (less the umask).
pub(crate) const FILE_MODE: u32 = 0o666;
/// The mode `create_dir` gives a new folder (less the umask).
pub(crate) const DIR_MODE: u32 = 0o777;

/// Temporary files (and folders) for output, created with the permissions the final file
/// would get (`mode` less the umask) rather than tempfile's private `0o600` / `0o700`.
pub(crate) fn temp_builder(suffix: &str, mode: u32) -> tempfile::Builder<'static, '_> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".zpipe-").suffix(suffix);
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(mode));
    #[cfg(not(unix))]
    let _ = mode;
    builder
}

/// Reads an 8-bit RGB or RGBA PNG as `(width, height, RGB8 bytes)` (for tests and tools).
///
/// # Errors
/// [`Error::Io`] if the file cannot be read or is not an 8-bit RGB(A) PNG.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>), Error> {
    let io = |e| Error::io(path, e);
    let invalid = |what: String| Error::io(path, std::io::Error::new(std::io::ErrorKind::InvalidData, what));
    let file = std::io::BufReader::new(std::fs::File::open(path).map_err(io)?);
    let mut reader = png::Decoder::new(file).read_info().map_err(|e| invalid(e.to_string()))?;
    let mut buf = vec![0; reader.output_buffer_size().ok_or_else(|| invalid("image too large".into()))?];
    let info = reader.next_frame(&mut buf).map_err(|e| invalid(e.to_string()))?;
    let channels = match (info.color_type, info.bit_depth) {
        (png::ColorType::Rgb, png::BitDepth::Eight) => 3,
        (png::ColorType::Rgba, png::BitDepth::Eight) => 4,
        other => return Err(invalid(format!("expected an 8-bit RGB or RGBA PNG, got {other:?}"))),
    };
    let rgb = buf[..info.buffer_size()].chunks_exact(channels).flat_map(|p| [p[0], p[1], p[2]]).collect();
    Ok((info.width, info.height, rgb))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_png_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.png");
        let rgb: Vec<u8> = (0..4 * 3 * 3).map(|i| (i * 7) as u8).collect();
        write_png(&path, 4, 3, &rgb).unwrap();
        assert_eq!(read_png(&path).unwrap(), (4, 3, rgb));
        let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
        assert_eq!(leftovers, 1, "no temporary file stays behind");
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_alone() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.png");
        std::fs::write(&path, b"old").unwrap();
        // A folder in the way of the rename: the write fails, the old file is a sibling.
        let blocked = dir.path().join("sub");
        std::fs::create_dir(&blocked).unwrap();
        assert!(write_png(&blocked, 1, 1, &[0, 0, 0]).is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert!(write_png(&dir.path().join("missing/out.png"), 1, 1, &[0, 0, 0]).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_into_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        write_png(Path::new("/dev/null"), 1, 1, &[0, 0, 0]).unwrap();
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    }
}
