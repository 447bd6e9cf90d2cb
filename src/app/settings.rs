//! The Experiment panel's settings and the plan of what the next Start runs.

use std::path::PathBuf;

use super::platform::clock;
use crate::error::{Error, Result};
use crate::experiment::config::{load_environment, parse_environment};
use crate::experiment::run::RunInputs;
use crate::experiment::ExperimentConfig;
use crate::sim::Environment;

/// The Experiment panel's editable settings; applying them starts a new run.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// A shipped environment name or a TOML file path.
    pub env: String,
    /// Run seed.
    pub seed: u64,
    /// Individuals per generation.
    pub population: usize,
    /// Generations to evaluate.
    pub generations: u32,
    /// Per-bit mutation rate of the gait bits.
    pub gait_mutation: f64,
    /// Per-bit rate of the other bits after a generation with a success.
    pub mutation_after_success: f64,
    /// Per-bit rate of the other bits after a generation without one.
    pub mutation_no_success: f64,
    /// Fitness bonus on success.
    pub goal_bonus: f64,
    /// Noise profile of training.
    pub profile: String,
    /// The TOML text of an environment opened without a path (a browser's file picker):
    /// used instead of looking `env` up; `env` is then its file name, for messages.
    pub env_text: Option<String>,
}

impl Settings {
    /// The settings of `cfg` for environment `env`.
    pub fn of(cfg: &ExperimentConfig, env: &str) -> Self {
        Self {
            env: env.to_string(),
            seed: cfg.seed,
            population: cfg.ga.population,
            generations: cfg.ga.generations,
            gait_mutation: cfg.ga.gait_mutation,
            mutation_after_success: cfg.ga.mutation_after_success,
            mutation_no_success: cfg.ga.mutation_no_success,
            goal_bonus: cfg.fitness.goal_bonus,
            profile: cfg.profile.clone(),
            env_text: None,
        }
    }

    /// `base` with these settings applied, validated, and the environment they name.
    pub fn resolve(&self, base: &ExperimentConfig) -> Result<(ExperimentConfig, Environment)> {
        let mut cfg = base.clone();
        cfg.seed = self.seed;
        cfg.ga.population = self.population;
        cfg.ga.generations = self.generations;
        cfg.ga.gait_mutation = self.gait_mutation;
        cfg.ga.mutation_after_success = self.mutation_after_success;
        cfg.ga.mutation_no_success = self.mutation_no_success;
        cfg.fitness.goal_bonus = self.goal_bonus;
        cfg.noise_profile(&self.profile)?;
        cfg.profile = self.profile.clone();
        cfg.validate()
            .map_err(|m| Error::input(format!("invalid settings: {m}")))?;
        let env = match &self.env_text {
            Some(text) => parse_environment(text, self.env.trim(), &cfg)?,
            None => load_environment(self.env.trim(), &cfg)?,
        };
        Ok((cfg.in_environment(&env), env))
    }
}

/// A fresh default run folder: `runs/studio-<env>-seed-<seed>-<unix time>` (with a suffix
/// if that exists already).
pub fn default_out(env: &str, seed: u64) -> PathBuf {
    // The platform's clock: std's panics in a browser.
    let t = clock::SystemTime::now()
        .duration_since(clock::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let base = format!("runs/studio-{env}-seed-{seed}-{t}");
    let mut p = PathBuf::from(&base);
    let mut k = 2;
    while p.exists() {
        p = PathBuf::from(format!("{base}-{k}"));
        k += 1;
    }
    p
}

/// What the next Start runs: the applied settings in a run folder, or a continued folder.
pub struct RunPlan {
    /// The configuration every setting is applied to.
    pub base: ExperimentConfig,
    /// The Experiment panel's settings (edited).
    pub settings: Settings,
    /// The settings of the live run.
    pub applied: Settings,
    /// The run folder of the next run.
    pub out: PathBuf,
    /// Whether `out` is a generated name (a new run gets a new one) rather than the
    /// user's `--out`.
    pub out_is_default: bool,
    /// Continuing an existing run folder: its inputs (the live run's settings come from
    /// the folder, not from the Experiment panel).
    pub continuing: Option<RunInputs>,
    /// The generation count a continued run is extended to.
    pub continue_to: Option<u32>,
    /// The design a new run's generation 0 holds at index 0 (the design lab's "Evolve
    /// from this design"); `ga.initial_design` of its configuration.
    pub initial_design: Option<crate::ga::Chromosome>,
}

impl RunPlan {
    /// The configuration and environment of the next run.
    pub fn resolve(&self) -> Result<(ExperimentConfig, Environment)> {
        match &self.continuing {
            Some(i) => Ok((i.config.clone(), i.env.clone())),
            None => {
                let (mut cfg, env) = self.applied.resolve(&self.base)?;
                cfg.ga.initial_design = self.initial_design;
                Ok((cfg, env))
            }
        }
    }

    /// Whether the panel's settings differ from the applied ones.
    pub fn edited(&self) -> bool {
        self.settings != self.applied
    }
}
