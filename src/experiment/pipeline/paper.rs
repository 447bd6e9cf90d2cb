//! `hexevo paper` as a library function: the paper's runs as a sweep (prepared, executed,
//! collected), its report, and its figures (learning curves, Fig. 6, Fig. 7), which are
//! assembled here from the paper folder and drawn by a [`FigureDrawer`].

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::executor::{ExecHooks, Executor};
use super::figures::{CurvePanel, FigureDrawer, PaperDesign, PaperFigure};
use crate::error::{Error, Result};
use crate::experiment::config::ExperimentConfig;
use crate::experiment::paper::{
    append_figures, claims, collect_paper, prepare_paper, Claim, PaperResults, Plan,
};
use crate::experiment::RunDir;

/// A file of a `hexevo paper` folder, with its path for messages.
fn read_paper_file(dir: &Path, name: &str) -> Result<(PathBuf, String)> {
    let p = dir.join(name);
    let text = std::fs::read_to_string(&p).map_err(|e| {
        Error::input(format!(
            "{}: {e} (not a `hexevo paper` folder?)",
            p.display()
        ))
    })?;
    Ok((p, text))
}

/// `(environment, best run folder)` from a paper folder's `table.csv`.
pub fn paper_best_runs(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let (p, text) = read_paper_file(dir, "table.csv")?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "best_seed")
        .ok_or_else(|| Error::input(format!("{}: no best_seed column", p.display())))?;
    lines
        .enumerate()
        .map(|(i, l)| {
            let f: Vec<&str> = l.split(',').collect();
            let seed = f
                .get(col)
                .ok_or_else(|| Error::input(format!("{}:{}: malformed row", p.display(), i + 2)))?;
            Ok((
                f[0].to_string(),
                dir.join("runs").join(f[0]).join(format!("seed-{seed}")),
            ))
        })
        .collect()
}

/// Each environment's best design of a paper folder (the `best_seed` column of
/// `table.csv`), in table order; an error when the table lists none.
pub fn paper_designs(dir: &Path) -> Result<Vec<PaperDesign>> {
    let designs = paper_best_runs(dir)?
        .into_iter()
        .map(|(env_name, run)| {
            let rd = RunDir::open(&run)?;
            let inputs = rd.inputs()?;
            Ok(PaperDesign {
                env_name,
                config: inputs.config,
                env: inputs.env,
                chromosome: rd.best()?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    if designs.is_empty() {
        return Err(Error::input(format!(
            "{}: table.csv lists no environment",
            dir.display()
        )));
    }
    Ok(designs)
}

/// Curves of a paper folder, one titled panel per environment of `curves.csv`.
pub fn paper_curves(dir: &Path) -> Result<Vec<CurvePanel>> {
    let (p, text) = read_paper_file(dir, "curves.csv")?;
    let mut out: Vec<CurvePanel> = Vec::new();
    for (i, l) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = l.split(',').collect();
        let bad = || Error::input(format!("{}:{}: malformed row", p.display(), i + 1));
        if f.len() != 4 {
            return Err(bad());
        }
        let row = (
            f[1].parse().map_err(|_| bad())?,
            f[2].parse().map_err(|_| bad())?,
            f[3].parse().map_err(|_| bad())?,
        );
        match out.last_mut() {
            Some((env, rows)) if env == f[0] => rows.push(row),
            _ => out.push((f[0].to_string(), vec![row])),
        }
    }
    for (env, _) in &mut out {
        *env = format!("{env} (mean of runs)");
    }
    Ok(out)
}

/// Writes the paper folder's figures (`curves.png`, 1500 x 1000; when the drawer can draw
/// scenes `fig6.png`, 1500 x 1100, 3 trials, and `fig7.png` of the first environment's best
/// design, 1400 wide, 1 trial; all at `cfg`'s evaluation seed) and returns their names.
/// When it cannot draw scenes, `note` hears one warning and no scene figure is drawn.
pub fn paper_figures(
    dir: &Path,
    cfg: &ExperimentConfig,
    drawer: &mut dyn FigureDrawer,
    note: &mut dyn FnMut(&str),
) -> Result<Vec<String>> {
    let mut written = Vec::new();
    let panels = paper_curves(dir)?;
    let curves = PaperFigure::Curves {
        panels: &panels,
        width: 1500,
        height: 1000,
    };
    drawer.paper(&curves, &dir.join("curves.png"))?;
    written.push("curves.png".to_string());
    if let Err(why) = drawer.scenes_ready() {
        note(&format!("warning: figures skipped: {why}"));
        return Ok(written);
    }
    let seed = cfg.evaluation.seed;
    let designs = paper_designs(dir)?;
    let fig6 = PaperFigure::BestDesigns {
        designs: &designs,
        config: cfg,
        seed,
        trials: 3,
        width: 1500,
        height: 1100,
    };
    drawer.paper(&fig6, &dir.join("fig6.png"))?;
    written.push("fig6.png".into());
    let fig7 = PaperFigure::TwoWorlds {
        design: &designs[0],
        seed,
        trials: 1,
        width: 1400,
    };
    drawer.paper(&fig7, &dir.join("fig7.png"))?;
    written.push("fig7.png".into());
    Ok(written)
}

/// What [`run_paper`] runs.
#[derive(Clone, Copy, Debug)]
pub struct PaperJob<'a> {
    /// The configuration (its `[paper_experiment]` gives the plan).
    pub config: &'a ExperimentConfig,
    /// The reduced plan of `[paper_experiment.quick]`.
    pub quick: bool,
    /// The paper folder: absent or empty, or an unfinished one of this same plan (resumed).
    pub out: &'a Path,
    /// Run nothing: write the report from the finished runs of `out` (after a Slurm
    /// execution), which must hold this same plan.
    pub collect_only: bool,
}

/// What [`run_paper`] did.
#[derive(Clone, Debug)]
pub enum PaperOutcome {
    /// The runs were handed to the cluster and are not done yet: run again with
    /// `collect_only` once they are.
    Submitted,
    /// Every run is done and the report is written.
    Reported(Box<PaperReport>),
}

/// A written paper report.
#[derive(Clone, Debug)]
pub struct PaperReport {
    /// The measured results.
    pub results: PaperResults,
    /// Each claim of the paper beside what was measured.
    pub claims: Vec<Claim>,
    /// The figures written into the folder (see [`paper_figures`]).
    pub figures: Vec<String>,
    /// The report's path (`out/report.md`).
    pub report: PathBuf,
}

/// Runs the paper: prepares (or resumes) its sweep folder, executes it with `exec`, then
/// reads the finished runs into the report (`report.md`, the CSVs) with its figures. The
/// report's fresh evaluations run on `exec.jobs` threads (default every core). With a
/// Slurm executor the runs are submitted and [`PaperOutcome::Submitted`] returned.
pub fn run_paper(
    job: &PaperJob<'_>,
    exec: &Executor,
    hooks: &mut dyn ExecHooks,
    drawer: &mut dyn FigureDrawer,
) -> Result<PaperOutcome> {
    exec.check()?;
    let cfg = job.config;
    let plan = Plan::from_config(cfg, job.quick);
    let t0 = Instant::now();
    if !job.collect_only {
        exec.check_out(job.out)?;
        let dir = prepare_paper(cfg, &plan, job.out)?;
        if !exec.execute(&dir, hooks)? {
            return Ok(PaperOutcome::Submitted);
        }
    }
    let out = job.out;
    // The report's fresh evaluations are parallel over trials: every core by default.
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = exec.jobs {
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| Error::input(format!("cannot start threads: {e}")))?;
    let results = pool.install(|| collect_paper(cfg, &plan, out, t0))?;
    let figures = paper_figures(out, cfg, drawer, &mut |l| hooks.note(l))?;
    append_figures(out, &figures)?;
    Ok(PaperOutcome::Reported(Box::new(PaperReport {
        claims: claims(cfg, &results),
        results,
        figures,
        report: out.join("report.md"),
    })))
}
