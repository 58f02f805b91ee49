//! The render thread: it takes view states from the window's thread, draws the newest one,
//! and hands finished frames back, so the window answers input while a big mesh renders.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, Sender, TryRecvError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use zpipe::{Scene, SceneRenderer};

use crate::state::ViewState;

/// What the window's thread asks for.
pub enum Request {
    /// Draw this state (dropped when a newer one is already waiting).
    Draw(ViewState),
    /// Draw this state and write it as a PNG to the path (never dropped).
    Screenshot(ViewState, PathBuf),
}

/// A finished frame.
pub struct Frame {
    /// The state it shows.
    pub state: ViewState,
    /// `0RGB` pixels, row 0 at the top, exactly the PNG's.
    pub pixels: Vec<u32>,
    /// Preparing the scene, rendering and converting.
    pub elapsed: Duration,
    /// Triangles drawn.
    pub triangles: usize,
}

/// What the render thread sends back.
pub enum Reply {
    /// A frame to show.
    Frame(Frame),
    /// A screenshot was written (or could not be): the line to print.
    Saved(Result<String, String>),
    /// A state could not be drawn: why.
    Failed(String),
}

/// The render thread and its two channels.
pub struct Worker {
    requests: Option<Sender<Request>>,
    /// Replies, to poll without blocking.
    pub replies: Receiver<Reply>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Starts the thread for `scene`.
    #[must_use]
    pub fn spawn(scene: Arc<Scene>) -> Self {
        let (requests, inbox) = std::sync::mpsc::channel();
        let (outbox, replies) = std::sync::mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("zpipe-view render".into())
            .spawn(move || serve(&scene, &inbox, &outbox))
            .expect("spawning the render thread");
        Self { requests: Some(requests), replies, thread: Some(thread) }
    }

    /// Queues a request; false if the thread has stopped.
    pub fn send(&self, request: Request) -> bool {
        self.requests.as_ref().is_some_and(|r| r.send(request).is_ok())
    }
}

impl Drop for Worker {
    /// Closes the request channel and waits for the frame in progress.
    fn drop(&mut self) {
        self.requests = None;
        if let Some(thread) = self.thread.take() {
            // A panic on the render thread has already been printed by the panic hook.
            let _ = thread.join();
        }
    }
}

/// Answers requests until the window's thread hangs up.
fn serve(scene: &Scene, inbox: &Receiver<Request>, outbox: &Sender<Reply>) {
    let mut rgb = Vec::new();
    while let Ok(first) = inbox.recv() {
        let mut batch = vec![first];
        loop {
            match inbox.try_recv() {
                Ok(request) => batch.push(request),
                Err(TryRecvError::Empty) => break,
                Err(TryRecvError::Disconnected) => return,
            }
        }
        let last_draw = batch.iter().rposition(|r| matches!(r, Request::Draw(_)));
        for (i, request) in batch.into_iter().enumerate() {
            let replies = match request {
                Request::Draw(state) if Some(i) == last_draw => vec![drawn(draw(scene, state, &mut rgb))],
                Request::Draw(_) => continue,
                Request::Screenshot(state, path) => match draw(scene, state, &mut rgb) {
                    Ok(frame) => {
                        let written = zpipe_io::image::write_png(&path, state.width, state.height, &rgb)
                            .map(|()| format!("wrote {} ({}×{})", path.display(), state.width, state.height))
                            .map_err(|e| e.to_string());
                        vec![Reply::Frame(frame), Reply::Saved(written)]
                    }
                    Err(e) => vec![Reply::Saved(Err(e))],
                },
            };
            if replies.into_iter().any(|reply| outbox.send(reply).is_err()) {
                return;
            }
        }
    }
}

fn drawn(frame: Result<Frame, String>) -> Reply {
    frame.map_or_else(Reply::Failed, Reply::Frame)
}

/// Renders `state` into `rgb` (the RGB8 image `zpipe render` would write) and as a frame.
fn draw(base: &Scene, state: ViewState, rgb: &mut Vec<u8>) -> Result<Frame, String> {
    let start = Instant::now();
    let scene = state.scene(base);
    let mut renderer = SceneRenderer::new(&scene).map_err(|e| e.to_string())?;
    renderer.render();
    renderer.to_rgb8(rgb);
    let pixels = rgb.chunks_exact(3).map(|p| u32::from_be_bytes([0, p[0], p[1], p[2]])).collect();
    Ok(Frame { state, pixels, elapsed: start.elapsed(), triangles: renderer.triangle_count() })
}
