//! The executors of a sweep: every local core, or a Slurm job array that is submitted and,
//! for the pipelines that need every run before they go on (the paper's report, a study's
//! next stage), waited for. The CLI's `--executor`, `--jobs`, `--threads`, `--dry-run` and
//! `--sbatch-arg` fill an [`Executor`]; what it shows while it works goes through
//! [`ExecHooks`], so a library caller chooses how (or whether) progress is shown.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use crate::error::{Error, Result};
use crate::experiment::run::Quiet;
use crate::experiment::slurm::{check_folder, submit, wait_for_job, SlurmOptions};
use crate::experiment::sweep::{
    run_local, LocalSummary, SweepDir, TaskEntry, TaskState, TaskStatus,
};

/// Where the runs of a sweep execute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ExecutorKind {
    /// Whole runs in parallel on this machine, one per thread (the default).
    #[default]
    Local,
    /// A Slurm job array (`sbatch`), one task per run, on a shared filesystem.
    Slurm,
}

/// How a sweep (or the paper, or a study's stages) is executed.
#[derive(Clone, Debug, Default)]
pub struct Executor {
    /// Where the runs execute.
    pub kind: ExecutorKind,
    /// Runs at once (local: default all cores; slurm: the array's %M limit, default none).
    pub jobs: Option<usize>,
    /// Threads per run (local: the runs share a pool of jobs x N threads, default N = 1;
    /// slurm: --cpus-per-task, default 1).
    pub threads: Option<usize>,
    /// Slurm: write DIR/slurm/array.sbatch without submitting it.
    pub dry_run: bool,
    /// Slurm: extra sbatch arguments (partition, account, time).
    pub sbatch_args: Vec<String>,
}

/// What an executor does on this machine and tells its user. Every method has a default:
/// runs without progress or a way to stop them, and silence.
pub trait ExecHooks {
    /// Runs every task of `sweep` here, `jobs` whole runs at once with `threads` threads
    /// each, to the end (an error when a run failed, was stopped or is held by another
    /// process). Default: [`run_local`] with no stop and no progress; the CLI overrides it
    /// with a progress bar and Ctrl-C.
    fn run_here(&mut self, sweep: &SweepDir, jobs: usize, threads: usize) -> Result<()> {
        let never = AtomicBool::new(false);
        let summary = run_local(sweep, jobs, threads, &never, &|_| {})?;
        finish_local(sweep, &summary, &mut |l| self.note(l))
    }
    /// What the executor did, for the record (the CLI prints it on stdout): a submitted
    /// job array, a script written but not submitted.
    fn say(&mut self, _line: &str) {}
    /// A line on the side (the CLI prints it on stderr): nothing to submit, runs another
    /// process held that are done by now.
    fn note(&mut self, _line: &str) {}
}

/// Every default: no progress, nothing said.
impl ExecHooks for Quiet {}

impl Executor {
    /// Checks the values before anything is written.
    pub fn check(&self) -> Result<()> {
        for (flag, v) in [("--jobs", self.jobs), ("--threads", self.threads)] {
            if let Some(n) = v {
                if n == 0 || n > 1024 {
                    return Err(Error::input(format!("{flag} {n}: expected 1..=1024")));
                }
            }
        }
        if self.kind == ExecutorKind::Local && (self.dry_run || !self.sbatch_args.is_empty()) {
            return Err(Error::input(
                "--dry-run and --sbatch-arg go with --executor slurm",
            ));
        }
        Ok(())
    }

    /// Checks, before the sweep folder `out` is written, that the executor can use it (a
    /// Slurm array script must be able to name it).
    pub fn check_out(&self, out: &Path) -> Result<()> {
        if self.kind == ExecutorKind::Slurm {
            check_folder(&std::path::absolute(out).map_err(|e| Error::io(out, e))?)?;
        }
        Ok(())
    }

    /// Whether a stage's sweeps are handed over all at once: a cluster runs their arrays
    /// side by side; local cores take one sweep at a time.
    pub fn all_at_once(&self) -> bool {
        self.kind != ExecutorKind::Local
    }

    /// Executes every task of the sweep folder: locally to the end, or by submitting the
    /// array. Returns whether every run is done here and now.
    pub fn execute(&self, sweep: &SweepDir, hooks: &mut dyn ExecHooks) -> Result<bool> {
        match self.kind {
            ExecutorKind::Local => {
                let jobs = self
                    .jobs
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
                hooks.run_here(sweep, jobs, self.threads.unwrap_or(1))?;
                Ok(true)
            }
            ExecutorKind::Slurm => {
                if !self.dry_run && all_done(sweep) {
                    hooks.note(&format!(
                        "nothing to submit to Slurm: all {} runs of {} are done",
                        sweep.len(),
                        sweep.path.display()
                    ));
                    return Ok(true);
                }
                self.submit_array(sweep, hooks)?;
                Ok(false)
            }
        }
    }

    /// Submits the sweep's job array (or writes its script, `dry_run`) and says so.
    fn submit_array(&self, sweep: &SweepDir, hooks: &mut dyn ExecHooks) -> Result<Option<String>> {
        let opts = SlurmOptions {
            sbatch_args: self.sbatch_args.clone(),
            max_parallel: self.jobs,
            cpus_per_task: self.threads.unwrap_or(1),
            dry_run: self.dry_run,
            exe: None,
        };
        let abs = std::path::absolute(&sweep.path).map_err(|e| Error::io(&sweep.path, e))?;
        let s = submit(&abs, sweep.len(), &opts)?;
        hooks.say(&match &s.job_id {
            Some(id) => format!(
                "submitted job array {id} ({} tasks, script {}); follow it with `hexevo sweep status {}`",
                sweep.len(),
                s.script.display(),
                sweep.path.display()
            ),
            None => format!(
                "wrote {} ({} tasks); not submitted (--dry-run)",
                s.script.display(),
                sweep.len()
            ),
        });
        Ok(s.job_id)
    }

    /// Executes every task of the sweep folders and returns when all are done: locally, or
    /// by submitting the arrays and waiting for them (polling `squeue`); a task that did not
    /// finish is an error naming `sweep status`. `dry_run` is an error: nothing would run.
    pub fn execute_and_wait(&self, sweeps: &[SweepDir], hooks: &mut dyn ExecHooks) -> Result<()> {
        if self.kind == ExecutorKind::Local {
            for sweep in sweeps {
                self.execute(sweep, hooks)?;
            }
            return Ok(());
        }
        if self.dry_run {
            return Err(Error::input(
                "--dry-run: this command needs each sweep's runs before it can go on; leave --dry-run out",
            ));
        }
        // Every array first, so that the cluster runs them side by side; then wait for each.
        // A finished sweep submits nothing.
        let sweeps: Vec<&SweepDir> = sweeps.iter().filter(|s| !all_done(s)).collect();
        let mut ids = Vec::new();
        for sweep in &sweeps {
            ids.push(
                self.submit_array(sweep, hooks)?
                    .expect("a submitted array has a job id"),
            );
        }
        for (sweep, id) in sweeps.iter().zip(&ids) {
            wait_for_job(id, std::time::Duration::from_secs(30 * 24 * 3600))?;
            let status = sweep.status();
            let left = status.len() - done_count(&status);
            if left > 0 {
                return Err(Error::Io(format!(
                    "job {id} ended with {left} of {} runs not done; see `hexevo sweep status {}`, then run the same command again",
                    sweep.len(),
                    sweep.path.display()
                )));
            }
        }
        Ok(())
    }
}

/// Whether every run of the sweep is done (as `sweep status` reads it).
fn all_done(sweep: &SweepDir) -> bool {
    let status = sweep.status();
    done_count(&status) == status.len()
}

/// How many runs of a sweep's `status` are done.
fn done_count(status: &[TaskStatus]) -> usize {
    status.iter().filter(|s| s.state == TaskState::Done).count()
}

/// Turns the summary of a local execution ([`run_local`]) into its outcome: an error when
/// it was interrupted, a run failed or another process still writes a run; `note` hears
/// of the held runs that are done by now.
pub fn finish_local(
    sweep: &SweepDir,
    summary: &LocalSummary,
    note: &mut dyn FnMut(&str),
) -> Result<()> {
    let n = sweep.len();
    if summary.interrupted {
        return Err(Error::Interrupted(format!(
            "interrupted; every run is checkpointed: re-run the same command to continue ({} of {n} done)",
            done_count(&sweep.status())
        )));
    }
    if summary.failed > 0 {
        return Err(Error::Io(format!(
            "{} of {n} runs failed; see `hexevo sweep status {}`",
            summary.failed,
            sweep.path.display()
        )));
    }
    // A run another process held may be done by now; the others are still running there.
    let status = sweep.status();
    let elsewhere: Vec<&TaskEntry> = summary
        .held
        .iter()
        .filter(|t| status[t.index].state != TaskState::Done)
        .collect();
    if !elsewhere.is_empty() {
        let done = done_count(&status);
        return Err(Error::Busy(format!(
            "sweep {:?}: {done} of {n} runs done, {} running elsewhere (being written by another hexevo process): {}; run the same command again once it ends",
            sweep.list.name,
            elsewhere.len(),
            list_dirs(&elsewhere)
        )));
    }
    if !summary.held.is_empty() {
        note(&format!(
            "{} run(s) were held by another hexevo process and are done: {}",
            summary.held.len(),
            list_dirs(&summary.held.iter().collect::<Vec<_>>())
        ));
    }
    Ok(())
}

/// The run folders of `tasks`, the first few of them.
fn list_dirs(tasks: &[&TaskEntry]) -> String {
    const SHOWN: usize = 5;
    let mut s = tasks
        .iter()
        .take(SHOWN)
        .map(|t| t.dir.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    if tasks.len() > SHOWN {
        s += &format!(" and {} more", tasks.len() - SHOWN);
    }
    s
}
