//! The crate's one error type: every message names the file and the place in it.

use std::path::PathBuf;

/// What went wrong at the edges, split by who is at fault: the input files, or the system.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    // The input is wrong.
    /// A scene file value is missing, unknown, of the wrong type or out of range.
    #[error("{}: {key}: {message}", file.display())]
    Scene {
        /// The scene file.
        file: PathBuf,
        /// Where in it, e.g. `[camera].fov_y` or `[[object]] #2.material.kd`.
        key: String,
        /// What is wrong, e.g. `expected a number in (0, 180), got 200`.
        message: String,
    },
    /// A text file (scene or mesh) that cannot be parsed at a given line.
    #[error("{}:{line}: {message}", file.display())]
    Syntax {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A mesh that parses but cannot be rendered (no triangles, NaN coordinates).
    #[error("{}: {message}", file.display())]
    Mesh {
        /// The mesh file (or `builtin:NAME`).
        file: PathBuf,
        /// What is wrong with it.
        message: String,
    },

    /// An output the chosen format cannot hold (a GIF too large or too fast).
    #[error("{}: {message}", path.display())]
    Output {
        /// The output file.
        path: PathBuf,
        /// What does not fit.
        message: String,
    },

    /// A texture image that cannot be used (not PNG or JPEG, corrupt, empty, too large).
    #[error("{}: {message}", file.display())]
    Texture {
        /// The image file (or `builtin:NAME`).
        file: PathBuf,
        /// What is wrong with it.
        message: String,
    },

    // The system failed.
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("{}: cannot encode PNG: {source}", path.display())]
    Png {
        /// The output file.
        path: PathBuf,
        /// The encoder's reason.
        source: png::EncodingError,
    },
    /// The GIF encoder failed.
    #[error("{}: cannot encode GIF: {source}", path.display())]
    Gif {
        /// The output file.
        path: PathBuf,
        /// The encoder's reason.
        source: gif::EncodingError,
    },
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io { path: path.into(), source }
    }
}
