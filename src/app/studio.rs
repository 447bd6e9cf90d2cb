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
use super::live::{LiveRun, RunView};
use super::panels::discard::DiscardQuestion;
use super::panels::{self, colony_view::Hover, export::ExportFields, progress_text};
use super::platform::clock;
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
use crate::ga::{Chromosome, Snapshots};
use crate::render::build::{add_edit_marks, build_scene, EditMarks, SceneInput};
use crate::render::colony::ColonyScene as Scene;
use crate::render::figures::{design_figure, DesignView};
use crate::render::Figure;
use crate::sim::trial::{record_fresh, Frame};
use crate::sim::{Environment, Trajectory, TrialOptions, World};

mod actions;
mod browse;
mod downloads;
mod jobs;
mod lab;
mod layout;
mod lessons;
mod run;

pub use super::automation::{save_screenshot, Automation};
pub use super::panels::colony_view::ViewGeometry;
pub use super::settings::{default_out, RunPlan, Settings};

pub use super::frame_stats::THROTTLED_FRAME;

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
/// the automation. No field is public: panels get narrow views of it ([`RunView`], the
/// sub-states read-only) and change it by pushing [`Action`]s, which [`Studio::apply`]
/// routes to the sub-state they belong to; what the sub-states share (the run, the world,
/// the source, the design on show) only the studio changes.
pub struct Studio {
    /// What the next Start runs (the Experiment panel's settings).
    plan: RunPlan,
    /// The live run.
    live: LiveRun,
    source: Source,
    browsed: Option<Browsed>,
    /// The run browser's fields.
    browser: BrowserFields,
    /// The world and environment on show: set only by [`Studio::refresh_world`].
    world: World,
    env: Environment,
    /// What the view shows.
    shown: Option<Shown>,
    /// Replay state.
    replay: Replay,
    /// The design lab.
    lab: Lab,
    /// Whether the population cloud is drawn.
    show_population: bool,
    /// Sensor slot selected in the genome inspector.
    selected_slot: Option<usize>,
    /// The colony view's pan and zoom (the default fits the whole colony).
    camera: ViewCamera,
    /// The world editor (while open, the world on show is its draft).
    editor: Editor,
    /// Dark theme.
    dark: bool,
    /// The last message for the status bar.
    message: Option<String>,
    /// The Export panel's fields (the desktop's: a page downloads from its Files window).
    export: ExportFields,
    /// Frame timing (for `--stats`).
    frames: FrameStats,
    automation: AutomationState,
    view_geometry: Option<ViewGeometry>,
    /// The robot's position in colony units in the last frame (for the screenshot's JSON).
    robot: Option<[f32; 2]>,
    plot_bounds: Option<[f64; 4]>,
    success_plot_bounds: Option<[f64; 4]>,
    /// The open lesson, presenter mode and the shortcuts window.
    lessons: LessonState,
    /// The Lessons menu: (name, title, summary) of each shipped lesson, read once, or why
    /// they could not be read.
    catalogue: std::result::Result<Vec<(String, String, String)>, String>,
    /// What the studio remembers between sessions ([`super::remembered`]).
    remembered: Remembered,
    /// The workbench: animation export, comparisons, the generation view.
    bench: Workbench,
    /// The History window: the run's morphology over time and the shown design's lineage.
    history: crate::app::history::HistoryState,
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

    /// The run on show, read-only (the top bar's, the status bar's and the plot's view).
    pub fn run(&self) -> RunView<'_> {
        RunView {
            live: &self.live,
            browsed: self.browsing(),
            plan: &self.plan,
        }
    }

    /// What the next Start runs (the Experiment panel's settings).
    pub fn plan(&self) -> &RunPlan {
        &self.plan
    }

    /// The live run.
    pub fn live(&self) -> &LiveRun {
        &self.live
    }

    /// The run browser's fields.
    pub fn browser(&self) -> &BrowserFields {
        &self.browser
    }

    /// The design on show, if any.
    pub fn shown(&self) -> Option<&Shown> {
        self.shown.as_ref()
    }

    /// The replay of the design on show.
    pub fn replay(&self) -> &Replay {
        &self.replay
    }

    /// The design lab.
    pub fn lab(&self) -> &Lab {
        &self.lab
    }

    /// The world editor.
    pub fn editor(&self) -> &Editor {
        &self.editor
    }

    /// The workbench: animation export, comparisons, the generation view.
    pub fn bench(&self) -> &Workbench {
        &self.bench
    }

    /// The History window's state.
    pub fn history(&self) -> &crate::app::history::HistoryState {
        &self.history
    }

    /// The open lesson, presenter mode and the shortcuts window.
    pub fn lessons(&self) -> &LessonState {
        &self.lessons
    }

    /// What the studio remembers between sessions ([`super::remembered`]).
    pub fn remembered(&self) -> &Remembered {
        &self.remembered
    }

    /// The sensor slot selected in the genome inspector.
    pub fn selected_slot(&self) -> Option<usize> {
        self.selected_slot
    }

    /// Whether the theme is dark (the default).
    pub fn dark(&self) -> bool {
        self.dark
    }

    /// The status bar's last message.
    pub fn message(&self) -> Option<&str> {
        self.message.as_deref()
    }

    /// Sets the status bar's message (the page's own notes: a download, a bad argument).
    pub fn say(&mut self, m: impl Into<String>) {
        self.message = Some(m.into());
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

    /// The replay's frame of the shown design.
    pub fn current_frame(&self) -> Option<&Frame> {
        self.replay.frame_of(self.shown.as_ref())
    }

    /// The scene of the colony view at the fitted camera (the whole colony). While the
    /// world editor is open: its draft's nominal blocks with the editor's marks, no robot.
    fn fitted_scene(&self) -> Scene {
        if self.editor.active {
            let mut scene =
                build_scene(&SceneInput::new(&self.world, &self.env.blocks).dark(self.dark));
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
        build_scene(
            &SceneInput::new(&self.world, &self.env.blocks)
                .trials(trials)
                .at(self.replay.trial, self.replay.frame as usize)
                .design(shown.map(|s| &s.design))
                .highlight_slot(self.selected_slot)
                .population(pop)
                .dark(self.dark),
        )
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
