//! The GA's and the fitness function's numbers, read from `assets/experiment.toml`.

use serde::{Deserialize, Serialize};

use super::chromosome::Chromosome;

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
    /// How an individual's trials make its fitness (default: their mean).
    ///
    /// Omitted from a written configuration when it is the default, so that run and sweep
    /// folders written before this option existed keep their identity.
    #[serde(default, skip_serializing_if = "is_default")]
    pub combine: TrialCombine,
}

/// How the fitness of an individual is made from its trials' fitnesses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrialCombine {
    /// The mean of the trials (hexevo's reading of the paper, `[chosen]`).
    #[default]
    Mean,
    /// The worst trial: a design is as good as its unluckiest start.
    Min,
}

impl TrialCombine {
    /// Combines trial fitnesses given in trial order (the mean sums in that order).
    pub fn combine(self, fitness: impl IntoIterator<Item = f64>) -> f64 {
        let (mut sum, mut min, mut n) = (0.0, f64::INFINITY, 0u32);
        for f in fitness {
            sum += f;
            min = min.min(f);
            n += 1;
        }
        match self {
            TrialCombine::Mean => sum / n as f64,
            TrialCombine::Min => min,
        }
    }
}

/// What the elite (the best individual, passed on unchanged) scores in its next generation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ElitePolicy {
    /// It is evaluated again on the new generation's fresh trials like everyone else
    /// (`[chosen]`): a lucky score is not carried forward.
    #[default]
    Reevaluate,
    /// It keeps the fitness (and successes) it earned; it is not simulated again.
    Keep,
}

fn is_default<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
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
    /// Whether the elite is re-evaluated (default) or keeps its fitness.
    ///
    /// Omitted from a written configuration when it is the default (see
    /// [`FitnessParams::combine`]).
    #[serde(default, skip_serializing_if = "is_default")]
    pub elite: ElitePolicy,
    /// A design placed at index 0 of generation 0, beside the random individuals 1..N
    /// (the studio's "Evolve from this design", `hexevo evolve --from`). The random
    /// individuals are drawn exactly as without it.
    ///
    /// Omitted from a written configuration when absent (see [`FitnessParams::combine`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_design: Option<Chromosome>,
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
