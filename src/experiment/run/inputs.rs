//! What a run folder holds besides its checkpoint, and the problem it defines.

use crate::error::Result;
use crate::experiment::config::ExperimentConfig;
use crate::ga::Problem;
use crate::sim::Environment;

/// What a run folder holds besides its checkpoint.
#[derive(Clone, Debug)]
pub struct RunInputs {
    /// Resolved configuration.
    pub config: ExperimentConfig,
    /// Environment.
    pub env: Environment,
}

/// The problem a run folder's inputs define.
pub fn problem(inputs: &RunInputs) -> Result<Problem> {
    let cfg = &inputs.config;
    Ok(Problem {
        world: cfg.world(),
        env: inputs.env.clone(),
        profile: cfg.noise_profile(&cfg.profile)?.clone(),
        fitness: cfg.fitness.clone(),
        ga: cfg.ga.clone(),
        trials: cfg.trial.trials,
        seed: cfg.seed,
    })
}
