//! The checkpoint: the serialised state after an evaluated generation, rewritten every
//! `checkpoint_every` generations (and after the last), from which a run resumes.

use serde::{Deserialize, Serialize};

use crate::ga::evolution::Evaluation;
use crate::ga::{Chromosome, Generation};

/// Version of the checkpoint's layout.
pub const CHECKPOINT_FORMAT: u32 = 2;

/// Checkpoint file name.
pub const CHECKPOINT: &str = "checkpoint.json";

/// The serialised state after an evaluated generation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    /// File format version.
    pub format: u32,
    /// The last evaluated generation.
    pub generation: u32,
    /// Its population, as the chromosomes' 64-bit words (compact and fast to write, since
    /// the checkpoint is rewritten every generation).
    #[serde(with = "as_words")]
    pub population: Vec<Chromosome>,
    /// Fitness of each individual as IEEE-754 bits (exact round trip).
    pub fitness_bits: Vec<u64>,
    /// Successful trials of each individual.
    pub successes: Vec<u32>,
    /// Robot-steps of each individual.
    pub robot_steps: Vec<u64>,
    /// Robot-steps simulated in the whole run so far.
    pub total_robot_steps: u64,
}

impl Checkpoint {
    /// Captures an evaluated generation.
    pub fn of(g: &Generation, total_robot_steps: u64) -> Self {
        Self {
            format: CHECKPOINT_FORMAT,
            generation: g.index,
            population: g.population.clone(),
            fitness_bits: g.evaluations.iter().map(|e| e.fitness.to_bits()).collect(),
            successes: g.evaluations.iter().map(|e| e.successes).collect(),
            robot_steps: g.evaluations.iter().map(|e| e.robot_steps).collect(),
            total_robot_steps,
        }
    }

    /// Rebuilds the evaluated generation.
    pub fn generation(&self) -> Generation {
        Generation {
            index: self.generation,
            population: self.population.clone(),
            evaluations: (0..self.population.len())
                .map(|i| Evaluation {
                    fitness: f64::from_bits(self.fitness_bits[i]),
                    successes: self.successes[i],
                    robot_steps: self.robot_steps[i],
                })
                .collect(),
        }
    }
}

mod as_words {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::ga::Chromosome;

    pub fn serialize<S: Serializer>(pop: &[Chromosome], s: S) -> Result<S::Ok, S::Error> {
        let words: Vec<[u64; 4]> = pop.iter().map(|c| c.words()).collect();
        words.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Chromosome>, D::Error> {
        let words = Vec::<[u64; 4]>::deserialize(d)?;
        Ok(words.into_iter().map(Chromosome::from_words).collect())
    }
}

/// The generation whose checkpoint is due next after generation `after` was checkpointed
/// (`None`: none yet): rows never go past it.
pub(super) fn next_checkpoint(after: Option<u32>, total: u32, every: u32) -> u32 {
    match after {
        None => 0,
        Some(c) if c + 1 >= total => c,
        Some(c) => ((c / every.max(1) + 1) * every.max(1)).min(total - 1),
    }
}
