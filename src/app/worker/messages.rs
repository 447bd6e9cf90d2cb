//! What the studio and its evolution worker say to each other: the run to make
//! ([`RunSpec`]), the UI's [`Command`]s, and the worker's [`Event`]s with what they carry.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::experiment::ExperimentConfig;
use crate::ga::{Chromosome, Problem, Snapshots, Summary};
use crate::sim::{Design, Environment, Trajectory};

/// What a new run is made of.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunSpec {
    /// The resolved configuration (seed, GA settings, profile, ...).
    pub config: ExperimentConfig,
    /// The environment trained in.
    pub env: Environment,
    /// The run folder to create (absent or empty), or an existing run folder to continue.
    pub out: PathBuf,
    /// Pause automatically once this many generations have been evaluated.
    pub pause_at: Option<u32>,
    /// Continuing an existing run folder: extend it to this many generations in all
    /// (its `config.toml` is rewritten, as `hexevo evolve --resume DIR --generations N`
    /// does). `None` keeps the folder's own count.
    pub extend_to: Option<u32>,
    /// Hold the run in memory instead of a folder (a page, which has no file system; its
    /// files are downloadable): `out` then only names it.
    #[serde(default)]
    pub in_memory: bool,
}

/// How fast a running evolution goes. Pacing only waits between generations in the
/// worker; the GA computes exactly the same generations at any pace.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum Pace {
    /// One generation after the other, as fast as the machine can.
    #[default]
    Fastest,
    /// At most this many generations per second (waits between generations).
    PerSecond(f32),
    /// Pause after each generation (Start/Resume then evaluates exactly one).
    Step,
}

impl Pace {
    /// The wait from the start of one generation to the start of the next, if any.
    pub fn interval(self) -> Option<Duration> {
        match self {
            Pace::PerSecond(r) if r.is_finite() && r > 0.0 => {
                Some(Duration::from_secs_f64(1.0 / r as f64))
            }
            _ => None,
        }
    }
}

/// A command from the UI to the worker.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum Command {
    /// Evolve continuously (creating the run folder first if needed).
    Start,
    /// Stop after the generation being evaluated; the checkpoint is written.
    Pause,
    /// Continue after a pause.
    Resume,
    /// Evaluate exactly one more generation, then pause.
    Step,
    /// Stop the run for good (checkpoint written); a new run needs [`Command::Reset`].
    Stop,
    /// Drop the current run and prepare a new one from this spec (nothing is evaluated
    /// until [`Command::Start`] or [`Command::Step`]).
    Reset(Box<RunSpec>),
    /// How fast to evolve from now on (see [`Pace`]).
    SetPace(Pace),
    /// Whether to record every individual's path after each generation (the population
    /// cloud). Turning it on also records the last evaluated generation at once.
    WantPopulation(bool),
    /// End the worker thread.
    Shutdown,
}

/// The worker's state, as the UI shows it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RunState {
    /// A run is prepared but nothing was evaluated since it was set up or paused.
    Idle,
    /// Evolving continuously.
    Running,
    /// Paused (by the user, after a single step or at the `pause_at` limit).
    Paused,
    /// Every configured generation was evaluated.
    Finished,
    /// Stopped by the user.
    Stopped,
}

impl RunState {
    /// A short word for the status bar.
    pub fn label(self) -> &'static str {
        match self {
            RunState::Idle => "ready",
            RunState::Running => "running",
            RunState::Paused => "paused",
            RunState::Finished => "finished",
            RunState::Stopped => "stopped",
        }
    }
}

/// The best design of one generation with its training trials, recorded.
#[derive(Clone, Debug)]
pub struct BestDesign {
    /// Generation index.
    pub generation: u32,
    /// Index of the individual in its population.
    pub individual: usize,
    /// Its chromosome.
    pub chromosome: Chromosome,
    /// Decoded.
    pub design: Design,
    /// Its fitness.
    pub fitness: f64,
    /// Its training trials, exactly as the GA evaluated them.
    pub trials: Vec<Trajectory>,
}

/// Every individual's path in its first training trial of one generation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PopulationPaths {
    /// Generation index.
    pub generation: u32,
    /// One path per individual (robot centres, colony units).
    pub paths: Vec<Vec<[f32; 2]>>,
}

/// An event from the worker to the UI.
#[derive(Clone, Debug)]
pub enum Event {
    /// A run was prepared (folder created or opened); its problem is fixed from now on.
    Prepared {
        /// The run folder.
        dir: PathBuf,
        /// Its problem (world, environment, GA settings).
        problem: Arc<Problem>,
        /// Summaries of generations already in the folder (a continued run).
        done: Vec<Summary>,
        /// The run's evaluated generations kept for going back (the generation view's
        /// traces), offered by the worker as it evolves.
        snapshots: Arc<Mutex<Snapshots>>,
    },
    /// One generation was evaluated and written to the run folder.
    Generation(Summary),
    /// The generation's best design and its recorded trials.
    Best(Arc<BestDesign>),
    /// The population's paths (only while [`Command::WantPopulation`] is on).
    Population(Arc<PopulationPaths>),
    /// The worker's state changed.
    State(RunState),
    /// Something failed (one line); the run is stopped.
    Error(String),
}
