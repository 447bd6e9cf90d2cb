//! The simulated colony, the hexapod's gaits, its sensors and its reactive controller.
//!
//! Pure Rust: no GPU or UI crate, so evolution runs anywhere.

pub mod batch;
pub mod difficulty;
pub mod env;
pub mod gait;
pub mod geom;
pub mod params;
pub mod rng;
pub mod sensor;
pub mod trial;
pub mod world;

pub use env::Environment;
pub use gait::GaitTable;
pub use geom::Block;
pub use params::NoiseProfile;
pub use sensor::{Design, SensorGene, SensorKind, SLOT_COUNT};
pub use trial::{record_trial, run_trial, Trajectory, TrialKey, TrialOptions, TrialOutcome};
pub use world::{Pose, World};
