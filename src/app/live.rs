//! The live run: the worker, what it reported, and how fast it evolves.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use super::platform::clock::Instant;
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
    arrivals: std::collections::VecDeque<Instant>,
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
        self.arrivals.push_back(Instant::now());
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

/// The run on show, read-only: what the top bar, the status bar and the fitness plot draw.
/// While browsing it is the browsed run; otherwise the live run, with the plan of the run it
/// will be (its generation count and population before the worker has prepared it).
#[derive(Clone, Copy)]
pub struct RunView<'a> {
    /// The live run.
    pub live: &'a LiveRun,
    /// The browsed run while the studio shows it (None in the live mode).
    pub browsed: Option<&'a super::browse::Browsed>,
    /// What the next Start runs.
    pub plan: &'a super::settings::RunPlan,
}

impl RunView<'_> {
    /// The generation count of the live run (the run's own once it is prepared).
    pub fn total_generations(&self) -> u32 {
        if let Some(p) = &self.live.problem {
            return p.ga.generations;
        }
        match (&self.plan.continuing, self.plan.continue_to) {
            (_, Some(n)) => n,
            (Some(i), None) => i.config.ga.generations,
            (None, None) => self.plan.applied.generations,
        }
    }

    /// The fitness plot's rows: the browsed run's while browsing, else the live run's.
    pub fn curves(&self) -> Vec<(u32, f64, f64, f64, u32)> {
        match self.browsed {
            Some(b) => b.curves(),
            None => self.live.curves(),
        }
    }

    /// The population of the run on show (the planned one's before the live run is
    /// prepared).
    pub fn population(&self) -> usize {
        match self.browsed {
            Some(b) => b.problem.ga.population,
            None => self.live_population(),
        }
    }

    /// The live run's population (the planned one's before it is prepared).
    fn live_population(&self) -> usize {
        self.live
            .problem
            .as_ref()
            .map_or(self.plan.applied.population, |p| p.ga.population)
    }

    /// The plot's fixed frame: the generation count and the maximum fitness.
    pub fn plot_axes(&self) -> (u32, f64) {
        use crate::ga::fitness::max_fitness;
        let (problem, total) = match self.browsed {
            Some(b) => (Some(&*b.problem), b.inputs.config.ga.generations),
            None => (self.live.problem.as_deref(), self.total_generations()),
        };
        let fmax = match problem {
            Some(p) => max_fitness(&p.fitness, p.profile.steps),
            None => {
                let c = &self.live.config;
                let steps = c.noise_profile(&c.profile).map_or(300, |p| p.steps);
                max_fitness(&c.fitness, steps)
            }
        };
        (total, fmax)
    }

    /// `STATE · k of N generations done`: the live run's progress in the top bar.
    pub fn live_bar_text(&self) -> String {
        format!(
            "{} \u{b7} {}",
            self.live.state.label(),
            super::panels::progress_text(self.live.generations_done(), self.total_generations())
        )
    }

    /// `· best F · successes N of M individuals` for the live run's last generation, if any.
    pub fn successes_bar_text(&self) -> Option<String> {
        let s = self.live.summaries.last()?;
        Some(format!(
            "\u{b7} best {:.1} \u{b7} {}",
            s.best,
            super::panels::successes_text(s.successes, self.live_population() as u32)
        ))
    }
}
