//! `hexevo paper`: the paper's runs as a sweep (every core, or a Slurm array), then its
//! report.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::sweep::ExecArgs;
use crate::error::{Error, Result};
use crate::experiment::paper::{claims, collect_paper, prepare_paper, Plan};
use crate::experiment::ExperimentConfig;

/// `hexevo paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// The reduced plan of `[paper_experiment.quick]`: well under a minute.
    #[arg(long)]
    pub quick: bool,
    /// Output folder (absent or empty; or an unfinished one of this same plan, to resume).
    #[arg(long, value_name = "DIR", default_value = "paper-out")]
    pub out: PathBuf,
    /// Write the report from the finished runs of DIR (after `--executor slurm`), with the
    /// same --quick and --config it was run with.
    #[arg(long, value_name = "DIR", conflicts_with = "out")]
    pub collect: Option<PathBuf>,
    /// Experiment config file merged over the shipped one.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Where and how the runs execute.
    #[command(flatten)]
    pub exec: ExecArgs,
}

/// Runs `hexevo paper`.
pub fn run(a: PaperArgs) -> Result<()> {
    a.exec.check()?;
    let cfg = ExperimentConfig::load(a.config.as_deref())?;
    let plan = Plan::from_config(&cfg, a.quick);
    let t0 = Instant::now();
    let out = match &a.collect {
        Some(dir) => dir.clone(),
        None => {
            let dir = prepare_paper(&cfg, &plan, &a.out)?;
            if !a.exec.execute(&dir)? {
                let mut again = String::new();
                if a.quick {
                    again.push_str(" --quick");
                }
                if let Some(c) = &a.config {
                    again.push_str(&format!(" --config {}", c.display()));
                }
                outln!(
                    "when every run is done (`hexevo sweep status {}`): `hexevo paper --collect {}{again}`",
                    a.out.display(),
                    a.out.display()
                );
                return Ok(());
            }
            a.out.clone()
        }
    };
    // The report's fresh evaluations are parallel over trials: every core by default.
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = a.exec.jobs {
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| Error::input(format!("cannot start threads: {e}")))?;
    let results = pool.install(|| collect_paper(&cfg, &plan, &out, t0))?;
    let figures = super::render::paper_figures(&out, &cfg)?;
    crate::experiment::paper::append_figures(&out, &figures)?;
    for c in claims(&cfg, &results) {
        outln!(
            "[{}] paper: {}\n      measured: {}",
            if c.agrees { "agrees" } else { "differs" },
            c.paper,
            c.measured
        );
    }
    outln!("report: {}", out.join("report.md").display());
    Ok(())
}
