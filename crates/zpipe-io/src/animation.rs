//! Animated output, chosen by the output path, written as atomically as [`crate::image`]:
//!
//! - `NAME.gif`: an animated GIF looping forever, one global palette ([`crate::palette`]);
//!   the frames are held until the last one, since the palette is trained on all of them.
//! - `NAME.png` or `NAME.apng`: an animated PNG (lossless, exactly the rendered pixels),
//!   written frame by frame.
//! - a folder (a path ending in `/`, an existing folder, or a path without extension): a PNG
//!   per frame, `frame_0000.png`, `frame_0001.png`, ….
//!
//! A file is written to a temporary file in its folder and renamed at the end. A sequence is
//! written into a temporary folder: a new folder is renamed into place whole; into an existing
//! folder each frame is renamed at the end. A run that fails or is killed leaves nothing under
//! the final names (at most a hidden `.zpipe-*` temporary beside them).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::Error;
use crate::image::{DIR_MODE, FILE_MODE, cannot_create, encode, temp_builder};
use crate::palette::{Palette, PaletteError};

/// Centiseconds per second: GIF frame delays are in hundredths of a second.
const GIF_TICKS_PER_SECOND: u64 = 100;
/// The fastest GIF playback: browsers play delays under 2/100 s as 10/100 s.
pub const MAX_GIF_FPS: u32 = 50;
/// The largest GIF side (its sizes are 16-bit).
const MAX_GIF_SIZE: u32 = u16::MAX as u32;
/// PNG compression of animations: `Fast` (fdeflate) writes 700 × 700 frames four times as
/// fast as `Balanced`, the rate-limiting step before, for files about a quarter larger.
const COMPRESSION: png::Compression = crate::image::DEFAULT_COMPRESSION;
/// Digits of the frame numbers in sequence file names, at least.
const SEQUENCE_DIGITS: usize = 4;

/// The kinds of animated output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Animated GIF.
    Gif,
    /// Animated PNG.
    Apng,
    /// A folder of numbered PNGs.
    Sequence,
}

impl Format {
    /// The format `path` asks for, or why it names none.
    ///
    /// # Errors
    /// A message for an extension that is not `gif`, `png` or `apng`.
    pub fn for_path(path: &Path) -> Result<Self, String> {
        let text = path.as_os_str().to_string_lossy();
        if text.ends_with('/') || path.is_dir() {
            return Ok(Self::Sequence);
        }
        match path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()) {
            None => Ok(Self::Sequence),
            Some(e) if e == "gif" => Ok(Self::Gif),
            Some(e) if e == "png" || e == "apng" => Ok(Self::Apng),
            Some(e) => Err(format!(
                "{}: unknown output type \".{e}\" (use .gif, .png for an animated PNG, or a folder for a PNG sequence)",
                path.display()
            )),
        }
    }

    /// Whether the writer holds every frame until the end.
    #[must_use]
    pub fn holds_frames(self) -> bool {
        self == Self::Gif
    }
}

/// What an animation is.
#[derive(Clone, Copy, Debug)]
pub struct Movie {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Frames.
    pub frames: u32,
    /// Frames per second.
    pub fps: u32,
}

/// The name of frame `i` of `frames` in a sequence.
#[must_use]
pub fn sequence_name(i: u32, frames: u32) -> String {
    let digits = frames.saturating_sub(1).to_string().len().max(SEQUENCE_DIGITS);
    format!("frame_{i:0digits$}.png")
}

/// The GIF delay of frame `i` in 1/100 s: the delays add up to the exact times, so 30 fps
/// plays as 3, 4, 3, 3, 4, 3, … hundredths.
#[must_use]
pub fn gif_delay(i: u32, fps: u32) -> u16 {
    let at = |i: u32| (u64::from(i) * GIF_TICKS_PER_SECOND * 2 + u64::from(fps)) / (2 * u64::from(fps));
    u16::try_from(at(i + 1) - at(i)).unwrap_or(u16::MAX)
}

/// An animation being written: push every frame in order, then finish.
pub struct Writer {
    path: PathBuf,
    movie: Movie,
    target: Target,
    pushed: u32,
}

enum Target {
    Gif { output: Output, frames: Vec<Vec<u8>>, background: [u8; 3] },
    Apng { output: Output, png: png::Writer<BufWriter<File>> },
    Sequence { dir: tempfile::TempDir, into_existing: bool },
}

/// Where a file's bytes go: a temporary file to rename at the end, or a device (`/dev/null`)
/// written into, which a rename would replace.
struct Output {
    file: File,
    temp: Option<tempfile::NamedTempFile>,
}

impl Output {
    fn create(path: &Path) -> Result<Self, Error> {
        let io = |e| Error::io(path, e);
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
            let file = std::fs::OpenOptions::new().write(true).open(path).map_err(io)?;
            return Ok(Self { file, temp: None });
        }
        let temp = temp_builder(".tmp", FILE_MODE).tempfile_in(parent(path)).map_err(|e| io(cannot_create(&e)))?;
        Ok(Self { file: temp.as_file().try_clone().map_err(io)?, temp: Some(temp) })
    }

    /// Syncs and renames over `path` (everything written has been flushed into `file`).
    fn persist(self, path: &Path) -> Result<(), Error> {
        let io = |e| Error::io(path, e);
        if let Some(temp) = self.temp {
            self.file.sync_all().map_err(io)?;
            temp.persist(path).map_err(|e| io(e.error))?;
        }
        Ok(())
    }
}

/// The folder `path` is in.
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

impl Writer {
    /// Starts writing `movie` in `format` to `path`; `background` is the render's background
    /// colour (a GIF gives it an exact palette entry).
    ///
    /// # Errors
    /// [`Error::Io`] if the output's folder takes no new file, [`Error::Output`] for a GIF
    /// too large or too fast, [`Error::Png`] if the encoder refuses.
    pub fn create(path: &Path, format: Format, movie: Movie, background: [u8; 3]) -> Result<Self, Error> {
        let target = match format {
            Format::Gif => {
                check_gif(path, movie)?;
                Target::Gif { output: Output::create(path)?, frames: Vec::new(), background }
            }
            Format::Apng => apng(path, movie)?,
            Format::Sequence => sequence_dir(path)?,
        };
        Ok(Self { path: path.into(), movie, target, pushed: 0 })
    }

    /// Adds the next frame, RGB8 row-major, `width · height · 3` bytes (a GIF keeps it).
    ///
    /// # Errors
    /// [`Error::Io`] or [`Error::Png`] if writing fails.
    ///
    /// # Panics
    /// If `rgb` has the wrong size or more frames are pushed than the movie has.
    pub fn push(&mut self, rgb: Vec<u8>) -> Result<(), Error> {
        let Movie { width, height, frames, .. } = self.movie;
        assert_eq!(rgb.len(), width as usize * height as usize * 3, "RGB8 frame size");
        assert!(self.pushed < frames, "more frames than the movie has");
        let png_error = |source| Error::Png { path: self.path.clone(), source };
        match &mut self.target {
            Target::Gif { frames, .. } => frames.push(rgb),
            Target::Apng { png, .. } => {
                png.set_frame_delay(1, self.movie.fps as u16).map_err(png_error)?;
                png.write_image_data(&rgb).map_err(png_error)?;
            }
            Target::Sequence { dir, .. } => {
                let file = dir.path().join(sequence_name(self.pushed, frames));
                let out = BufWriter::new(File::create(&file).map_err(|e| Error::io(&self.path, e))?);
                encode(&self.path, out, width, height, &rgb, COMPRESSION)?;
            }
        }
        self.pushed += 1;
        Ok(())
    }

    /// Writes what is held and moves the output under its final name. For a GIF, says how far
    /// its palette is from the frames.
    ///
    /// # Errors
    /// As [`Writer::push`], and [`Error::Io`] if the rename fails.
    ///
    /// # Panics
    /// If fewer frames were pushed than the movie has.
    pub fn finish(self) -> Result<Option<PaletteError>, Error> {
        assert_eq!(self.pushed, self.movie.frames, "every frame is pushed before finishing");
        let path = &self.path;
        match self.target {
            Target::Gif { output, frames, background } => {
                let mut out = BufWriter::new(&output.file);
                let error = write_gif(path, &mut out, self.movie, &frames, background)?;
                out.flush().map_err(|e| Error::io(path, e))?;
                drop(out);
                output.persist(path)?;
                Ok(Some(error))
            }
            Target::Apng { output, png } => {
                png.finish().map_err(|source| Error::Png { path: path.clone(), source })?;
                output.persist(path)?;
                Ok(None)
            }
            Target::Sequence { dir, into_existing } => {
                finish_sequence(path, dir, into_existing, self.movie.frames)?;
                Ok(None)
            }
        }
    }
}

fn check_gif(path: &Path, movie: Movie) -> Result<(), Error> {
    let problem = if movie.fps > MAX_GIF_FPS {
        format!("a GIF plays at most {MAX_GIF_FPS} fps (its delays are in 1/100 s), got --fps {}", movie.fps)
    } else if movie.width > MAX_GIF_SIZE || movie.height > MAX_GIF_SIZE {
        format!("a GIF is at most {MAX_GIF_SIZE} pixels wide and high, got {}×{}", movie.width, movie.height)
    } else {
        return Ok(());
    };
    Err(Error::Output { path: path.into(), message: format!("{problem}; write .png or a folder instead") })
}

/// Trains the palette, maps the frames and encodes them.
fn write_gif(
    path: &Path,
    out: impl Write,
    movie: Movie,
    frames: &[Vec<u8>],
    bg: [u8; 3],
) -> Result<PaletteError, Error> {
    let gif_error = |source| Error::Gif { path: path.into(), source };
    let palette = Palette::train(frames, bg);
    let indexed = palette.map_all(frames);
    let (width, height) = (movie.width as u16, movie.height as u16);
    let mut encoder = gif::Encoder::new(out, width, height, palette.rgb()).map_err(gif_error)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
    let errors: Vec<PaletteError> = frames.par_iter().zip(&indexed).map(|(rgb, i)| palette.error(rgb, i)).collect();
    // LZW-compressing the frames is independent work; writing them is in order.
    let compressed: Vec<gif::Frame<'static>> = (0..movie.frames)
        .into_par_iter()
        .zip(indexed)
        .map(|(i, indices)| {
            let frame = gif::Frame::from_indexed_pixels(width, height, indices, None);
            let mut frame = gif::Frame { delay: gif_delay(i, movie.fps), ..frame };
            frame.make_lzw_pre_encoded();
            frame
        })
        .collect();
    for frame in &compressed {
        encoder.write_lzw_pre_encoded_frame(frame).map_err(gif_error)?;
    }
    let mut worst = PaletteError::default();
    let mut sum = 0.0;
    for error in errors {
        worst.max = worst.max.max(error.max);
        sum += error.mean;
    }
    encoder.into_inner().map_err(gif_error)?;
    worst.mean = sum / frames.len().max(1) as f64;
    Ok(worst)
}

/// An APNG encoder on a temporary file: every frame shown for `1 / fps` s, looping forever.
fn apng(path: &Path, movie: Movie) -> Result<Target, Error> {
    let png_error = |source| Error::Png { path: path.into(), source };
    let fps = u16::try_from(movie.fps).map_err(|_| Error::Output {
        path: path.into(),
        message: format!("an animated PNG plays at most {} fps, got {}", u16::MAX, movie.fps),
    })?;
    let output = Output::create(path)?;
    let file = output.file.try_clone().map_err(|e| Error::io(path, e))?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), movie.width, movie.height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(COMPRESSION);
    encoder.set_animated(movie.frames, 0).map_err(png_error)?;
    encoder.set_frame_delay(1, fps).map_err(png_error)?;
    Ok(Target::Apng { png: encoder.write_header().map_err(png_error)?, output })
}

/// The temporary folder a sequence is written into: beside a new folder, inside an existing
/// one (so that its frames are renamed within one file system).
fn sequence_dir(path: &Path) -> Result<Target, Error> {
    let into_existing = path.is_dir();
    let base = if into_existing { path } else { parent(path) };
    let dir = temp_builder(".tmp", DIR_MODE).tempdir_in(base).map_err(|e| Error::io(path, cannot_create(&e)))?;
    Ok(Target::Sequence { dir, into_existing })
}

fn finish_sequence(path: &Path, dir: tempfile::TempDir, into_existing: bool, frames: u32) -> Result<(), Error> {
    let io = |e| Error::io(path, e);
    if !into_existing {
        let kept = dir.keep();
        return std::fs::rename(&kept, path).map_err(|e| {
            let _ = std::fs::remove_dir_all(&kept);
            io(e)
        });
    }
    for i in 0..frames {
        let name = sequence_name(i, frames);
        std::fs::rename(dir.path().join(&name), path.join(&name)).map_err(io)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_path_chooses_the_format() {
        let dir = tempfile::tempdir().unwrap();
        let existing = dir.path().join("shots.png");
        std::fs::create_dir(&existing).unwrap();
        for (path, format) in [
            (Path::new("spin.gif"), Format::Gif),
            (Path::new("SPIN.GIF"), Format::Gif),
            (Path::new("spin.png"), Format::Apng),
            (Path::new("spin.apng"), Format::Apng),
            (Path::new("frames"), Format::Sequence),
            (Path::new("out/frames.v2/"), Format::Sequence),
            (&existing, Format::Sequence),
        ] {
            assert_eq!(Format::for_path(path), Ok(format), "{}", path.display());
        }
        let err = Format::for_path(Path::new("spin.mp4")).unwrap_err();
        assert_eq!(
            err,
            "spin.mp4: unknown output type \".mp4\" (use .gif, .png for an animated PNG, or a folder for a PNG sequence)"
        );
    }

    #[test]
    fn sequence_names_sort_in_frame_order() {
        assert_eq!(sequence_name(7, 60), "frame_0007.png");
        assert_eq!(sequence_name(9999, 10_000), "frame_9999.png");
        assert_eq!(sequence_name(42, 10_001), "frame_00042.png");
    }

    #[test]
    fn gif_delays_add_up_to_the_exact_time() {
        for fps in [1, 7, 24, 25, 30, 50] {
            let total: u32 = (0..fps).map(|i| u32::from(gif_delay(i, fps))).sum();
            assert_eq!(total, 100, "{fps} frames at {fps} fps last one second");
        }
        assert_eq!(gif_delay(0, 1), 100);
    }
}
