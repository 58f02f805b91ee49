//! One 256-colour palette for a whole animation, and frames mapped to it without dithering.
//!
//! GIF frames are indexed colour. A palette per frame makes smooth shading flicker as the
//! palette changes; dithering turns smooth gradients into noise that also crawls from frame
//! to frame. So: one global palette for every frame, and each pixel mapped to its nearest
//! palette colour. The palette is NeuQuant's (`color_quant`), trained on the colours of all
//! frames, then refined by a few rounds of k-means (Lloyd) over the colour histogram, which
//! brings each entry to the mean of the colours it stands for: on a grey ramp NeuQuant alone
//! is off by up to 8 levels, refined by 2. The background (usually most of the image) is
//! kept out of the training and gets an exact entry of its own, so it costs the shaded pixels
//! no colours and stays exactly the render's. Frames with at most 255 other colours (flat or
//! unlit shading) get each of them exactly.

use std::collections::HashMap;

use color_quant::NeuQuant;
use rayon::prelude::*;

/// Colours a GIF palette holds.
const PALETTE_SIZE: usize = 256;
/// Palette entries for the shaded pixels: all but the background's.
const SHADED: usize = PALETTE_SIZE - 1;
/// The background's entry.
const BACKGROUND_INDEX: u8 = 0;
/// At most this many pixels train NeuQuant (an even sample of the histogram); more only adds
/// time, since k-means refines the result on every colour.
const MAX_TRAINING_PIXELS: usize = 1 << 16;
/// NeuQuant's sampling factor: 1 learns from every training pixel (best quality).
const SAMPLE_FACTOR: i32 = 1;
/// An opaque pixel's alpha for NeuQuant, which works on RGBA.
const OPAQUE: u8 = 255;
/// Rounds of k-means after NeuQuant; the error stops improving after a handful.
const REFINE_ROUNDS: usize = 6;
/// Entries kept for the colours farthest from the trained ones: k-means serves the many
/// pixels, and a highlight of a few pixels would otherwise be off by 40 levels or more.
const OUTLIERS: usize = 16;
/// Entries NeuQuant and k-means train.
const TRAINED: usize = SHADED - OUTLIERS;

/// A palette and the way to its entries.
pub struct Palette {
    colors: Vec<u8>,
    background: [u8; 3],
    /// The entry of every colour the palette was trained on (each found once, not per frame).
    entry: HashMap<[u8; 3], u8>,
}

/// How far the mapped frames are from the rendered ones, per 8-bit channel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PaletteError {
    /// The largest difference of one channel of one pixel.
    pub max: u8,
    /// The mean difference over every channel of every pixel.
    pub mean: f64,
}

impl Palette {
    /// Trains a palette on `frames` (RGB8 each); `background` gets an exact entry.
    #[must_use]
    pub fn train(frames: &[Vec<u8>], background: [u8; 3]) -> Self {
        let histogram = histogram(frames, background);
        let entries = if histogram.len() <= SHADED {
            histogram.iter().map(|&(rgb, _)| rgb).collect()
        } else {
            let mut entries = neuquant(&histogram);
            for _ in 0..REFINE_ROUNDS {
                entries = refine(&histogram, &entries);
            }
            add_outliers(&histogram, &mut entries);
            entries
        };
        let entry = histogram
            .par_iter()
            .map(|&(rgb, _)| (rgb, u8::try_from(nearest(&entries, rgb) + 1).expect("at most 255 entries")))
            .collect();
        let mut colors = background.to_vec();
        colors.extend(entries.iter().flatten());
        colors.resize(PALETTE_SIZE * 3, 0);
        Self { colors, background, entry }
    }

    /// The palette as `[r, g, b, …]`, 256 entries.
    #[must_use]
    pub fn rgb(&self) -> &[u8] {
        &self.colors
    }

    /// `frame` (RGB8) as palette indices.
    #[must_use]
    pub fn map(&self, frame: &[u8]) -> Vec<u8> {
        let entries: Vec<[u8; 3]> = self.colors.chunks_exact(3).skip(1).map(|c| [c[0], c[1], c[2]]).collect();
        let index = |p: &[u8]| -> u8 {
            let rgb = [p[0], p[1], p[2]];
            if rgb == self.background {
                return BACKGROUND_INDEX;
            }
            // A colour the palette was not trained on is searched for.
            self.entry
                .get(&rgb)
                .copied()
                .unwrap_or_else(|| u8::try_from(nearest(&entries, rgb) + 1).expect("255 entries"))
        };
        frame.chunks_exact(3).map(index).collect()
    }

    /// Maps every frame (in parallel; the result does not depend on the thread count).
    #[must_use]
    pub fn map_all(&self, frames: &[Vec<u8>]) -> Vec<Vec<u8>> {
        frames.par_iter().map(|f| self.map(f)).collect()
    }

    /// How far `indices` shows `frame` from its true colours.
    #[must_use]
    pub fn error(&self, frame: &[u8], indices: &[u8]) -> PaletteError {
        let (mut max, mut sum) = (0u8, 0u64);
        for (pixel, &i) in frame.chunks_exact(3).zip(indices) {
            let entry = &self.colors[usize::from(i) * 3..][..3];
            for (a, b) in pixel.iter().zip(entry) {
                let d = a.abs_diff(*b);
                max = max.max(d);
                sum += u64::from(d);
            }
        }
        PaletteError { max, mean: sum as f64 / frame.len().max(1) as f64 }
    }
}

/// Every colour but the background with its pixel count, in colour order (so that nothing
/// depends on hashing).
fn histogram(frames: &[Vec<u8>], background: [u8; 3]) -> Vec<([u8; 3], u64)> {
    let count = |frame: &Vec<u8>| {
        let mut counts: HashMap<[u8; 3], u64> = HashMap::new();
        for p in frame.chunks_exact(3) {
            let rgb = [p[0], p[1], p[2]];
            if rgb != background {
                *counts.entry(rgb).or_default() += 1;
            }
        }
        counts
    };
    let merge = |mut a: HashMap<[u8; 3], u64>, b: HashMap<[u8; 3], u64>| {
        for (rgb, n) in b {
            *a.entry(rgb).or_default() += n;
        }
        a
    };
    let counts = frames.par_iter().map(count).reduce(HashMap::new, merge);
    let mut histogram: Vec<_> = counts.into_iter().collect();
    histogram.sort_unstable();
    histogram
}

/// NeuQuant's palette, trained on an even sample of the pixels the histogram counts.
fn neuquant(histogram: &[([u8; 3], u64)]) -> Vec<[u8; 3]> {
    let pixels: u64 = histogram.iter().map(|&(_, n)| n).sum();
    let step = pixels.div_ceil(MAX_TRAINING_PIXELS as u64).max(1);
    // Pixel k of the histogram's colour run is in the sample when k is a multiple of `step`.
    let mut sample = Vec::new();
    let mut before = 0u64;
    for &(rgb, n) in histogram {
        let taken = (before + n).div_ceil(step) - before.div_ceil(step);
        for _ in 0..taken {
            sample.extend([rgb[0], rgb[1], rgb[2], OPAQUE]);
        }
        before += n;
    }
    let network = NeuQuant::new(SAMPLE_FACTOR, TRAINED, &sample);
    network.color_map_rgb().chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

/// One round of k-means: every entry moves to the mean of the colours nearest to it (in
/// integers, so the result does not depend on the order of the sums); an entry nearest to no
/// colour stays.
fn refine(histogram: &[([u8; 3], u64)], entries: &[[u8; 3]]) -> Vec<[u8; 3]> {
    let sums = histogram
        .par_chunks(histogram.len().div_ceil(rayon::current_num_threads()).max(1))
        .map(|colors| {
            let mut sums = vec![[0u64; 4]; entries.len()];
            for &(rgb, n) in colors {
                let sum = &mut sums[nearest(entries, rgb)];
                for c in 0..3 {
                    sum[c] += u64::from(rgb[c]) * n;
                }
                sum[3] += n;
            }
            sums
        })
        .reduce(
            || vec![[0u64; 4]; entries.len()],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(&b) {
                    for c in 0..4 {
                        x[c] += y[c];
                    }
                }
                a
            },
        );
    let mean = |sum: u64, n: u64| u8::try_from((sum + n / 2) / n).expect("a mean of bytes");
    entries
        .iter()
        .zip(&sums)
        .map(|(&entry, s)| if s[3] == 0 { entry } else { [mean(s[0], s[3]), mean(s[1], s[3]), mean(s[2], s[3])] })
        .collect()
}

/// Adds the [`OUTLIERS`] entries that each time lower the worst error most: the colour
/// farthest from every entry so far (the first of equals).
fn add_outliers(histogram: &[([u8; 3], u64)], entries: &mut Vec<[u8; 3]>) {
    let mut distance: Vec<u32> =
        histogram.iter().map(|&(rgb, _)| distance(entries[nearest(entries, rgb)], rgb)).collect();
    for _ in 0..OUTLIERS {
        let (mut worst, mut at) = (0, 0);
        for (i, &d) in distance.iter().enumerate() {
            if d > worst {
                (worst, at) = (d, i);
            }
        }
        let added = histogram[at].0;
        entries.push(added);
        for (d, &(rgb, _)) in distance.iter_mut().zip(histogram) {
            *d = (*d).min(self::distance(added, rgb));
        }
    }
}

/// Squared RGB distance.
fn distance(a: [u8; 3], b: [u8; 3]) -> u32 {
    (0..3).map(|c| u32::from(a[c].abs_diff(b[c])).pow(2)).sum()
}

/// The entry closest to `rgb` (squared RGB distance; the first of equals).
fn nearest(entries: &[[u8; 3]], rgb: [u8; 3]) -> usize {
    let mut best = (u32::MAX, 0);
    for (i, &e) in entries.iter().enumerate() {
        let d = distance(e, rgb);
        if d < best.0 {
            best = (d, i);
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal grey ramp of `width` pixels (as many greys as fit) over a blue background band.
    fn ramp(width: usize) -> Vec<u8> {
        let mut rgb: Vec<u8> = (0..width).flat_map(|x| [(x * 255 / (width - 1)) as u8; 3]).collect();
        rgb.extend([0, 0, 255].repeat(width));
        rgb
    }

    #[test]
    fn few_colours_map_exactly() {
        let frame = ramp(255);
        let palette = Palette::train(std::slice::from_ref(&frame), [0, 0, 255]);
        let indices = palette.map(&frame);
        assert_eq!(palette.error(&frame, &indices), PaletteError { max: 0, mean: 0.0 });
    }

    #[test]
    fn a_ramp_of_many_colours_maps_almost_exactly_and_the_background_exactly() {
        let frame = ramp(600);
        let palette = Palette::train(std::slice::from_ref(&frame), [0, 0, 255]);
        assert_eq!(palette.rgb().len(), 768);
        let indices = palette.map(&frame);
        assert!(indices[600..].iter().all(|&i| i == BACKGROUND_INDEX));
        let error = palette.error(&frame, &indices);
        assert!(error.max <= 2 && error.mean < 0.2, "{error:?}");
    }

    #[test]
    fn only_background_needs_no_training() {
        let frame = [7u8, 8, 9].repeat(10);
        let palette = Palette::train(std::slice::from_ref(&frame), [7, 8, 9]);
        let indices = palette.map(&frame);
        assert_eq!(palette.error(&frame, &indices), PaletteError { max: 0, mean: 0.0 });
    }
}
