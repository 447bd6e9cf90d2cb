//! The paper experiment's plan and results: what `hexevo paper` runs, and what it read
//! back from the run folders (per run, per environment, the claim tests), kept apart from
//! the code that runs, collects and reports them so each stays a readable size.

use std::path::PathBuf;

use crate::experiment::claims::Verdict;
use crate::experiment::config::ExperimentConfig;
use crate::experiment::run::CurveRow;
use crate::ga::{Chromosome, FreshEvaluation};
use crate::sim::Environment;

/// What the experiment runs.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Environments, in report order.
    pub environments: Vec<String>,
    /// Seeds of the runs.
    pub seeds: Vec<u64>,
    /// Generations per run.
    pub generations: u32,
    /// Population per run.
    pub population: usize,
    /// Fresh trials per evaluation.
    pub trials: u32,
}

impl Plan {
    /// The full plan or the `--quick` one.
    pub fn from_config(cfg: &ExperimentConfig, quick: bool) -> Self {
        let p = &cfg.paper_experiment;
        if quick {
            Self {
                environments: p.quick.environments.clone(),
                seeds: p.quick.seeds.clone(),
                generations: p.quick.generations,
                population: p.quick.population,
                trials: p.quick.trials,
            }
        } else {
            Self {
                environments: p.environments.clone(),
                seeds: p.seeds.clone(),
                generations: cfg.ga.generations,
                population: cfg.ga.population,
                trials: cfg.evaluation.trials,
            }
        }
    }

    /// The plan as the sweep folder's `plan.toml` (a record of what was run).
    pub fn to_toml(&self) -> String {
        let q = |v: &[String]| {
            v.iter()
                .map(|s| format!("{s:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "# The plan of `hexevo paper`, run as a sweep of one cell (cells/paper/config.toml);\n\
             # its runs are under runs/<env>/seed-<k>. Fresh trials per evaluation in the report: {}.\n\
             name = \"paper\"\nenvironments = [{}]\nseeds = [{}]\ngenerations = {}\npopulation = {}\n",
            self.trials,
            q(&self.environments),
            self.seeds.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", "),
            self.generations,
            self.population
        )
    }
}

/// One evolutionary run of the experiment.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Seed.
    pub seed: u64,
    /// Its run folder.
    pub dir: PathBuf,
    /// Final best design.
    pub best: Chromosome,
    /// Its training fitness in the last generation.
    pub final_fitness: f64,
    /// First generation with an individual that reached the goal.
    pub first_success: Option<u32>,
    /// The best design over fresh trials.
    pub fresh: FreshEvaluation,
    /// The per-generation curve.
    pub curve: Vec<CurveRow>,
}

/// Per-environment results.
#[derive(Clone, Debug)]
pub struct EnvOutcome {
    /// Environment.
    pub env: Environment,
    /// Its runs.
    pub runs: Vec<RunOutcome>,
    /// Index into `runs` of the environment's best design (highest fresh success rate).
    pub best_run: usize,
    /// That design in the transfer profile.
    pub transfer: FreshEvaluation,
    /// That design in every environment of the plan (same order).
    pub specialisation: Vec<FreshEvaluation>,
}

impl EnvOutcome {
    /// The environment's best design.
    pub fn best(&self) -> &RunOutcome {
        &self.runs[self.best_run]
    }
    /// Runs whose best succeeds in at least `rate` of fresh trials.
    pub fn converged(&self, rate: f64) -> usize {
        self.runs
            .iter()
            .filter(|r| r.fresh.success_rate >= rate)
            .count()
    }
    /// Mean and standard deviation of the final best fitness over runs.
    pub fn final_fitness_stats(&self) -> (f64, f64) {
        let v: Vec<f64> = self.runs.iter().map(|r| r.final_fitness).collect();
        mean_sd(&v)
    }
    /// Per-generation (mean, best) averaged over the runs.
    pub fn averaged_curve(&self) -> Vec<(f64, f64)> {
        let n = self.runs.iter().map(|r| r.curve.len()).min().unwrap_or(0);
        (0..n)
            .map(|g| {
                let k = self.runs.len() as f64;
                let m = self.runs.iter().map(|r| r.curve[g].mean).sum::<f64>() / k;
                let b = self.runs.iter().map(|r| r.curve[g].best).sum::<f64>() / k;
                (m, b)
            })
            .collect()
    }
    /// Whether the averaged mean curve rises quickly (half its total gain within the first
    /// tenth of the run) and keeps improving (the last tenth above the middle tenth).
    pub fn curve_rises_and_improves(&self) -> bool {
        let c = self.averaged_curve();
        let n = c.len();
        if n < 10 {
            return false;
        }
        let avg = |a: usize, b: usize| c[a..b].iter().map(|x| x.0).sum::<f64>() / (b - a) as f64;
        let (start, end) = (c[0].0, avg(n - n / 10, n));
        let early = c[n / 10].0;
        let middle = avg(n * 4 / 10, n * 5 / 10);
        end > start && early - start >= 0.5 * (end - start) && end > middle
    }
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n;
    (m, var.sqrt())
}

/// The whole experiment's results.
#[derive(Clone, Debug)]
pub struct PaperResults {
    /// The plan run.
    pub plan: Plan,
    /// Per environment, in plan order.
    pub envs: Vec<EnvOutcome>,
    /// The claim tests on these runs (the study's "seeds 1..5" experiment).
    pub verdict: Verdict,
    /// Wall time, seconds.
    pub wall_s: f64,
}
