//! `hexevo study`: the replication study, stage by stage (each a set of resumable sweeps,
//! local or on Slurm), then its report, CSVs and figures. The pipeline is
//! `experiment::pipeline::run_study_plan`; this file parses its flags and prints what it found.

use std::path::{Path, PathBuf};

use clap::Args;

use super::figures::PngFigures;
use super::sweep::{ExecArgs, Terminal};
use crate::error::Result;
use crate::experiment::claims::CLAIMS;
use crate::experiment::pipeline::{run_study_plan, StudyJob, StudyOutcome};
use crate::experiment::study::plan;
use crate::experiment::study::search::{interval_label, SearchResults};
use crate::experiment::study::{StudyResults, WorldResult};

/// `hexevo study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// The plan: a study plan file (TOML), or a shipped plan's name (`v1`, `v2`:
    /// assets/studies/v1.toml, v2.toml). It fixes the base world, the choices and their
    /// values, every stage's seeds and the rules; see assets/studies/v2.toml.
    #[arg(value_name = "PLAN")]
    pub plan: PathBuf,
    /// The plan at a few seeds per stage, a few settings, 20 generations: checks the whole
    /// pipeline in about a minute (its numbers are not a result).
    #[arg(long)]
    pub quick: bool,
    /// Study folder (absent or empty; or a study of the same plan, to continue it).
    #[arg(long, value_name = "DIR", default_value = "study-out")]
    pub out: PathBuf,
    /// Also write the report to FILE, its figures to the folder beside it named after it
    /// (`--docs docs/replication.md`: `docs/replication/*.png`), and the search design's
    /// data tables there too.
    #[arg(long, value_name = "FILE")]
    pub docs: Option<PathBuf>,
    /// Where and how the runs execute.
    #[command(flatten)]
    pub exec: ExecArgs,
}

/// Runs `hexevo study`.
pub fn run(a: StudyArgs) -> Result<()> {
    let exec = a.exec.executor();
    exec.check()?;
    let file = plan::load(&a.plan)?;
    let job = StudyJob {
        plan: &file,
        quick: a.quick,
        out: &a.out,
        docs: a.docs.as_deref(),
    };
    match run_study_plan(&job, &exec, &mut Terminal, &mut PngFigures::default())? {
        StudyOutcome::V1(results) => print_v1(&results, &a.out),
        StudyOutcome::Search(r) => print_search(&r),
    }
    Ok(())
}

/// The claims' probabilities in the four worlds of the first study, and the calibrated
/// world.
fn print_v1(results: &StudyResults, out: &Path) {
    for (k, claim) in CLAIMS.iter().enumerate() {
        let p = |w: &WorldResult| {
            w.probs.probability[k].map_or("n/a".to_string(), |p| format!("{:>4.0}%", 100.0 * p))
        };
        outln!(
            "claim {}: {claim:<48} defaults {} (fresh {}), calibrated {} (fresh {})",
            k + 1,
            p(&results.default),
            p(&results.default_fresh),
            p(&results.calibrated),
            p(&results.calibrated_fresh)
        );
    }
    outln!(
        "calibrated world: {}; report: {}",
        results.calibrated.setting.id(),
        out.join("report.md").display()
    );
}

/// Each confirmation world's claims of a search study, and its winner.
fn print_search(r: &SearchResults) {
    for j in &r.confirmation {
        let w = &j.world;
        let cells: Vec<String> = (0..6)
            .map(|k| {
                format!(
                    "{} {}",
                    w.probs.probability[k]
                        .map_or("n/a".to_string(), |p| format!("{:.0}%", 100.0 * p)),
                    interval_label(&w.intervals, k)
                )
            })
            .collect();
        outln!(
            "confirmation {}: {}; claims reproduced {}",
            w.setting.id(),
            cells.join(", "),
            w.probs.reproduced()
        );
    }
    outln!(
        "winner: {}; {}: {}",
        r.winner.id(),
        if r.adopted {
            "adopted"
        } else {
            "the default stays"
        },
        r.adoption
    );
}
