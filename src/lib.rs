//! hexevo: co-evolving the sensor morphology and reactive control of a hexapod robot,
//! after Parker & Nathan, "Concurrently Evolving Sensor Morphology and Control for a Hexapod
//! Robot" (IEEE CEC 2010).
//!
//! Layers, each depending only on those before it: [`sim`] and [`ga`] (pure Rust),
//! [`experiment`] (configs, run folders, reports), `render` (wgpu), `app` (the egui studio)
//! and [`cli`].
#![warn(missing_docs)]

pub mod app;
pub mod cli;
pub mod error;
pub mod experiment;
pub mod ga;
pub mod render;
pub mod sim;
