//! Comparisons (issue 10, "Compare"): one design in every environment (a row of the
//! specialisation matrix, with the trials behind it), and two designs in one environment on
//! the same trials. The success rates are the paper's: [`fresh_in`], the configuration's
//! fresh evaluation trials, so a row here is the row `specialisation.csv` gives the design.

use super::claims::fresh_in;
use super::config::ExperimentConfig;
use crate::error::{Error, Result};
use crate::ga::{Chromosome, FreshEvaluation};
use crate::sim::trial::record_fresh;
use crate::sim::{Environment, Trajectory, TrialOptions};

/// A design in one environment: its fresh evaluation and the first trials of it, recorded.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The environment.
    pub env: Environment,
    /// The design.
    pub chromosome: Chromosome,
    /// Success rate and mean fitness over the fresh trials (`evaluation.trials` of them,
    /// keyed by `evaluation.seed`).
    pub fresh: FreshEvaluation,
    /// Fresh trials 0.. of the same evaluation, recorded (for drawing).
    pub shown: Vec<Trajectory>,
}

/// Evaluates `c` in `env` on `cfg`'s fresh trials, and records the first `shown` of them.
pub fn outcome(
    cfg: &ExperimentConfig,
    env: &Environment,
    c: &Chromosome,
    shown: u32,
) -> Result<Outcome> {
    let world = cfg.world();
    let design = c.decode();
    let profile = cfg.noise_profile(&cfg.profile)?;
    let fresh = fresh_in(cfg, &world, env, &design, profile);
    let shown = record_fresh(
        &world,
        env,
        &design,
        &TrialOptions::training(profile),
        cfg.evaluation.seed,
        shown.min(cfg.evaluation.trials),
    );
    Ok(Outcome {
        env: env.clone(),
        chromosome: *c,
        fresh,
        shown,
    })
}

/// One design in each of `envs` (small multiples of the specialisation matrix's row).
pub fn everywhere(
    cfg: &ExperimentConfig,
    envs: &[Environment],
    c: &Chromosome,
    shown: u32,
) -> Result<Vec<Outcome>> {
    envs.iter().map(|e| outcome(cfg, e, c, shown)).collect()
}

/// Two designs in one environment on the same trials: trial k of each has the same key, so
/// the same block jitter, start pose and noise draws; only the designs differ.
pub fn side_by_side(
    cfg: &ExperimentConfig,
    env: &Environment,
    designs: [&Chromosome; 2],
    shown: u32,
) -> Result<[Outcome; 2]> {
    let [a, b] = designs;
    Ok([outcome(cfg, env, a, shown)?, outcome(cfg, env, b, shown)?])
}

/// The environments of the paper's specialisation matrix (`paper.environments`), loaded.
pub fn matrix_environments(cfg: &ExperimentConfig) -> Result<Vec<Environment>> {
    cfg.paper_experiment
        .environments
        .iter()
        .map(|n| super::config::load_environment(n, cfg))
        .collect()
}

/// The name a comparison gives a design it was given as `text` ([`design_from`]'s
/// input): "chromosome" for 212 bits (the string itself is no name: it would fill a table
/// column or a figure title), else the run folder as given.
pub fn design_name(text: &str) -> String {
    let text = text.trim();
    let bits = text.len() == crate::ga::BITS && text.bytes().all(|b| b == b'0' || b == b'1');
    if bits {
        "chromosome".into()
    } else {
        text.to_string()
    }
}

/// A design as a comparison takes it: 212 characters of 0/1, or a run folder (its last
/// generation's best: the final best once the run is finished, as `--run DIR` reads it).
pub fn design_from(text: &str) -> Result<Chromosome> {
    let bits = text.len() == crate::ga::BITS && text.bytes().all(|b| b == b'0' || b == b'1');
    if bits {
        return Chromosome::parse(text).map_err(|e| Error::input(e.to_string()));
    }
    let expected = |e: Error| {
        Error::input(format!(
            "{text}: expected a run folder or 212 characters of 0/1 ({e})"
        ))
    };
    let rows = super::RunDir::open(std::path::Path::new(text))
        .and_then(|d| d.curves())
        .map_err(expected)?;
    rows.last()
        .map(|r| r.chromosome)
        .ok_or_else(|| Error::input(format!("{text}: the run has no generation done yet")))
}
