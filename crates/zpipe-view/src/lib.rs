//! # zpipe-view
//!
//! `zpipe view`: a window showing the live render of a scene, with mouse and keyboard
//! control of the camera and the render modes. The window (minifb, X11) lives here so that
//! the library `zpipe` never depends on a windowing crate.
//!
//! The window's thread handles input and shows frames; a render thread draws them
//! ([`worker`]). Everything that decides a frame is a [`ViewState`]; [`save`] writes one as
//! a scene file that `zpipe render` draws with the same pixels.

pub mod modes;
pub mod orbit;
pub mod overlay;
pub mod save;
pub mod source;
pub mod state;
mod window;
pub mod worker;

pub use state::ViewState;
pub use window::{Options, run};

/// Why the viewer could not run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// No X display to open a window on.
    #[error("no display: DISPLAY is not set (`zpipe view` needs an X11 display; `zpipe render` does not)")]
    NoDisplay,
    /// The window system refused the window.
    #[error("cannot open a window on display {display:?} (is an X server running there?): {reason}")]
    Window {
        /// The `DISPLAY` asked for.
        display: String,
        /// What minifb said.
        reason: String,
    },
}
