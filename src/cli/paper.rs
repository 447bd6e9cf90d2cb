//! `hexevo paper`: the paper's runs as a sweep (every core, or a Slurm array), then its
//! report. The pipeline is `experiment::pipeline::run_paper`; this file parses its flags and
//! prints the claims it judged.

use std::path::PathBuf;

use clap::Args;

use super::figures::PngFigures;
use super::sweep::{ExecArgs, Terminal};
use crate::error::Result;
use crate::experiment::pipeline::{run_paper, PaperJob, PaperOutcome};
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
    let exec = a.exec.executor();
    exec.check()?;
    let cfg = ExperimentConfig::load(a.config.as_deref())?;
    let job = PaperJob {
        config: &cfg,
        quick: a.quick,
        out: a.collect.as_deref().unwrap_or(&a.out),
        collect_only: a.collect.is_some(),
    };
    let report = match run_paper(&job, &exec, &mut Terminal, &mut PngFigures::default())? {
        PaperOutcome::Reported(r) => r,
        PaperOutcome::Submitted => {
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
    };
    for c in &report.claims {
        outln!(
            "[{}] paper: {}\n      measured: {}",
            if c.agrees { "agrees" } else { "differs" },
            c.paper,
            c.measured
        );
    }
    outln!("report: {}", report.report.display());
    Ok(())
}
