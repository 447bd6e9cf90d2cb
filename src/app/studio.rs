//! The studio's state and its frame. [`Studio::ui`] lays out the panels
//! ([`crate::app::panels`]), each drawing from the state it is handed and pushing
//! [`Action`]s, then applies the actions ([`Studio::apply`]): the one place that changes
//! the mode (live or browsed), the run and the world shown. It works with or without a
//! wgpu render state (headless UI tests draw the colony with egui's painter).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use egui::Ui;

use super::action::Action;
use super::automation::{AutomationInputs, AutomationState, AutomationStep};
use super::browse::{Browsed, BrowserFields};
use super::editor::Editor;
use super::files::{Files, Mode as FileMode, Pick, Saved};
use super::frame_stats::FrameStats;
use super::lab::Lab;
use super::lessons::{LessonState, PRESENTER_REPLAY_SPEED};
use super::live::LiveRun;
use super::panels::discard::DiscardQuestion;
use super::panels::{
    self, colony_view::Hover, export::ExportFields, progress_text, successes_text,
};
use super::remembered::Remembered;
use super::replay::{Replay, Shown};
use super::view::ViewCamera;
use super::workbench::{
    compare_steps, run_animation_job, trace_steps, AnimationJob, CompareJob, Job, Step, Workbench,
    JOBS_RUN_IN_FRAMES,
};
use super::worker::{Command, Event, Pace, RunSpec, RunState, WorkerHandle};
use crate::error::{Error, Result};
use crate::experiment::design_file::{design_from_text, design_json};
use crate::experiment::run::{parse_curves, problem as problem_of, CurveRow, RunDir, RunInputs};
use crate::experiment::ExperimentConfig;
use crate::ga::fitness::max_fitness;
use crate::ga::{Chromosome, Snapshots};
use crate::render::build::{add_edit_marks, build_scene, EditMarks, SceneInput};
use crate::render::figures::{design_figure, DesignView};
use crate::render::scene::Scene;
use crate::render::Figure;
use crate::sim::trial::{record_fresh, Frame};
use crate::sim::{Environment, Trajectory, TrialOptions, World};

mod actions;
mod jobs;
mod lab;

pub use super::automation::{save_screenshot, Automation};
pub use super::panels::colony_view::ViewGeometry;
pub use super::settings::{default_out, RunPlan, Settings};

/// How often a throttled studio draws ([`Studio::frames_throttled`]).
pub const THROTTLED_FRAME: Duration = Duration::from_millis(500);

/// Why a run opened from a lone file cannot be continued.
pub const CANNOT_CONTINUE_A_FILE: &str = "a run opened from its file alone cannot be \
    continued: the file holds neither its world and settings nor its checkpoint (continue \
    it where its folder is, with the desktop studio or hexevo evolve --resume)";

/// Where the studio's data comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The live evolution.
    Live,
    /// A browsed run folder (read-only).
    Browse,
}

/// Everything the studio shows and edits, as sub-states: the plan of the next run, the
/// live run, the browsed run, the shown design and its replay, the camera, frame stats and
/// the automation.
pub struct Studio {
    /// What the next Start runs (the Experiment panel's settings).
    pub plan: RunPlan,
    /// The live run.
    pub live: LiveRun,
    source: Source,
    browsed: Option<Browsed>,
    /// The run browser's fields.
    pub browser: BrowserFields,
    /// The world and environment on show: set only by [`Studio::refresh_world`].
    world: World,
    env: Environment,
    /// What the view shows.
    pub shown: Option<Shown>,
    /// Replay state.
    pub replay: Replay,
    /// The design lab.
    pub lab: Lab,
    /// Whether the population cloud is drawn.
    pub show_population: bool,
    /// Sensor slot selected in the genome inspector.
    pub selected_slot: Option<usize>,
    /// The colony view's pan and zoom (the default fits the whole colony).
    pub camera: ViewCamera,
    /// The world editor (while open, the world on show is its draft).
    pub editor: Editor,
    /// Dark theme.
    pub dark: bool,
    /// The last message for the status bar.
    pub message: Option<String>,
    /// The Export panel's fields (the desktop's: a page downloads from its Files window).
    export: ExportFields,
    /// Frame timing (for `--stats`).
    pub frames: FrameStats,
    automation: AutomationState,
    view_geometry: Option<ViewGeometry>,
    /// The robot's position in colony units in the last frame (for the screenshot's JSON).
    robot: Option<[f32; 2]>,
    plot_bounds: Option<[f64; 4]>,
    success_plot_bounds: Option<[f64; 4]>,
    /// The open lesson, presenter mode and the shortcuts window.
    pub lessons: LessonState,
    /// The Lessons menu: (name, title, summary) of each shipped lesson, read once, or why
    /// they could not be read.
    pub catalogue: std::result::Result<Vec<(String, String, String)>, String>,
    /// What the studio remembers between sessions ([`super::remembered`]).
    pub remembered: Remembered,
    /// The workbench: animation export, comparisons, the generation view.
    pub bench: Workbench,
    /// The History window: the run's morphology over time and the shown design's lineage.
    pub history: crate::app::history::HistoryState,
    /// The UI's context, for the background jobs to wake it when they finish.
    repaint: Option<egui::Context>,
    /// Where saves go and loads come from: the disk, or the page's downloads.
    files: Files,
    /// Whether the frames are drawn on the CPU (lavapipe, SwiftShader): they then share
    /// the cores the GA runs on. Known from the first frame with a GPU.
    cpu_drawn: Option<bool>,
    /// Whether frames are throttled now (shared with the worker's waker).
    throttled: Arc<std::sync::atomic::AtomicBool>,
    /// The question asked before the live run would be left behind.
    discard: Option<DiscardQuestion>,
}

impl Studio {
    /// A studio for `settings` writing its run to `out`, with no worker yet
    /// ([`Studio::connect`] starts it).
    pub fn new(base: ExperimentConfig, settings: Settings, out: PathBuf) -> Result<Self> {
        let (cfg, env) = settings.resolve(&base)?;
        let browser = BrowserFields {
            path: out.display().to_string(),
            extend_field: cfg.ga.generations,
        };
        Ok(Self {
            world: cfg.world(),
            editor: Editor::new(&cfg, &env),
            env,
            live: LiveRun::new(cfg),
            plan: RunPlan {
                base,
                applied: settings.clone(),
                settings,
                out,
                out_is_default: false,
                continuing: None,
                continue_to: None,
                initial_design: None,
            },
            source: Source::Live,
            browsed: None,
            browser,
            shown: None,
            replay: Replay::default(),
            lab: Lab::default(),
            show_population: false,
            selected_slot: None,
            camera: ViewCamera::default(),
            dark: true,
            message: None,
            export: ExportFields::default(),
            frames: FrameStats::default(),
            automation: AutomationState::new(Automation::default()),
            view_geometry: None,
            robot: None,
            plot_bounds: None,
            success_plot_bounds: None,
            lessons: LessonState::default(),
            catalogue: crate::experiment::lessons::shipped_lessons()
                .map(|all| {
                    all.into_iter()
                        .map(|l| (l.name, l.title, l.summary))
                        .collect()
                })
                .map_err(|e| e.to_string()),
            remembered: Remembered::default(),
            bench: Workbench::default(),
            history: Default::default(),
            repaint: None,
            files: Files::default(),
            discard: None,
            cpu_drawn: None,
            throttled: Arc::default(),
        })
    }

    /// Sets the unattended options (exit after N generations, screenshot).
    pub fn set_automation(&mut self, a: Automation) {
        self.automation = AutomationState::new(a);
    }

    /// Marks the run folder as a generated default name (a new run then gets a new one).
    pub fn set_out_is_default(&mut self, yes: bool) {
        self.plan.out_is_default = yes;
    }

    /// Sets the GA pool's threads (0 = one per core) of the worker [`Studio::connect`]
    /// starts.
    pub fn set_threads(&mut self, threads: usize) {
        self.live.threads = threads;
    }

    /// Where the data comes from now.
    pub fn source(&self) -> Source {
        self.source
    }

    /// The browsed run while the studio shows it (the one mode check of the panels).
    pub fn browsing(&self) -> Option<&Browsed> {
        match self.source {
            Source::Browse => self.browsed.as_ref(),
            Source::Live => None,
        }
    }

    /// The world on show (the browsed run's, the live run's or the planned run's).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The environment on show.
    pub fn env(&self) -> &Environment {
        &self.env
    }

    /// Sets the world and environment on show from the mode and the runs: the world
    /// editor's draft while it is open, else the browsed run's while browsing, else the
    /// live run's once prepared, else the continued folder's, else the applied settings'.
    /// The one place the world is assigned.
    fn refresh_world(&mut self) {
        if self.editor.active {
            self.world = self.editor.world();
            self.env = self.editor.environment();
            return;
        }
        let (world, env) = match (self.browsing(), &self.live.problem, &self.plan.continuing) {
            (Some(b), _, _) => (b.problem.world.clone(), b.problem.env.clone()),
            (None, Some(p), _) => (p.world.clone(), p.env.clone()),
            (None, None, Some(i)) => (i.config.world(), i.env.clone()),
            (None, None, None) => match self.plan.applied.resolve(&self.plan.base) {
                Ok((cfg, env)) => (cfg.world(), env),
                Err(_) => return,
            },
        };
        self.world = world;
        self.env = env;
    }

    /// Switches the mode and the world with it.
    fn set_source(&mut self, source: Source) {
        self.source = source;
        self.refresh_world();
    }

    /// What the next Start runs: the applied settings, or the continued run folder.
    pub fn spec(&self) -> Result<RunSpec> {
        let (config, env) = self.plan.resolve()?;
        Ok(RunSpec {
            config,
            env,
            out: self.plan.out.clone(),
            pause_at: self.automation.options.exit_after,
            extend_to: self.plan.continue_to,
            in_memory: self.files.mode() == FileMode::Downloads,
        })
    }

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

    /// Generations of the live run evaluated so far (generation numbers are 0..done).
    pub fn generations_done(&self) -> u32 {
        self.live.generations_done()
    }

    /// Starts the worker thread; `wake` is called whenever it sends events.
    pub fn connect(&mut self, wake: impl Fn() + Send + 'static) -> Result<()> {
        let spec = self.spec()?;
        // While frames are throttled ([`Studio::frames_throttled`]) the worker's events
        // wake nothing: the studio's own timer shows them.
        let throttled = self.throttled.clone();
        let wake = move || {
            if !throttled.load(std::sync::atomic::Ordering::Relaxed) {
                wake()
            }
        };
        let w = WorkerHandle::spawn(spec, self.live.threads, wake)
            .map_err(|e| Error::Io(format!("cannot start the evolution thread: {e}")))?;
        self.live.worker = Some(w);
        Ok(())
    }

    /// Sends a command to the worker. Start and Step on a run that has not begun apply
    /// the Experiment panel's edits first, so what the panel shows is what runs.
    pub fn command(&mut self, c: Command) {
        if matches!(c, Command::Start | Command::Step)
            && self.live.state == RunState::Idle
            && self.plan.edited()
            && !self.apply_settings()
        {
            return;
        }
        if self.live.worker.is_some() {
            if matches!(c, Command::Start | Command::Step | Command::Resume) {
                self.set_source(Source::Live);
            }
            if let Some(w) = &self.live.worker {
                w.send(c);
            }
        }
    }

    /// Sets the evolution's pace (see [`Pace`]).
    pub fn set_pace(&mut self, p: Pace) {
        self.live.pace = p;
        if let Pace::PerSecond(r) = p {
            self.live.pace_rate = r;
        }
        if let Some(w) = &self.live.worker {
            w.send(Command::SetPace(p));
        }
    }

    /// Applies the edited settings: a new run (in a fresh folder unless the given `--out`
    /// is still unused). Returns false (with the reason in the status bar) if they are
    /// invalid.
    pub fn apply_settings(&mut self) -> bool {
        match self.plan.settings.resolve(&self.plan.base) {
            Ok((cfg, env)) => {
                let plan = &mut self.plan;
                // Settings applied anew start from random individuals again.
                plan.initial_design = None;
                plan.applied = plan.settings.clone();
                plan.continuing = None;
                plan.continue_to = None;
                if plan.out_is_default || self.live.run_dir.is_some() || plan.out.exists() {
                    plan.out = default_out(&env.name, cfg.seed);
                    plan.out_is_default = true;
                }
                self.reset_live();
                self.message = Some(if self.files.mode() == FileMode::Downloads {
                    format!("new run: {} seed {} (in this page)", env.name, cfg.seed)
                } else {
                    format!(
                        "new run: {} seed {} into {}",
                        env.name,
                        cfg.seed,
                        self.plan.out.display()
                    )
                });
                true
            }
            Err(e) => {
                self.message = Some(e.to_string());
                false
            }
        }
    }

    /// Uses the environment in TOML `text` (from a file named `name`, picked in a
    /// browser) for a new run, as if its path were typed in the Experiment panel. Invalid
    /// text leaves the settings as they were and says why (file, field, what is expected).
    pub fn use_environment_text(&mut self, name: &str, text: &str) -> Result<()> {
        let mut s = self.plan.settings.clone();
        s.env = name.to_string();
        s.env_text = Some(text.to_string());
        s.resolve(&self.plan.base)?;
        self.plan.settings = s;
        self.apply_settings();
        Ok(())
    }

    /// Makes the browsed run the live run and continues it (to `extend_to` generations in
    /// all, or to its own count): the same folder, resumed from its checkpoint, exactly
    /// as `hexevo evolve --resume DIR [--generations N]`.
    pub fn continue_browsed(&mut self, extend_to: Option<u32>) {
        if self.browsed.as_ref().is_some_and(|b| b.from_file) {
            self.message = Some(CANNOT_CONTINUE_A_FILE.to_string());
            return;
        }
        let Some(b) = self.browsed.take() else {
            return;
        };
        let plan = &mut self.plan;
        plan.settings = Settings::of(&b.inputs.config, &b.inputs.env.name);
        plan.applied = plan.settings.clone();
        plan.out = b.dir.clone();
        plan.out_is_default = false;
        plan.continuing = Some(b.inputs.clone());
        plan.continue_to = extend_to;
        self.reset_live();
        self.live.prior_rows = b.curves;
        self.message = Some(format!("continuing {}", self.plan.out.display()));
        self.command(Command::Start);
    }

    /// Drops the live run and prepares a new one (same settings, fresh folder if the old
    /// one was used).
    pub fn reset(&mut self) {
        if self.plan.continuing.take().is_some() {
            self.plan.continue_to = None;
        }
        if self.live.run_dir.is_some() || self.plan.out.join("config.toml").exists() {
            let env = match self.plan.applied.resolve(&self.plan.base) {
                Ok((_, e)) => e.name,
                Err(_) => self.env.name.clone(),
            };
            self.plan.out = default_out(&env, self.plan.applied.seed);
            self.plan.out_is_default = true;
        }
        self.reset_live();
    }

    fn reset_live(&mut self) {
        self.live.clear();
        self.shown = None;
        self.replay = Replay::default();
        match self.spec() {
            Ok(spec) => {
                self.live.config = spec.config.clone();
                if let Some(w) = &self.live.worker {
                    w.send(Command::Reset(Box::new(spec)));
                }
            }
            Err(e) => self.message = Some(e.to_string()),
        }
        self.set_source(Source::Live);
    }

    /// Handles every pending worker event (called each frame; never waits).
    pub fn drain_events(&mut self) {
        let events = match &self.live.worker {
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
            Event::Prepared {
                dir,
                problem,
                done,
                snapshots,
            } => {
                if let Ok(rows) = RunDir::open(&dir).and_then(|d| d.curves()) {
                    if !done.is_empty() {
                        self.message = Some(format!(
                            "continuing {}: {}",
                            dir.display(),
                            progress_text(rows.len() as u32, problem.ga.generations)
                        ));
                    }
                    self.live.prior_rows = rows;
                }
                self.live.summaries = done;
                self.live.run_dir = Some(dir);
                self.live.problem = Some(problem);
                self.live.snapshots = snapshots;
                self.refresh_world();
            }
            Event::Generation(s) => self.live.push(s),
            Event::Best(b) => {
                if self.live.follow_live && self.source == Source::Live && !self.lab.open {
                    let keep = self.replay;
                    self.shown = Some(Shown::of_best(&b));
                    self.replay.trial = keep.trial.min(b.trials.len().saturating_sub(1));
                }
                self.live.latest_best = Some(b);
            }
            Event::Population(p) => self.live.population = Some(p),
            Event::State(s) => self.live.state = s,
            Event::Error(m) => self.message = Some(m),
        }
    }

    /// Shows generation `g`'s best of the live run (re-recording its training trials), or
    /// of the browsed run while browsing.
    pub fn show_generation(&mut self, g: u32) {
        if let Some(b) = self.browsing() {
            let Some(r) = b.curves.iter().find(|r| r.generation == g).cloned() else {
                return;
            };
            self.show_browsed(
                r.chromosome,
                format!("generation {} best", r.generation),
                Some(r.generation),
                Some(r.best),
            );
            return;
        }
        let (Some(p), Some(s)) = (
            &self.live.problem,
            self.live.summaries.iter().find(|s| s.generation == g),
        ) else {
            return;
        };
        let design = s.best_chromosome.decode();
        let trials = p.record_training_trials(s.generation, s.best_index, &design);
        self.shown = Some(Shown::new(
            format!("generation {} best (#{})", s.generation, s.best_index),
            Some(s.generation),
            s.best_chromosome,
            Some(s.best),
            Arc::new(trials),
        ));
        self.live.follow_live = false;
        self.replay.frame = 0.0;
    }

    /// Opens a run folder read-only in the run browser.
    pub fn open_run(&mut self, path: &Path) -> Result<()> {
        let dir = RunDir::open(path)?;
        let inputs = dir.inputs()?;
        let curves = dir.curves()?;
        let best = dir.best().ok();
        self.browse(path, inputs, curves, best, false)
    }

    /// Opens a run's file read-only without its folder (a browser's file picker): its
    /// `generations.csv` (every generation's best) or its `best.json` (the final best),
    /// named `name`, shown in the Experiment panel's applied world. Bad text is an error
    /// naming the file, line or field.
    pub fn open_run_text(&mut self, name: &str, text: &str) -> Result<()> {
        let (config, env) = self.plan.applied.resolve(&self.plan.base)?;
        let inputs = RunInputs { config, env };
        let (curves, best) = if name.ends_with(".json") {
            let report: serde_json::Value =
                serde_json::from_str(text).map_err(|e| Error::input(format!("{name}: {e}")))?;
            let bits = report["chromosome"].as_str().ok_or_else(|| {
                Error::input(format!(
                    "{name}: no \"chromosome\" field (expected a run's best.json)"
                ))
            })?;
            let c = Chromosome::parse(bits)
                .map_err(|e| Error::input(format!("{name}: chromosome: {e}")))?;
            (Vec::new(), Some(c))
        } else {
            (parse_curves(text, name)?, None)
        };
        self.browse(Path::new(name), inputs, curves, best, true)
    }

    /// Shows a run read-only: its inputs, curve rows and final best, as opened from `path`.
    fn browse(
        &mut self,
        path: &Path,
        inputs: RunInputs,
        curves: Vec<CurveRow>,
        best: Option<Chromosome>,
        from_file: bool,
    ) -> Result<()> {
        let problem = Arc::new(problem_of(&inputs)?);
        // Continue to the run's own count; a finished run offers to double it.
        let total = inputs.config.ga.generations;
        let done = curves.len() as u32;
        self.browser.extend_field = if done >= total { total * 2 } else { total };
        self.browser.path = path.display().to_string();
        // The last generation's best, as `hexevo render --run DIR` shows it (the final best,
        // best.txt, once the run is finished).
        let last = curves
            .last()
            .map(|r| (r.clone(), best == Some(r.chromosome)));
        // A trace starts from the run's checkpoint where it can (the generation view).
        let mut snapshots = Snapshots::default();
        if !from_file {
            if let Ok(Some(c)) = RunDir::open(path).and_then(|d| d.checkpoint()) {
                snapshots.offer(&c.generation());
            }
        }
        self.browsed = Some(Browsed {
            dir: path.to_path_buf(),
            problem,
            curves,
            best,
            eval_seed: inputs.config.evaluation.seed,
            inputs,
            from_file,
            snapshots: Arc::new(Mutex::new(snapshots)),
        });
        self.set_source(Source::Browse);
        self.remembered.last_folder = Some(path.display().to_string());
        self.live.follow_live = false;
        match (last, best) {
            (Some((r, is_best_txt)), _) => {
                let label = if is_best_txt {
                    format!("generation {} best (best.txt)", r.generation)
                } else {
                    format!("generation {} best", r.generation)
                };
                self.show_browsed(r.chromosome, label, Some(r.generation), Some(r.best));
            }
            // A best design alone (best.json).
            (None, Some(c)) => self.show_browsed(c, "the run's best".into(), None, None),
            (None, None) => self.shown = None,
        }
        Ok(())
    }

    /// Shows a browsed run's design replayed on fresh trials (re-simulated).
    fn show_browsed(&mut self, c: Chromosome, label: String, g: Option<u32>, fit: Option<f64>) {
        let Some(b) = &self.browsed else { return };
        let p = &b.problem;
        let trials = record_fresh(
            &p.world,
            &p.env,
            &c.decode(),
            &p.trial_options(),
            b.eval_seed,
            p.trials.max(1),
        );
        self.shown = Some(Shown::new(
            format!("{label} (fresh trials)"),
            g,
            c,
            fit,
            Arc::new(trials),
        ));
        self.replay = Replay::default();
    }

    /// Opens a lesson (a shipped name or a lesson file): its world becomes the planned
    /// run's environment (a new live run, with the lesson's noise profile if it names one;
    /// the world is set by `refresh_world`, as always), its design is shown on fresh trials
    /// in that world, and its text in the lesson panel. Nothing changes if it cannot be
    /// opened.
    pub fn open_lesson(&mut self, arg: &str) -> Result<()> {
        let lesson = crate::experiment::lessons::lesson(arg)?;
        let mut settings = Settings::of(&self.plan.base, &lesson.env);
        if let Some(p) = &lesson.profile {
            settings.profile = p.clone();
        }
        let (cfg, _) = settings.resolve(&self.plan.base)?;
        let profile = cfg.noise_profile(&cfg.profile)?.clone();
        self.browsed = None;
        self.plan.settings = settings;
        if !self.apply_settings() {
            return Err(Error::input(self.message.clone().unwrap_or_default()));
        }
        let design = lesson.design.decode();
        let trials = record_fresh(
            &self.world,
            &self.env,
            &design,
            &TrialOptions::training(&profile),
            cfg.evaluation.seed,
            cfg.trial.trials.max(1),
        );
        self.shown = Some(Shown::new(
            format!("lesson design ({}, fresh trials)", lesson.design_file),
            None,
            lesson.design,
            None,
            Arc::new(trials),
        ));
        self.replay = Replay {
            trial: lesson.trial,
            ..Replay::default()
        };
        if self.lessons.presenter {
            self.replay.speed = PRESENTER_REPLAY_SPEED;
        }
        // A slot picked in the last design says nothing about this one (it may be off).
        self.selected_slot = None;
        self.message = Some(format!("lesson: {}", lesson.title));
        self.lessons.open = Some(lesson);
        Ok(())
    }

    /// Presenter mode on or off: slow-motion replay while on (the speed before is given
    /// back after), large text and the side panels hidden (in [`Studio::ui`]).
    pub fn set_presenter(&mut self, on: bool) {
        if on == self.lessons.presenter {
            return;
        }
        self.lessons.presenter = on;
        if on {
            self.lessons.saved_speed = Some(self.replay.speed);
            self.replay.speed = PRESENTER_REPLAY_SPEED;
        } else if let Some(v) = self.lessons.saved_speed.take() {
            self.replay.speed = v;
        }
    }

    /// Puts back what an earlier session remembered: the last folder in the run browser's
    /// field (unless this session was given a run to open).
    pub fn restore(&mut self, r: Remembered) {
        // What this session already did (a `--run` opened) is newer than what was saved.
        if self.remembered.last_folder.is_some() {
            return;
        }
        if let Some(f) = &r.last_folder {
            self.browser.path = f.clone();
        }
        self.remembered = r;
    }

    /// Returns to the live run after browsing.
    pub fn back_to_live(&mut self) {
        self.browsed = None;
        self.live.follow_live = true;
        self.set_source(Source::Live);
        self.shown = self.live.latest_best.as_deref().map(Shown::of_best);
    }

    /// The fitness plot's rows: the browsed run's while browsing, else the live run's.
    pub fn curves(&self) -> Vec<(u32, f64, f64, f64, u32)> {
        match self.browsing() {
            Some(b) => b.curves(),
            None => self.live.curves(),
        }
    }

    /// Whether the population cloud can be drawn: it is recorded for one generation, and
    /// is shown only with that generation's best.
    pub fn population_matches_shown(&self) -> bool {
        match (&self.live.population, &self.shown) {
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

    /// The successes chart's axis ranges in the last frame (below the fitness plot, on its
    /// own axis: 0 to the population), as [`Studio::plot_bounds`].
    pub fn success_plot_bounds(&self) -> Option<[f64; 4]> {
        self.success_plot_bounds
    }

    /// The shown design as a figure: the same function and layout as `hexevo render --run`
    /// (title, legend, tick labels), independent of the view's pan and zoom.
    pub fn export_figure(&self) -> Option<Figure> {
        let shown = self.shown.as_ref()?;
        let config = self.config_on_show();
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

    /// The plot's fixed frame: the generation count and the maximum fitness.
    pub fn plot_axes(&self) -> (u32, f64) {
        let (problem, total) = match self.browsing() {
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

    /// The replay's frame of the shown design.
    pub fn current_frame(&self) -> Option<&Frame> {
        self.replay.frame_of(self.shown.as_ref())
    }

    /// The scene of the colony view at the fitted camera (the whole colony). While the
    /// world editor is open: its draft's nominal blocks with the editor's marks, no robot.
    fn fitted_scene(&self) -> Scene {
        if self.editor.active {
            let mut scene = build_scene(&SceneInput {
                world: &self.world,
                nominal_blocks: &self.env.blocks,
                trials: &[],
                trial: 0,
                frame: 0,
                design: None,
                highlight_slot: None,
                population: None,
                dark: self.dark,
                coloring: Default::default(),
                split_at_frame: false,
            });
            add_edit_marks(
                &mut scene,
                &EditMarks {
                    world: &self.world,
                    blocks: &self.env.blocks,
                    selected: self.editor.selected,
                    invalid: self.editor.invalid_item(),
                    dark: self.dark,
                },
            );
            return scene;
        }
        let shown = self.shown.as_ref();
        let trials: &[Trajectory] = shown.map_or(&[], |s| s.trials.as_slice());
        // The cloud belongs to one generation: drawn only with that generation's best.
        let pop = if self.show_population
            && self.source == Source::Live
            && self.population_matches_shown()
        {
            self.live.population.as_ref().map(|p| p.paths.as_slice())
        } else {
            None
        };
        build_scene(&SceneInput {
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
            split_at_frame: false,
        })
    }

    /// The scene of the colony view as it is now.
    pub fn scene(&self) -> Scene {
        let mut scene = self.fitted_scene();
        scene.camera = self.camera.apply(scene.camera);
        scene
    }

    /// The colony view's tooltip at scene point `q` (robot, block, goal or IR light).
    pub fn hover_text(&self, scene: &Scene, q: glam::Vec2) -> Option<String> {
        panels::colony_view::hover_text(scene, q, &self.hover())
    }

    fn hover(&self) -> Hover<'_> {
        Hover {
            world: &self.world,
            env: &self.env,
            frame: self.current_frame(),
        }
    }

    /// Draws one frame of the studio. `gpu` is the eframe wgpu render state (None in
    /// headless UI tests: the colony is then drawn with egui's painter). The panels push
    /// [`Action`]s; they are applied after the layout.
    pub fn ui(&mut self, ui: &mut Ui, gpu: Option<&egui_wgpu::RenderState>) {
        let ctx = ui.ctx().clone();
        self.drain_events();
        self.poll_lab();
        self.repaint = Some(ctx.clone());
        for m in self.bench.poll() {
            self.message = Some(m);
        }
        if let Some(m) = self.history.poll() {
            self.message = Some(m);
        }
        if let Some(line) = self.history.job.as_ref().map(|j| j.progress()) {
            if !line.is_empty() {
                self.message = Some(line);
            }
        }
        if let Some(k) = self.history.advance() {
            self.show_ancestor(k);
        }
        if self.history.playing.is_some() {
            ctx.request_repaint_after(std::time::Duration::from_millis(100));
        }
        if let Some(line) = self.bench.progress() {
            self.message = Some(line);
        }
        if let (None, Some(g)) = (self.cpu_drawn, gpu) {
            // Asked once: the adapter does not change.
            self.cpu_drawn = Some(g.adapter.get_info().device_type == wgpu::DeviceType::Cpu);
        }
        let throttled = self.frames_throttled();
        self.throttled
            .store(throttled, std::sync::atomic::Ordering::Relaxed);
        let dt = self.frames.tick();
        let playing = self.replay.advance(self.shown.as_ref(), dt);
        let busy = self.bench.busy() || self.history.busy();
        if busy && JOBS_RUN_IN_FRAMES {
            // The page's jobs run in the frames' polls: a frame follows a frame until done.
            ctx.request_repaint();
        } else if throttled {
            ctx.request_repaint_after(THROTTLED_FRAME);
        } else if busy {
            // A job's end wakes the studio; this keeps its progress text fresh.
            ctx.request_repaint_after(Duration::from_millis(100));
        } else if playing {
            ctx.request_repaint_after(Duration::from_millis(16));
        }
        ctx.set_theme(if self.dark {
            egui::Theme::Dark
        } else {
            egui::Theme::Light
        });
        self.apply_font_scale(&ctx);
        // Shortcuts first: a key they take is not also a focused button's.
        let mut actions =
            super::shortcuts::read(&ctx, self.lessons.presenter, self.lessons.shortcuts_open);
        let out = &mut actions;
        let presenter = self.lessons.presenter;

        // Side and bottom panels take at most a share of the window, so the colony view and
        // its replay controls keep room at any window size and UI zoom (Ctrl +).
        let full = ctx.content_rect().size();
        egui::Panel::top("hexevo-top").show(ui, |ui| panels::top_bar::ui(ui, self, out));
        if !presenter {
            self.side_panels_ui(ui, gpu, out);
        }
        if let (Some(lesson), true) = (&self.lessons.open, presenter) {
            egui::Panel::right("hexevo-lesson")
                .resizable(true)
                .default_size(380.0_f32.min(full.x * 0.3))
                .max_size((full.x * 0.45).max(160.0))
                .show(ui, |ui| {
                    egui::ScrollArea::vertical()
                        .auto_shrink([false, false])
                        .show(ui, |ui| panels::lesson::ui(ui, lesson, presenter, out))
                });
        }
        if !presenter {
            let (fitness, successes) = egui::Panel::bottom("hexevo-plot")
                .resizable(true)
                .default_size(200.0_f32.min(full.y * 0.2))
                .max_size((full.y * 0.33).max(80.0))
                .show(ui, |ui| panels::fitness_plot::ui(ui, self, out))
                .inner;
            self.plot_bounds = Some(fitness);
            self.success_plot_bounds = Some(successes);
        }
        egui::CentralPanel::default().show(ui, |ui| self.central_ui(ui, gpu, out));
        panels::shortcuts::ui(&ctx, self.lessons.shortcuts_open, out);
        let page = self.files.mode() == FileMode::Downloads;
        panels::compare::window(&ctx, &mut self.bench, self.shown.is_some(), page, out);
        let g = self.shown.as_ref().and_then(|s| s.generation);
        panels::generation::window(&ctx, &mut self.bench, g, out);
        let can_load = self.history_source().is_ok();
        panels::history::window(&ctx, &mut self.history, g, can_load, self.dark, page, out);
        panels::discard::ui(&ctx, self.discard.as_ref(), out);
        for a in actions {
            self.apply(a, gpu);
        }
        self.sync_lab(&ctx);
        self.automation_step(&ctx);
    }

    /// Sets egui's text sizes for the mode (presenter mode's large text), when it changes.
    fn apply_font_scale(&mut self, ctx: &egui::Context) {
        let scale = self.lessons.font_scale();
        if self.lessons.applied_font_scale == Some(scale) {
            return;
        }
        let sizes = egui::style::default_text_styles();
        ctx.all_styles_mut(|st| {
            for (k, f) in &sizes {
                st.text_styles.insert(
                    k.clone(),
                    egui::FontId::new(f.size * scale, f.family.clone()),
                );
            }
        });
        self.lessons.applied_font_scale = Some(scale);
    }

    /// The status bar and the side panels (hidden in presenter mode).
    fn side_panels_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        out: &mut Vec<Action>,
    ) {
        // The page has no Export panel (its Files window downloads a PNG) and exports no
        // animation (the desktop and the CLI do).
        let page = self.files.mode() == FileMode::Downloads;
        let full = ui.ctx().content_rect().size();
        egui::Panel::bottom("hexevo-status").show(ui, |ui| panels::status_bar::ui(ui, self));
        egui::Panel::left("hexevo-left")
            .resizable(true)
            .default_size(290.0_f32.min(full.x * 0.23))
            .max_size((full.x * 0.27).max(120.0))
            .show(ui, |ui| {
                // Wide content is clipped at the panel's share, not allowed to widen it.
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        let browsing = self.source == Source::Browse;
                        let shown_browsed = if browsing {
                            self.browsed.as_ref()
                        } else {
                            None
                        };
                        if let Some(lesson) = &self.lessons.open {
                            egui::CollapsingHeader::new("Lesson")
                                .default_open(true)
                                .show(ui, |ui| panels::lesson::ui(ui, lesson, false, out));
                        }
                        egui::CollapsingHeader::new("Experiment")
                            .default_open(true)
                            .show(ui, |ui| {
                                panels::experiment::ui(
                                    ui,
                                    &mut self.plan,
                                    shown_browsed,
                                    self.live.state,
                                    self.files.mode(),
                                    out,
                                )
                            });
                        egui::CollapsingHeader::new("Run browser")
                            .default_open(true)
                            .show(ui, |ui| {
                                panels::run_browser::ui(
                                    ui,
                                    &mut self.browser,
                                    self.browsed.as_ref(),
                                    browsing,
                                    page,
                                    out,
                                )
                            });
                        if !page {
                            egui::CollapsingHeader::new("Export")
                                .default_open(true)
                                .show(ui, |ui| {
                                    panels::export::ui(
                                        ui,
                                        &mut self.export,
                                        self.live.run_dir.as_deref(),
                                        gpu.is_some() && self.shown.is_some(),
                                        out,
                                    )
                                });
                        }
                        egui::CollapsingHeader::new("World editor")
                            .default_open(true)
                            .show(ui, |ui| {
                                panels::editor::ui(ui, &mut self.editor, self.dark, out)
                            });
                        egui::CollapsingHeader::new("Workbench")
                            .default_open(true)
                            .show(ui, |ui| {
                                if !page {
                                    panels::export_animation::ui(
                                        ui,
                                        &mut self.bench.animation,
                                        self.live.run_dir.as_deref(),
                                        self.shown.is_some(),
                                        self.bench.export_job.is_some(),
                                        out,
                                    );
                                }
                                ui.horizontal(|ui| {
                                    ui.toggle_value(&mut self.bench.compare_open, "Compare")
                                        .on_hover_text(
                                            "the shown design in every environment, or beside another on the same trials",
                                        );
                                    ui.toggle_value(
                                        &mut self.bench.generation_open,
                                        "Generation view",
                                    )
                                    .on_hover_text(
                                        "how the shown generation was bred: selection, crossover, mutation, the elite",
                                    );
                                    ui.toggle_value(&mut self.history.open, "History")
                                        .on_hover_text(
                                            "how the population's sensors moved over the run, and how the shown design was found",
                                        );
                                });
                            });
                    });
            });
        // On a screen taller than wide (a tablet in portrait) the design lab, legend and
        // genome inspector go below the view, so the colony view keeps the width.
        let portrait = full.y > full.x * 1.1;
        let right = if portrait {
            egui::Panel::bottom("hexevo-right-below")
                .default_size(340.0_f32.min(full.y * 0.32))
                .max_size((full.y * 0.45).max(140.0))
        } else {
            egui::Panel::right("hexevo-right")
                .default_size(400.0_f32.min(full.x * 0.31))
                .max_size((full.x * 0.31).max(140.0))
        };
        right.resizable(true).show(ui, |ui| {
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| {
                    // A button that says what it does (a toggle read as a heading).
                    let open = self.lab.open;
                    let label = if open {
                        "Close the design lab"
                    } else {
                        "Open the design lab"
                    };
                    if ui
                        .button(label)
                        .on_hover_text(
                            "edit a design by hand and see its paths in fresh trials; it \
                                 opens on the design on show",
                        )
                        .clicked()
                    {
                        out.push(Action::OpenLab(!open));
                    }
                    if self.lab.open {
                        let inputs = panels::lab::LabInputs {
                            world: &self.world,
                            dark: self.dark,
                            files: self.files.mode(),
                        };
                        panels::lab::ui(ui, &mut self.lab, &inputs, out);
                        ui.separator();
                    }
                    egui::CollapsingHeader::new("Colony view legend")
                        .default_open(true)
                        .show(ui, |ui| panels::legend::ui(ui, self.dark));
                    panels::genome::ui(ui, self, out);
                });
        });
    }

    /// The central panel: the replay controls above the colony view.
    fn central_ui(
        &mut self,
        ui: &mut Ui,
        gpu: Option<&egui_wgpu::RenderState>,
        out: &mut Vec<Action>,
    ) {
        // The panel's own rectangle, before any row could widen it.
        let area = ui.max_rect();
        let inputs = panels::replay::ReplayInputs {
            shown: self.shown.as_ref(),
            env_name: &self.env.name,
            gaits: &self.world.gaits,
            population: self.live.population.as_deref(),
            population_matches: self.population_matches_shown(),
            show_population: self.show_population,
            evolving: matches!(self.live.state, RunState::Running | RunState::Paused),
            world_edited: self.editor.changed_since_open(),
        };
        panels::replay::ui(ui, &mut self.replay, &inputs, out);
        let fitted = self.fitted_scene();
        let hover = Hover {
            world: &self.world,
            env: &self.env,
            frame: self.replay.frame_of(self.shown.as_ref()),
        };
        let edit = self.editor.active.then_some(&mut self.editor);
        let (g, robot) = panels::colony_view::ui(
            ui,
            gpu,
            area,
            &mut self.camera,
            fitted,
            &hover,
            self.dark,
            edit,
            out,
        );
        self.view_geometry = Some(g);
        self.robot = robot;
    }

    /// A closure that wakes the UI (a background job's result is in).
    fn waker(&self) -> impl Fn() + Send + 'static {
        let ctx = self.repaint.clone();
        move || {
            if let Some(c) = &ctx {
                c.request_repaint();
            }
        }
    }

    /// The configuration of the world on show (the browsed run's or the live run's).
    fn config_on_show(&self) -> &ExperimentConfig {
        match self.browsing() {
            Some(b) => &b.inputs.config,
            None => &self.live.config,
        }
    }

    /// Whether the studio draws a frame only every [`THROTTLED_FRAME`]: while the GA runs as
    /// fast as possible, or a workbench job (an animation export, a comparison, a trace)
    /// runs, on a machine that draws on the CPU, every frame would take the work's cores (at
    /// 1280 x 800 lavapipe spends about 0.1 s a frame), so the view refreshes a few times a
    /// second instead; input still redraws at once.
    pub fn frames_throttled(&self) -> bool {
        self.cpu_drawn == Some(true)
            && (((self.bench.busy() || self.history.busy()) && !JOBS_RUN_IN_FRAMES)
                || (self.live.state == RunState::Running && self.live.pace == Pace::Fastest))
    }

    fn automation_step(&mut self, ctx: &egui::Context) {
        let g = self.view_geometry;
        let inputs = AutomationInputs {
            generations: self.live.summaries.len() as u32,
            at_rest: matches!(self.live.state, RunState::Paused | RunState::Finished),
            failed: matches!(self.live.state, RunState::Stopped) && self.message.is_some(),
            colony_px: g.map(|g| g.colony_px),
            robot: self.robot,
        };
        match self.automation.step(ctx, &inputs) {
            AutomationStep::None => {}
            AutomationStep::HoldReplay => self.replay.hold_at_end(self.shown.as_ref()),
            AutomationStep::Failed(m) => self.message = Some(m),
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
            self.live.state.label(),
            progress_text(self.generations_done(), self.total_generations())
        )
    }

    /// `· best F · successes N of M individuals` for the last generation, if any.
    pub fn successes_bar_text(&self) -> Option<String> {
        let s = self.live.summaries.last()?;
        let pop = self
            .live
            .problem
            .as_ref()
            .map_or(self.plan.applied.population, |p| p.ga.population);
        Some(format!(
            "\u{b7} best {:.1} \u{b7} {}",
            s.best,
            successes_text(s.successes, pop as u32)
        ))
    }

    /// Records a frame time (seconds).
    pub fn record_frame_time(&mut self, secs: f32) {
        self.frames.record(secs);
    }

    /// `frames: N, p50 X ms, p99 Y ms` of the recorded frame times.
    pub fn frame_stats_line(&self) -> String {
        self.frames.line()
    }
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
    panels::export::render_figure_png(ctx, &fig, path, size)
}
