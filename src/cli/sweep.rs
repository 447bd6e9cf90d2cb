//! `hexevo sweep run|task|status|collect`: thin wiring over `experiment::sweep`.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use clap::{Args, Subcommand, ValueEnum};

use super::args::print_json;
use crate::error::{Error, Result};
use crate::experiment::pipeline::executor::{finish_local, ExecHooks, Executor, ExecutorKind};
use crate::experiment::sweep::{run_local, SweepDir, SweepEvent, SweepPlan, TaskState};

/// `hexevo sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: SweepCommand,
}

/// The `sweep` subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Run a plan (seeds x environments x every [grid] combination) into a sweep folder, on
    /// every local core or as a Slurm job array; re-running it resumes.
    Run(SweepRunArgs),
    /// Run one task of a sweep folder (what each Slurm array task runs): skipped when
    /// finished or written by another process, resumed when partial, redone when damaged.
    Task(SweepTaskArgs),
    /// Count done, partial, not started, damaged and failed runs of a sweep folder.
    Status(SweepStatusArgs),
    /// Write runs.csv, curves.csv, summary.md and one learning-curve figure per cell.
    Collect(SweepCollectArgs),
}

/// Where the runs of a sweep execute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ExecutorArg {
    /// Whole runs in parallel on this machine, one per thread.
    Local,
    /// A Slurm job array (`sbatch`), one task per run, on a shared filesystem.
    Slurm,
}

/// How a sweep (or the paper) is executed.
#[derive(Debug, Clone, Args)]
pub struct ExecArgs {
    /// Where the runs execute.
    #[arg(long, value_enum, default_value = "local")]
    pub executor: ExecutorArg,
    /// Runs at once (local: default all cores; slurm: the array's %M limit, default none).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Threads per run (local: the runs share a pool of jobs x N threads, default N = 1;
    /// slurm: --cpus-per-task, default 1).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Slurm: write DIR/slurm/array.sbatch without submitting it.
    #[arg(long)]
    pub dry_run: bool,
    /// Slurm: an extra sbatch argument (partition, account, time), e.g.
    /// --sbatch-arg=--partition=short; repeatable.
    #[arg(long, value_name = "ARG", allow_hyphen_values = true)]
    pub sbatch_arg: Vec<String>,
}

impl ExecArgs {
    /// The executor these flags ask for.
    pub fn executor(&self) -> Executor {
        Executor {
            kind: match self.executor {
                ExecutorArg::Local => ExecutorKind::Local,
                ExecutorArg::Slurm => ExecutorKind::Slurm,
            },
            jobs: self.jobs,
            threads: self.threads,
            dry_run: self.dry_run,
            sbatch_args: self.sbatch_arg.clone(),
        }
    }
}

/// The CLI's [`ExecHooks`]: local runs with a progress bar (plain lines when stderr is no
/// terminal) and Ctrl-C; what was submitted on stdout, notes on stderr.
pub struct Terminal;

impl ExecHooks for Terminal {
    fn run_here(&mut self, sweep: &SweepDir, jobs: usize, threads: usize) -> Result<()> {
        run_local_with_progress(sweep, jobs, threads)
    }
    fn say(&mut self, line: &str) {
        outln!("{line}");
    }
    fn note(&mut self, line: &str) {
        errln!("{line}");
    }
}

/// `hexevo sweep run`.
#[derive(Debug, Args)]
pub struct SweepRunArgs {
    /// The plan (TOML: name, environments, seeds, generations, population, config, [grid]).
    #[arg(value_name = "PLAN")]
    pub plan: PathBuf,
    /// Sweep folder (absent or empty; or one of this same plan, to resume).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    #[command(flatten)]
    pub exec: ExecArgs,
}

/// `hexevo sweep task`.
#[derive(Debug, Args)]
pub struct SweepTaskArgs {
    /// Sweep folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Task index (0-based, as in sweep.json; the Slurm array task id).
    #[arg(long, value_name = "I")]
    pub index: usize,
    /// Threads of the run (default: SLURM_CPUS_PER_TASK, else 1).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

/// `hexevo sweep status`.
#[derive(Debug, Args)]
pub struct SweepStatusArgs {
    /// Sweep folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Print the counts and every run's state as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `hexevo sweep collect`.
#[derive(Debug, Args)]
pub struct SweepCollectArgs {
    /// Sweep folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
}

static STOP: AtomicBool = AtomicBool::new(false);

/// Runs `hexevo sweep`.
pub fn run(a: SweepArgs) -> Result<()> {
    match a.command {
        SweepCommand::Run(a) => run_plan(a),
        SweepCommand::Task(a) => task(a),
        SweepCommand::Status(a) => status(a),
        SweepCommand::Collect(a) => collect(a),
    }
}

fn run_plan(a: SweepRunArgs) -> Result<()> {
    let exec = a.exec.executor();
    exec.check()?;
    let plan = SweepPlan::load(&a.plan)?;
    let sweep = plan.resolve()?;
    exec.check_out(&a.out)?;
    sweep.prepare(&a.out)?;
    let dir = SweepDir::open(&a.out)?;
    if exec.execute(&dir, &mut Terminal)? {
        outln!(
            "sweep {:?}: all {} runs done in {}; summarise with `hexevo sweep collect {}`",
            dir.list.name,
            dir.len(),
            a.out.display(),
            a.out.display()
        );
    }
    Ok(())
}

/// Runs every task locally with a progress bar over runs on a terminal (done / running /
/// left, ETA), plain lines otherwise; Ctrl-C stops after each run's current generation.
pub fn run_local_with_progress(sweep: &SweepDir, jobs: usize, threads: usize) -> Result<()> {
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::Relaxed));
    let n = sweep.len();
    let already = sweep
        .status()
        .iter()
        .filter(|s| s.state == TaskState::Done)
        .count();
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(n as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos} of {len} runs done, {msg}, eta {eta}",
            )
            .expect("progress template"),
        );
        bar.set_position(already as u64);
        bar.reset_eta();
        bar
    });
    // (done or failed, running, running elsewhere)
    let counts = Mutex::new((0usize, 0usize, 0usize));
    let on_event = |ev: SweepEvent<'_>| {
        let mut c = counts.lock().unwrap();
        let line = match ev {
            SweepEvent::Started(_) => {
                c.1 += 1;
                None
            }
            SweepEvent::Finished(t, o) => {
                c.0 += 1;
                c.1 -= 1;
                let redone = match &o.redone {
                    Some(why) => format!(" (was damaged, redone from scratch: {why})"),
                    None => String::new(),
                };
                Some(match (&o.last, o.skipped) {
                    (_, true) => format!("{} already done", t.dir),
                    (Some(s), _) => format!(
                        "{}: final best {:.1} (generation {}){redone}",
                        t.dir, s.best, s.generation
                    ),
                    (None, _) => format!("{}{redone}", t.dir),
                })
            }
            SweepEvent::Held(t, e) => {
                c.1 -= 1;
                c.2 += 1;
                Some(format!("{}: skipped, running elsewhere ({e})", t.dir))
            }
            SweepEvent::Failed(t, e) => {
                c.0 += 1;
                c.1 -= 1;
                Some(format!("{} failed: {e}", t.dir))
            }
        };
        match &bar {
            Some(bar) => {
                bar.set_position(c.0.max(already) as u64);
                bar.set_message(format!(
                    "{} running, {} running elsewhere, {} left",
                    c.1,
                    c.2,
                    n.saturating_sub(c.0 + c.1 + c.2)
                ));
            }
            None => {
                if let Some(l) = line {
                    errln!("{} of {n} runs done: {l}", c.0);
                }
            }
        }
    };
    let summary = run_local(sweep, jobs, threads, &STOP, &on_event)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    finish_local(sweep, &summary, &mut |l| errln!("{l}"))
}

fn task(a: SweepTaskArgs) -> Result<()> {
    let threads = match a.threads {
        Some(n) => n,
        None => std::env::var("SLURM_CPUS_PER_TASK")
            .ok()
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or(1),
    };
    if threads == 0 || threads > 1024 {
        return Err(Error::input(format!(
            "--threads {threads}: expected 1..=1024"
        )));
    }
    let sweep = SweepDir::open(&a.dir)?;
    let t = sweep.task(a.index)?.clone();
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::Relaxed));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::input(format!("cannot start {threads} threads: {e}")))?;
    struct Stop;
    impl crate::experiment::run::Progress for Stop {
        fn should_stop(&self) -> bool {
            STOP.load(Ordering::Relaxed)
        }
    }
    let o = match pool.install(|| sweep.run_task(a.index, &mut Stop)) {
        // Another process (an earlier submission's task) writes this run: nothing to do.
        Err(e @ Error::Busy(_)) => {
            outln!(
                "task {}: {} skipped, running elsewhere ({e})",
                a.index,
                t.dir
            );
            return Ok(());
        }
        r => r?,
    };
    if o.skipped {
        outln!("task {}: {} already done", a.index, t.dir);
    } else {
        if let Some(why) = &o.redone {
            errln!(
                "task {}: {} was damaged, redone from scratch: {why}",
                a.index,
                t.dir
            );
        }
        outln!(
            "task {}: {} done ({} generations; final best {})",
            a.index,
            t.dir,
            o.generations,
            o.last.as_ref().map_or(f64::NAN, |s| s.best)
        );
    }
    Ok(())
}

fn status(a: SweepStatusArgs) -> Result<()> {
    let sweep = SweepDir::open(&a.dir)?;
    let st = sweep.status();
    let count = |s: TaskState| st.iter().filter(|t| t.state == s).count();
    let (done, partial, not_started, damaged, failed) = (
        count(TaskState::Done),
        count(TaskState::Partial),
        count(TaskState::NotStarted),
        count(TaskState::Damaged),
        count(TaskState::Failed),
    );
    if a.json {
        print_json(&serde_json::json!({
            "name": sweep.list.name, "plan_hash": sweep.list.plan_hash,
            "tasks": st.len(), "done": done, "partial": partial,
            "not_started": not_started, "damaged": damaged, "failed": failed, "runs": st,
        }));
        return Ok(());
    }
    outln!(
        "sweep {:?}: {} runs: {done} done, {partial} partial, {not_started} not started, {damaged} damaged, {failed} failed",
        sweep.list.name,
        st.len()
    );
    for t in &st {
        match t.state {
            TaskState::Partial => outln!(
                "partial  task {}: {} ({} of {} generations)",
                t.index,
                t.dir,
                t.generations_done,
                t.generations
            ),
            TaskState::Failed => outln!(
                "failed   task {}: {}: {}",
                t.index,
                t.dir,
                t.error.as_deref().unwrap_or_default()
            ),
            TaskState::Damaged => outln!(
                "damaged  task {}: {}: {} (`sweep run` redoes it)",
                t.index,
                t.dir,
                t.error.as_deref().unwrap_or_default()
            ),
            _ => {}
        }
    }
    Ok(())
}

fn collect(a: SweepCollectArgs) -> Result<()> {
    let sweep = SweepDir::open(&a.dir)?;
    let c = sweep.collect()?;
    for s in &c.skipped {
        errln!("not collected: {}: {}", s.dir.display(), s.reason);
    }
    let figures = super::sweep_figures::cell_figures(&a.dir, &c)?
        + super::sweep_figures::cell_morphology_figures(&a.dir, &sweep, &c)?;
    outln!(
        "collected {} of {} runs ({} not collected); wrote {}, {}, {} and {figures} figure{} under {}",
        c.runs.len(),
        sweep.len(),
        c.skipped.len(),
        a.dir.join("runs.csv").display(),
        a.dir.join("curves.csv").display(),
        a.dir.join("summary.md").display(),
        if figures == 1 { "" } else { "s" },
        a.dir.join("figures").display()
    );
    Ok(())
}
