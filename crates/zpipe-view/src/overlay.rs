//! The status line, drawn into the window's copy of a frame with an 8×8 bitmap font (the
//! frame itself, and so a screenshot, never has it).

use font8x8::legacy::BASIC_LEGACY;

/// Glyph side in pixels.
const GLYPH: usize = 8;
/// Space around the text, inside its dark box.
const PAD: usize = 2;
/// The rows the status line may cover, from the top of the window.
pub const HEIGHT: usize = GLYPH + 2 * PAD;
/// Text colour, `0RGB`.
const INK: u32 = 0x00_ff_ff_ff;
/// The box behind the text, `0RGB`.
const PAPER: u32 = 0x00_20_20_20;

/// Draws `text` (ASCII; anything else shows as `?`) at the top left of a `width`-pixel-wide
/// image, on a dark box as wide as the text, clipped to the image.
pub fn draw(pixels: &mut [u32], width: usize, text: &str) {
    let height = pixels.len() / width.max(1);
    let box_width = (text.chars().count() * GLYPH + 2 * PAD).min(width);
    for row in pixels.chunks_exact_mut(width.max(1)).take(HEIGHT.min(height)) {
        row[..box_width].fill(PAPER);
    }
    for (i, c) in text.chars().enumerate() {
        let glyph = BASIC_LEGACY[if c.is_ascii() { c as usize } else { '?' as usize }];
        let left = PAD + i * GLYPH;
        for (y, bits) in glyph.iter().enumerate() {
            let row = PAD + y;
            for x in (0..GLYPH).filter(|x| bits >> x & 1 == 1) {
                // Bit 0 is the glyph's leftmost pixel.
                if left + x < width && row < height {
                    pixels[row * width + left + x] = INK;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_stays_in_its_band_and_box() {
        let (width, height) = (40, 20);
        let mut pixels = vec![1; width * height];
        draw(&mut pixels, width, "Hi");
        let touched: Vec<usize> = (0..pixels.len()).filter(|&i| pixels[i] != 1).collect();
        assert!(touched.iter().all(|&i| i / width < HEIGHT && i % width < 2 * GLYPH + 2 * PAD));
        assert!(pixels.contains(&INK) && pixels.contains(&PAPER));
        // Clipped, not out of bounds, in a tiny image.
        let mut tiny = vec![0; 3 * 2];
        draw(&mut tiny, 3, "long text ü");
    }
}
