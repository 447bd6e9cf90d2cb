//! The live run: the worker, what it reported, and how fast it evolves.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use super::worker::{BestDesign, Pace, PopulationPaths, RunState, WorkerHandle};
use crate::experiment::run::CurveRow;
use crate::experiment::ExperimentConfig;
use crate::ga::{Problem, Snapshots, Summary};

/// The live evolution and what its worker has reported.
pub struct LiveRun {
    pub(crate) worker: Option<WorkerHandle>,
    /// The live run's folder once prepared.
    pub run_dir: Option<PathBuf>,
    /// The live run's problem once prepared.
    pub problem: Option<Arc<Problem>>,
    /// The live run's generations kept by its worker, for the generation view's traces.
    pub snapshots: Arc<Mutex<Snapshots>>,
    /// The worker's state.
    pub state: RunState,
    /// Summaries of the live run, one per generation.
    pub summaries: Vec<Summary>,
    /// The latest generation's best design.
    pub latest_best: Option<Arc<BestDesign>>,
    /// The latest recorded population cloud.
    pub population: Option<Arc<PopulationPaths>>,
    /// Rows of a continued run's `generations.csv` from before this session.
    pub prior_rows: Vec<CurveRow>,
    /// The configuration of the live run (for the figure export).
    pub config: ExperimentConfig,
    /// Whether the view follows each new generation's best.
    pub follow_live: bool,
    /// The evolution's pace.
    pub pace: Pace,
    /// Generations per second of [`Pace::PerSecond`] in the pace control.
    pub pace_rate: f32,
    /// Threads of the GA pool (0 = one per core).
    pub threads: usize,
    /// When the last few generations arrived, for the status bar's generations per second.
    arrivals: std::collections::VecDeque<web_time::Instant>,
}

/// Generations the speed shown in the status bar is averaged over.
const RATE_WINDOW: usize = 10;

impl LiveRun {
    /// A live run of `config` with no worker and nothing evaluated.
    pub fn new(config: ExperimentConfig) -> Self {
        Self {
            worker: None,
            run_dir: None,
            problem: None,
            snapshots: Arc::default(),
            state: RunState::Idle,
            summaries: Vec::new(),
            latest_best: None,
            population: None,
            prior_rows: Vec::new(),
            config,
            follow_live: true,
            pace: Pace::Fastest,
            pace_rate: 2.0,
            threads: 0,
            arrivals: Default::default(),
        }
    }

    /// Takes a new generation's summary (and the time it arrived, for the speed).
    pub fn push(&mut self, s: Summary) {
        if self.arrivals.len() == RATE_WINDOW {
            self.arrivals.pop_front();
        }
        self.arrivals.push_back(web_time::Instant::now());
        self.summaries.push(s);
    }

    /// Generations per second over the last few generations of this session (`None`
    /// before they span half a second). Arrivals are when the UI took the summaries, and
    /// a fast GA hands over several in one frame, so a shorter window would say nonsense.
    pub fn generations_per_second(&self) -> Option<f64> {
        let (first, last) = (self.arrivals.front()?, self.arrivals.back()?);
        let secs = last.duration_since(*first).as_secs_f64();
        (self.arrivals.len() >= 2 && secs >= 0.5).then(|| (self.arrivals.len() - 1) as f64 / secs)
    }

    /// Generations evaluated so far (generation numbers are 0..done).
    pub fn generations_done(&self) -> u32 {
        self.summaries.last().map_or(0, |s| s.generation + 1)
    }

    /// Forgets what the worker reported (a new run is being prepared).
    pub fn clear(&mut self) {
        // A new run follows its latest best, whatever the last one was set to.
        self.follow_live = true;
        self.prior_rows.clear();
        self.summaries.clear();
        self.arrivals.clear();
        self.latest_best = None;
        self.population = None;
        self.run_dir = None;
        self.problem = None;
        self.snapshots = Arc::default();
    }

    /// `(generation, best, mean, min, successes)` of every generation: a continued run's
    /// rows from before this session, then this session's.
    pub fn curves(&self) -> Vec<(u32, f64, f64, f64, u32)> {
        let first = self.summaries.first().map_or(u32::MAX, |s| s.generation);
        self.prior_rows
            .iter()
            .filter(|r| r.generation < first)
            .map(|r| (r.generation, r.best, r.mean, r.min, r.successes))
            .chain(
                self.summaries
                    .iter()
                    .map(|s| (s.generation, s.best, s.mean, s.min, s.successes)),
            )
            .collect()
    }
}
