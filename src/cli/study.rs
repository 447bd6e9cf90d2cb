//! `hexevo study`: the replication study, stage by stage (each a set of resumable sweeps,
//! local or on Slurm), then its report, CSVs and figures.

use std::path::{Path, PathBuf};

use clap::Args;

use super::sweep::ExecArgs;
use crate::error::{Error, Result};
use crate::experiment::claims::CLAIMS;
use crate::experiment::fsutil::write_atomic;
use crate::experiment::study::{run_study, StudyPlan};
use crate::render::study_plots::draw_study;

/// `hexevo study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// Few seeds, 20 generations, one value per choice, a 1 x 1 grid: checks the whole
    /// pipeline in about a minute (its numbers are not a result).
    #[arg(long)]
    pub quick: bool,
    /// Seeds per environment of the defaults and the calibrated world (default 20; 6 with
    /// --quick); the screen and the grid use the first half.
    #[arg(long, value_name = "N")]
    pub seeds: Option<u64>,
    /// Values screened per choice: 1 (the first of each, in the direction of a harder
    /// world) or 2 (both values around the default; about twice the screen's runs).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    pub values: u8,
    /// Screen only these choices (comma-separated keys, e.g. `gait_step,goal_radius`;
    /// default: all eleven).
    #[arg(long, value_name = "KEYS", value_delimiter = ',')]
    pub choices: Vec<String>,
    /// The base world every setting is merged over (a file, or a shipped world:
    /// `original`, `calibrated`); default: the shipped configuration.
    #[arg(long, value_name = "FILE|NAME")]
    pub config: Option<PathBuf>,
    /// Study folder (absent or empty; or a study of the same plan, to continue it).
    #[arg(long, value_name = "DIR", default_value = "study-out")]
    pub out: PathBuf,
    /// Also write the report to FILE, its figures to the folder beside it named after it
    /// (`--docs docs/replication.md`: `docs/replication/*.png`).
    #[arg(long, value_name = "FILE")]
    pub docs: Option<PathBuf>,
    /// Where and how the runs execute.
    #[command(flatten)]
    pub exec: ExecArgs,
}

/// Runs `hexevo study`.
pub fn run(a: StudyArgs) -> Result<()> {
    a.exec.check()?;
    if let Some(n) = a.seeds {
        if !(5..=1000).contains(&n) {
            return Err(Error::input(format!(
                "--seeds {n}: expected 5..=1000 (an experiment is 5 seeds)"
            )));
        }
    }
    a.exec.check_out(&a.out)?;
    let base = a
        .config
        .as_deref()
        .map(crate::experiment::config::user_table)
        .transpose()?;
    let plan = StudyPlan::new(a.quick, a.seeds, Some(a.values as usize), base)?.only(&a.choices)?;
    let exec = a.exec.clone();
    let results = run_study(
        &plan,
        &a.out,
        &mut |dir| exec.execute_and_wait(dir),
        &mut |line| errln!("{line}"),
    )?;
    let figures = draw_study(&results, &a.out)?;
    crate::experiment::study::write_report(&results, &a.out, &figures)?;
    if let Some(doc) = &a.docs {
        copy_to_docs(&a.out, doc)?;
    }
    for (k, claim) in CLAIMS.iter().enumerate() {
        let p = |w: &crate::experiment::study::WorldResult| {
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
        a.out.join("report.md").display()
    );
    Ok(())
}

/// Copies the report to `doc` with its figure links pointing at `<doc stem>/`, and the
/// figures there.
fn copy_to_docs(out: &Path, doc: &Path) -> Result<()> {
    let stem = doc
        .file_stem()
        .ok_or_else(|| Error::input(format!("--docs {}: expected a file name", doc.display())))?
        .to_string_lossy()
        .into_owned();
    let fig_dir = doc.with_file_name(&stem);
    std::fs::create_dir_all(&fig_dir).map_err(|e| Error::io(&fig_dir, e))?;
    let src = out.join("figures");
    for entry in std::fs::read_dir(&src).map_err(|e| Error::io(&src, e))? {
        let p = entry.map_err(|e| Error::io(&src, e))?.path();
        if p.extension().is_some_and(|x| x == "png") {
            let bytes = std::fs::read(&p).map_err(|e| Error::io(&p, e))?;
            write_atomic(&fig_dir.join(p.file_name().expect("a file")), &bytes)?;
        }
    }
    let md = std::fs::read_to_string(out.join("report.md")).map_err(|e| Error::io(out, e))?;
    write_atomic(
        doc,
        md.replace("](figures/", &format!("]({stem}/")).as_bytes(),
    )
}
