//! hexevo: co-evolving the sensor morphology and reactive control of a hexapod robot,
//! after Parker & Nathan, "Concurrently Evolving Sensor Morphology and Control for a Hexapod
//! Robot" (IEEE CEC 2010).
//!
//! Layers, each depending only on those before it: [`sim`] and [`ga`] (pure Rust),
//! [`experiment`] (configs, run folders, reports), `render` (wgpu), `app` (the egui studio)
//! and [`cli`].
//!
//! ```
//! use hexevo::experiment::{load_environment, ExperimentConfig};
//! use hexevo::ga::Chromosome;
//! use hexevo::sim::{run_trial, trial::NoObserver, TrialKey, TrialOptions};
//!
//! let cfg = ExperimentConfig::shipped();
//! let world = cfg.world();
//! let env = load_environment("central-mountain", &cfg).unwrap();
//! let design = Chromosome::parse(&"0".repeat(212)).unwrap().decode();
//! assert_eq!(design.sensors_on(), 0);
//! let profile = cfg.noise_profile("paper").unwrap();
//! let opts = TrialOptions::training(profile);
//! let out = run_trial(&world, &env, &design, &TrialKey::fresh(1, 0), &opts, &mut Vec::new(), &mut NoObserver);
//! // With no sensors the robot walks its default gait (straight) into the colony.
//! assert!(out.reached_at.is_none() && out.steps == 300);
//! ```
#![warn(missing_docs)]

pub mod app;
// The command line exists only natively; the browser build (wasm32) shares everything else.
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
pub mod error;
pub mod experiment;
pub mod ga;
pub mod platform;
pub mod render;
pub mod sim;
#[cfg(target_arch = "wasm32")]
pub mod web;
