//! The studio's state and its panels. [`Studio::ui`] draws one frame; it works with or
//! without a wgpu render state (headless UI tests draw the colony with egui's painter).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use egui::{Color32, RichText, Ui};

use super::view::{self, ColonyCallback, ViewCamera};
use super::worker::{
    record_training_trials, BestDesign, Command, Event, PopulationPaths, RunSpec, RunState,
    WorkerHandle,
};
use crate::error::{Error, Result};
use crate::experiment::config::{load_environment, SHIPPED_ENVIRONMENTS};
use crate::experiment::run::{problem as problem_of, RunDir};
use crate::experiment::ExperimentConfig;
use crate::ga::chromosome::{fields, FieldKind};
use crate::ga::{Chromosome, Problem, Summary, BITS};
use crate::render::build::{build_scene, SceneInput};
use crate::render::scene::{Color, Scene};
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
    camera: ViewCamera,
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
}

impl Studio {
    /// A studio for `settings` writing its run to `out`, with no worker yet
    /// ([`Studio::connect`] starts it).
    pub fn new(base: ExperimentConfig, settings: Settings, out: PathBuf) -> Result<Self> {
        let (cfg, env) = settings.resolve(&base)?;
        let browse_path = out.display().to_string();
        Ok(Self {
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

    fn spec(&self) -> Result<RunSpec> {
        let (config, env) = self.applied.resolve(&self.base)?;
        Ok(RunSpec {
            config,
            env,
            out: self.spec_out.clone(),
            pause_at: self.automation.exit_after,
        })
    }

    /// Starts the worker thread; `wake` is called whenever it sends events.
    pub fn connect(&mut self, wake: impl Fn() + Send + 'static) -> Result<()> {
        let spec = self.spec()?;
        let w = WorkerHandle::spawn(spec, self.threads, wake)
            .map_err(|e| Error::Io(format!("cannot start the evolution thread: {e}")))?;
        self.worker = Some(w);
        Ok(())
    }

    /// Sends a command to the worker.
    pub fn command(&mut self, c: Command) {
        if let Some(w) = &self.worker {
            if matches!(c, Command::Start | Command::Step | Command::Resume) {
                self.source = Source::Live;
            }
            w.send(c);
        }
    }

    /// Applies the edited settings: a new run in a fresh folder.
    pub fn apply_settings(&mut self) {
        match self.settings.resolve(&self.base) {
            Ok((cfg, env)) => {
                self.applied = self.settings.clone();
                self.world = cfg.world();
                self.env = env.clone();
                self.spec_out = default_out(&env.name, cfg.seed);
                self.reset_live();
                self.message = Some(format!(
                    "new run: {} seed {} into {}",
                    env.name,
                    cfg.seed,
                    self.spec_out.display()
                ));
            }
            Err(e) => self.message = Some(e.to_string()),
        }
    }

    /// Drops the live run and prepares a new one (same settings, fresh folder if the old
    /// one was used).
    pub fn reset(&mut self) {
        if self.run_dir.is_some() {
            self.spec_out = default_out(&self.env.name, self.applied.seed);
        }
        self.reset_live();
    }

    fn reset_live(&mut self) {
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
                    if !done.is_empty() && rows.len() > 1 {
                        self.message = Some(format!(
                            "continuing {} at generation {}",
                            dir.display(),
                            rows.len()
                        ));
                    }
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
        let b = Browsed {
            dir: path.to_path_buf(),
            problem,
            curves,
            best,
            eval_seed: inputs.config.evaluation.seed,
        };
        self.world = b.problem.world.clone();
        self.env = b.problem.env.clone();
        self.browsed = Some(b);
        self.source = Source::Browse;
        self.follow_live = false;
        let best = self.browsed.as_ref().and_then(|b| {
            b.best
                .map(|c| (c, "best.txt".to_string(), None))
                .or_else(|| {
                    b.curves.last().map(|r| {
                        (
                            r.chromosome,
                            format!("generation {} best", r.generation),
                            Some(r.generation),
                        )
                    })
                })
        });
        if let Some((c, label, g)) = best {
            self.show_browsed(c, label, g, None);
        } else {
            self.shown = None;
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
            _ => self
                .summaries
                .iter()
                .map(|s| (s.generation, s.best, s.mean, s.min, s.successes))
                .collect(),
        }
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
        let pop = if self.show_population && self.source == Source::Live {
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

        egui::Panel::top("hexevo-top").show(ui, |ui| self.top_bar_ui(ui));
        egui::Panel::bottom("hexevo-status").show(ui, |ui| self.status_bar_ui(ui));
        egui::Panel::left("hexevo-left")
            .resizable(true)
            .default_size(290.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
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
            .default_size(400.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.genome_ui(ui));
            });
        egui::Panel::bottom("hexevo-plot")
            .resizable(true)
            .default_size(200.0)
            .show(ui, |ui| self.fitness_plot_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| {
            self.replay_ui(ui);
            self.colony_view_ui(ui, gpu);
        });
        self.automation_step(&ctx);
    }

    fn top_bar_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            ui.heading("hexevo studio");
            ui.separator();
            let live = self.source == Source::Live;
            let s = self.state;
            let can_start = matches!(s, RunState::Idle) && live;
            if ui
                .add_enabled(can_start, egui::Button::new("Start"))
                .on_hover_text("evolve continuously")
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
                .on_hover_text("evaluate one generation")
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
            ui.separator();
            let gen = self.summaries.last().map_or(0, |s| s.generation + 1);
            ui.label(format!(
                "{}  ·  generation {}/{}",
                s.label(),
                gen,
                self.applied.generations
            ));
            if let Some(s) = self.summaries.last() {
                ui.label(format!("· best {:.1} · successes {}", s.best, s.successes));
            }
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let label = if self.dark {
                    "Light theme"
                } else {
                    "Dark theme"
                };
                if ui.button(label).clicked() {
                    self.dark = !self.dark;
                }
            });
        });
    }

    fn status_bar_ui(&mut self, ui: &mut Ui) {
        ui.horizontal(|ui| {
            match (&self.source, &self.run_dir, &self.browsed) {
                (Source::Browse, _, Some(b)) => {
                    ui.label(format!("browsing {} (read-only)", b.dir.display()));
                }
                (_, Some(d), _) => {
                    ui.label(format!(
                        "run folder: {} (saved every generation)",
                        d.display()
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

    /// The Experiment panel: environment, seed, GA and fitness settings.
    pub fn experiment_ui(&mut self, ui: &mut Ui) {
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
        let edited = self.settings != self.applied;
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

    /// The run browser: open a run folder made by `hexevo evolve` or `hexevo paper`.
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
            ui.label(format!(
                "{}: {} generations, {}",
                b.problem.env.name,
                b.curves.len(),
                if b.best.is_some() {
                    "best.txt present"
                } else {
                    "no best.txt yet"
                }
            ));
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
                .add_enabled(gpu.is_some(), egui::Button::new("Save PNG"))
                .on_hover_text("render the current view offscreen at 1024 x 1024")
                .clicked()
            {
                if let Some(g) = gpu {
                    let p = PathBuf::from(self.export_path.trim());
                    self.message = Some(match export_png(g, &self.scene(), &p, 1024) {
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
        ui.horizontal_wrapped(|ui| {
            ui.strong("Fitness");
            for (name, c) in [
                ("best", BEST_C),
                ("mean", MEAN_C),
                ("min", MIN_C),
                ("successes (scaled, dashed)", SUCC_C),
            ] {
                swatch_ui(ui, c);
                ui.label(name);
            }

            if self.source == Source::Live
                && ui
                    .checkbox(&mut self.follow_live, "follow the latest best")
                    .changed()
                && self.follow_live
            {
                self.shown = self.latest_best.as_deref().map(Shown::of_best);
            }
        });
        let pts = |f: fn(&(u32, f64, f64, f64, u32)) -> f64| -> PlotPoints<'static> {
            rows.iter().map(|r| [r.0 as f64, f(r)]).collect()
        };
        let resp = Plot::new("fitness-plot")
            .allow_scroll(false)
            .x_axis_label("generation")
            .show(ui, |pu| {
                pu.line(Line::new("best", pts(|r| r.1)).color(BEST_C));
                pu.line(Line::new("mean", pts(|r| r.2)).color(MEAN_C));
                pu.line(Line::new("min", pts(|r| r.3)).color(MIN_C));
                let max_s = rows.iter().map(|r| r.4).max().unwrap_or(0).max(1) as f64;
                let max_f = rows.iter().map(|r| r.1).fold(1.0, f64::max);
                let scale = max_f / max_s;
                pu.line(
                    Line::new(
                        "successes (scaled)",
                        rows.iter()
                            .map(|r| [r.0 as f64, r.4 as f64 * scale])
                            .collect::<PlotPoints>(),
                    )
                    .color(SUCC_C)
                    .style(egui_plot::LineStyle::dashed_loose()),
                );
                if let Some(g) = shown_gen {
                    pu.vline(VLine::new("shown", g as f64).color(Color32::GRAY));
                }
                pu.pointer_coordinate()
            });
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
        let fired = frame.as_ref().and_then(|f| f.rule);
        let gaits = &self.world.gaits;
        let hl = if self.dark {
            Color32::from_rgb(0xff, 0xd1, 0x66)
        } else {
            Color32::from_rgb(0xb0, 0x6d, 0x00)
        };
        egui::Grid::new("genome-grid")
            .striped(true)
            .num_columns(7)
            .spacing([8.0, 3.0])
            .show(ui, |ui| {
                for h in ["#", "kind", "mount", "on", "angle", "range", "gait (rule)"] {
                    ui.strong(h);
                }
                ui.end_row();
                for slot in 0..SLOT_COUNT {
                    let g = shown.design.sensors[slot];
                    let kind = SensorKind::of_slot(slot);
                    let selected = self.selected_slot == Some(slot);
                    let detecting = frame.as_ref().is_some_and(|f| f.detections[slot]);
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
        ui.label(format!(
            "{} sensors on, {} rules used",
            shown.design.sensors_on(),
            shown.design.rules_used()
        ));
        ui.add_space(6.0);
        ui.strong("Chromosome (212 bits)");
        self.bits_ui(ui, &shown.chromosome);
    }

    fn bits_ui(&mut self, ui: &mut Ui, c: &Chromosome) {
        let cols = 32usize;
        let cell = (ui.available_width() / cols as f32).clamp(6.0, 12.0);
        let rows = BITS.div_ceil(cols);
        let (rect, resp) = ui.allocate_exact_size(
            egui::vec2(cell * cols as f32, cell * rows as f32),
            egui::Sense::hover(),
        );
        let painter = ui.painter_at(rect);
        let field_color = |k: FieldKind| match k {
            FieldKind::Enable => Color32::from_rgb(0x4c, 0xc9, 0x6a),
            FieldKind::Angle(_) => Color32::from_rgb(0x5b, 0x9b, 0xf0),
            FieldKind::Range(_) => Color32::from_rgb(0xc0, 0x7b, 0xf0),
            FieldKind::Gait(_) => Color32::from_rgb(0xe8, 0xb9, 0x3c),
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

    /// Replay controls: trial, play/pause, speed, scrub slider, the current step.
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
        ui.horizontal(|ui| {
            ui.strong(format!("{} · {}", self.env.name, shown.label));
            if let Some(f) = shown.fitness {
                ui.label(format!("fitness {f:.1}"));
            }
        });
        ui.horizontal(|ui| {
            ui.strong("Replay");
            egui::ComboBox::from_id_salt("trial-combo")
                .width(80.0)
                .selected_text(format!("trial {}", self.replay.trial))
                .show_ui(ui, |ui| {
                    for i in 0..n_trials {
                        ui.selectable_value(&mut self.replay.trial, i, format!("trial {i}"));
                    }
                });
            let label = if self.replay.playing { "Hold" } else { "Play" };
            if ui.button(label).on_hover_text("play / pause").clicked() {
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
                egui::Slider::new(&mut self.replay.speed, 1.0..=300.0)
                    .logarithmic(true)
                    .suffix(" steps/s"),
            );
            ui.checkbox(&mut self.show_population, "population")
                .on_hover_text("every individual's path in the last generation")
                .changed()
                .then(|| {
                    let on = self.show_population;
                    self.command(Command::WantPopulation(on));
                });
        });
        ui.horizontal(|ui| {
            let mut f = self.replay.frame.floor() as usize;
            let w = (ui.available_width() - 260.0).max(120.0);
            ui.spacing_mut().slider_width = w;
            if ui
                .add(egui::Slider::new(&mut f, 0..=len.saturating_sub(1)).prefix("t = "))
                .changed()
            {
                self.replay.frame = f as f32;
                self.replay.playing = false;
            }
            if let Some(fr) = self.current_frame() {
                let rule = match fr.rule {
                    Some(DEFAULT_RULE) => "default rule".to_string(),
                    Some(r) => format!("rule {r}"),
                    None => "start".to_string(),
                };
                let gait = fr.gait.map_or("-", |g| self.world.gaits.name(g));
                ui.label(format!("{rule} · {gait}"));
            }
            if let Some(t) = shown.trials.get(self.replay.trial) {
                ui.label(match t.outcome.reached_at {
                    Some(s) => format!("· goal at step {s}"),
                    None => format!("· missed ({:.0} from goal)", t.outcome.final_distance),
                });
            }
        });
    }

    /// The colony view with pan (drag), zoom (scroll; double-click resets) and tooltips.
    pub fn colony_view_ui(&mut self, ui: &mut Ui, gpu: Option<&egui_wgpu::RenderState>) {
        let avail = ui.available_size();
        let side = avail.x.min(avail.y).max(50.0);
        let (rect, resp) = ui.allocate_exact_size(
            egui::vec2(avail.x.max(50.0), side),
            egui::Sense::click_and_drag(),
        );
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
        let clear = view::color_of(ui.visuals().extreme_bg_color);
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

    fn hover_text(&self, scene: &Scene, q: glam::Vec2) -> Option<String> {
        if let Some(r) = scene.robots.first() {
            if (q - r.pose.pos()).length() <= r.size * 0.75 {
                let f = self.current_frame();
                let mut s = format!(
                    "robot at ({:.1}, {:.1}), heading {:.1}°",
                    r.pose.x, r.pose.y, r.pose.heading_deg
                );
                if let Some(f) = f {
                    s.push_str(&format!("\nstep {}", f.t));
                    if let (Some(rule), Some(g)) = (f.rule, f.gait) {
                        s.push_str(&format!(
                            ": rule {} fired → {}",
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
                    "block {i}: centre ({:.1}, {:.1}), {:.0} × {:.0}",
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
                "UV light (the goal) at ({:.1}, {:.1})",
                self.world.goal.x, self.world.goal.y
            ));
        }
        if l(self.world.ir_light) <= 10.0 {
            return Some(format!(
                "IR light at ({:.1}, {:.1})",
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
                        if let Err(e) = save_screenshot(&img, &p, self.colony_rect_px) {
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
/// pixel rectangle (so tests and scripts can find the colony in the image).
pub fn save_screenshot(
    img: &egui::ColorImage,
    path: &Path,
    colony: Option<[f32; 4]>,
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
        });
        let side = path.with_extension("json");
        std::fs::write(&side, format!("{json}\n")).map_err(|e| Error::io(&side, e))?;
    }
    Ok(())
}

/// Renders `scene` offscreen (the CLI's render path) at `size` x `size` and saves a PNG.
pub fn export_png(
    gpu: &egui_wgpu::RenderState,
    scene: &Scene,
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
    export_scene_png(&ctx, scene, path, size)
}

/// Renders `scene` offscreen on `ctx` at `size` x `size` on white and saves a PNG
/// atomically: the Save PNG button's path, testable without a window.
pub fn export_scene_png(
    ctx: &crate::render::GpuContext,
    scene: &Scene,
    path: &Path,
    size: u32,
) -> Result<()> {
    let mut off = crate::render::Offscreen::new(ctx);
    off.clear = Color::WHITE;
    let mut s = scene.clone();
    if s.background.is_none() {
        s.background = Some(Color::WHITE);
    }
    let img = off
        .render_scene(&s, size, size)
        .map_err(|e| Error::Render(e.to_string()))?;
    crate::render::save_png_atomic(&img, path).map_err(|e| Error::Io(e.to_string()))
}

const BEST_C: Color32 = Color32::from_rgb(0x4c, 0xc9, 0x6a);
const MEAN_C: Color32 = Color32::from_rgb(0x5b, 0x9b, 0xf0);
const MIN_C: Color32 = Color32::from_rgb(0xe0, 0x6c, 0x5a);
const SUCC_C: Color32 = Color32::from_rgb(0xe8, 0xb9, 0x3c);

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
