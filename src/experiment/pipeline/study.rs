//! `hexevo study` as a library function: the study's stages in order (each a set of
//! resumable sweeps, executed by an [`Executor`]), then its report, CSVs and figures, and
//! on request a copy of the report and its figures into the docs.

use std::path::Path;

use super::executor::{ExecHooks, Executor};
use super::figures::FigureDrawer;
use crate::error::{Error, Result};
use crate::experiment::fsutil::write_atomic;
use crate::experiment::study::plan::{Design, PlanFile};
use crate::experiment::study::search::{run_search, SearchResults, SearchStudy};
use crate::experiment::study::search_report::{write_search_report, DATA_FILES};
use crate::experiment::study::StudyResults;
use crate::experiment::study::{open_folder, run_study, write_report, Execute, StudyPlan};

/// What [`run_study_plan`] runs.
#[derive(Clone, Copy, Debug)]
pub struct StudyJob<'a> {
    /// The plan ([`crate::experiment::study::plan::load`]).
    pub plan: &'a PlanFile,
    /// The plan at a few seeds per stage, a few settings, 20 generations (checks the
    /// pipeline; its numbers are not a result).
    pub quick: bool,
    /// The study folder: absent or empty, or a study of the same plan (continued).
    pub out: &'a Path,
    /// Also write the report to this file, its figures to the folder beside it named after
    /// it (`docs/replication.md`: `docs/replication/*.png`) and, for a search study, its
    /// data tables there too.
    pub docs: Option<&'a Path>,
}

/// What a study measured, by its design.
#[derive(Clone, Debug)]
pub enum StudyOutcome {
    /// The first study's results (`design = "v1"`).
    V1(Box<StudyResults>),
    /// A search study's results (`design = "search"`).
    Search(Box<SearchResults>),
}

/// Runs a study: opens (or continues) its folder, executes its stages in order with
/// `exec` (a stage's sweeps all at once on a cluster, one at a time locally), then writes
/// its report with the figures `drawer` draws, and the docs copy. `hooks` hears the
/// executor's messages and each stage's progress line (as notes).
pub fn run_study_plan(
    job: &StudyJob<'_>,
    exec: &Executor,
    hooks: &mut dyn ExecHooks,
    drawer: &mut dyn FigureDrawer,
) -> Result<StudyOutcome> {
    exec.check()?;
    exec.check_out(job.out)?;
    let (file, out) = (job.plan, job.out);
    let mut execute = Execute {
        executor: exec,
        hooks,
    };
    match &file.design {
        Design::V1(v) => {
            let plan = StudyPlan::from_plan(file, v, job.quick)?;
            open_folder(out, file, job.quick)?;
            let results = run_study(&plan, out, &mut execute)?;
            let figures = drawer.study(&results, out)?;
            write_report(&results, out, &figures)?;
            if let Some(doc) = job.docs {
                copy_to_docs(out, doc)?;
            }
            Ok(StudyOutcome::V1(Box::new(results)))
        }
        Design::Search(sp) => {
            let study = SearchStudy::new(file, sp, job.quick)?;
            open_folder(out, file, job.quick)?;
            let r = run_search(&study, out, &mut execute)?;
            let figures = drawer.search_study(&r, out)?;
            write_search_report(&r, out, &figures)?;
            if let Some(doc) = job.docs {
                copy_to_docs(out, doc)?;
                let stem = doc.with_extension("");
                for f in DATA_FILES {
                    let bytes =
                        std::fs::read(out.join(f)).map_err(|e| Error::io(&out.join(f), e))?;
                    write_atomic(&stem.join(f), &bytes)?;
                }
            }
            Ok(StudyOutcome::Search(Box::new(r)))
        }
    }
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
