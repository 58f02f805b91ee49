//! The line reader under every pass over an OBJ or MTL file: lines at most
//! [`MAX_LINE_BYTES`] long, split into words as `tobj` splits them, and the reader handed to
//! `tobj` that counts its lines so that its errors can say where.

use std::borrow::Cow;
use std::io::{BufRead, Read};
use std::path::Path;

use crate::Error;

/// Bytes read from a file at a time.
pub(super) const READ_BUFFER_BYTES: usize = 1 << 16;

/// The longest line read. OBJ lines are short — a vertex, a face of a few corners; a longer
/// one is a broken or hostile file, refused before it is held in memory.
pub const MAX_LINE_BYTES: usize = 16 << 20;

/// Why a pass over the lines stopped.
pub(super) enum Failure {
    /// Reading failed.
    Io(std::io::Error),
    /// Line `.0` is wrong: `.1`.
    Syntax(usize, String),
}

/// Calls `f` with every line of `reader` (without its newline) and its 1-based number, until
/// `f` fails; refuses a line longer than [`MAX_LINE_BYTES`] without reading all of it.
pub(super) fn for_each_line<R: BufRead>(
    mut reader: R,
    mut f: impl FnMut(usize, &[u8]) -> Result<(), String>,
) -> Result<(), Failure> {
    let mut buf = Vec::new();
    for number in 1.. {
        buf.clear();
        let limit = MAX_LINE_BYTES as u64 + 1;
        if (&mut reader).take(limit).read_until(b'\n', &mut buf).map_err(Failure::Io)? == 0 {
            break;
        }
        let line = buf.strip_suffix(b"\n").unwrap_or(&buf);
        if line.len() > MAX_LINE_BYTES {
            return Err(Failure::Syntax(number, format!("line longer than {} MiB", MAX_LINE_BYTES >> 20)));
        }
        f(number, line).map_err(|message| Failure::Syntax(number, message))?;
    }
    Ok(())
}

/// Calls `f` with the words of every line of the text file `path` that `reader` reads; its
/// error becomes an [`Error::Syntax`] at that line.
pub(crate) fn for_each_line_of(
    reader: impl BufRead,
    path: &Path,
    mut f: impl FnMut(&[&str]) -> Result<(), String>,
) -> Result<(), Error> {
    for_each_line(reader, |_, line| f(&statement_words(&text(line)).collect::<Vec<_>>())).map_err(|failure| {
        match failure {
            Failure::Io(e) => Error::io(path, e),
            Failure::Syntax(line, message) => Error::Syntax { file: path.into(), line, message },
        }
    })
}

/// A line as text: borrowed when it is valid UTF-8 (checked by `from_utf8`, several times as
/// fast as `from_utf8_lossy`'s scan of a valid line), else with the bad bytes replaced.
pub(super) fn text(line: &[u8]) -> Cow<'_, str> {
    std::str::from_utf8(line).map_or_else(|_| String::from_utf8_lossy(line), Cow::Borrowed)
}

/// The words of a statement, split as `tobj` splits them (at any Unicode whitespace, which
/// includes vertical tabs and no-break spaces), so that the passes see the statements it sees.
pub(super) fn statement_words(line: &str) -> Words<'_> {
    if line.is_ascii() { Words::Ascii(line) } else { Words::Unicode(line.split_whitespace()) }
}

/// The words of a line: an ASCII line split byte by byte (decoding it into `char`s for
/// `split_whitespace` was the largest cost of loading a mesh: Igea's 270 k faces went through
/// it three times), any other with `split_whitespace`. The same words either way.
#[derive(Clone)]
pub(super) enum Words<'a> {
    /// What is left of an ASCII line.
    Ascii(&'a str),
    /// The words of any other line.
    Unicode(std::str::SplitWhitespace<'a>),
}

impl<'a> Iterator for Words<'a> {
    type Item = &'a str;

    fn next(&mut self) -> Option<&'a str> {
        let rest = match self {
            Self::Unicode(words) => return words.next(),
            Self::Ascii(rest) => rest,
        };
        let bytes = rest.as_bytes();
        let Some(start) = bytes.iter().position(|&b| !is_unicode_space(b)) else {
            *rest = "";
            return None;
        };
        let end = bytes[start..].iter().position(|&b| is_unicode_space(b)).map_or(bytes.len(), |n| start + n);
        // Byte offsets of ASCII bytes are character boundaries.
        let word = &rest[start..end];
        *rest = &rest[end..];
        Some(word)
    }
}

/// Whether an ASCII byte is Unicode whitespace (`char::is_whitespace`): tab, line feed,
/// vertical tab, form feed, carriage return and space.
fn is_unicode_space(b: u8) -> bool {
    matches!(b, b'\t' | b'\n' | b'\x0B' | b'\x0C' | b'\r' | b' ')
}

/// What `tobj` reads: the file a line at a time, the lines counted, to say where `tobj`
/// stopped; for OBJ files, with `l` (polyline) statements turned into comments — `tobj`
/// would fan a polyline of three or more points into triangles, and lines are not drawn.
pub(crate) struct LineCounter<R> {
    inner: R,
    line: Vec<u8>,
    at: usize,
    lines: usize,
    polylines_as_comments: bool,
}

impl<R: BufRead> LineCounter<R> {
    /// Counts the lines of `inner` and changes nothing (for `.mtl` files).
    pub(crate) fn new(inner: R) -> Self {
        Self { inner, line: Vec::new(), at: 0, lines: 0, polylines_as_comments: false }
    }

    /// Counts the lines of an OBJ file and comments out its polylines.
    pub(super) fn obj(inner: R) -> Self {
        Self { polylines_as_comments: true, ..Self::new(inner) }
    }

    /// The 1-based number of the last line read (the one a parse error is on: `tobj` reads a
    /// line to its end before it parses it, and no further).
    pub(crate) fn line(&self) -> usize {
        self.lines
    }
}

impl<R: BufRead> Read for LineCounter<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(buf.len());
        buf[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for LineCounter<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        if self.at == self.line.len() {
            // The survey has seen every line, so none is longer than MAX_LINE_BYTES.
            self.line.clear();
            self.at = 0;
            if self.inner.read_until(b'\n', &mut self.line)? > 0 {
                self.lines += 1;
            }
            let polyline = || statement_words(&text(&self.line)).next() == Some("l");
            if self.polylines_as_comments && polyline() {
                let start = self.line.iter().position(|&b| b == b'l').unwrap_or(0);
                self.line[start] = b'#';
            }
        }
        Ok(&self.line[self.at..])
    }

    fn consume(&mut self, amount: usize) {
        self.at = (self.at + amount).min(self.line.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_split_as_split_whitespace_does() {
        // Every ASCII character that is Unicode whitespace, and some that are not, in every
        // position; and lines with non-ASCII whitespace, which take the other path.
        let pieces = ["v", "1.5", "f", "1/2/3", " ", "\t", "\u{b}", "\u{c}", "\r", "\n", "\u{1c}", "\u{a0}", "é", ""];
        for a in pieces {
            for b in pieces {
                for c in pieces {
                    let line = format!("{a}{b}x{c}{a}");
                    let ours: Vec<&str> = statement_words(&line).collect();
                    assert_eq!(ours, line.split_whitespace().collect::<Vec<_>>(), "{line:?}");
                    assert_eq!(statement_words(&line).clone().count(), ours.len());
                }
            }
        }
    }

    #[test]
    fn invalid_utf8_is_replaced_and_valid_text_borrowed() {
        assert!(matches!(text(b"v 1 2 3"), Cow::Borrowed("v 1 2 3")));
        assert_eq!(text(b"v \xff 1"), "v \u{fffd} 1");
    }
}
