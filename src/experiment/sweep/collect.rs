//! `collect`: every finished run read back, with its fresh evaluation, into `runs.csv`,
//! `curves.csv` and `summary.md`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::PathBuf;

use rayon::prelude::*;

use super::folder::RunState;
use super::{SweepDir, TaskEntry};
use crate::error::Result;
use crate::experiment::config::ExperimentConfig;
use crate::experiment::fsutil::write_atomic;
use crate::experiment::run::{CurveRow, FolderState};
use crate::experiment::stats::mean_with_interval;
use crate::ga::Chromosome;
use crate::sim::sensor::DEFAULT_RULE;
use crate::sim::{run_trial, Block, Environment, Pose, SensorKind, TrialKey, TrialOptions};

/// Counts the steps whose rule came from an IR sensor.
struct IrSteps {
    ir: u64,
    all: u64,
}

impl crate::sim::trial::Observer for IrSteps {
    const DETECTIONS: bool = false;
    fn step(&mut self, _t: u32, _p: Pose, _g: u8, rule: u8, _d: &[bool; crate::sim::SLOT_COUNT]) {
        self.all += 1;
        if rule != DEFAULT_RULE && SensorKind::of_slot(rule as usize) == SensorKind::Ir {
            self.ir += 1;
        }
    }
}

/// A design over the configuration's fresh evaluation trials (`evaluation.seed`,
/// `evaluation.trials`, the training profile): its success rate and the fraction of steps
/// decided by an IR sensor's rule. Trial k is trial k of `hexevo evaluate`.
pub fn fresh_with_ir(
    cfg: &ExperimentConfig,
    env: &Environment,
    design: &Chromosome,
) -> Result<(f64, f64)> {
    let world = cfg.in_environment(env).world();
    let profile = cfg.noise_profile(&cfg.profile)?;
    let d = design.decode();
    let opts = TrialOptions::training(profile);
    let trials = cfg.evaluation.trials;
    let per: Vec<(bool, u64, u64)> = (0..trials)
        .into_par_iter()
        .map_init(Vec::<Block>::new, |scratch, k| {
            let key = TrialKey::fresh(cfg.evaluation.seed, k as u64);
            let mut obs = IrSteps { ir: 0, all: 0 };
            let o = run_trial(&world, env, &d, &key, &opts, scratch, &mut obs);
            (o.reached_at.is_some(), obs.ir, obs.all)
        })
        .collect();
    let ok = per.iter().filter(|p| p.0).count() as f64;
    let (ir, all) = per.iter().fold((0, 0), |a, p| (a.0 + p.1, a.1 + p.2));
    Ok((ok / trials.max(1) as f64, ir as f64 / all.max(1) as f64))
}

/// One finished run, read back by `collect`.
#[derive(Clone, Debug)]
pub struct CollectedRun {
    /// Its task.
    pub task: TaskEntry,
    /// Final best fitness.
    pub final_best: f64,
    /// Generations evaluated.
    pub generations: u32,
    /// The final best design.
    pub best: Chromosome,
    /// Fresh success rate of the best design.
    pub fresh_success_rate: f64,
    /// Whether that rate reaches `evaluation.converged_success_rate`.
    pub converged: bool,
    /// Fraction of its fresh-trial steps decided by an IR sensor.
    pub ir_step_fraction: f64,
    /// Its learning curve.
    pub curve: Vec<CurveRow>,
}

/// A run folder `collect` did not read, and why.
#[derive(Clone, Debug)]
pub struct Skipped {
    /// The run folder.
    pub dir: PathBuf,
    /// Why.
    pub reason: String,
}

/// The learning curve of one cell in one environment, averaged over its seeds.
#[derive(Clone, Debug)]
pub struct GroupCurve {
    /// Cell id.
    pub cell: String,
    /// Environment.
    pub env: String,
    /// Seeds averaged.
    pub runs: usize,
    /// Per generation: (generation, best mean, lo, hi, mean mean, lo, hi).
    pub rows: Vec<(u32, [f64; 6])>,
}

/// What `collect` read and wrote.
#[derive(Clone, Debug)]
pub struct Collected {
    /// Finished runs, in task order.
    pub runs: Vec<CollectedRun>,
    /// Run folders not read.
    pub skipped: Vec<Skipped>,
    /// Per cell x environment curves.
    pub curves: Vec<GroupCurve>,
}

impl SweepDir {
    /// Reads one task's run folder for `collect`, as `status` and `run` read it: `Err`
    /// names why it is not data (missing, unfinished, damaged, of another plan).
    pub fn read_run(&self, t: &TaskEntry) -> std::result::Result<CollectedRun, String> {
        let path = self.run_path(t);
        let inputs = self.task_inputs(t).map_err(|e| e.to_string())?;
        let reading = match self.run_state(t, &inputs) {
            RunState::Foreign(e) => {
                return Err(e
                    .to_string()
                    .strip_prefix(&format!("{}: ", path.display()))
                    .unwrap_or_default()
                    .to_string())
            }
            RunState::Folder(FolderState::NotStarted) => return Err("missing (not run yet)".into()),
            RunState::Folder(FolderState::Partial(r)) => {
                return Err(format!(
                    "unfinished: {} of {} generations done",
                    r.generations_done(),
                    inputs.config.ga.generations
                ))
            }
            RunState::Folder(FolderState::Damaged(why)) => return Err(format!("damaged: {why}")),
            RunState::Folder(FolderState::Done(r)) => r,
        };
        let curve = reading.rows;
        let best = reading.best.expect("a finished run has best.txt");
        let last = curve.last().expect("a finished run has rows");
        let (rate, ir) =
            fresh_with_ir(&inputs.config, &inputs.env, &best).map_err(|e| e.to_string())?;
        Ok(CollectedRun {
            task: t.clone(),
            final_best: last.best,
            generations: curve.len() as u32,
            best,
            fresh_success_rate: rate,
            converged: rate >= inputs.config.evaluation.converged_success_rate,
            ir_step_fraction: ir,
            curve,
        })
    }

    /// Reads every run folder and writes `runs.csv`, `curves.csv` and `summary.md` (the
    /// summary links `figures/<cell>.png`, which the CLI draws with the plot code). A folder
    /// that is not data is listed in `skipped`, never read.
    pub fn collect(&self) -> Result<Collected> {
        let (runs, skipped) = self.read_runs();
        write_atomic(&self.path.join("runs.csv"), self.runs_csv(&runs).as_bytes())?;
        let curves = self.group_curves(&runs);
        write_atomic(
            &self.path.join("curves.csv"),
            curves_csv(&curves).as_bytes(),
        )?;
        let md = self.summary_md(&runs, &skipped, &curves);
        write_atomic(&self.path.join("summary.md"), md.as_bytes())?;
        Ok(Collected {
            runs,
            skipped,
            curves,
        })
    }

    /// Every task's run folder read ([`Self::read_run`]): the finished runs in task order,
    /// and the folders that are not data.
    fn read_runs(&self) -> (Vec<CollectedRun>, Vec<Skipped>) {
        let results: Vec<std::result::Result<CollectedRun, String>> = self
            .list
            .tasks
            .par_iter()
            .map(|t| self.read_run(t))
            .collect();
        let mut runs = Vec::new();
        let mut skipped = Vec::new();
        for (t, r) in self.list.tasks.iter().zip(results) {
            match r {
                Ok(r) => runs.push(r),
                Err(reason) => skipped.push(Skipped {
                    dir: self.run_path(t),
                    reason,
                }),
            }
        }
        (runs, skipped)
    }

    /// `runs.csv`: one row per finished run.
    fn runs_csv(&self, runs: &[CollectedRun]) -> String {
        let varied = &self.list.varied;
        let cell_values: BTreeMap<&str, &BTreeMap<String, String>> = self
            .list
            .cells
            .iter()
            .map(|c| (c.id.as_str(), &c.values))
            .collect();
        let mut csv = String::from("cell");
        for k in varied {
            let _ = write!(csv, ",{}", csv_field(k));
        }
        csv.push_str(",env,seed,final_best,generations,converged,fresh_success_rate,sensors_on,rules_used,ir_step_fraction,run_dir\n");
        for r in runs {
            let _ = write!(csv, "{}", csv_field(&r.task.cell));
            for k in varied {
                let v = cell_values
                    .get(r.task.cell.as_str())
                    .and_then(|m| m.get(k))
                    .cloned()
                    .unwrap_or_default();
                let _ = write!(csv, ",{}", csv_field(&v));
            }
            let d = r.best.decode();
            let _ = writeln!(
                csv,
                ",{},{},{},{},{},{},{},{},{},{}",
                csv_field(&r.task.env),
                r.task.seed,
                r.final_best,
                r.generations,
                r.converged,
                r.fresh_success_rate,
                d.sensors_on(),
                d.rules_used(),
                r.ir_step_fraction,
                csv_field(&r.task.dir)
            );
        }
        csv
    }

    /// Per cell x environment, the learning curve averaged over its seeds, with bootstrap
    /// intervals.
    fn group_curves(&self, runs: &[CollectedRun]) -> Vec<GroupCurve> {
        let mut curves = Vec::new();
        for c in &self.list.cells {
            for e in &self.list.environments {
                let group: Vec<&CollectedRun> = runs
                    .iter()
                    .filter(|r| r.task.cell == c.id && &r.task.env == e)
                    .collect();
                if group.is_empty() {
                    continue;
                }
                let n = group.iter().map(|r| r.curve.len()).min().unwrap_or(0);
                let rows = (0..n)
                    .map(|g| {
                        let best: Vec<f64> = group.iter().map(|r| r.curve[g].best).collect();
                        let mean: Vec<f64> = group.iter().map(|r| r.curve[g].mean).collect();
                        let seed = (curves.len() as u64) << 32 | g as u64;
                        let b = mean_with_interval(&best, seed);
                        let m = mean_with_interval(&mean, seed ^ 0x5eed);
                        (g as u32, [b[0], b[1], b[2], m[0], m[1], m[2]])
                    })
                    .collect();
                curves.push(GroupCurve {
                    cell: c.id.clone(),
                    env: e.clone(),
                    runs: group.len(),
                    rows,
                });
            }
        }
        curves
    }

    /// `summary.md`: a row per cell x environment, the folders not collected and the
    /// figures' links.
    fn summary_md(
        &self,
        runs: &[CollectedRun],
        skipped: &[Skipped],
        curves: &[GroupCurve],
    ) -> String {
        let mut md = format!(
            "# Sweep {}\n\n{} runs: {} collected, {} not collected. Data: `runs.csv` (one row per run), `curves.csv` (per cell, environment and generation: best and mean fitness averaged over seeds, with 95% bootstrap intervals).\n\n",
            self.list.name,
            self.len(),
            runs.len(),
            skipped.len()
        );
        md.push_str("| cell | environment | runs | final best (mean) | converged | fresh success (mean) | IR-decided steps (mean) |\n|---|---|---|---|---|---|---|\n");
        for c in &self.list.cells {
            for e in &self.list.environments {
                let g: Vec<&CollectedRun> = runs
                    .iter()
                    .filter(|r| r.task.cell == c.id && &r.task.env == e)
                    .collect();
                if g.is_empty() {
                    continue;
                }
                let k = g.len() as f64;
                let _ = writeln!(
                    md,
                    "| {} | {e} | {} | {:.1} | {}/{} | {:.0}% | {:.1}% |",
                    c.id,
                    g.len(),
                    g.iter().map(|r| r.final_best).sum::<f64>() / k,
                    g.iter().filter(|r| r.converged).count(),
                    g.len(),
                    100.0 * g.iter().map(|r| r.fresh_success_rate).sum::<f64>() / k,
                    100.0 * g.iter().map(|r| r.ir_step_fraction).sum::<f64>() / k,
                );
            }
        }
        if !skipped.is_empty() {
            md.push_str("\n## Not collected\n\n");
            for s in skipped {
                let rel = s.dir.strip_prefix(&self.path).unwrap_or(&s.dir);
                let _ = writeln!(md, "- `{}`: {}", rel.display(), s.reason);
            }
        }
        md.push_str("\n## Learning curves\n\nPer cell, one panel per environment: best and mean fitness per generation, averaged over the seeds, each with its 95% bootstrap band; the panels share their y range.\n\n");
        let drawn = self
            .list
            .cells
            .iter()
            .filter(|c| curves.iter().any(|g| g.cell == c.id))
            .count();
        if drawn > 1 {
            md.push_str("Every cell's best curve in one figure, a panel per environment:\n\n![every cell](figures/cells.png)\n\n");
        }
        for c in &self.list.cells {
            if curves.iter().any(|g| g.cell == c.id) {
                let _ = writeln!(
                    md,
                    "### {}\n\n![{}](figures/{}.png)\n",
                    c.id,
                    c.id,
                    figure_name(&c.id)
                );
            }
        }
        md
    }
}

/// `curves.csv`: a row per cell, environment and generation.
fn curves_csv(curves: &[GroupCurve]) -> String {
    let mut ccsv = String::from(
        "cell,env,generation,runs,best_mean,best_lo,best_hi,mean_mean,mean_lo,mean_hi\n",
    );
    for g in curves {
        for (gen, v) in &g.rows {
            let _ = writeln!(
                ccsv,
                "{},{},{gen},{},{},{},{},{},{},{}",
                csv_field(&g.cell),
                csv_field(&g.env),
                g.runs,
                v[0],
                v[1],
                v[2],
                v[3],
                v[4],
                v[5]
            );
        }
    }
    ccsv
}

/// The figure file stem of a cell (its id; `,` and `=` are safe in file names but not in
/// every Markdown renderer's link, so they become `_` and `-`).
pub fn figure_name(cell: &str) -> String {
    cell.replace(',', "_").replace('=', "-")
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}
