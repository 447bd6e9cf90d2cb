//! Slurm executor of a sweep: a stand-in with the agreed interface until the Slurm
//! executor lands; it writes nothing and submits nothing.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// How a sweep's job array is submitted.
#[derive(Clone, Debug, Default)]
pub struct SlurmOptions {
    /// Extra `sbatch` arguments (partition, account, time), passed as they are.
    pub sbatch_args: Vec<String>,
    /// Tasks that may run at once (the `%M` of `--array`); `None` for no limit.
    pub max_parallel: Option<usize>,
    /// `--cpus-per-task` (the threads of each run).
    pub cpus_per_task: usize,
    /// Write the script without submitting it.
    pub dry_run: bool,
    /// The hexevo binary the tasks run (default: this one).
    pub exe: Option<PathBuf>,
}

/// What a submission did.
#[derive(Clone, Debug)]
pub struct Submitted {
    /// The array script (`DIR/slurm/array.sbatch`).
    pub script: PathBuf,
    /// The job id `sbatch` printed; `None` after a dry run.
    pub job_id: Option<String>,
}

/// Writes `DIR/slurm/array.sbatch` for `tasks` tasks and submits it.
pub fn submit(sweep_dir: &Path, tasks: usize, opts: &SlurmOptions) -> Result<Submitted> {
    let _ = (sweep_dir, tasks, opts);
    Err(Error::input(
        "--executor slurm: not built yet in this build of hexevo",
    ))
}

/// Checks that the array script can name `dir` (call it before writing a sweep folder, so a
/// folder Slurm cannot carry is refused with nothing written).
pub fn check_folder(dir: &Path) -> Result<()> {
    let _ = dir;
    Ok(())
}
