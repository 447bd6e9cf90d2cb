//! The replication study (`hexevo study PLAN.toml`): how likely each of the paper's claims is
//! in hexevo's world, which unpublished choices decide them, and whether another world should
//! be the default.
//!
//! A study is a **plan file** (`assets/studies/*.toml`, [`plan`]): the base world, the
//! choices and their values, the seeds of every stage, the evaluation and bootstrap seeds,
//! the search and its budget, the selection and adoption rules. The plan is fixed before any
//! run: a study folder keeps the plan's text and refuses another (its SHA-256 differs), and
//! the report states that hash and the commit of the binary that wrote it.
//!
//! Every stage is a set of ordinary resumable sweep folders (`super::sweep`) under
//! `DIR/sweeps/<setting>/s<a>-<b>/`, so a study interrupted at any point continues where it
//! stopped, on local cores or on Slurm. Which settings a later stage runs depends only on the
//! data of the stages before (never on a clock or a thread), so the same folder always
//! continues the same study.
//!
//! Two designs:
//! - `v1` ([`v1`]): the first study (one choice at a time, a grid over the two that moved the
//!   claims most, the best extended, then fresh seeds), kept so that `assets/studies/v1.toml`
//!   reproduces its report;
//! - `search` ([`search`]): a joint search over the calibratable choices by successive
//!   halving on screening seeds, the best few re-run on selection seeds, the winner and the
//!   default confirmed on fresh seeds with fresh evaluation trials and bootstrap draws, every
//!   probability with a 95% interval ([`intervals`]), and a stated adoption rule.

pub mod cache;
pub mod choice;
pub mod intervals;
pub mod plan;
pub mod results;
pub mod search;
pub mod search_report;
pub mod v1;

pub use choice::{choices, gait_parameters, gait_table, Choice, Setting, Value};
pub use v1::*;

use std::path::Path;

use crate::error::{Error, Result};
use crate::experiment::fsutil::{check_out_dir, write_atomic};
use crate::experiment::pipeline::executor::{ExecHooks, Executor};
use crate::experiment::sweep::{SweepDir, TaskState};
pub use cache::sweep_path;
use cache::Worlds;
use plan::PlanFile;

/// Opens (or starts) the study folder `out` for `plan`: a new folder (absent or empty) gets
/// the plan's exact text (`plan.toml`) and its identity (`study.toml`: SHA-256, origin,
/// `--quick`); an existing one must hold the same plan, else one line says whose it is.
pub fn open_folder(out: &Path, plan: &PlanFile, quick: bool) -> Result<()> {
    let record = format!(
        "# `hexevo study`: the plan this folder holds (its text: plan.toml).\nplan_sha256 = {:?}\nplan = {:?}\nquick = {quick}\n",
        plan.sha256, plan.origin
    );
    let record_path = out.join("study.toml");
    match std::fs::read_to_string(&record_path) {
        Ok(old) => {
            let field = |t: &str, k: &str| {
                t.parse::<toml::Table>()
                    .ok()
                    .and_then(|t| t.get(k).cloned())
            };
            let (sha, q) = (field(&old, "plan_sha256"), field(&old, "quick"));
            if sha != Some(toml::Value::String(plan.sha256.clone()))
                || q != Some(toml::Value::Boolean(quick))
            {
                return Err(Error::input(format!(
                    "--out {}: holds a study of another plan ({}: its study.toml says SHA-256 {}, quick {}; {} is {}, quick {quick}); give that plan, or a new --out",
                    out.display(),
                    record_path.display(),
                    sha.as_ref().and_then(|v| v.as_str()).unwrap_or("?"),
                    q.map_or("?".into(), |v| v.to_string()),
                    plan.origin,
                    plan.sha256
                )));
            }
        }
        Err(_) => {
            check_out_dir(out)?;
            std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
            write_atomic(&out.join("plan.toml"), plan.text.as_bytes())?;
            write_atomic(&record_path, record.as_bytes())?;
        }
    }
    Ok(())
}

/// The sizes of `hexevo study --quick`, any plan: the whole pipeline in about a minute on
/// two cores (its numbers are not a result).
pub struct Quick {
    /// Generations of every run.
    pub generations: i64,
    /// Population of every run.
    pub population: i64,
    /// Fresh trials per evaluation.
    pub trials: i64,
    /// Bootstrap experiments per probability.
    pub experiments: usize,
    /// Resamples per interval.
    pub resamples: usize,
    /// Experiments per resample.
    pub interval_experiments: usize,
    /// Seeds kept of each stage's range (its first ones).
    pub seeds: u64,
    /// Settings of the search's first rung.
    pub settings: usize,
}

/// `--quick`'s sizes.
pub const QUICK: Quick = Quick {
    generations: 20,
    population: 32,
    trials: 20,
    experiments: 200,
    resamples: 20,
    interval_experiments: 50,
    seeds: 2,
    settings: 6,
};

/// `--quick`'s overrides of every run's configuration.
pub fn quick_overrides() -> Vec<(String, toml::Value)> {
    vec![
        (
            "ga.generations".to_string(),
            toml::Value::Integer(QUICK.generations),
        ),
        (
            "ga.population".to_string(),
            toml::Value::Integer(QUICK.population),
        ),
        (
            "evaluation.trials".to_string(),
            toml::Value::Integer(QUICK.trials),
        ),
    ]
}

/// How a study's sweeps are executed, and who hears of its progress.
pub struct Execute<'a> {
    /// Executes the unfinished tasks of the sweep folders and returns when they are done.
    /// When it hands every sweep of a stage over at once ([`Executor::all_at_once`]: a
    /// cluster runs their arrays side by side), they are measured after; otherwise one at
    /// a time, each measured into its ledger ([`cache::Ledger`]) as soon as it is done, so
    /// a local study that is stopped keeps every sweep it finished.
    pub executor: &'a Executor,
    /// Hears the executor's messages, and each stage's progress line as a note.
    pub hooks: &'a mut dyn ExecHooks,
}

impl Execute<'_> {
    /// Executes the sweep folders' unfinished tasks and returns when they are done.
    fn run(&mut self, dirs: &[SweepDir]) -> Result<()> {
        self.executor.execute_and_wait(dirs, self.hooks)
    }

    /// Tells the hooks what a stage runs (a note).
    pub fn progress(&mut self, line: &str) {
        self.hooks.note(line);
    }
}

/// Executes each `(setting, a, b)` sweep of a stage that has no ledger yet (preparing its
/// folder, running what is not done) and measures it into its ledger. A sweep with a ledger
/// is never prepared again: its run folders may be gone.
pub fn run_stage(
    plan: &dyn Worlds,
    out: &Path,
    stage: &[(Setting, u64, u64)],
    cache: &mut cache::Cache,
    exec: &mut Execute<'_>,
) -> Result<()> {
    let mut todo = Vec::new();
    let mut left = Vec::new();
    for (s, a, b) in stage {
        let sweep = plan.sweep(s, *a, *b)?;
        let at = cache::ledger_path(out, s, *a, *b);
        if cache::Ledger::read(&at, &sweep.list.plan_hash)?.is_some() {
            continue;
        }
        let path = sweep_path(out, s, *a, *b);
        sweep.prepare(&path)?;
        let dir = SweepDir::open(&path)?;
        let done = dir.status().iter().all(|t| t.state == TaskState::Done);
        left.push(((s.clone(), *a, *b), (!done).then_some(dir)));
    }
    if exec.executor.all_at_once() {
        todo.extend(left.iter_mut().filter_map(|(_, d)| d.take()));
        if !todo.is_empty() {
            exec.run(&todo)?;
        }
    }
    for ((s, a, b), dir) in left {
        if let Some(dir) = dir {
            exec.run(std::slice::from_ref(&dir))?;
        }
        cache.sweep(plan, out, &s, a, b)?;
    }
    Ok(())
}
