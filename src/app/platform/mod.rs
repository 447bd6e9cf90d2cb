//! What differs between the desktop and the page, in one place: the rest of the studio is
//! written once, against this module, and never asks which platform it is on.
//!
//! * Running work apart from the UI: [`Background`] runs a [`Work`] on a thread of its own
//!   on the desktop, and in slices on the page's event loop (or in the frames that pump
//!   it) where a page has no threads. The evolution worker, the design lab's trials and
//!   the workbench's [`Job`]s are all [`Work`]s.
//! * The page's Web Worker, where a browser has module workers ([`WebWorker`], and the
//!   worker side's [`scope`]); the desktop has none (it has threads).
//! * Files: whether there is a file system ([`HAS_FILE_SYSTEM`], from the crate's
//!   [`crate::platform`]; a page has none, so it holds its run in memory and the studio's
//!   [`crate::app::files`] turns saves into downloads), and the page's [`download`] and
//!   [`pick_file`].
//! * Clocks: [`clock`] (std's on the desktop, the page's `performance.now()` in a browser,
//!   where std's panics).
//!
//! Only this module (with [`crate::platform`] below the studio, and the entry points:
//! `src/main.rs`, `src/lib.rs`, `src/web.rs`, and `app/mod.rs`'s gate of the desktop
//! window) says `cfg(target_arch = "wasm32")`: `desktop.rs` and `page.rs` are its two
//! halves, with the same items; `work.rs` is the interface both run and `job.rs` is built
//! on it. Nothing here imports the rest of the studio, so everything may import it.

#[cfg(not(target_arch = "wasm32"))]
mod desktop;
#[cfg(not(target_arch = "wasm32"))]
use desktop as imp;
#[cfg(target_arch = "wasm32")]
mod page;
#[cfg(target_arch = "wasm32")]
use page as imp;

mod job;
mod work;

pub use crate::platform::HAS_FILE_SYSTEM;
pub use imp::{download, pick_file, scope, wait_for, Background, WebWorker};
pub use job::{Job, Step};
pub use work::{Picked, Work};

/// The clock the studio reads: std's on the desktop; in a browser, where std's panics,
/// the page's (`performance.now()`, `Date.now()`), through `web_time`.
pub mod clock {
    pub use web_time::{Instant, SystemTime, UNIX_EPOCH};
}

/// Whether work can run on threads of its own (the desktop); a page has one thread, and
/// runs [`Background`] work in slices on its event loop.
pub const HAS_THREADS: bool = imp::HAS_THREADS;

/// Whether jobs run in the frames' [`Job::poll`] (a page) rather than on threads of their
/// own (the desktop): then a frame must follow a frame while one runs.
pub const JOBS_RUN_IN_FRAMES: bool = !HAS_THREADS;

/// Where [`Background`] work runs, as the page's `data-ga` says it: `"thread"` (the
/// desktop) or `"page-thread"` (a page, between frames).
pub const RUNS_IN: &str = imp::RUNS_IN;
