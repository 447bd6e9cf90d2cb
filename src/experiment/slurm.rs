//! The Slurm executor of a sweep: one job array whose task `i` runs
//! `hexevo sweep task DIR --index i`, submitted with `sbatch`.
//!
//! hexevo uses Slurm as university clusters run it: a shared filesystem (the sweep folder
//! and the hexevo binary are at the same absolute paths on every node), one `sbatch` of a
//! job array, no scheduler of its own and no accounting database (no `sacct`). Every task
//! is resumable by itself (a finished run is skipped, an interrupted one resumes from its
//! checkpoint), so re-submitting the same array after a cancelled or pre-empted task
//! completes the sweep and changes nothing already done.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::experiment::fsutil::write_atomic;

/// Where the array script goes, relative to the sweep folder.
pub const SCRIPT: &str = "slurm/array.sbatch";
/// Where the tasks' output files go, relative to the sweep folder.
pub const LOGS: &str = "slurm/logs";

/// How to build and submit the job array.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmOptions {
    /// Extra `sbatch` options (partition, account, time, ...), each one argument such as
    /// `--partition=short`. Written into the script as `#SBATCH` lines, so re-submitting
    /// the script by hand gives the same job.
    pub sbatch_args: Vec<String>,
    /// At most this many tasks run at once (the `%M` of `--array=0-N%M`); `None`: no limit
    /// beyond the cluster's.
    pub max_parallel: Option<usize>,
    /// CPUs per task (`--cpus-per-task`); each run's GA uses that many threads. At least 1.
    pub cpus_per_task: usize,
    /// Write the script without submitting it.
    pub dry_run: bool,
    /// The hexevo binary the tasks run; `None`: this process's own executable
    /// ([`std::env::current_exe`]). It must be at the same path on the compute nodes.
    pub exe: Option<PathBuf>,
}

impl Default for SlurmOptions {
    fn default() -> Self {
        SlurmOptions {
            sbatch_args: Vec::new(),
            max_parallel: None,
            cpus_per_task: 1,
            dry_run: false,
            exe: None,
        }
    }
}

/// What [`submit`] did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submitted {
    /// The array script (absolute path), `DIR/slurm/array.sbatch`.
    pub script: PathBuf,
    /// The job id `sbatch` gave the array; `None` for a dry run.
    pub job_id: Option<String>,
}

/// Writes `DIR/slurm/array.sbatch` for `tasks` tasks (indices `0..tasks`) and, unless
/// `opts.dry_run`, submits it with `sbatch --parsable` and returns the job id.
///
/// `sweep_dir` must exist (it holds `sweep.json`, written by the caller). Errors are one
/// line: a path or option the script cannot carry (exit 2), or `sbatch` missing or
/// refusing the job, with its own message (exit 1).
pub fn submit(sweep_dir: &Path, tasks: usize, opts: &SlurmOptions) -> Result<Submitted> {
    let dir = std::fs::canonicalize(sweep_dir).map_err(|e| Error::io(sweep_dir, e))?;
    let exe = match &opts.exe {
        Some(exe) => std::path::absolute(exe).map_err(|e| Error::io(exe, e))?,
        None => std::env::current_exe().map_err(|e| {
            Error::Io(format!(
                "cannot find the hexevo executable for the Slurm tasks: {e}"
            ))
        })?,
    };
    let text = array_script(&dir, &exe, tasks, opts)?;
    let logs = dir.join(LOGS);
    std::fs::create_dir_all(&logs).map_err(|e| Error::io(&logs, e))?;
    let script = dir.join(SCRIPT);
    write_atomic(&script, text.as_bytes())?;
    if opts.dry_run {
        return Ok(Submitted {
            script,
            job_id: None,
        });
    }
    let out = run_slurm(
        Command::new("sbatch").arg("--parsable").arg(&script),
        "sbatch",
    )?;
    if !out.status.success() {
        return Err(Error::Io(format!(
            "sbatch refused {}: {}",
            script.display(),
            first_line(&out)
        )));
    }
    // `--parsable` prints "JOBID" or "JOBID;CLUSTER".
    let stdout = String::from_utf8_lossy(&out.stdout);
    let id = stdout
        .trim()
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_string();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        return Err(Error::Io(format!(
            "sbatch accepted {} but printed no job id (got {:?})",
            script.display(),
            stdout.trim()
        )));
    }
    Ok(Submitted {
        script,
        job_id: Some(id),
    })
}

/// The text of the array script: `#SBATCH` options, then one task's command.
///
/// `dir` and `exe` must be absolute (every node sees the same shared filesystem).
pub fn array_script(dir: &Path, exe: &Path, tasks: usize, opts: &SlurmOptions) -> Result<String> {
    if tasks == 0 {
        return Err(Error::input(
            "the sweep has no tasks: nothing to submit to Slurm",
        ));
    }
    if opts.cpus_per_task == 0 {
        return Err(Error::input("--cpus-per-task: must be at least 1"));
    }
    if opts.max_parallel == Some(0) {
        return Err(Error::input(
            "the Slurm array's parallel limit (%M) must be at least 1",
        ));
    }
    debug_assert!(dir.is_absolute() && exe.is_absolute());
    check_folder(dir)?;
    let dir_str = utf8(dir, "sweep folder")?;
    let exe_str = utf8(exe, "hexevo executable")?;
    // In --output, `%` starts a pattern (`%a` is the task, `%A` the job); `%%` is a `%`.
    let logs = format!("{}/{LOGS}", dir_str).replace('%', "%%");
    let last = tasks - 1;
    let array = match opts.max_parallel {
        Some(m) => format!("0-{last}%{m}"),
        None => format!("0-{last}"),
    };
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut s = String::from("#!/bin/sh\n");
    s += &format!(
        "#SBATCH --job-name={}\n",
        quote_spaces(&format!("hexevo-{name}"))
    );
    s += &format!("#SBATCH --array={array}\n");
    s += &format!("#SBATCH --cpus-per-task={}\n", opts.cpus_per_task);
    // One file per task and submission, so a re-submission keeps the earlier task's log.
    s += &format!(
        "#SBATCH {}\n",
        quote_spaces(&format!("--output={logs}/task-%a.job-%A.out"))
    );
    for arg in &opts.sbatch_args {
        s += &format!("#SBATCH {}\n", sbatch_word(arg)?);
    }
    s += &format!(
        "#\n# Written by hexevo sweep run --executor slurm: {tasks} task(s), one run each.\n\
         # Tasks are resumable; to finish an interrupted sweep, submit again: sbatch {}\n\
         # `sweep task` runs with SLURM_CPUS_PER_TASK threads (results do not depend on it).\n\
         set -eu\n\
         exec {} sweep task {} --index \"$SLURM_ARRAY_TASK_ID\"\n",
        sh_quote(&format!("{dir_str}/{SCRIPT}")),
        sh_quote(exe_str),
        sh_quote(dir_str),
    );
    Ok(s)
}

/// Waits until job `job_id` (all its array tasks) has left the queue, polling
/// `squeue -h -j ID` every half second; an error after `timeout`.
///
/// Without accounting (no slurmdbd) this says the job ended, not how: each task's result is
/// in its run folder (`hexevo sweep status`).
pub fn wait_for_job(job_id: &str, timeout: Duration) -> Result<()> {
    let start = Instant::now();
    loop {
        let out = run_slurm(
            Command::new("squeue").args(["-h", "-o", "%i", "-j", job_id]),
            "squeue",
        )?;
        let stdout = String::from_utf8_lossy(&out.stdout);
        if out.status.success() && stdout.trim().is_empty() {
            return Ok(());
        }
        // Once the controller has purged a finished job (MinJobAge), squeue calls its id
        // invalid: the job has ended too.
        let stderr = String::from_utf8_lossy(&out.stderr);
        if !out.status.success() {
            if stderr.contains("Invalid job id") {
                return Ok(());
            }
            return Err(Error::Io(format!(
                "squeue -j {job_id}: {}",
                first_line(&out)
            )));
        }
        if start.elapsed() >= timeout {
            let left = stdout.lines().count();
            return Err(Error::Io(format!(
                "Slurm job {job_id} still has {left} task(s) queued or running after {} s",
                timeout.as_secs()
            )));
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

/// Checks that the array script can name `dir` (call it before writing a sweep folder, so a
/// folder Slurm cannot carry is refused with nothing written).
///
/// sbatch reads `#SBATCH` lines itself (not through a shell): it splits them at whitespace
/// outside double quotes, so a double quote, a backslash or a line break in the path cannot
/// be carried; such a folder is refused, not misread.
pub fn check_folder(dir: &Path) -> Result<()> {
    let s = utf8(dir, "sweep folder")?;
    match s.chars().find(|c| UNCARRIED.contains(*c)) {
        Some(c) => Err(Error::input(format!(
            "{}: the Slurm array script cannot carry a sweep folder whose path has {c:?}; \
             use a folder path without double quotes, backslashes or line breaks",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// Runs a Slurm client command, naming it (and what to do) when it is not installed.
fn run_slurm(cmd: &mut Command, name: &str) -> Result<Output> {
    cmd.output().map_err(|e| {
        if e.kind() == ErrorKind::NotFound {
            Error::Io(format!(
                "{name} not found: --executor slurm needs Slurm's client commands on PATH \
                 (run on a cluster's login node, or start a one-node cluster with \
                 scripts/slurm-cluster.sh)"
            ))
        } else {
            Error::Io(format!("cannot run {name}: {e}"))
        }
    })
}

/// The first non-empty line a command wrote to stderr (or stdout), for a one-line error.
fn first_line(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr);
    let std = String::from_utf8_lossy(&out.stdout);
    err.lines()
        .chain(std.lines())
        .map(str::trim)
        .find(|l| !l.is_empty())
        .map(|l| l.strip_prefix("sbatch: error: ").unwrap_or(l).to_string())
        .unwrap_or_else(|| format!("exit status {}", out.status))
}

fn utf8<'a>(p: &'a Path, what: &str) -> Result<&'a str> {
    p.to_str()
        .ok_or_else(|| Error::input(format!("{}: the {what}'s path is not UTF-8", p.display())))
}

/// Characters a `#SBATCH` line cannot carry (sbatch has no escape for them there).
const UNCARRIED: &str = "\"\\\n\r";

/// One `#SBATCH` argument given by the user (`--sbatch-arg`), checked and quoted.
fn sbatch_word(arg: &str) -> Result<String> {
    if let Some(c) = arg.chars().find(|c| UNCARRIED.contains(*c)) {
        return Err(Error::input(format!(
            "--sbatch-arg {arg:?}: cannot carry {c:?} into the array script; \
             expected one sbatch option such as --partition=short"
        )));
    }
    if arg.is_empty() {
        return Err(Error::input(
            "--sbatch-arg: empty; expected one sbatch option such as --partition=short",
        ));
    }
    Ok(quote_spaces(arg))
}

/// sbatch splits a `#SBATCH` line at whitespace outside double quotes: an argument with
/// whitespace is double-quoted whole (it has no double quote: see [`UNCARRIED`]).
fn quote_spaces(arg: &str) -> String {
    if arg.chars().any(char::is_whitespace) {
        format!("\"{arg}\"")
    } else {
        arg.to_string()
    }
}

/// Quotes a word for `sh`: single quotes, with each `'` written as `'\''`.
fn sh_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts() -> SlurmOptions {
        SlurmOptions::default()
    }

    #[test]
    fn script_has_the_array_options_and_the_task_command() {
        let o = SlurmOptions {
            max_parallel: Some(3),
            cpus_per_task: 2,
            sbatch_args: vec!["--partition=short".into(), "--time=01:00:00".into()],
            ..opts()
        };
        let s = array_script(Path::new("/data/sw"), Path::new("/opt/bin/hexevo"), 8, &o).unwrap();
        let want = "#!/bin/sh\n\
            #SBATCH --job-name=hexevo-sw\n\
            #SBATCH --array=0-7%3\n\
            #SBATCH --cpus-per-task=2\n\
            #SBATCH --output=/data/sw/slurm/logs/task-%a.job-%A.out\n\
            #SBATCH --partition=short\n\
            #SBATCH --time=01:00:00\n";
        assert!(s.starts_with(want), "{s}");
        assert!(
            s.ends_with(
                "exec '/opt/bin/hexevo' sweep task '/data/sw' --index \"$SLURM_ARRAY_TASK_ID\"\n"
            ),
            "{s}"
        );
        assert!(
            s.contains("submit again: sbatch '/data/sw/slurm/array.sbatch'\n"),
            "{s}"
        );
        // All #SBATCH lines come before the first command: sbatch stops reading them there.
        let first_cmd = s.lines().position(|l| !l.starts_with('#')).unwrap();
        assert!(s.lines().skip(first_cmd).all(|l| !l.starts_with("#SBATCH")));
    }

    #[test]
    fn no_limit_gives_a_plain_range_and_one_task_is_0_0() {
        let s = array_script(Path::new("/d"), Path::new("/x"), 1, &opts()).unwrap();
        assert!(s.contains("#SBATCH --array=0-0\n"), "{s}");
        assert!(s.contains("#SBATCH --cpus-per-task=1\n"), "{s}");
    }

    #[test]
    fn percent_in_the_folder_is_escaped_in_output_and_quotes_in_the_exe_survive_sh() {
        let s = array_script(Path::new("/d/50%"), Path::new("/o'k/hexevo"), 2, &opts()).unwrap();
        assert!(
            s.contains("#SBATCH --output=/d/50%%/slurm/logs/task-%a.job-%A.out\n"),
            "{s}"
        );
        assert!(
            s.contains("exec '/o'\\''k/hexevo' sweep task '/d/50%'"),
            "{s}"
        );
    }

    #[test]
    fn a_folder_with_spaces_is_quoted_in_sbatch_lines_and_for_sh() {
        let s = array_script(Path::new("/my runs/it's"), Path::new("/x"), 2, &opts()).unwrap();
        assert!(s.contains("#SBATCH --job-name=hexevo-it's\n"), "{s}");
        assert!(
            s.contains("#SBATCH \"--output=/my runs/it's/slurm/logs/task-%a.job-%A.out\"\n"),
            "{s}"
        );
        assert!(s.contains("sweep task '/my runs/it'\\''s' --index"), "{s}");
    }

    #[test]
    fn sbatch_args_with_spaces_are_quoted_and_unsafe_ones_refused() {
        let o = SlurmOptions {
            sbatch_args: vec!["--comment=a b".into()],
            ..opts()
        };
        let s = array_script(Path::new("/d"), Path::new("/x"), 2, &o).unwrap();
        assert!(s.contains("#SBATCH \"--comment=a b\"\n"), "{s}");
        for bad in ["--comment=\"x\"", "--a\n#SBATCH --b", "x\\y", ""] {
            let o = SlurmOptions {
                sbatch_args: vec![bad.into()],
                ..opts()
            };
            let e = array_script(Path::new("/d"), Path::new("/x"), 2, &o).unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().starts_with("--sbatch-arg"), "{e}");
            assert!(!e.to_string().contains('\n') || bad.contains('\n'), "{e}");
        }
    }

    #[test]
    fn bad_counts_and_folders_are_one_line_input_errors() {
        let x = Path::new("/x");
        let cases = [
            (Path::new("/d"), 0, opts(), "no tasks"),
            (
                Path::new("/d"),
                2,
                SlurmOptions {
                    cpus_per_task: 0,
                    ..opts()
                },
                "--cpus-per-task",
            ),
            (
                Path::new("/d"),
                2,
                SlurmOptions {
                    max_parallel: Some(0),
                    ..opts()
                },
                "%M",
            ),
            (Path::new("/my\"runs/d"), 2, opts(), "/my\"runs/d"),
        ];
        for (dir, n, o, want) in cases {
            let e = array_script(dir, x, n, &o).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{e}");
            assert!(e.to_string().contains(want), "{e}");
            assert!(!e.to_string().contains('\n'), "{e}");
        }
    }

    #[test]
    fn dry_run_writes_the_script_and_log_folder_and_submits_nothing() {
        let tmp = tempfile::tempdir().unwrap();
        let o = SlurmOptions {
            dry_run: true,
            exe: Some(PathBuf::from("/usr/local/bin/hexevo")),
            ..opts()
        };
        let sub = submit(tmp.path(), 4, &o).unwrap();
        let dir = std::fs::canonicalize(tmp.path()).unwrap();
        assert_eq!(sub.job_id, None);
        assert_eq!(sub.script, dir.join("slurm/array.sbatch"));
        assert!(dir.join("slurm/logs").is_dir());
        let text = std::fs::read_to_string(&sub.script).unwrap();
        assert_eq!(
            text,
            array_script(&dir, Path::new("/usr/local/bin/hexevo"), 4, &o).unwrap()
        );
        // Nothing but the script and the log folder (no temporary file left behind).
        let names: Vec<_> = std::fs::read_dir(dir.join("slurm"))
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    #[test]
    fn a_missing_sweep_folder_is_named() {
        let e = submit(Path::new("/nonexistent/sweep"), 2, &opts()).unwrap_err();
        assert!(e.to_string().starts_with("/nonexistent/sweep: "), "{e}");
    }
}
