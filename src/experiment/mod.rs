//! Experiments: configuration, run folders with checkpoints, reports, sweeps of many runs
//! and the paper (a sweep of its own).

pub mod claims;
pub mod compare;
pub mod config;
pub mod design_file;
pub mod fsutil;
pub mod history;
pub mod lessons;
pub mod lineage;
pub mod lock;
pub mod paper;
pub mod pipeline;
pub mod report;
pub mod run;
pub mod slurm;
pub mod stats;
pub mod study;
pub mod sweep;

pub use config::{load_environment, ExperimentConfig};
pub use run::{run_evolution, RunDir};
