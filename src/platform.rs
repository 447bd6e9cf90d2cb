//! What differs between a native build and a browser's (wasm32) below the studio, for the
//! layers that must not depend on it (the experiment layer's run-folder lock, the charts'
//! font): a file system with locks, and plotters' font registry. The studio's own half
//! (threads, downloads, Web Workers, clocks) is [`crate::app::platform`]. Only these two
//! modules, the entry points that pick which modules exist (`src/main.rs`, `src/lib.rs`,
//! `src/app/mod.rs`) and the batch evaluator's SIMD dispatch say
//! `cfg(target_arch = "wasm32")`; `tests/architecture.rs` checks it.

use std::fs::File;

/// Whether there is a file system (native); a browser page has none (`std::fs` fails
/// there), so its runs are held in memory.
pub const HAS_FILE_SYSTEM: bool = cfg!(not(target_arch = "wasm32"));

/// Why [`lock_file`] did not take its lock.
#[derive(Debug)]
pub enum LockRefused {
    /// Another holder has it (only without waiting).
    WouldBlock,
    /// The file system could not lock (or there is none).
    Error(std::io::Error),
}

/// Takes an exclusive OS lock (`flock`, through `fs4`) on `file`, waiting for its holder
/// if `wait`, else refusing at once. The OS releases it when the file closes or the
/// process ends. Without a file system: an error.
pub fn lock_file(file: &File, wait: bool) -> Result<(), LockRefused> {
    imp::lock_file(file, wait)
}

/// Registers `bytes` as plotters' "sans-serif" (once per process), so that charts look
/// the same on every machine. In a browser plotters measures and draws text with the
/// page's canvas fonts and has no font registry: nothing to register.
pub fn register_plot_font(bytes: &'static [u8]) {
    imp::register_plot_font(bytes)
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::fs::File;

    use fs4::{FileExt, TryLockError};

    use super::LockRefused;

    pub fn lock_file(file: &File, wait: bool) -> Result<(), LockRefused> {
        // Fully qualified: std's File has methods of the same names since Rust 1.89.
        let locked = if wait {
            FileExt::lock(file).map_err(TryLockError::Error)
        } else {
            FileExt::try_lock(file)
        };
        locked.map_err(|e| match e {
            TryLockError::WouldBlock => LockRefused::WouldBlock,
            TryLockError::Error(e) => LockRefused::Error(e),
        })
    }

    pub fn register_plot_font(bytes: &'static [u8]) {
        static FONT: std::sync::Once = std::sync::Once::new();
        FONT.call_once(|| {
            let _ = plotters::style::register_font(
                "sans-serif",
                plotters::style::FontStyle::Normal,
                bytes,
            );
        });
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::fs::File;

    use super::LockRefused;

    pub fn lock_file(_file: &File, _wait: bool) -> Result<(), LockRefused> {
        Err(LockRefused::Error(std::io::Error::new(
            std::io::ErrorKind::Unsupported,
            "a browser page has no file system",
        )))
    }

    pub fn register_plot_font(_bytes: &'static [u8]) {}
}
