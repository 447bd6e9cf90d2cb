//! The crate's error type and the CLI's exit codes.

/// Exit code for bad input (arguments, files, values).
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code after Ctrl-C or a termination signal.
pub const EXIT_INTERRUPTED: i32 = 130;

/// Everything that can go wrong, each with a one-line message.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: an argument, a file or a value. Exit code 2.
    #[error("{0}")]
    Input(String),
    /// A file could not be read or written.
    #[error("{0}")]
    Io(String),
    /// Rendering failed (no adapter, device lost, ...).
    #[error("{0}")]
    Render(String),
    /// Interrupted by a signal; the run folder is resumable.
    #[error("{0}")]
    Interrupted(String),
    /// A folder is being written by another hexevo process (it holds the folder's lock).
    /// Exit code 2.
    #[error("{0}")]
    Busy(String),
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) | Error::Busy(_) => EXIT_BAD_INPUT,
            Error::Io(_) | Error::Render(_) => 1,
            Error::Interrupted(_) => EXIT_INTERRUPTED,
        }
    }

    /// A bad-input error.
    pub fn input(msg: impl Into<String>) -> Self {
        Error::Input(msg.into())
    }

    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: std::io::Error) -> Self {
        Error::Io(format!("{}: {e}", path.display()))
    }
}

/// Result with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
