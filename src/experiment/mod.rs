//! Experiments: configuration, run folders with checkpoints, reports and the paper's plan.

pub mod config;
pub mod fsutil;
pub mod paper;
pub mod report;
pub mod run;
pub mod slurm;

pub use config::{load_environment, ExperimentConfig};
pub use run::{run_evolution, RunDir};
