//! The egui evolution studio (stub: being built).

use std::path::PathBuf;

use clap::Args;

use crate::error::{Error, Result};

/// `hexevo studio` (also `hexevo` with no subcommand).
#[derive(Debug, Clone, Default, Args)]
pub struct StudioArgs {
    /// Environment: a shipped name or a .toml file.
    #[arg(long, value_name = "NAME|FILE")]
    pub env: Option<String>,
    /// Run seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Open this run folder (read-only browsing, or continue it).
    #[arg(long, value_name = "DIR")]
    pub run: Option<PathBuf>,
    /// Run folder for the new evolution (absent or empty).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Start evolving at once.
    #[arg(long)]
    pub autostart: bool,
    /// Exit after this many generations have been evaluated.
    #[arg(long, value_name = "N")]
    pub exit_after_generations: Option<u32>,
    /// Save a screenshot of the window to this PNG before exiting.
    #[arg(long, value_name = "FILE")]
    pub screenshot: Option<PathBuf>,
    /// Print frame-time statistics (p50/p99) to stderr on exit.
    #[arg(long)]
    pub stats: bool,
}

/// Opens the studio.
pub fn run(_args: StudioArgs) -> Result<()> {
    Err(Error::input("the studio is not built yet"))
}
