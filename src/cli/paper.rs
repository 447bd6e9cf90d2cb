//! `hexevo paper`.

use std::path::PathBuf;

use clap::Args;

use super::args::ThreadArgs;
use crate::error::Result;
use crate::experiment::paper::{claims, run_paper, Plan};
use crate::experiment::ExperimentConfig;

/// `hexevo paper`.
#[derive(Debug, Args)]
pub struct PaperArgs {
    /// The reduced plan of `[paper_experiment.quick]`: well under a minute.
    #[arg(long)]
    pub quick: bool,
    /// Output folder (absent or empty).
    #[arg(long, value_name = "DIR", default_value = "paper-out")]
    pub out: PathBuf,
    /// Experiment config file merged over the shipped one.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Threads.
    #[command(flatten)]
    pub threads: ThreadArgs,
}

/// Runs `hexevo paper`.
pub fn run(a: PaperArgs) -> Result<()> {
    a.threads.check()?;
    let cfg = ExperimentConfig::load(a.config.as_deref())?;
    let plan = Plan::from_config(&cfg, a.quick);
    let results = a
        .threads
        .install(|| run_paper(&cfg, &plan, &a.out, &mut |m| errln!("{m}")))??;
    let figures = super::render::paper_figures(&a.out, &cfg)?;
    crate::experiment::paper::append_figures(&a.out, &figures)?;
    for c in claims(&cfg, &results) {
        outln!(
            "[{}] paper: {}\n      measured: {}",
            if c.agrees { "agrees" } else { "differs" },
            c.paper,
            c.measured
        );
    }
    outln!("report: {}", a.out.join("report.md").display());
    Ok(())
}
