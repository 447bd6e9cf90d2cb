//! The genetic algorithm: chromosome, operators, fitness and the generational loop.
//!
//! Pure Rust (glam, rand, rayon, serde): no GPU or UI crate.

pub mod breeding;
pub mod chromosome;
pub mod evolution;
pub mod fitness;
pub mod lineage;
pub mod morphology;
pub mod operators;
pub mod params;
pub mod snapshots;

pub use breeding::{BreedTrace, ChildTrace, GenerationTrace};
pub use chromosome::{Chromosome, ParseError, BITS};
pub use evolution::{
    evaluate_fresh, Evaluation, FreshEvaluation, Generation, PartialGeneration, Problem, Summary,
};
pub use lineage::{Individual, LineageRecord, Pedigree};
pub use morphology::Morphology;
pub use params::{ElitePolicy, FitnessParams, GaParams, TrialCombine};
pub use snapshots::Snapshots;
