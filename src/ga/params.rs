//! The GA's and the fitness function's numbers, read from `assets/experiment.toml`.

use serde::{Deserialize, Serialize};

/// Fitness function weights (the paper's Fig. 5; docs/model.md, "Fitness").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitnessParams {
    /// Reward per sensor turned off, on success.
    pub sensor_off_weight: f64,
    /// Reward per step left, on success.
    pub time_weight: f64,
    /// Added on success.
    pub goal_bonus: f64,
    /// Failure fitness is `failure_constant - distance_weight * distance`.
    pub failure_constant: f64,
    /// See `failure_constant`.
    pub distance_weight: f64,
}

/// GA settings (docs/model.md, "Genetic algorithm").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaParams {
    /// Individuals per generation.
    pub population: usize,
    /// Generations evaluated (0..generations-1).
    pub generations: u32,
    /// Per-bit mutation rate of the 52 gait bits.
    pub gait_mutation: f64,
    /// Per-bit rate of the other bits after a generation with a success.
    pub mutation_after_success: f64,
    /// Per-bit rate of the other bits after a generation without one.
    pub mutation_no_success: f64,
    /// Generations between checkpoints.
    pub checkpoint_every: u32,
}

impl GaParams {
    /// Range checks with one-line messages naming the field.
    pub fn validate(&self) -> Result<(), String> {
        if self.population < 2 || self.population > 1_000_000 {
            return Err(format!(
                "ga.population = {}: expected 2..=1000000",
                self.population
            ));
        }
        if self.generations == 0 || self.generations > 10_000_000 {
            return Err(format!(
                "ga.generations = {}: expected 1..=10000000",
                self.generations
            ));
        }
        for (name, p) in [
            ("ga.gait_mutation", self.gait_mutation),
            ("ga.mutation_after_success", self.mutation_after_success),
            ("ga.mutation_no_success", self.mutation_no_success),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(format!("{name} = {p}: expected a probability in [0, 1]"));
            }
        }
        if self.checkpoint_every == 0 {
            return Err("ga.checkpoint_every = 0: expected at least 1".into());
        }
        Ok(())
    }
}
