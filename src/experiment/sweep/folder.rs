//! A sweep folder on disk: its tasks' inputs, running one task under its run folder's lock,
//! and every task's state as `status`, `run` and `collect` read it.

use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Serialize;

use super::{read_task_list, TaskEntry, TaskList};
use crate::error::{Error, Result};
use crate::experiment::config::{environment_toml, parse_environment, ExperimentConfig};
use crate::experiment::fsutil::write_atomic;
use crate::experiment::lock::RunLock;
use crate::experiment::run::{run_evolution, FolderState, Progress, RunDir};
use crate::ga::Summary;
use crate::sim::Environment;

/// A sweep folder on disk.
#[derive(Clone, Debug)]
pub struct SweepDir {
    /// Its path.
    pub path: PathBuf,
    /// Its task list.
    pub list: TaskList,
}

/// What a task's run folder should hold: its resolved configuration and environment.
#[derive(Clone, Debug)]
pub struct TaskInputs {
    /// The cell's configuration with the task's seed.
    pub config: ExperimentConfig,
    /// The environment.
    pub env: Environment,
}

/// The state of one task's run folder.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TaskState {
    /// Every generation evaluated and the best design written.
    Done,
    /// Some generations evaluated (resumable), or a run in progress.
    Partial,
    /// No generation evaluated yet.
    NotStarted,
    /// The run folder is not what a run writes (with the line saying what and where):
    /// `sweep run` redoes it from scratch.
    Damaged,
    /// The last attempt failed (with its error line).
    Failed,
}

/// One task's state for `status`.
#[derive(Clone, Debug, Serialize)]
pub struct TaskStatus {
    /// Task index.
    pub index: usize,
    /// Run folder, relative to the sweep folder.
    pub dir: String,
    /// State.
    pub state: TaskState,
    /// Generations evaluated.
    pub generations_done: u32,
    /// Generations configured.
    pub generations: u32,
    /// The last error line of a failed task, or what is wrong with a damaged run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// What running a task did.
#[derive(Clone, Debug)]
pub struct TaskOutcome {
    /// Whether the run was already finished (nothing was done).
    pub skipped: bool,
    /// The run folder was damaged (this says how) and was redone from scratch.
    pub redone: Option<String>,
    /// Whether it was stopped (Ctrl-C) before its end; its folder is resumable.
    pub interrupted: bool,
    /// Generations it has now.
    pub generations: u32,
    /// The last generation's summary, if this invocation evaluated one.
    pub last: Option<Summary>,
}

impl SweepDir {
    /// Opens a sweep folder.
    pub fn open(path: &Path) -> Result<Self> {
        Ok(Self {
            path: path.to_path_buf(),
            list: read_task_list(path)?,
        })
    }

    /// Number of tasks.
    pub fn len(&self) -> usize {
        self.list.tasks.len()
    }

    /// Whether the sweep has no task.
    pub fn is_empty(&self) -> bool {
        self.list.tasks.is_empty()
    }

    /// Task `index`, or an error naming the valid range.
    pub fn task(&self, index: usize) -> Result<&TaskEntry> {
        self.list.tasks.get(index).ok_or_else(|| {
            Error::input(format!(
                "--index {index}: {} has tasks 0..={}",
                self.path.display(),
                self.len().saturating_sub(1)
            ))
        })
    }

    /// A task's run folder.
    pub fn run_path(&self, t: &TaskEntry) -> PathBuf {
        self.path.join(&t.dir)
    }

    /// The resolved configuration of a cell.
    pub fn cell_config(&self, cell: &str) -> Result<ExperimentConfig> {
        let p = self.path.join("cells").join(cell).join("config.toml");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        ExperimentConfig::from_resolved(&text, &p.display().to_string())
    }

    /// What task `t`'s run folder must hold.
    pub fn task_inputs(&self, t: &TaskEntry) -> Result<TaskInputs> {
        let mut config = self.cell_config(&t.cell)?;
        config.seed = t.seed;
        let p = self
            .path
            .join("environments")
            .join(format!("{}.toml", t.env));
        let text = std::fs::read_to_string(&p)
            .map_err(|e| Error::input(format!("{}: {e}", p.display())))?;
        let env = parse_environment(&text, &p.display().to_string(), &config)?;
        let config = config.in_environment(&env);
        Ok(TaskInputs { config, env })
    }

    fn failed_path(&self, index: usize) -> PathBuf {
        self.path.join("failed").join(format!("{index}.txt"))
    }

    /// Checks that an existing run folder holds exactly this task's configuration and
    /// environment (not a run of another plan); a file not written yet is no evidence.
    fn check_foreign(&self, run: &Path, inputs: &TaskInputs) -> Result<()> {
        for (name, want) in [
            ("config.toml", inputs.config.to_toml()),
            ("environment.toml", environment_toml(&inputs.env)),
        ] {
            let p = run.join(name);
            match std::fs::read_to_string(&p) {
                Ok(t) if t == want => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Ok(_) => {
                    return Err(Error::input(format!(
                    "{}: {name} is not this sweep's (a run of another plan); move the folder away",
                    run.display()
                )))
                }
                Err(e) => return Err(Error::input(format!("{}: {e}", p.display()))),
            }
        }
        Ok(())
    }

    /// Runs task `index` to its end on the current rayon pool, holding its run folder's
    /// lock from before it reads the folder: skipped when finished, resumed from its
    /// checkpoint when partial, started afresh when not started or damaged (everything in
    /// the folder but the lock file is removed first). A run another process holds is
    /// [`Error::Busy`] ("running elsewhere"), and nothing is written. A failure is recorded
    /// in `failed/<index>.txt` for `status`.
    pub fn run_task(&self, index: usize, progress: &mut dyn Progress) -> Result<TaskOutcome> {
        let t = self.task(index)?.clone();
        let result = self.run_task_inner(&t, progress);
        let fp = self.failed_path(index);
        match &result {
            Err(Error::Interrupted(_) | Error::Busy(_)) => {}
            Err(e) => {
                let _ = std::fs::create_dir_all(self.path.join("failed"));
                let _ = write_atomic(&fp, format!("{e}\n").as_bytes());
            }
            Ok(_) => {
                if fp.exists() {
                    let _ = std::fs::remove_file(&fp);
                }
            }
        }
        result
    }

    fn run_task_inner(&self, t: &TaskEntry, progress: &mut dyn Progress) -> Result<TaskOutcome> {
        let inputs = self.task_inputs(t)?;
        let run = self.run_path(t);
        std::fs::create_dir_all(&run).map_err(|e| Error::io(&run, e))?;
        let lock = RunLock::acquire(&run)?;
        let total = inputs.config.ga.generations;
        let (rd, redone) = match self.run_state(t, &inputs) {
            RunState::Foreign(e) => return Err(e),
            RunState::Folder(FolderState::Done(r)) => {
                return Ok(TaskOutcome {
                    skipped: true,
                    redone: None,
                    interrupted: false,
                    generations: r.generations_done(),
                    last: None,
                })
            }
            RunState::Folder(FolderState::Partial(_)) => (RunDir { path: run.clone() }, None),
            RunState::Folder(state) => {
                // Nothing to keep (not started), or nothing to trust (damaged).
                let redone = match state {
                    FolderState::Damaged(why) => Some(why),
                    _ => None,
                };
                RunDir::clear(&lock)?;
                let rd = RunDir::create_locked(&lock, &inputs.config, &inputs.env)?;
                (rd, redone)
            }
        };
        let r = run_evolution(&rd, lock, progress)?;
        if r.interrupted {
            return Err(Error::Interrupted(format!(
                "{}: interrupted with {} of {total} generations done",
                run.display(),
                r.generations
            )));
        }
        Ok(TaskOutcome {
            skipped: false,
            redone,
            interrupted: false,
            generations: r.generations,
            last: r.last,
        })
    }

    /// The state of task `t`'s run folder ([`RunDir::state`]), or why it is not this
    /// task's: the one reading that `status`, `run` and `collect` share.
    pub(super) fn run_state(&self, t: &TaskEntry, inputs: &TaskInputs) -> RunState {
        let run = self.run_path(t);
        match self.check_foreign(&run, inputs) {
            Err(e) if run.join("config.toml").is_file() => RunState::Foreign(e),
            _ => RunState::Folder(RunDir { path: run }.state()),
        }
    }

    /// The state of every task, from the files alone (any executor, any machine).
    pub fn status(&self) -> Vec<TaskStatus> {
        self.list
            .tasks
            .par_iter()
            .map(|t| {
                let generations = self.cell_config(&t.cell).map_or(0, |c| c.ga.generations);
                let failed = std::fs::read_to_string(self.failed_path(t.index))
                    .ok()
                    .map(|e| e.lines().last().unwrap_or_default().to_string());
                let state = match self.task_inputs(t) {
                    Ok(inputs) => self.run_state(t, &inputs),
                    Err(e) => RunState::Foreign(e),
                };
                let done = match &state {
                    RunState::Folder(FolderState::Done(r) | FolderState::Partial(r)) => {
                        r.generations_done()
                    }
                    _ => 0,
                };
                let (state, error) = match state {
                    RunState::Folder(FolderState::Done(_)) => (TaskState::Done, None),
                    _ if failed.is_some() => (TaskState::Failed, failed),
                    RunState::Foreign(e) => (TaskState::Failed, Some(e.to_string())),
                    RunState::Folder(FolderState::Damaged(why)) => (TaskState::Damaged, Some(why)),
                    RunState::Folder(FolderState::Partial(_)) => (TaskState::Partial, None),
                    RunState::Folder(FolderState::NotStarted) => (TaskState::NotStarted, None),
                };
                TaskStatus {
                    index: t.index,
                    dir: t.dir.clone(),
                    state,
                    generations_done: done,
                    generations,
                    error,
                }
            })
            .collect()
    }
}

/// A task's run folder as `status`, `run` and `collect` read it.
// Not boxed: one lives per task while it is read, and every caller matches into it.
#[allow(clippy::large_enum_variant)]
pub(super) enum RunState {
    /// Its state.
    Folder(FolderState),
    /// It holds another plan's run (or the sweep's own files are unreadable): never read,
    /// never overwritten.
    Foreign(Error),
}
