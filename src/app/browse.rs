//! A run folder opened read-only in the run browser, and the browser's own fields.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use crate::experiment::run::{CurveRow, RunInputs};
use crate::ga::{Chromosome, Problem, Snapshots};

/// A run folder opened read-only in the run browser.
#[derive(Clone, Debug)]
pub struct Browsed {
    /// Its folder.
    pub dir: PathBuf,
    /// Its problem.
    pub problem: Arc<Problem>,
    /// Rows of `generations.csv`.
    pub curves: Vec<CurveRow>,
    /// `best.txt`, if written.
    pub best: Option<Chromosome>,
    /// Fresh-trial seed of reports.
    pub eval_seed: u64,
    /// Its configuration and environment (what the Experiment panel shows while browsing).
    pub inputs: RunInputs,
    /// Opened from a lone file (the page's picker) rather than a run folder: the file holds
    /// neither the run's world and settings nor a checkpoint, so it is shown in the applied
    /// world and cannot be continued.
    pub from_file: bool,
    /// Its generations kept for the generation view's traces: the checkpoint's to begin
    /// with, then those the traces evolve again.
    pub snapshots: Arc<Mutex<Snapshots>>,
}

impl Browsed {
    /// `(generation, best, mean, min, successes)` of every row.
    pub fn curves(&self) -> Vec<(u32, f64, f64, f64, u32)> {
        self.curves
            .iter()
            .map(|r| (r.generation, r.best, r.mean, r.min, r.successes))
            .collect()
    }
}

/// The run browser panel's fields.
#[derive(Clone, Debug, Default)]
pub struct BrowserFields {
    /// The folder field.
    pub path: String,
    /// The "continue to N generations" field.
    pub extend_field: u32,
}
