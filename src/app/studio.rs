//! The studio's state and its panels. [`Studio::ui`] draws one frame; it works with or
//! without a wgpu render state (headless UI tests draw the colony with egui's painter).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::{Color32, RichText, Ui};

use super::view::{self, ColonyCallback, ViewCamera};
use super::worker::{
    record_training_trials, BestDesign, Command, Event, Pace, PopulationPaths, RunSpec, RunState,
    WorkerHandle,
};
use crate::error::{Error, Result};
use crate::experiment::config::{load_environment, SHIPPED_ENVIRONMENTS};
use crate::experiment::run::{problem as problem_of, CurveRow, RunDir, RunInputs};
use crate::experiment::ExperimentConfig;
use crate::ga::chromosome::{fields, FieldKind};
use crate::ga::fitness::max_fitness;
use crate::ga::{Chromosome, Problem, Summary, BITS};
use crate::render::build::{build_scene, SceneInput};
use crate::render::figures::{design_figure, DesignView};
use crate::render::scene::{Camera, Scene};
use crate::render::{theme, Figure};
use crate::sim::sensor::{mount_name, SensorKind, DEFAULT_RULE};
use crate::sim::trial::record_fresh;
use crate::sim::{Design, Environment, Trajectory, World, SLOT_COUNT};

/// The Experiment panel's editable settings; applying them starts a new run.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// A shipped environment name or a TOML file path.
    pub env: String,
    /// Run seed.
    pub seed: u64,
    /// Individuals per generation.
    pub population: usize,
    /// Generations to evaluate.
    pub generations: u32,
    /// Per-bit mutation rate of the gait bits.
    pub gait_mutation: f64,
    /// Per-bit rate of the other bits after a generation with a success.
    pub mutation_after_success: f64,
    /// Per-bit rate of the other bits after a generation without one.
    pub mutation_no_success: f64,
    /// Fitness bonus on success.
    pub goal_bonus: f64,
    /// Noise profile of training.
    pub profile: String,
}

impl Settings {
    /// The settings of `cfg` for environment `env`.
    pub fn of(cfg: &ExperimentConfig, env: &str) -> Self {
        Self {
            env: env.to_string(),
            seed: cfg.seed,
            population: cfg.ga.population,
            generations: cfg.ga.generations,
            gait_mutation: cfg.ga.gait_mutation,
            mutation_after_success: cfg.ga.mutation_after_success,
            mutation_no_success: cfg.ga.mutation_no_success,
            goal_bonus: cfg.fitness.goal_bonus,
            profile: cfg.profile.clone(),
        }
    }

    /// `base` with these settings applied, validated, and the environment they name.
    pub fn resolve(&self, base: &ExperimentConfig) -> Result<(ExperimentConfig, Environment)> {
        let mut cfg = base.clone();
        cfg.seed = self.seed;
        cfg.ga.population = self.population;
        cfg.ga.generations = self.generations;
        cfg.ga.gait_mutation = self.gait_mutation;
        cfg.ga.mutation_after_success = self.mutation_after_success;
        cfg.ga.mutation_no_success = self.mutation_no_success;
        cfg.fitness.goal_bonus = self.goal_bonus;
        cfg.noise_profile(&self.profile)?;
        cfg.profile = self.profile.clone();
        cfg.validate()
            .map_err(|m| Error::input(format!("invalid settings: {m}")))?;
        let env = load_environment(self.env.trim(), &cfg)?;
        Ok((cfg, env))
    }
}

/// A fresh default run folder: `runs/studio-<env>-seed-<seed>-<unix time>` (with a suffix
/// if that exists already).
pub fn default_out(env: &str, seed: u64) -> PathBuf {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let base = format!("runs/studio-{env}-seed-{seed}-{t}");
    let mut p = PathBuf::from(&base);
    let mut k = 2;
    while p.exists() {
        p = PathBuf::from(format!("{base}-{k}"));
        k += 1;
    }
    p
}

/// The design shown in the colony view, with the trials it is replayed from.
#[derive(Clone, Debug)]
pub struct Shown {
    /// What it is ("generation 12 best", "best.txt", ...).
    pub label: String,
    /// Generation it comes from, if any.
    pub generation: Option<u32>,
    /// Its chromosome.
    pub chromosome: Chromosome,
    /// Decoded.
    pub design: Design,
    /// Its fitness, if known.
    pub fitness: Option<f64>,
    /// Recorded trials.
    pub trials: Arc<Vec<Trajectory>>,
}

impl Shown {
    fn of_best(b: &BestDesign) -> Self {
        Self {
            label: format!("generation {} best (#{})", b.generation, b.individual),
            generation: Some(b.generation),
            chromosome: b.chromosome,
            design: b.design,
            fitness: Some(b.fitness),
            trials: Arc::new(b.trials.clone()),
        }
    }
}

/// Replay of the shown design's trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Replay {
    /// Which trial.
    pub trial: usize,
    /// Current frame (fractional while playing).
    pub frame: f32,
    /// Playing.
    pub playing: bool,
    /// Steps per second.
    pub speed: f32,
    /// Loop at the end.
    pub looping: bool,
}

impl Default for Replay {
    fn default() -> Self {
        Self {
            trial: 0,
            frame: 0.0,
            playing: true,
            speed: 30.0,
            looping: true,
        }
    }
}

/// A run folder opened read-only in the run browser.
#[derive(Clone, Debug)]
pub struct Browsed {
    /// Its folder.
    pub dir: PathBuf,
    /// Its problem.
    pub problem: Arc<Problem>,
    /// Rows of `generations.csv`.
    pub curves: Vec<crate::experiment::run::CurveRow>,
    /// `best.txt`, if written.
    pub best: Option<Chromosome>,
    /// Fresh-trial seed of reports.
    pub eval_seed: u64,
    /// Its configuration and environment (what the Experiment panel shows while browsing).
    pub inputs: RunInputs,
}

/// Where the studio's data comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The live evolution.
    Live,
    /// A browsed run folder (read-only).
    Browse,
}

/// Options from the command line that drive the studio unattended.
#[derive(Clone, Debug, Default)]
pub struct Automation {
    /// Close after this many generations (after the screenshot, if any).
    pub exit_after: Option<u32>,
    /// Save a screenshot of the window here before closing.
    pub screenshot: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ExitPhase {
    Waiting,
    Settling(u32),
    Shooting,
    Closing,
}

/// Everything the studio shows and edits.
pub struct Studio {
    base: ExperimentConfig,
    /// The Experiment panel's settings (edited).
    pub settings: Settings,
    applied: Settings,
    world: World,
    env: Environment,
    worker: Option<WorkerHandle>,
    spec_out: PathBuf,
    /// The live run's folder once prepared.
    pub run_dir: Option<PathBuf>,
    problem: Option<Arc<Problem>>,
    /// The worker's state.
    pub state: RunState,
    /// Summaries of the live run, one per generation.
    pub summaries: Vec<Summary>,
    latest_best: Option<Arc<BestDesign>>,
    /// What the view shows.
    pub shown: Option<Shown>,
    /// Whether the view follows each new generation's best.
    pub follow_live: bool,
    population: Option<Arc<PopulationPaths>>,
    /// Whether the population cloud is drawn.
    pub show_population: bool,
    /// Replay state.
    pub replay: Replay,
    /// Sensor slot selected in the genome inspector.
    pub selected_slot: Option<usize>,
    /// The colony view's pan and zoom (the default fits the whole colony).
    pub camera: ViewCamera,
    /// Dark theme.
    pub dark: bool,
    /// Where the data comes from.
    pub source: Source,
    browsed: Option<Browsed>,
    browse_path: String,
    export_path: String,
    export_default: String,
    /// The last message for the status bar.
    pub message: Option<String>,
    last_frame: Option<Instant>,
    /// Frame times in seconds (for `--stats`).
    pub frame_times: Vec<f32>,
    frames_seen: u64,
    frame_intervals: Vec<f32>,
    last_interval: Option<f32>,
    automation: Automation,
    exit: ExitPhase,
    shot_rx: Option<std::sync::mpsc::Receiver<Arc<egui::ColorImage>>>,
    colony_rect_px: Option<[f32; 4]>,
    last_scene: Option<Arc<Scene>>,
    /// Threads of the GA pool (0 = one per core).
    pub threads: usize,
    /// Whether `spec_out` is a generated name (a new run gets a new one) rather than the
    /// user's `--out`.
    out_is_default: bool,
    /// Continuing an existing run folder: its inputs (the live run's settings come from
    /// the folder, not from the Experiment panel).
    continuing: Option<RunInputs>,
    /// The generation count a continued run is extended to.
    continue_to: Option<u32>,
    /// Rows of a continued run's `generations.csv` from before this session.
    prior_rows: Vec<CurveRow>,
    /// The configuration of the live run (for the figure export).
    live_config: ExperimentConfig,
    /// The evolution's pace.
    pub pace: Pace,
    /// Generations per second of [`Pace::PerSecond`] in the pace control.
    pub pace_rate: f32,
    /// The Run browser's "extend to N generations" field.
    pub extend_field: u32,
    view_geometry: Option<ViewGeometry>,
    plot_bounds: Option<[f64; 4]>,
}

/// Where the colony view was drawn in the last frame (egui points), for tests and scripts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewGeometry {
    /// The view's rectangle.
    pub view: egui::Rect,
    /// The visible part of the window around it (the central panel's clip rectangle).
    pub clip: egui::Rect,
    /// The colony with its walls, on screen.
    pub arena: egui::Rect,
    /// The camera the view was drawn with.
    pub camera: Camera,
}

impl Studio {
    /// A studio for `settings` writing its run to `out`, with no worker yet
    /// ([`Studio::connect`] starts it).
    pub fn new(base: ExperimentConfig, settings: Settings, out: PathBuf) -> Result<Self> {
        let (cfg, env) = settings.resolve(&base)?;
        let browse_path = out.display().to_string();
        Ok(Self {
            out_is_default: false,
            continuing: None,
            continue_to: None,
            prior_rows: Vec::new(),
            pace: Pace::Fastest,
            pace_rate: 2.0,
            extend_field: cfg.ga.generations,
            view_geometry: None,
            plot_bounds: None,
            live_config: cfg.clone(),
            world: cfg.world(),
            env,
            base,
            applied: settings.clone(),
            settings,
            worker: None,
            spec_out: out,
            run_dir: None,
            problem: None,
            state: RunState::Idle,
            summaries: Vec::new(),
            latest_best: None,
            shown: None,
            follow_live: true,
            population: None,
            show_population: false,
            replay: Replay::default(),
            selected_slot: None,
            camera: ViewCamera::default(),
            dark: true,
            source: Source::Live,
            browsed: None,
            browse_path,
            export_path: String::new(),
            export_default: String::new(),
            message: None,
            last_frame: None,
            frame_times: Vec::new(),
            frames_seen: 0,
            frame_intervals: Vec::new(),
            last_interval: None,
            automation: Automation::default(),
            exit: ExitPhase::Waiting,
            shot_rx: None,
            colony_rect_px: None,
            last_scene: None,
            threads: 0,
        })
    }

    /// Sets the unattended options (exit after N generations, screenshot).
    pub fn set_automation(&mut self, a: Automation) {
        self.automation = a;
    }

    /// Marks the run folder as a generated default name (a new run then gets a new one).
    pub fn set_out_is_default(&mut self, yes: bool) {
        self.out_is_default = yes;
    }

    /// What the next Start runs: the applied settings, or the continued run folder.
    pub fn spec(&self) -> Result<RunSpec> {
        let (config, env) = match &self.continuing {
            Some(i) => (i.config.clone(), i.env.clone()),
            None => self.applied.resolve(&self.base)?,
        };
        Ok(RunSpec {
            config,
            env,
            out: self.spec_out.clone(),
            pause_at: self.automation.exit_after,
            extend_to: self.continue_to,
        })
    }

    /// The generation count of the live run (the run's own once it is prepared).
    pub fn total_generations(&self) -> u32 {
        if let Some(p) = &self.problem {
            return p.ga.generations;
        }
        match (&self.continuing, self.continue_to) {
            (_, Some(n)) => n,
            (Some(i), None) => i.config.ga.generations,
            (None, None) => self.applied.generations,
        }
    }

    /// Generations of the live run evaluated so far (generation numbers are 0..done).
    pub fn generations_done(&self) -> u32 {
        self.summaries.last().map_or(0, |s| s.generation + 1)
    }

    /// Starts the worker thread; `wake` is called whenever it sends events.
    pub fn connect(&mut self, wake: impl Fn() + Send + 'static) -> Result<()> {
        let spec = self.spec()?;
        let w = WorkerHandle::spawn(spec, self.threads, wake)
            .map_err(|e| Error::Io(format!("cannot start the evolution thread: {e}")))?;
        self.worker = Some(w);
        Ok(())
    }

    /// Sends a command to the worker. Start and Step on a run that has not begun apply
    /// the Experiment panel's edits first, so what the panel shows is what runs.
    pub fn command(&mut self, c: Command) {
        if matches!(c, Command::Start | Command::Step)
            && self.state == RunState::Idle
            && self.settings != self.applied
            && !self.apply_settings()
        {
            return;
        }
        if let Some(w) = &self.worker {
            if matches!(c, Command::Start | Command::Step | Command::Resume) {
                self.source = Source::Live;
            }
            w.send(c);
        }
    }

    /// Sets the evolution's pace (see [`Pace`]).
    pub fn set_pace(&mut self, p: Pace) {
        self.pace = p;
        if let Some(w) = &self.worker {
            w.send(Command::SetPace(p));
        }
    }

    /// Applies the edited settings: a new run (in a fresh folder unless the given `--out`
    /// is still unused). Returns false (with the reason in the status bar) if they are
    /// invalid.
    pub fn apply_settings(&mut self) -> bool {
        match self.settings.resolve(&self.base) {
            Ok((cfg, env)) => {
                self.applied = self.settings.clone();
                self.continuing = None;
                self.continue_to = None;
                self.world = cfg.world();
                self.env = env.clone();
                if self.out_is_default || self.run_dir.is_some() || self.spec_out.exists() {
                    self.spec_out = default_out(&env.name, cfg.seed);
                    self.out_is_default = true;
                }
                self.reset_live();
                self.message = Some(format!(
                    "new run: {} seed {} into {}",
                    env.name,
                    cfg.seed,
                    self.spec_out.display()
                ));
                true
            }
            Err(e) => {
                self.message = Some(e.to_string());
                false
            }
        }
    }

    /// Makes the browsed run the live run and continues it (to `extend_to` generations in
    /// all, or to its own count): the same folder, resumed from its checkpoint, exactly
    /// as `hexevo evolve --resume DIR [--generations N]`.
    pub fn continue_browsed(&mut self, extend_to: Option<u32>) {
        let Some(b) = self.browsed.take() else {
            return;
        };
        self.settings = Settings::of(&b.inputs.config, &b.inputs.env.name);
        self.applied = self.settings.clone();
        self.live_config = b.inputs.config.clone();
        self.world = b.inputs.config.world();
        self.env = b.inputs.env.clone();
        self.spec_out = b.dir.clone();
        self.out_is_default = false;
        self.continuing = Some(b.inputs.clone());
        self.continue_to = extend_to;
        self.reset_live();
        self.prior_rows = b.curves;
        self.message = Some(format!("continuing {}", self.spec_out.display()));
        self.command(Command::Start);
    }

    /// Drops the live run and prepares a new one (same settings, fresh folder if the old
    /// one was used).
    pub fn reset(&mut self) {
        if self.continuing.take().is_some() {
            self.continue_to = None;
            if let Ok((cfg, env)) = self.applied.resolve(&self.base) {
                self.world = cfg.world();
                self.env = env;
            }
        }
        if self.run_dir.is_some() || self.spec_out.join("config.toml").exists() {
            self.spec_out = default_out(&self.env.name, self.applied.seed);
            self.out_is_default = true;
        }
        self.reset_live();
    }

    fn reset_live(&mut self) {
        // A new run follows its latest best, whatever the last one was set to.
        self.follow_live = true;
        self.prior_rows.clear();
        self.summaries.clear();
        self.latest_best = None;
        self.shown = None;
        self.population = None;
        self.run_dir = None;
        self.problem = None;
        self.replay = Replay::default();
        self.source = Source::Live;
        match self.spec() {
            Ok(spec) => {
                self.live_config = spec.config.clone();
                if let Some(w) = &self.worker {
                    w.send(Command::Reset(Box::new(spec)));
                }
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Handles every pending worker event (called each frame; never waits).
    pub fn drain_events(&mut self) {
        let events = match &self.worker {
            Some(w) => w.drain(),
            None => return,
        };
        for e in events {
            self.handle(e);
        }
    }

    /// Handles one worker event.
    pub fn handle(&mut self, e: Event) {
        match e {
            Event::Prepared { dir, problem, done } => {
                if let Ok(rows) = RunDir::open(&dir).and_then(|d| d.curves()) {
                    if !done.is_empty() {
                        self.message = Some(format!(
                            "continuing {}: {}",
                            dir.display(),
                            progress_text(rows.len() as u32, problem.ga.generations)
                        ));
                    }
                    self.prior_rows = rows;
                }
                self.world = problem.world.clone();
                self.env = problem.env.clone();
                self.summaries = done;
                self.run_dir = Some(dir);
                self.problem = Some(problem);
            }
            Event::Generation(s) => self.summaries.push(s),
            Event::Best(b) => {
                if self.follow_live && self.source == Source::Live {
                    let keep = self.replay;
                    self.shown = Some(Shown::of_best(&b));
                    self.replay.trial = keep.trial.min(b.trials.len().saturating_sub(1));
                }
                self.latest_best = Some(b);
            }
            Event::Population(p) => self.population = Some(p),
            Event::State(s) => self.state = s,
            Event::Error(m) => self.message = Some(m),
        }
    }

    /// Shows generation `g`'s best of the live run (re-recording its training trials).
    pub fn show_generation(&mut self, g: u32) {
        if self.source == Source::Browse {
            self.show_browsed_generation(g);
            return;
        }
        let (Some(p), Some(s)) = (
            &self.problem,
            self.summaries.iter().find(|s| s.generation == g),
        ) else {
            return;
        };
        let design = s.best_chromosome.decode();
        let trials = record_training_trials(p, s.generation, s.best_index, &design);
        self.shown = Some(Shown {
            label: format!("generation {} best (#{})", s.generation, s.best_index),
            generation: Some(s.generation),
            chromosome: s.best_chromosome,
            design,
            fitness: Some(s.best),
            trials: Arc::new(trials),
        });
        self.follow_live = false;
        self.replay.frame = 0.0;
    }

    /// Opens a run folder read-only in the run browser.
    pub fn open_run(&mut self, path: &Path) -> Result<()> {
        let dir = RunDir::open(path)?;
        let inputs = dir.inputs()?;
        let problem = Arc::new(problem_of(&inputs)?);
        let curves = dir.curves()?;
        let best = dir.best().ok();
        // Continue to the run's own count; a finished run offers to double it.
        let total = inputs.config.ga.generations;
        let done = curves.len() as u32;
        self.extend_field = if done >= total { total * 2 } else { total };
        self.browse_path = path.display().to_string();
        let b = Browsed {
            dir: path.to_path_buf(),
            problem,
            curves,
            best,
            eval_seed: inputs.config.evaluation.seed,
            inputs,
        };
        self.world = b.problem.world.clone();
        self.env = b.problem.env.clone();
        self.browsed = Some(b);
        self.source = Source::Browse;
        self.follow_live = false;
        // The last generation's best, as `hexevo render --run DIR` shows it (the final best,
        // best.txt, once the run is finished).
        let last = self.browsed.as_ref().and_then(|b| {
            b.curves.last().map(|r| {
                let is_best_txt = b.best == Some(r.chromosome);
                (r.clone(), is_best_txt)
            })
        });
        match last {
            Some((r, is_best_txt)) => {
                let label = if is_best_txt {
                    format!("generation {} best (best.txt)", r.generation)
                } else {
                    format!("generation {} best", r.generation)
                };
                self.show_browsed(r.chromosome, label, Some(r.generation), Some(r.best));
            }
            None => self.shown = None,
        }
        Ok(())
    }

    fn show_browsed_generation(&mut self, g: u32) {
        let Some(r) = self
            .browsed
            .as_ref()
            .and_then(|b| b.curves.iter().find(|r| r.generation == g).cloned())
        else {
            return;
        };
        self.show_browsed(
            r.chromosome,
            format!("generation {} best", r.generation),
            Some(r.generation),
            Some(r.best),
        );
    }

    /// Shows a browsed run's design replayed on fresh trials (re-simulated).
    fn show_browsed(&mut self, c: Chromosome, label: String, g: Option<u32>, fit: Option<f64>) {
        let Some(b) = &self.browsed else { return };
        let p = &b.problem;
        let design = c.decode();
        let opts = p.trial_options();
        let trials = record_fresh(
            &p.world,
            &p.env,
            &design,
            &opts,
            b.eval_seed,
            p.trials.max(1),
        );
        self.shown = Some(Shown {
            label: format!("{label} (fresh trials)"),
            generation: g,
            chromosome: c,
            design,
            fitness: fit,
            trials: Arc::new(trials),
        });
        self.replay = Replay::default();
    }

    /// Returns to the live run after browsing.
    pub fn back_to_live(&mut self) {
        self.source = Source::Live;
        self.browsed = None;
        self.follow_live = true;
        if let Some(p) = &self.problem {
            self.world = p.world.clone();
            self.env = p.env.clone();
        } else if let Ok((cfg, env)) = self.applied.resolve(&self.base) {
            self.world = cfg.world();
            self.env = env;
        }
        self.shown = self.latest_best.as_deref().map(Shown::of_best);
    }

    fn curves(&self) -> Vec<(u32, f64, f64, f64, u32)> {
        match (self.source, &self.browsed) {
            (Source::Browse, Some(b)) => b
                .curves
                .iter()
                .map(|r| (r.generation, r.best, r.mean, r.min, r.successes))
                .collect(),
            _ => {
                // A continued run: the rows from before this session, then this session's.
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
    }

    /// Whether the population cloud can be drawn: it is recorded for one generation, and
    /// is shown only with that generation's best.
    pub fn population_matches_shown(&self) -> bool {
        match (&self.population, &self.shown) {
            (Some(p), Some(s)) => s.generation == Some(p.generation),
            _ => false,
        }
    }

    /// The colony view's geometry in the last frame.
    pub fn view_geometry(&self) -> Option<ViewGeometry> {
        self.view_geometry
    }

    /// The fitness plot's axis ranges in the last frame: `[x min, x max, y min, y max]`.
    pub fn plot_bounds(&self) -> Option<[f64; 4]> {
        self.plot_bounds
    }

    /// The shown design as a figure: the same function and layout as `hexevo render --run`
    /// (title, legend, tick labels), independent of the view's pan and zoom.
    pub fn export_figure(&self) -> Option<Figure> {
        let shown = self.shown.as_ref()?;
        let config = match (self.source, &self.browsed) {
            (Source::Browse, Some(b)) => &b.inputs.config,
            _ => &self.live_config,
        };
        let caption = match (shown.generation, shown.fitness) {
            (Some(g), Some(f)) => format!("generation {g}, training fitness {f:.1}"),
            _ => shown.label.clone(),
        };
        let v = DesignView {
            config,
            env: &self.env,
            chromosome: shown.chromosome,
            caption,
            coloring: Default::default(),
        };
        Some(design_figure(&v, &shown.trials))
    }

    fn current_frame(&self) -> Option<&crate::sim::trial::Frame> {
        let s = self.shown.as_ref()?;
        let t = s.trials.get(self.replay.trial)?;
        t.frames
            .get((self.replay.frame as usize).min(t.frames.len().saturating_sub(1)))
    }

    /// The scene of the colony view as it is now.
    pub fn scene(&self) -> Scene {
        let shown = self.shown.as_ref();
        let trials: &[Trajectory] = shown.map_or(&[], |s| s.trials.as_slice());
        // The cloud belongs to one generation: drawn only with that generation's best.
        let pop = if self.show_population
            && self.source == Source::Live
            && self.population_matches_shown()
        {
            self.population.as_ref().map(|p| p.paths.as_slice())
        } else {
            None
        };
        let mut scene = build_scene(&SceneInput {
            world: &self.world,
            nominal_blocks: &self.env.blocks,
            trials,
            trial: self.replay.trial,
            frame: self.replay.frame as usize,
            design: shown.map(|s| &s.design),
            highlight_slot: self.selected_slot,
            population: pop,
            dark: self.dark,
            coloring: Default::default(),
        });
        scene.camera = self.camera.apply(scene.camera);
        scene
    }

    fn advance_replay(&mut self, dt: f32) -> bool {
        let Some(s) = &self.shown else { return false };
        let Some(t) = s.trials.get(self.replay.trial) else {
            return false;
        };
        if !self.replay.playing {
            return false;
        }
        let last = t.frames.len().saturating_sub(1) as f32;
        self.replay.frame += dt.min(0.25) * self.replay.speed;
        if self.replay.frame > last {
            if self.replay.looping {
                self.replay.frame = 0.0;
            } else {
                self.replay.frame = last;
                self.replay.playing = false;
            }
        }
        true
    }

    /// Draws one frame of the studio. `gpu` is the eframe wgpu render state (None in
    /// headless UI tests: the colony is then drawn with egui's painter).
    pub fn ui(&mut self, ui: &mut Ui, gpu: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        self.drain_events();
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| now.duration_since(t).as_secs_f32());
        self.last_interval = self.last_frame.map(|_| dt);
        self.last_frame = Some(now);
        if self.advance_replay(dt) {
            ctx.request_repaint_after(Duration::from_millis(16));
        }
        ctx.set_theme(if self.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });

        // Side and bottom panels take at most a share of the window, so the colony view and
        // its replay controls keep room at any window size and UI zoom (Ctrl +).
        let full = ctx.content_rect().size();
        egui::Panel::top("hexevo-top").show(ui, |ui| self.top_bar_ui(ui));
        egui::Panel::bottom("hexevo-status").show(ui, |ui| self.status_bar_ui(ui));
        egui::Panel::left("hexevo-left")
            .resizable(true)
            .default_size(290.0_f32.min(full.x * 0.23))
            .max_size((full.x * 0.27).max(120.0))
            .show(ui, |ui| {
                // Wide content is clipped at the panel's share, not allowed to widen it.
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        egui::CollapsingHeader::new("Experiment")
                            .default_open(true)
                            .show(ui, |ui| self.experiment_ui(ui));
                        egui::CollapsingHeader::new("Run browser")
                            .default_open(true)
                            .show(ui, |ui| self.run_browser_ui(ui));
                        egui::CollapsingHeader::new("Export")
                            .default_open(true)
                            .show(ui, |ui| self.export_ui(ui, gpu));
                    });
            });
        egui::Panel::right("hexevo-right")
            .resizable(true)
            .default_size(400.0_f32.min(full.x * 0.31))
            .max_size((full.x * 0.31).max(140.0))
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        egui::CollapsingHeader::new("Colony view legend")
                            .default_open(true)
                            .show(ui, |ui| self.view_legend_ui(ui));
                        self.genome_ui(ui);
                    });
            });
        egui::Panel::bottom("hexevo-plot")
            .resizable(true)
            .default_size(200.0_f32.min(full.y * 0.2))
            .max_size((full.y * 0.33).max(80.0))
            .show(ui, |ui| self.fitness_plot_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            // The panel's own rectangle, before any row could widen it.
            let area = ui.max_rect();
            self.replay_ui(ui);
            self.colony_view_ui(ui, gpu, area);
        });
        self.automation_step(&ctx);
    }

    fn top_bar_ui(&mut self, ui: &mut Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("hexevo studio");
            ui.separator();
            if self.source == Source::Browse {
                self.browse_bar_ui(ui);
            } else {
                self.live_bar_ui(ui);
            }
            ui.separator();
            let label = if self.dark {
                "Light theme"
            } else {
                "Dark theme"
            };
            if ui.button(label).clicked() {
                self.dark = !self.dark;
            }
        });
    }

    /// The top bar while browsing: the browsed run, not the live one.
    fn browse_bar_ui(&mut self, ui: &mut Ui) {
        let Some(b) = &self.browsed else { return };
        let done = b.curves.len() as u32;
        let total = b.inputs.config.ga.generations;
        ui.label(self.browse_bar_text());
        let n = self.extend_field.max(done);
        let label = if n > total || done >= total {
            format!("Extend to {n}")
        } else {
            "Continue".to_string()
        };
        if ui
            .add_enabled(n > done, egui::Button::new(label))
            .on_hover_text(
                "make this run the live run and evolve it on in its own folder, resumed from \
                 its checkpoint (set the count in the Run browser)",
            )
            .clicked()
        {
            self.continue_browsed((n != total).then_some(n));
        }
        if ui.button("Back to the live run").clicked() {
            self.back_to_live();
        }
    }

    /// `browsing DIR: ENV, seed S, k of N generations done (read-only)`.
    pub fn browse_bar_text(&self) -> String {
        let Some(b) = &self.browsed else {
            return String::new();
        };
        format!(
            "browsing {}: {}, seed {}, {} (read-only)",
            b.dir.display(),
            b.inputs.env.name,
            b.inputs.config.seed,
            progress_text(b.curves.len() as u32, b.inputs.config.ga.generations)
        )
    }

    /// `STATE · k of N generations done`: the live run's progress in the top bar.
    pub fn live_bar_text(&self) -> String {
        format!(
            "{} \u{b7} {}",
            self.state.label(),
            progress_text(self.generations_done(), self.total_generations())
        )
    }

    fn live_bar_ui(&mut self, ui: &mut Ui) {
        let s = self.state;
        if ui
            .add_enabled(s == RunState::Idle, egui::Button::new("Start"))
            .on_hover_text("evolve with the Experiment panel's settings")
            .clicked()
        {
            self.command(Command::Start);
        }
        if s == RunState::Running {
            if ui.button("Pause").clicked() {
                self.command(Command::Pause);
            }
        } else if ui
            .add_enabled(s == RunState::Paused, egui::Button::new("Resume"))
            .clicked()
        {
            self.command(Command::Resume);
        }
        if ui
            .add_enabled(
                matches!(s, RunState::Idle | RunState::Paused),
                egui::Button::new("Step"),
            )
            .on_hover_text("evaluate one generation, then pause")
            .clicked()
        {
            self.command(Command::Step);
        }
        if ui
            .add_enabled(
                matches!(s, RunState::Running | RunState::Paused),
                egui::Button::new("Stop"),
            )
            .clicked()
        {
            self.command(Command::Stop);
        }
        if ui
            .button("Reset")
            .on_hover_text("a new run with the same settings")
            .clicked()
        {
            self.reset();
        }
        self.pace_ui(ui);
        ui.separator();
        ui.label(self.live_bar_text());
        if let Some(text) = self.successes_bar_text() {
            let trials = self.problem.as_ref().map_or(3, |p| p.trials);
            ui.label(text).on_hover_text(format!(
                "individuals of the last generation that reached the goal in at least one of \
                 their {trials} trials"
            ));
        }
    }

    /// `· best F · successes N of M individuals` for the last generation, if any.
    pub fn successes_bar_text(&self) -> Option<String> {
        let s = self.summaries.last()?;
        let pop = self
            .problem
            .as_ref()
            .map_or(self.applied.population, |p| p.ga.population);
        Some(format!(
            "\u{b7} best {:.1} \u{b7} {}",
            s.best,
            successes_text(s.successes, pop as u32)
        ))
    }

    /// The pace control: as fast as possible, N generations per second, or one at a time.
    fn pace_ui(&mut self, ui: &mut Ui) {
        let mut pace = self.pace;
        let name = |p: Pace| match p {
            Pace::Fastest => "as fast as possible",
            Pace::PerSecond(_) => "generations per second",
            Pace::Step => "pause after each generation",
        };
        let l = ui.label("Pace");
        egui::ComboBox::from_id_salt("pace-combo")
            .selected_text(name(pace))
            .show_ui(ui, |ui| {
                for p in [Pace::Fastest, Pace::PerSecond(self.pace_rate), Pace::Step] {
                    let on = std::mem::discriminant(&p) == std::mem::discriminant(&pace);
                    if ui.selectable_label(on, name(p)).clicked() {
                        pace = p;
                    }
                }
            })
            .response
            .labelled_by(l.id)
            .on_hover_text("how fast the GA evolves; the results are the same at any pace");
        if let Pace::PerSecond(_) = pace {
            let l = ui.label("rate");
            if ui
                .add(
                    egui::DragValue::new(&mut self.pace_rate)
                        .range(0.1..=100.0)
                        .speed(0.1)
                        .suffix(" gen/s"),
                )
                .labelled_by(l.id)
                .changed()
            {
                pace = Pace::PerSecond(self.pace_rate);
            }
        }
        if pace != self.pace {
            self.set_pace(pace);
        }
    }

    fn status_bar_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            match (&self.source, &self.run_dir, &self.browsed) {
                (Source::Browse, _, Some(b)) => {
                    ui.label(format!(
                        "browsing {} (read-only): {}",
                        b.dir.display(),
                        progress_text(b.curves.len() as u32, b.inputs.config.ga.generations)
                    ));
                }
                (_, Some(d), _) => {
                    ui.label(format!(
                        "run folder: {} (saved every generation): {}",
                        d.display(),
                        progress_text(self.generations_done(), self.total_generations())
                    ));
                }
                _ => {
                    ui.label(format!(
                        "run folder: {} (created on start)",
                        self.spec_out.display()
                    ));
                }
            }
            if let Some(m) = &self.message {
                ui.separator();
                ui.label(RichText::new(m).weak());
            }
        });
    }

    /// The Experiment panel: environment, seed, GA and fitness settings. While browsing it
    /// shows the browsed run's settings, read-only.
    pub fn experiment_ui(&mut self, ui: &mut Ui) {
        if let (Source::Browse, Some(b)) = (self.source, &self.browsed) {
            let shown = Settings::of(&b.inputs.config, &b.inputs.env.name);
            ui.label(RichText::new("The browsed run's settings (read-only):").weak());
            settings_grid_ro(ui, &shown);
            return;
        }
        if self.continuing.is_some() {
            ui.label(RichText::new("The continued run's settings (from its folder):").weak());
        }
        self.settings_grid_edit(ui);
        let edited = self.settings != self.applied;
        if edited {
            let note = if self.state == RunState::Idle {
                "Edited: Start runs these settings (a new run)."
            } else {
                "Edited: the current run keeps its settings until \"Apply: new run\"."
            };
            ui.label(RichText::new(note).color(ui.visuals().warn_fg_color));
        }
        ui.horizontal(|ui| {
            if ui
                .add_enabled(edited, egui::Button::new("Apply: new run"))
                .clicked()
            {
                self.apply_settings();
            }
            if edited && ui.button("Revert").clicked() {
                self.settings = self.applied.clone();
            }
        });
    }

    fn settings_grid_edit(&mut self, ui: &mut Ui) {
        egui::Grid::new("experiment-grid")
            .num_columns(2)
            .spacing([8.0, 4.0])
            .show(ui, |ui| {
                let l = ui.label("Environment");
                let shipped = SHIPPED_ENVIRONMENTS
                    .iter()
                    .any(|(n, _)| *n == self.settings.env);
                egui::ComboBox::from_id_salt("env-combo")
                    .selected_text(if shipped {
                        self.settings.env.as_str()
                    } else {
                        "file…"
                    })
                    .show_ui(ui, |ui| {
                        for (n, _) in SHIPPED_ENVIRONMENTS {
                            ui.selectable_value(&mut self.settings.env, n.to_string(), n);
                        }
                    })
                    .response
                    .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("or TOML file");
                let mut file = if shipped {
                    String::new()
                } else {
                    self.settings.env.clone()
                };
                if ui
                    .add(egui::TextEdit::singleline(&mut file).hint_text("path/to/env.toml"))
                    .labelled_by(l.id)
                    .changed()
                    && !file.trim().is_empty()
                {
                    self.settings.env = file;
                }
                ui.end_row();
                let l = ui.label("Seed");
                ui.add(egui::DragValue::new(&mut self.settings.seed))
                    .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Population");
                ui.add(egui::DragValue::new(&mut self.settings.population).range(2..=100_000))
                    .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Generations");
                ui.add(egui::DragValue::new(&mut self.settings.generations).range(1..=1_000_000))
                    .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Gait mutation");
                ui.add(
                    egui::DragValue::new(&mut self.settings.gait_mutation)
                        .range(0.0..=1.0)
                        .speed(0.001)
                        .max_decimals(4),
                )
                .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Mutation (success)");
                ui.add(
                    egui::DragValue::new(&mut self.settings.mutation_after_success)
                        .range(0.0..=1.0)
                        .speed(0.001)
                        .max_decimals(4),
                )
                .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Mutation (no success)");
                ui.add(
                    egui::DragValue::new(&mut self.settings.mutation_no_success)
                        .range(0.0..=1.0)
                        .speed(0.001)
                        .max_decimals(4),
                )
                .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Goal bonus");
                ui.add(egui::DragValue::new(&mut self.settings.goal_bonus).speed(10.0))
                    .labelled_by(l.id);
                ui.end_row();
                let l = ui.label("Noise profile");
                egui::ComboBox::from_id_salt("profile-combo")
                    .selected_text(self.settings.profile.as_str())
                    .show_ui(ui, |ui| {
                        for n in self.base.profiles.keys() {
                            ui.selectable_value(&mut self.settings.profile, n.clone(), n);
                        }
                    })
                    .response
                    .labelled_by(l.id);
                ui.end_row();
            });
    }

    /// The run browser: open a run folder made by `hexevo evolve` or `hexevo paper`, and
    /// continue or extend it.
    pub fn run_browser_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            let l = ui.label("Folder");
            ui.add(
                egui::TextEdit::singleline(&mut self.browse_path)
                    .hint_text("runs/…")
                    .desired_width(160.0),
            )
            .labelled_by(l.id);
            if ui.button("Open").clicked() {
                let p = PathBuf::from(self.browse_path.trim());
                match self.open_run(&p) {
                    Ok(()) => self.message = Some(format!("opened {}", p.display())),
                    Err(e) => self.message = Some(e.to_string()),
                }
            }
        });
        if let Some(b) = &self.browsed {
            let done = b.curves.len() as u32;
            ui.label(browser_text(
                &b.problem.env.name,
                done,
                b.inputs.config.ga.generations,
                b.best.is_some(),
            ));
            ui.horizontal(|ui| {
                let l = ui.label("Continue to");
                ui.add(
                    egui::DragValue::new(&mut self.extend_field)
                        .range(done.max(1)..=1_000_000)
                        .suffix(" generations"),
                )
                .labelled_by(l.id)
                .on_hover_text("the generation count to evolve the browsed run to (Continue / Extend in the top bar)");
            });
        }
        if self.source == Source::Browse && ui.button("Back to the live run").clicked() {
            self.back_to_live();
        }
    }

    fn export_ui(&mut self, ui: &mut Ui, gpu: Option<&egui_wgpu::RenderState>) {
        if self.export_path.is_empty() || self.export_path == self.export_default {
            let dir = self.run_dir.clone().unwrap_or_else(|| PathBuf::from("."));
            self.export_default = dir.join("view.png").display().to_string();
            self.export_path = self.export_default.clone();
        }
        ui.horizontal(|ui| {
            let l = ui.label("PNG");
            ui.add(egui::TextEdit::singleline(&mut self.export_path).desired_width(160.0))
                .labelled_by(l.id);
            if ui
                .add_enabled(
                    gpu.is_some() && self.shown.is_some(),
                    egui::Button::new("Save PNG"),
                )
                .on_hover_text(
                    "the shown design as a 1024 x 1024 figure (title, legend, the whole \
                     colony), as `hexevo render --run` draws it",
                )
                .clicked()
            {
                if let Some(g) = gpu {
                    let p = PathBuf::from(self.export_path.trim());
                    self.message = Some(match export_png(g, self, &p, 1024) {
                        Ok(()) => format!("saved {}", p.display()),
                        Err(e) => e.to_string(),
                    });
                }
            }
        });
        if let Some(d) = &self.run_dir {
            ui.label(
                RichText::new(format!("The run is saved continuously in {}", d.display())).weak(),
            );
        }
    }

    /// The fitness plot: best, mean and min per generation and successes; click a
    /// generation to show its best design.
    pub fn fitness_plot_ui(&mut self, ui: &mut Ui) {
        use egui_plot::{Line, Plot, PlotPoints, VLine};
        let rows = self.curves();
        let shown_gen = self.shown.as_ref().and_then(|s| s.generation);
        let (best_c, mean_c, min_c, succ_c) = (
            view::color32_of(theme::PLOT_BEST),
            view::color32_of(theme::PLOT_MEAN),
            view::color32_of(theme::PLOT_MIN),
            view::color32_of(theme::PLOT_SUCCESS),
        );
        // One row (clipped when narrow), so the plot keeps its height.
        ui.horizontal(|ui| {
            if self.source == Source::Live
                && ui
                    .checkbox(&mut self.follow_live, "follow the latest best")
                    .changed()
                && self.follow_live
            {
                self.shown = self.latest_best.as_deref().map(Shown::of_best);
            }
            ui.strong("Fitness");
            for (name, c) in [
                ("best", best_c),
                ("mean", mean_c),
                ("min", min_c),
                ("successes (dashed)", succ_c),
            ] {
                swatch_ui(ui, c);
                ui.label(name).on_hover_text(match name {
                    "best" | "mean" | "min" => "fitness of the generation's individuals",
                    _ => "individuals that reached the goal in at least one trial, drawn so                           that all of the population is the top of the axis",
                });
            }
        });
        let (total, fmax) = self.plot_axes();
        let pts = |f: fn(&(u32, f64, f64, f64, u32)) -> f64| -> PlotPoints<'static> {
            rows.iter().map(|r| [r.0 as f64, f(r)]).collect()
        };
        let pop = match (self.source, &self.browsed) {
            (Source::Browse, Some(b)) => b.problem.ga.population,
            _ => self
                .problem
                .as_ref()
                .map_or(self.applied.population, |p| p.ga.population),
        };
        // A fixed frame: generations 0..N-1 across, fitness 0..the maximum up (the data may
        // reach below 0: a failure's fitness can be negative far from the goal).
        let resp = Plot::new("fitness-plot")
            .allow_scroll(false)
            .x_axis_label("generation")
            .y_axis_label("fitness")
            .include_x(0.0)
            .include_x(total.saturating_sub(1) as f64)
            .include_y(0.0)
            .include_y(fmax)
            .show(ui, |pu| {
                pu.line(Line::new("best", pts(|r| r.1)).color(best_c));
                pu.line(Line::new("mean", pts(|r| r.2)).color(mean_c));
                pu.line(Line::new("min", pts(|r| r.3)).color(min_c));
                // Successes on the fitness axis: all individuals = the maximum fitness.
                let scale = fmax / pop.max(1) as f64;
                pu.line(
                    Line::new(
                        "individuals with a success",
                        rows.iter()
                            .map(|r| [r.0 as f64, r.4 as f64 * scale])
                            .collect::<PlotPoints>(),
                    )
                    .color(succ_c)
                    .style(egui_plot::LineStyle::dashed_loose()),
                );
                if let Some(g) = shown_gen {
                    pu.vline(VLine::new("shown", g as f64).color(Color32::GRAY));
                }
                pu.pointer_coordinate()
            });
        let b = resp.transform.bounds();
        self.plot_bounds = Some([b.min()[0], b.max()[0], b.min()[1], b.max()[1]]);
        let resp_clicked = resp
            .response
            .on_hover_text("click a generation to show its best design")
            .clicked();
        if resp_clicked {
            if let Some(p) = resp.inner {
                let g = p.x.round().max(0.0) as u32;
                self.show_generation(g);
            }
        }
    }

    /// The plot's fixed frame: the generation count and the maximum fitness.
    fn plot_axes(&self) -> (u32, f64) {
        let (problem, total) = match (self.source, &self.browsed) {
            (Source::Browse, Some(b)) => (Some(&*b.problem), b.inputs.config.ga.generations),
            _ => (self.problem.as_deref(), self.total_generations()),
        };
        let fmax = match problem {
            Some(p) => max_fitness(&p.fitness, p.profile.steps),
            None => {
                let steps = self
                    .live_config
                    .noise_profile(&self.live_config.profile)
                    .map_or(300, |p| p.steps);
                max_fitness(&self.live_config.fitness, steps)
            }
        };
        (total, fmax)
    }

    /// The genome inspector: the 12 sensors (and rules) as a table, the default gait and
    /// the 212 bits coloured by field. Selecting a row highlights that sensor in the view.
    pub fn genome_ui(&mut self, ui: &mut Ui) {
        ui.strong("Genome inspector");
        let Some(shown) = self.shown.clone() else {
            ui.label("No design yet: start the evolution or open a run.");
            return;
        };
        ui.label(format!(
            "{}{}",
            shown.label,
            shown
                .fitness
                .map_or(String::new(), |f| format!(", fitness {f:.1}"))
        ));
        let frame = self.current_frame().cloned();
        let hl = view::color32_of(theme::highlight(self.dark));
        // Wider than the panel at a high zoom: scroll sideways. (Content wider than a right
        // panel would otherwise shrink the panel itself.)
        egui::ScrollArea::horizontal()
            .id_salt("genome-scroll")
            .show(ui, |ui| self.genome_grid_ui(ui, &shown, frame.as_ref(), hl));
        ui.label(format!(
            "{} sensors on, {} rules used",
            shown.design.sensors_on(),
            shown.design.rules_used()
        ));
        ui.horizontal_wrapped(|ui| {
            swatch_ui(ui, hl);
            ui.label(RichText::new(GENOME_LEGEND).small());
        });
        ui.add_space(6.0);
        ui.strong("Chromosome (212 bits)");
        egui::ScrollArea::horizontal()
            .id_salt("bits-scroll")
            .show(ui, |ui| self.bits_ui(ui, &shown.chromosome));
    }

    fn genome_grid_ui(
        &mut self,
        ui: &mut Ui,
        shown: &Shown,
        frame: Option<&crate::sim::trial::Frame>,
        hl: Color32,
    ) {
        let fired = frame.and_then(|f| f.rule);
        let gaits = &self.world.gaits;
        egui::Grid::new("genome-grid")
            .striped(true)
            .num_columns(7)
            .spacing([8.0, 3.0])
            .show(ui, |ui| {
                for (h, tip) in GENOME_COLUMNS {
                    ui.strong(h).on_hover_text(tip);
                }
                ui.end_row();
                for slot in 0..SLOT_COUNT {
                    let g = shown.design.sensors[slot];
                    let kind = SensorKind::of_slot(slot);
                    let selected = self.selected_slot == Some(slot);
                    let detecting = frame.is_some_and(|f| f.detections[slot]);
                    let is_fired = fired == Some(slot as u8);
                    let mut num = RichText::new(format!("{slot}"));
                    if detecting {
                        num = num.color(hl).strong();
                    }
                    if ui
                        .selectable_label(selected, num)
                        .on_hover_text("select: highlight this sensor in the view")
                        .clicked()
                    {
                        self.selected_slot = if selected { None } else { Some(slot) };
                    }
                    ui.label(kind.name());
                    ui.label(mount_name(slot));
                    ui.label(if g.enabled { "on" } else { "off" });
                    ui.label(format!("{}°", g.angle_deg));
                    ui.label(match kind {
                        SensorKind::Tactile => format!("{:.0}", self.world.sensors.tactile_length),
                        _ => format!("{:.0}", shown.design.range(slot, &self.world.sensors)),
                    });
                    let mut gait = RichText::new(gaits.name(g.gait));
                    if is_fired {
                        gait = gait.color(hl).strong();
                    } else if !g.enabled {
                        gait = gait.weak();
                    }
                    ui.label(gait);
                    ui.end_row();
                }
                ui.label("12");
                ui.label("default");
                ui.label("-");
                ui.label("-");
                ui.label("-");
                ui.label("-");
                let mut gait = RichText::new(gaits.name(shown.design.default_gait));
                if fired == Some(DEFAULT_RULE) {
                    gait = gait.color(hl).strong();
                }
                ui.label(gait);
                ui.end_row();
            });
    }

    fn bits_ui(&mut self, ui: &mut Ui, c: &Chromosome) {
        let cols = 32usize;
        let cell = (ui.available_width() / cols as f32).clamp(4.0, 12.0);
        let rows = BITS.div_ceil(cols);
        let (rect, resp) = ui.allocate_exact_size(
            egui::vec2(cell * cols as f32, cell * rows as f32),
            egui::Sense::hover(),
        );
        let painter = ui.painter_at(rect);
        let field_color = |k: FieldKind| {
            view::color32_of(match k {
                FieldKind::Enable => theme::BITS_ENABLE,
                FieldKind::Angle(_) => theme::BITS_ANGLE,
                FieldKind::Range(_) => theme::BITS_RANGE,
                FieldKind::Gait(_) => theme::BITS_GAIT,
            })
        };
        let sel = self.selected_slot;
        let mut hovered = None;
        for f in fields() {
            let base = field_color(f.kind);
            let in_sel = match (f.kind, sel) {
                (FieldKind::Angle(s) | FieldKind::Range(s) | FieldKind::Gait(s), Some(x)) => s == x,
                _ => false,
            };
            for p in f.from..f.to {
                let (r, col) = (p / cols, p % cols);
                let cr = egui::Rect::from_min_size(
                    rect.min + egui::vec2(col as f32 * cell, r as f32 * cell),
                    egui::vec2(cell - 1.0, cell - 1.0),
                );
                let on = c.bit(p);
                let fill = if on { base } else { base.gamma_multiply(0.28) };
                painter.rect_filled(cr, 1.0, fill);
                if in_sel || (f.kind == FieldKind::Enable && sel == Some(p)) {
                    painter.rect_stroke(
                        cr,
                        1.0,
                        egui::Stroke::new(1.5, ui.visuals().strong_text_color()),
                        egui::StrokeKind::Inside,
                    );
                }
                if resp.hovered() && resp.hover_pos().is_some_and(|h| cr.contains(h)) {
                    hovered = Some((p, *f, on));
                }
            }
        }
        if let Some((p, f, on)) = hovered {
            resp.on_hover_text(format!(
                "bit {p} = {}: {} [{}, {})",
                on as u8,
                match f.kind {
                    FieldKind::Enable => "enable bits".to_string(),
                    FieldKind::Angle(s) => format!("angle of sensor {s}"),
                    FieldKind::Range(s) => format!("range of sensor {s}"),
                    FieldKind::Gait(r) => format!("gait of rule {r}"),
                },
                f.from,
                f.to
            ));
        }
        ui.horizontal_wrapped(|ui| {
            for (name, k) in [
                ("enable", FieldKind::Enable),
                ("angle", FieldKind::Angle(0)),
                ("range", FieldKind::Range(0)),
                ("gait", FieldKind::Gait(0)),
            ] {
                swatch_ui(ui, field_color(k));
                ui.label(name);
            }
        });
    }

    /// Replay controls: trial, play/pause, speed, scrub slider, the current step. Every
    /// row keeps one height from frame to frame (text that changes is truncated to one
    /// line), so the colony view below does not move while a trial plays.
    pub fn replay_ui(&mut self, ui: &mut Ui) {
        let Some(shown) = self.shown.clone() else {
            ui.label("Waiting for the first generation…");
            return;
        };
        let n_trials = shown.trials.len();
        let len = shown
            .trials
            .get(self.replay.trial)
            .map_or(1, |t| t.frames.len());
        let title = match shown.fitness {
            Some(f) => format!(
                "{} \u{b7} {} \u{b7} fitness {f:.1}",
                self.env.name, shown.label
            ),
            None => format!("{} \u{b7} {}", self.env.name, shown.label),
        };
        ui.add(egui::Label::new(RichText::new(title).strong()).truncate());
        ui.horizontal_wrapped(|ui| {
            let l = ui.strong("Replay");
            egui::ComboBox::from_id_salt("trial-combo")
                .width(80.0)
                .selected_text(format!("trial {}", self.replay.trial))
                .show_ui(ui, |ui| {
                    for i in 0..n_trials {
                        ui.selectable_value(&mut self.replay.trial, i, format!("trial {i}"));
                    }
                })
                .response
                .labelled_by(l.id);
            let label = if self.replay.playing { "Hold" } else { "Play" };
            if ui
                .add(egui::Button::new(label).min_size(egui::vec2(40.0, 0.0)))
                .on_hover_text("play / pause")
                .clicked()
            {
                self.replay.playing = !self.replay.playing;
            }
            if ui.button(" < ").on_hover_text("back one step").clicked() {
                self.replay.playing = false;
                self.replay.frame = (self.replay.frame.floor() - 1.0).max(0.0);
            }
            if ui.button(" > ").on_hover_text("forward one step").clicked() {
                self.replay.playing = false;
                self.replay.frame = (self.replay.frame.floor() + 1.0).min((len - 1) as f32);
            }
            ui.add(
                egui::DragValue::new(&mut self.replay.speed)
                    .range(1.0..=300.0)
                    .speed(1.0)
                    .max_decimals(0)
                    .suffix(" steps/s"),
            )
            .accessible_name("replay speed")
            .on_hover_text("replay speed (drag)");
            let matches = self.population_matches_shown() || self.population.is_none();
            let tip = match (&self.population, shown.generation) {
                (Some(p), g) if !matches => format!(
                    "every individual's path in its first trial; hidden now: it is recorded for \
                     generation {}, the view shows {}",
                    p.generation,
                    g.map_or("a design of no generation".to_string(), |g| format!(
                        "generation {g}"
                    ))
                ),
                _ => "every individual's path in its first trial, in the shown best's generation"
                    .to_string(),
            };
            ui.checkbox(&mut self.show_population, "population")
                .on_hover_text(tip)
                .changed()
                .then(|| {
                    let on = self.show_population;
                    self.command(Command::WantPopulation(on));
                });
        });
        ui.horizontal(|ui| {
            let mut f = self.replay.frame.floor() as usize;
            // Half the row for the slider; the step's rule and gait, truncated to one line,
            // in the rest (so the row's height never changes during replay).
            ui.spacing_mut().slider_width = (ui.available_width() * 0.45 - 60.0).clamp(40.0, 600.0);
            if ui
                .add(
                    egui::Slider::new(&mut f, 0..=len.saturating_sub(1))
                        .prefix("t = ")
                        .text("step"),
                )
                .changed()
            {
                self.replay.frame = f as f32;
                self.replay.playing = false;
            }
            let mut info = String::new();
            if let Some(fr) = self.current_frame() {
                let rule = match fr.rule {
                    Some(DEFAULT_RULE) => "default rule".to_string(),
                    Some(r) => format!("rule {r}"),
                    None => "start".to_string(),
                };
                let gait = fr.gait.map_or("-", |g| self.world.gaits.name(g));
                info.push_str(&format!("{rule} \u{b7} {gait}"));
            }
            if let Some(t) = shown.trials.get(self.replay.trial) {
                info.push_str(&match t.outcome.reached_at {
                    Some(s) => format!(" \u{b7} goal at step {s}"),
                    None => format!(
                        " \u{b7} missed ({:.0} cm from the goal)",
                        t.outcome.final_distance
                    ),
                });
            }
            if info.is_empty() {
                info.push(' ');
            }
            ui.add(egui::Label::new(info).truncate());
        });
    }

    /// What the marks in the colony view mean, in the theme's colours.
    fn view_legend_ui(&self, ui: &mut Ui) {
        let st = theme::style_for(self.dark);
        let c = view::color32_of;
        ui.horizontal_wrapped(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            for (col, text) in [
                (c(st.start_fill.with_alpha(1.0)), "start area"),
                (c(st.uv_light), "UV light = goal"),
                (c(st.ir_light), "IR light"),
                (c(st.block_fill), "block"),
                (c(st.tactile), "tactile"),
                (c(st.ir_sensor), "IR"),
                (c(st.uv_sensor), "UV sensor (detecting: drawn stronger)"),
                (c(crate::render::scene::time_color(0.0)), "path: start"),
                (c(crate::render::scene::time_color(1.0)), "end"),
            ] {
                swatch_ui(ui, col);
                ui.label(RichText::new(text).small());
            }
            ui.label(RichText::new("faint: other trials \u{b7} cm").small());
        });
    }

    /// The colony view with pan (drag), zoom (scroll; double-click resets) and tooltips.
    /// It fills the central panel's remaining space, and at the default camera the whole
    /// colony with its walls fits in it, centred, at any size, scale factor and zoom.
    /// `area` is the central panel's rectangle: the view takes its full width and the
    /// height below the replay rows.
    pub fn colony_view_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        area: egui::Rect,
    ) {
        let clip = ui.clip_rect();
        let top = ui.cursor().min.y;
        let mut rect =
            egui::Rect::from_min_max(egui::pos2(area.min.x, top), area.max).intersect(clip);
        if rect.width() < 20.0 || rect.height() < 20.0 {
            rect = egui::Rect::from_min_size(rect.min, rect.size().max(egui::vec2(20.0, 20.0)));
        }
        // Whole points, so the view does not shift by sub-pixel amounts between frames.
        let rect = egui::Rect::from_min_max(rect.min.round(), rect.max.round());
        let resp = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        let scene = self.scene();
        let cam = scene.camera;
        if resp.dragged() {
            let d = resp.drag_delta();
            let mut c = cam;
            c.pan_pixels(
                glam::Vec2::new(d.x, d.y),
                &view::points_viewport(rect.size()),
            );
            self.camera.center = Some(c.center);
        }
        if resp.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                if let Some(p) = resp.hover_pos() {
                    let mut c = cam;
                    let px = p - rect.min;
                    c.zoom_about(
                        (scroll / 200.0).exp(),
                        glam::Vec2::new(px.x, px.y),
                        &view::points_viewport(rect.size()),
                    );
                    self.camera.zoom = c.zoom.clamp(0.5, 20.0);
                    self.camera.center = Some(c.center);
                }
            }
        }
        if resp.double_clicked() {
            self.camera = ViewCamera::default();
        }
        let scene = Arc::new(
            if self.camera.center != Some(cam.center) || self.camera.zoom != cam.zoom {
                self.scene()
            } else {
                scene
            },
        );
        // The surround is the colour the cones are clipped with at the walls.
        let clear = theme::surround(self.dark);
        let ppp = ui.ctx().pixels_per_point();
        match gpu {
            Some(_) => {
                let size_px = [
                    (rect.width() * ppp).round().max(1.0) as u32,
                    (rect.height() * ppp).round().max(1.0) as u32,
                ];
                ui.painter().add(egui_wgpu::Callback::new_paint_callback(
                    rect,
                    ColonyCallback {
                        scene: scene.clone(),
                        size_px,
                        px_scale: ppp,
                        clear,
                    },
                ));
            }
            None => view::paint_fallback(ui.painter(), rect, &scene, clear),
        }
        // Overlay labels drawn by egui (crisp at any DPI).
        let painter = ui.painter_at(rect);
        let text = ui.visuals().text_color();
        let goal = view::to_screen(
            &scene.camera,
            rect,
            glam::Vec2::new(self.world.goal.x as f32, self.world.goal.y as f32),
        );
        painter.text(
            goal + egui::vec2(0.0, 20.0 * scene.camera.zoom.min(2.0)),
            egui::Align2::CENTER_TOP,
            "UV goal",
            egui::FontId::proportional(12.0),
            text,
        );
        let wall = scene.floor.as_ref().map_or(0.0, |f| f.wall_thickness);
        let a0 = view::to_screen(
            &scene.camera,
            rect,
            scene.colony.min - glam::Vec2::splat(wall),
        );
        let a1 = view::to_screen(
            &scene.camera,
            rect,
            scene.colony.max + glam::Vec2::splat(wall),
        );
        self.view_geometry = Some(ViewGeometry {
            view: rect,
            clip,
            arena: egui::Rect::from_min_max(a0, a1),
            camera: scene.camera,
        });
        let c0 = view::to_screen(&scene.camera, rect, scene.colony.min);
        let c1 = view::to_screen(&scene.camera, rect, scene.colony.max);
        self.colony_rect_px = Some([c0.x * ppp, c0.y * ppp, c1.x * ppp, c1.y * ppp]);
        if let Some(p) = resp.hover_pos() {
            let q = view::to_scene(&scene.camera, rect, p);
            if let Some(tip) = self.hover_text(&scene, q) {
                resp.on_hover_text_at_pointer(tip);
            }
        }
        self.last_scene = Some(scene);
    }

    /// The colony view's tooltip at scene point `q` (robot, block, goal or IR light).
    pub fn hover_text(&self, scene: &Scene, q: glam::Vec2) -> Option<String> {
        if let Some(r) = scene.robots.first() {
            if (q - r.pose.pos()).length() <= r.size * 0.75 {
                let f = self.current_frame();
                let mut s = format!(
                    "robot at ({:.1}, {:.1}) cm, heading {:.1}\u{b0} (0 = +x, clockwise)",
                    r.pose.x, r.pose.y, r.pose.heading_deg
                );
                if let Some(f) = f {
                    s.push_str(&format!("\nstep {}", f.t));
                    if let (Some(rule), Some(g)) = (f.rule, f.gait) {
                        s.push_str(&format!(
                            ": rule {} fired -> gait {}",
                            rule,
                            self.world.gaits.name(g)
                        ));
                    }
                    let det: Vec<String> = (0..SLOT_COUNT)
                        .filter(|&i| f.detections[i])
                        .map(|i| format!("{i}"))
                        .collect();
                    if !det.is_empty() {
                        s.push_str(&format!("\ndetecting: sensors {}", det.join(", ")));
                    }
                }
                return Some(s);
            }
        }
        for (i, b) in scene.blocks.iter().enumerate() {
            let h = b.side * 0.5;
            let d = (q - b.center).abs();
            if d.x <= h && d.y <= h {
                let nominal = self.env.blocks.get(i);
                let mut s = format!(
                    "block {i}: centre ({:.1}, {:.1}) cm, {:.0} x {:.0} cm",
                    b.center.x, b.center.y, b.side, b.side
                );
                if let Some([x, y]) = nominal {
                    s.push_str(&format!(
                        "\nnominal ({x:.0}, {y:.0}), jittered in this trial"
                    ));
                }
                return Some(s);
            }
        }
        let l = |p: glam::DVec2| (q - glam::Vec2::new(p.x as f32, p.y as f32)).length();
        if l(self.world.goal) <= self.world.colony.goal_radius as f32 {
            return Some(format!(
                "UV light (the goal) at ({:.1}, {:.1}) cm",
                self.world.goal.x, self.world.goal.y
            ));
        }
        if l(self.world.ir_light) <= 10.0 {
            return Some(format!(
                "IR light at ({:.1}, {:.1}) cm",
                self.world.ir_light.x, self.world.ir_light.y
            ));
        }
        None
    }

    /// Records a frame time (seconds).
    pub fn record_frame_time(&mut self, secs: f32) {
        self.frames_seen += 1;
        // The first frames compile shaders and build font atlases: not steady state.
        if self.frames_seen > 3 && self.frame_times.len() < 1_000_000 {
            self.frame_times.push(secs);
            if let Some(dt) = self.last_interval {
                self.frame_intervals.push(dt);
            }
        }
    }

    /// `frames: N, p50 X ms, p99 Y ms` of the recorded frame times.
    pub fn frame_stats_line(&self) -> String {
        let (p50, p99) = percentiles(&self.frame_times);
        let (i50, i99) = percentiles(&self.frame_intervals);
        format!(
            "frames: {}, p50 {:.1} ms, p99 {:.1} ms (frame work); interval p50 {:.1} ms, p99 {:.1} ms",
            self.frame_times.len(),
            p50,
            p99,
            i50,
            i99
        )
    }

    fn automation_step(&mut self, ctx: &egui::Context) {
        let Some(n) = self.automation.exit_after else {
            return;
        };
        match self.exit {
            ExitPhase::Waiting => {
                let done = self.summaries.len() as u32 >= n
                    && matches!(self.state, RunState::Paused | RunState::Finished);
                let failed = matches!(self.state, RunState::Stopped) && self.message.is_some();
                if done {
                    // Show the whole path of the last best design in the screenshot.
                    self.replay.playing = false;
                    if let Some(t) = self
                        .shown
                        .as_ref()
                        .and_then(|s| s.trials.get(self.replay.trial))
                    {
                        self.replay.frame = t.frames.len().saturating_sub(1) as f32;
                    }
                    self.exit = ExitPhase::Settling(3);
                } else if failed {
                    self.exit = ExitPhase::Closing;
                }
                ctx.request_repaint();
            }
            ExitPhase::Settling(k) => {
                self.exit = if k == 0 {
                    match &self.automation.screenshot {
                        Some(_) => {
                            let (tx, rx) = std::sync::mpsc::channel();
                            let c2 = ctx.clone();
                            ctx.request_screenshot(move |img| {
                                let _ = tx.send(img);
                                c2.request_repaint();
                            });
                            self.shot_rx = Some(rx);
                            ExitPhase::Shooting
                        }
                        None => ExitPhase::Closing,
                    }
                } else {
                    ExitPhase::Settling(k - 1)
                };
                ctx.request_repaint();
            }
            ExitPhase::Shooting => {
                if let Some(img) = self.shot_rx.as_ref().and_then(|r| r.try_recv().ok()) {
                    if let Some(p) = self.automation.screenshot.clone() {
                        let robot = self
                            .last_scene
                            .as_ref()
                            .and_then(|s| s.robots.first())
                            .map(|r| [r.pose.x, r.pose.y]);
                        if let Err(e) = save_screenshot(&img, &p, self.colony_rect_px, robot) {
                            self.message = Some(e.to_string());
                            eprintln!("error: {e}");
                        }
                    }
                    self.exit = ExitPhase::Closing;
                }
                ctx.request_repaint_after(Duration::from_millis(20));
            }
            ExitPhase::Closing => {
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }

    /// Whether the unattended run reached its end and the window should close.
    pub fn wants_close(&self) -> bool {
        self.exit == ExitPhase::Closing
    }
}

/// Saves an egui screenshot as PNG, and next to it `<file>.json` with the colony square's
/// pixel rectangle, the theme and the robot's position in colony units (so tests and
/// scripts can find the colony and the robot in the image).
pub fn save_screenshot(
    img: &egui::ColorImage,
    path: &Path,
    colony: Option<[f32; 4]>,
    robot: Option<[f32; 2]>,
) -> Result<()> {
    let [w, h] = img.size;
    let mut bytes = Vec::with_capacity(w * h * 4);
    for c in &img.pixels {
        bytes.extend_from_slice(&c.to_srgba_unmultiplied());
    }
    let rgba = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
        .ok_or_else(|| Error::Render("screenshot has the wrong size".into()))?;
    crate::render::save_png_atomic(&rgba, path).map_err(|e| Error::Io(e.to_string()))?;
    if let Some([x0, y0, x1, y1]) = colony {
        let json = serde_json::json!({
            "width": w, "height": h,
            "colony_px": [x0, y0, x1, y1],
            "colony_size": 300.0,
            "robot": robot,
        });
        let side = path.with_extension("json");
        std::fs::write(&side, format!("{json}\n")).map_err(|e| Error::io(&side, e))?;
    }
    Ok(())
}

/// The Save PNG button: the studio's [`Studio::export_figure`] rendered offscreen on the
/// window's GPU at `size` x `size`.
pub fn export_png(
    gpu: &egui_wgpu::RenderState,
    studio: &Studio,
    path: &Path,
    size: u32,
) -> Result<()> {
    let info = gpu.adapter.get_info();
    let ctx = crate::render::GpuContext {
        instance: gpu.instance.clone(),
        adapter: gpu.adapter.clone(),
        device: gpu.device.clone(),
        queue: gpu.queue.clone(),
        info: crate::render::AdapterSummary {
            name: info.name.clone(),
            device_type: info.device_type,
            backend: info.backend,
            driver: info.driver_info.clone(),
        },
    };
    export_figure_png(&ctx, studio, path, size)
}

/// Renders the studio's figure of the shown design ([`Studio::export_figure`]) offscreen
/// on `ctx` at `size` x `size` and saves it atomically: the Save PNG button's path,
/// testable without a window.
pub fn export_figure_png(
    ctx: &crate::render::GpuContext,
    studio: &Studio,
    path: &Path,
    size: u32,
) -> Result<()> {
    let fig = studio
        .export_figure()
        .ok_or_else(|| Error::input("Save PNG: no design is shown yet"))?;
    let img = crate::render::Offscreen::new(ctx)
        .render_figure(&fig, size, size)
        .map_err(|e| Error::Render(e.to_string()))?;
    crate::render::save_png_atomic(&img, path).map_err(|e| Error::Io(e.to_string()))
}

/// `k of N generations done`: the one way the studio counts generations. Generations are
/// numbered 0..N-1 (row k of `generations.csv` is generation k); `k` were evaluated.
pub fn progress_text(done: u32, total: u32) -> String {
    format!("{done} of {total} generations done")
}

/// `successes N of M individuals`: the individuals of a generation that reached the goal
/// in at least one trial.
pub fn successes_text(successes: u32, population: u32) -> String {
    format!("successes {successes} of {population} individuals")
}

/// The run browser's line for an opened run.
pub fn browser_text(env: &str, done: u32, total: u32, best_txt: bool) -> String {
    let range = match done {
        0 => String::new(),
        1 => " (generation 0)".to_string(),
        n => format!(" (generations 0 to {})", n - 1),
    };
    format!(
        "{env}: {}{range}, {}",
        progress_text(done, total),
        if best_txt {
            "best.txt present"
        } else {
            "no best.txt yet"
        }
    )
}

/// The genome inspector's columns and what each means.
pub const GENOME_COLUMNS: [(&str, &str); 7] = [
    (
        "#",
        "sensor slot (= its rule number); highlighted while that sensor detects",
    ),
    ("kind", "tactile feeler, IR or UV light sensor"),
    ("mount", "where on the body the sensor sits"),
    ("on", "whether the sensor is enabled"),
    (
        "angle (\u{b0})",
        "mount angle in the robot frame, degrees: 0 = forward, growing clockwise (90 = to \
         the robot's right, 270 = to its left)",
    ),
    (
        "range (cm)",
        "feeler length, or a light sensor's range gene x 14 cm (before trial noise)",
    ),
    (
        "gait (rule)",
        "the gait this sensor's rule walks when it fires; highlighted: the rule that fired \
         at the replay step",
    ),
];

/// The genome inspector's legend for its highlights and units.
pub const GENOME_LEGEND: &str = "highlighted # = that sensor detects at the replay step; \
    highlighted gait = the rule that fired (row 12: the default rule). Angles: robot frame, \
    degrees, 0 = forward, clockwise (90 = right). Ranges in cm.";

/// The settings as a read-only grid (the browsed run's).
fn settings_grid_ro(ui: &mut Ui, s: &Settings) {
    egui::Grid::new("experiment-grid-ro")
        .num_columns(2)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            for (k, v) in [
                ("Environment", s.env.clone()),
                ("Seed", s.seed.to_string()),
                ("Population", s.population.to_string()),
                ("Generations", s.generations.to_string()),
                ("Gait mutation", s.gait_mutation.to_string()),
                ("Mutation (success)", s.mutation_after_success.to_string()),
                ("Mutation (no success)", s.mutation_no_success.to_string()),
                ("Goal bonus", s.goal_bonus.to_string()),
                ("Noise profile", s.profile.clone()),
            ] {
                ui.label(k);
                ui.label(RichText::new(v).strong());
                ui.end_row();
            }
        });
}

/// A small colour square for legends.
fn swatch_ui(ui: &mut Ui, c: Color32) {
    let (r, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(r, 2.0, c);
}

/// p50 and p99 of `v` (seconds) in milliseconds.
fn percentiles(v: &[f32]) -> (f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(f32::total_cmp);
    let q = |p: f64| -> f64 {
        if v.is_empty() {
            return 0.0;
        }
        let i = ((v.len() - 1) as f64 * p).round() as usize;
        v[i] as f64 * 1000.0
    };
    (q(0.5), q(0.99))
}
