//! Sweeps: many runs from one plan (seeds x environments x every combination of the
//! `[grid]` values), each an ordinary resumable run folder, executed on every local core or
//! as a Slurm job array, then summarised by `collect`.
//!
//! Layout of a sweep folder `DIR`:
//! - `plan.toml`: the plan as given;
//! - `sweep.json`: the task list (index -> cell, environment, seed, run folder) and the
//!   plan's hash, so that a folder of another plan is recognised;
//! - `cells/<cell>/config.toml`: each cell's resolved configuration (its runs differ only in
//!   `seed`);
//! - `environments/<env>.toml`: the environments as resolved when the plan was started;
//! - `cells/<cell>/<env>/seed-<k>/`: the run folders (`evolve --out` / `evolve --resume`);
//! - `failed/<index>.txt`: the last error of a task that failed (removed once it succeeds).
//!
//! A run depends only on its configuration, environment and seed: never on the executor,
//! the number of jobs or the order the tasks run in.
//!
//! Every task takes its run folder's lock ([`super::lock`]) before it reads the folder's
//! state or writes anything, so two executors on one sweep (two `sweep run`s, an array
//! submitted twice) never write one run together: the second skips a run the first holds
//! ("running elsewhere"). `status`, `run` and `collect` read a run folder the same way,
//! [`RunDir::state`](super::run::RunDir::state): done, partial, not started or damaged (a damaged run is redone from
//! scratch by `run`, never counted done or collected).

/// The task list's file name.
pub const SWEEP_FILE: &str = "sweep.json";
/// Version of `sweep.json`'s layout.
pub const SWEEP_FORMAT: u32 = 1;
/// A plan must have fewer tasks than this (a larger study is several sweeps).
pub const MAX_TASKS: usize = 100_000;

mod collect;
mod folder;
mod local;
mod plan;
mod tasks;
#[cfg(test)]
mod tests;

pub use crate::experiment::stats::{mean_with_interval, BOOTSTRAP_RESAMPLES};
pub use collect::{figure_name, fresh_with_ir, Collected, CollectedRun, GroupCurve, Skipped};
pub use folder::{SweepDir, TaskInputs, TaskOutcome, TaskState, TaskStatus};
pub use local::{run_local, LocalSummary, SweepEvent};
pub use plan::{parse_seeds, GridKey, SweepPlan};
pub use tasks::{read_task_list, value_id, Cell, CellEntry, Layout, Sweep, TaskEntry, TaskList};
