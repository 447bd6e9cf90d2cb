//! Run folders: the resolved config, the environment, `generations.csv`, the best design
//! and an atomic checkpoint, so any run can be resumed bit-identically.
//!
//! One writer at a time: whoever writes a folder holds its [`RunLock`](super::lock::RunLock)
//! (the functions that write take it as an argument, so no write can forget it). Readers
//! take no lock, so a reader may look at a folder while its writer appends to it;
//! [`RunDir::read`] accepts only what a single uninterrupted writer, stopped at some
//! instant, could have left (rows 0..n-1 in order, agreeing with the checkpoint), and names
//! the file and line otherwise.
//!
//! By concern: the folder ([`RunDir`], `dir.rs`) and its checked reading
//! ([`RunDir::read`], [`FolderState`], `reading.rs`); what it holds besides the checkpoint
//! ([`RunInputs`], `inputs.rs`); the appended files (`generations.csv`, `csv.rs`); the
//! checkpoint ([`Checkpoint`], `checkpoint.rs`); the best files (`best.rs`); the files held
//! in memory ([`RunFiles`], `files.rs`); the runner ([`Runner`], `runner.rs`, writing
//! through `store.rs`).

mod best;
mod checkpoint;
mod csv;
mod dir;
mod files;
mod inputs;
mod reading;
mod runner;
mod store;

pub use best::{best_files, write_best};
pub use checkpoint::{Checkpoint, CHECKPOINT, CHECKPOINT_FORMAT};
pub use csv::{csv_row, CSV_HEADER};
pub use dir::RunDir;
pub use files::RunFiles;
pub use inputs::{problem, RunInputs};
pub use reading::{parse_curves, CurveRow, FolderState, RunReading};
pub use runner::{run_evolution, Progress, Quiet, RunResult, Runner, SliceProgress};

#[cfg(test)]
mod tests;
