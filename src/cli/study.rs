//! `hexevo study`: the replication study, stage by stage (each a set of resumable sweeps,
//! local or on Slurm), then its report, CSVs and figures.

use std::path::{Path, PathBuf};

use clap::Args;

use super::sweep::ExecArgs;
use crate::error::{Error, Result};
use crate::experiment::claims::CLAIMS;
use crate::experiment::fsutil::write_atomic;
use crate::experiment::study::plan::{self, Design};
use crate::experiment::study::search::{interval_label, run_search, SearchStudy};
use crate::experiment::study::{open_folder, run_study, Execute, StudyPlan};
use crate::render::study_plots::draw_study;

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
    a.exec.check()?;
    let file = plan::load(&a.plan)?;
    a.exec.check_out(&a.out)?;
    let exec = a.exec.clone();
    // A cluster runs a stage's arrays side by side; local cores take one sweep at a time.
    let all_at_once = exec.executor != super::sweep::Executor::Local;
    match &file.design {
        Design::V1(v) => {
            let plan = StudyPlan::from_plan(&file, v, a.quick)?;
            open_folder(&a.out, &file, a.quick)?;
            let results = run_study(
                &plan,
                &a.out,
                &mut Execute {
                    run: &mut |dir| exec.execute_and_wait(dir),
                    all_at_once,
                },
                &mut |line| errln!("{line}"),
            )?;
            let figures = draw_study(&results, &a.out)?;
            crate::experiment::study::write_report(&results, &a.out, &figures)?;
            if let Some(doc) = &a.docs {
                copy_to_docs(&a.out, doc)?;
            }
            for (k, claim) in CLAIMS.iter().enumerate() {
                let p = |w: &crate::experiment::study::WorldResult| {
                    w.probs.probability[k]
                        .map_or("n/a".to_string(), |p| format!("{:>4.0}%", 100.0 * p))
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
        }
        Design::Search(sp) => {
            let study = SearchStudy::new(&file, sp, a.quick)?;
            open_folder(&a.out, &file, a.quick)?;
            let r = run_search(
                &study,
                &a.out,
                &mut Execute {
                    run: &mut |dir| exec.execute_and_wait(dir),
                    all_at_once,
                },
                &mut |line| errln!("{line}"),
            )?;
            let figures = crate::render::study_plots::draw_search_study(&r, &a.out)?;
            crate::experiment::study::search_report::write_search_report(&r, &a.out, &figures)?;
            if let Some(doc) = &a.docs {
                copy_to_docs(&a.out, doc)?;
                let stem = doc.with_extension("");
                for f in crate::experiment::study::search_report::DATA_FILES {
                    let bytes =
                        std::fs::read(a.out.join(f)).map_err(|e| Error::io(&a.out.join(f), e))?;
                    write_atomic(&stem.join(f), &bytes)?;
                }
            }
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
    }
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
    let entries = if src.exists() {
        std::fs::read_dir(&src)
            .map_err(|e| Error::io(&src, e))?
            .collect()
    } else {
        Vec::new()
    };
    for entry in entries {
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
