//! The workbench's sub-state (issue 10: export an animation, compare designs, the GA made
//! visible) and the jobs behind it. Every job runs on a background thread, never on the UI
//! thread, and hands its result back through a channel that the studio polls each frame.
//! Each job is a plain function of its inputs, so the same result is had headless (the
//! tests and `hexevo render --animate`, `hexevo compare`, `hexevo trace` call the same
//! library code).

use std::path::PathBuf;
use std::sync::mpsc::{channel, Receiver, TryRecvError};
use std::sync::{Arc, Mutex};

use image::RgbaImage;

use crate::error::{Error, Result};
use crate::experiment::compare::{design_from, design_name, matrix_environments, outcome, Outcome};
use crate::experiment::run::CurveRow;
use crate::experiment::ExperimentConfig;
pub use crate::ga::GenerationTrace;
use crate::ga::{Chromosome, Generation, Problem, Snapshots};
use crate::render::anim_encode::{save_animation_atomic, AnimEncoder, AnimFormat};
use crate::render::animation::{
    render_frame, replay_frames, timelapse_frames, AnimationKind, AnimationStyle, TimelapseTrials,
};
use crate::render::build::PathColoring;
use crate::render::compare::{everywhere_figure, side_by_side_figure};
use crate::render::figures::DesignView;
use crate::render::{GpuContext, Offscreen};
use crate::sim::{Environment, Trajectory};

/// One step of a job's work: more to do (with what it is doing, for the status bar), or
/// its result.
pub enum Step<T> {
    /// Not done; the progress line.
    More(String),
    /// Done.
    Done(T),
}

/// Whether jobs run in the frames' [`Job::poll`] (a page) rather than on threads of their
/// own (the desktop): then a frame must follow a frame while one runs.
pub const JOBS_RUN_IN_FRAMES: bool = cfg!(target_arch = "wasm32");

/// How long a page spends on a job's steps in one frame (the GA's slices take as long).
#[cfg(target_arch = "wasm32")]
const PAGE_STEP_BUDGET: std::time::Duration = std::time::Duration::from_millis(10);

/// A result computed apart from the UI: on a background thread on the desktop; in a page,
/// which has no threads for it, step by step in each frame's [`Job::poll`] within a few
/// milliseconds, so the page keeps drawing (and the status bar shows the progress line).
pub struct Job<T> {
    rx: Receiver<T>,
    /// What it computes, for the status bar.
    pub what: String,
    /// When it started (the status bar says how long it took).
    started: web_time::Instant,
    /// The latest progress line.
    progress: Arc<Mutex<String>>,
    /// The page's steps still to run, and where their result goes.
    #[cfg(target_arch = "wasm32")]
    steps: std::cell::RefCell<Option<(StepFn<T>, std::sync::mpsc::Sender<T>)>>,
}

#[cfg(target_arch = "wasm32")]
type StepFn<T> = Box<dyn FnMut() -> Step<T> + Send>;

impl<T: Send + 'static> Job<T> {
    /// Runs `f` apart from the UI (in one step); `wake` is called once its result is sent
    /// (a repaint).
    pub fn spawn(
        what: impl Into<String>,
        f: impl FnOnce() -> T + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        let mut f = Some(f);
        Self::stepped(
            what,
            move || Step::Done((f.take().expect("a job's one step runs once"))()),
            wake,
        )
    }

    /// [`Job::spawn`] for work that says how far it is: `f` is handed a function that sets
    /// the job's progress line (shown while it runs on the desktop; a page runs it in one
    /// step, so its line is not seen there).
    pub fn spawn_reporting(
        what: impl Into<String>,
        f: impl FnOnce(&dyn Fn(String)) -> T + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        let progress = Arc::new(Mutex::new(String::new()));
        let p = progress.clone();
        let mut f = Some(f);
        let mut job = Self::stepped(
            what,
            move || {
                let f = f.take().expect("a job's one step runs once");
                Step::Done(f(&|line| *lock(&p) = line))
            },
            wake,
        );
        job.progress = progress;
        job
    }

    /// Runs `step` until it is done: on a thread of its own on the desktop, a few
    /// milliseconds of steps a frame in a page. `wake` is called once the result is sent.
    pub fn stepped(
        what: impl Into<String>,
        step: impl FnMut() -> Step<T> + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        #[cfg(not(target_arch = "wasm32"))]
        let mut step = step;
        let (tx, rx) = channel();
        let progress = Arc::new(Mutex::new(String::new()));
        #[cfg(target_arch = "wasm32")]
        let steps = {
            let _ = wake; // the page polls every frame while a job runs
            std::cell::RefCell::new(Some((Box::new(step) as StepFn<T>, tx)))
        };
        #[cfg(not(target_arch = "wasm32"))]
        {
            let p = progress.clone();
            std::thread::spawn(move || loop {
                match step() {
                    Step::More(line) => *lock(&p) = line,
                    Step::Done(v) => {
                        let _ = tx.send(v);
                        wake();
                        break;
                    }
                }
            });
        }
        Job {
            rx,
            what: what.into(),
            started: web_time::Instant::now(),
            progress,
            #[cfg(target_arch = "wasm32")]
            steps,
        }
    }

    /// How long it has run, as the status bar says it (`0.7 s`).
    pub fn took(&self) -> String {
        format!("{:.1} s", self.started.elapsed().as_secs_f64())
    }

    /// What it is doing now (empty before its first step is done).
    pub fn progress(&self) -> String {
        lock(&self.progress).clone()
    }

    /// The result, once it is there (never waits). A job whose thread died gives
    /// `Some(None)`: it will never finish. In a page this runs the job's steps first, for
    /// at most a few milliseconds.
    pub fn poll(&self) -> Option<Option<T>> {
        #[cfg(target_arch = "wasm32")]
        self.run_page_steps();
        match self.rx.try_recv() {
            Ok(v) => Some(Some(v)),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(None),
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn run_page_steps(&self) {
        let mut steps = self.steps.borrow_mut();
        let t0 = web_time::Instant::now();
        while let Some((step, _)) = steps.as_mut() {
            match step() {
                Step::More(line) => {
                    *lock(&self.progress) = line;
                    if t0.elapsed() >= PAGE_STEP_BUDGET {
                        return;
                    }
                }
                Step::Done(v) => {
                    if let Some((_, tx)) = steps.take() {
                        let _ = tx.send(v);
                    }
                }
            }
        }
    }
}

/// The lock, whether or not a holder panicked (a progress line is always whole).
fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// Everything an animation export needs, copied out of the studio's state.
#[derive(Clone, Debug)]
pub struct AnimationJob {
    /// Replay or time-lapse.
    pub kind: AnimationKind,
    /// The file (`.gif` or `.png`).
    pub path: PathBuf,
    /// Frames per second.
    pub fps: u32,
    /// Most frames.
    pub frames: usize,
    /// Size and theme of the frames.
    pub style: AnimationStyle,
    /// The configuration of the shown design's run.
    pub config: ExperimentConfig,
    /// Its environment.
    pub env: Environment,
    /// The shown design.
    pub chromosome: Chromosome,
    /// The trials the view replays (the replay's).
    pub trials: Arc<Vec<Trajectory>>,
    /// The trial replayed.
    pub trial: usize,
    /// The run's generations (the time-lapse's).
    pub rows: Vec<CurveRow>,
}

/// Renders and writes an animation: the same frames and encoders as `hexevo render
/// --animate` (the replay of the trials the studio replays; the time-lapse on the
/// configuration's fresh trials). Returns the status line.
pub fn run_animation_job(ctx: &GpuContext, job: &AnimationJob) -> Result<String> {
    let format = AnimFormat::of_path(&job.path).ok_or_else(|| {
        Error::input(format!(
            "{}: expected FILE.gif or FILE.png (animated PNG)",
            job.path.display()
        ))
    })?;
    let v = DesignView {
        config: &job.config,
        env: &job.env,
        chromosome: job.chromosome,
        caption: String::new(),
        coloring: job.style.coloring,
    };
    let frames = match job.kind {
        AnimationKind::Replay => replay_frames(&v, &job.trials, job.trial, job.frames, &job.style),
        AnimationKind::Timelapse => {
            let fresh = TimelapseTrials {
                profile: job.config.noise_profile(&job.config.profile)?,
                seed: job.config.evaluation.seed,
                trials: 3,
            };
            timelapse_frames(&v, &job.rows, &fresh, job.frames, &job.style)
        }
    };
    if frames.len() < 2 {
        return Err(Error::input(format!(
            "{}: only {} frame to show (a time-lapse needs two generations done)",
            job.kind.name(),
            frames.len()
        )));
    }
    let mut off = Offscreen::new(ctx);
    let n = job.style.size;
    let mut enc = AnimEncoder::new(format, n, n, frames.len() as u32, job.fps)?;
    for f in &frames {
        enc.push(&render_frame(&mut off, f, &job.style)?)?;
    }
    let bytes = enc.finish()?;
    save_animation_atomic(&bytes, &job.path)?;
    Ok(format!(
        "saved {} ({} frames, {} KB)",
        job.path.display(),
        frames.len(),
        bytes.len().div_ceil(1024)
    ))
}

/// What the Compare window asks for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CompareMode {
    /// The shown design in every environment of the specialisation matrix.
    Everywhere,
    /// The shown design beside another (a run folder or 212 bits) in the shown world.
    SideBySide(String),
}

/// Everything a comparison needs, copied out of the studio's state.
#[derive(Clone, Debug)]
pub struct CompareJob {
    /// Which comparison.
    pub mode: CompareMode,
    /// The configuration (its fresh evaluation trials give the rates).
    pub config: ExperimentConfig,
    /// The environment of a side-by-side comparison.
    pub env: Environment,
    /// The shown design.
    pub chromosome: Chromosome,
    /// Figure width and height in pixels.
    pub size: [u32; 2],
}

/// A comparison's result: the table, and the figure when a GPU could draw it.
#[derive(Clone, Debug)]
pub struct CompareResult {
    /// `(design name, outcome)` per row.
    pub rows: Vec<(String, Outcome)>,
    /// The figure (`hexevo compare --out`'s), if drawn.
    pub image: Option<Arc<RgbaImage>>,
    /// Why the figure is missing, if it is.
    pub note: Option<String>,
}

/// A comparison in steps ([`Job::stepped`]): the designs and environments first, then one
/// environment's fresh trials a step (one design's, side by side), then the table and the
/// figure, drawn by the context `gpu` gives (none: the table only, as in a page). The same
/// trials and figure as `hexevo compare`.
pub fn compare_steps(
    job: CompareJob,
    gpu: impl FnOnce() -> Option<GpuContext> + Send + 'static,
) -> impl FnMut() -> Step<Result<CompareResult>> + Send + 'static {
    // (environment, design, its name) of each outcome, in the table's order.
    let mut todo: Option<Vec<(Environment, Chromosome, String)>> = None;
    let mut done: Vec<Outcome> = Vec::new();
    let mut gpu = Some(gpu);
    move || {
        let plan = match &todo {
            Some(t) => t,
            None => match compare_plan(&job) {
                Ok(t) => todo.insert(t),
                Err(e) => return Step::Done(Err(e)),
            },
        };
        if let Some((env, c, _)) = plan.get(done.len()) {
            match outcome(&job.config, env, c, 3) {
                Ok(o) => done.push(o),
                Err(e) => return Step::Done(Err(e)),
            }
            if done.len() < plan.len() {
                let what = match job.mode {
                    CompareMode::Everywhere => "environments",
                    CompareMode::SideBySide(_) => "designs",
                };
                return Step::More(format!(
                    "comparing: {} of {} {what}",
                    done.len(),
                    plan.len()
                ));
            }
        }
        let names: Vec<String> = plan.iter().map(|p| p.2.clone()).collect();
        let outcomes = std::mem::take(&mut done);
        let figure = match job.mode {
            CompareMode::Everywhere => {
                everywhere_figure(&job.config, &outcomes, PathColoring::Time)
            }
            CompareMode::SideBySide(_) => {
                let pair: [Outcome; 2] = [outcomes[0].clone(), outcomes[1].clone()];
                side_by_side_figure(&job.config, &pair, ["shown", &names[1]], PathColoring::Time)
            }
        };
        let (image, note) = match gpu.take().and_then(|g| g()) {
            Some(ctx) => {
                match Offscreen::new(&ctx).render_figure(&figure, job.size[0], job.size[1]) {
                    Ok(img) => (Some(Arc::new(img)), None),
                    Err(e) => return Step::Done(Err(e.into())),
                }
            }
            None => (None, Some("no GPU: the table only".to_string())),
        };
        let rows = names.into_iter().zip(outcomes).collect();
        Step::Done(Ok(CompareResult { rows, image, note }))
    }
}

/// What a comparison evaluates: each environment of the specialisation matrix for the
/// shown design, or the shown design and the named one in the world on show.
fn compare_plan(job: &CompareJob) -> Result<Vec<(Environment, Chromosome, String)>> {
    Ok(match &job.mode {
        CompareMode::Everywhere => matrix_environments(&job.config)?
            .into_iter()
            .map(|e| (e, job.chromosome, "shown".to_string()))
            .collect(),
        CompareMode::SideBySide(other) => {
            let text = other.trim();
            let second = design_from(text)?;
            vec![
                (job.env.clone(), job.chromosome, "shown".to_string()),
                (job.env.clone(), second, design_name(text)),
            ]
        }
    })
}

/// A trace in steps ([`Job::stepped`]): generation `g - 1` evolved again one generation a
/// step from the nearest of the run's kept generations (offering each to `snapshots`), then
/// the breeding of generation `g`, every child traced: [`Problem::trace_generation_from`]'s
/// trace, with generation 0 refused in words.
pub fn trace_steps(
    problem: Arc<Problem>,
    snapshots: Arc<Mutex<Snapshots>>,
    g: u32,
) -> impl FnMut() -> Step<Result<GenerationTrace>> + Send + 'static {
    let mut at: Option<Generation> = None;
    move || {
        let Some(before) = g.checked_sub(1) else {
            return Step::Done(Err(Error::input(
                "generation 0 is random, not bred: pick a later generation",
            )));
        };
        let gen = problem.regenerate_step(&snapshots, at.as_ref(), before);
        if gen.index >= before {
            return Step::Done(Ok(problem.trace_of(gen, g)));
        }
        let line = format!(
            "tracing: generation {} of {before} evolved again",
            gen.index
        );
        at = Some(gen);
        Step::More(line)
    }
}

/// The Export animation fields.
#[derive(Clone, Debug)]
pub struct AnimationFields {
    /// The file field.
    pub path: String,
    /// Replay or time-lapse.
    pub kind: AnimationKind,
    /// Frames per second.
    pub fps: u32,
    /// Most frames.
    pub frames: usize,
    /// Frame side in pixels.
    pub size: u32,
}

impl Default for AnimationFields {
    fn default() -> Self {
        Self {
            path: String::new(),
            kind: AnimationKind::Replay,
            fps: 12,
            frames: 60,
            size: 400,
        }
    }
}

/// The workbench's state: its fields, the running jobs and their last results.
#[derive(Default)]
pub struct Workbench {
    /// Export animation fields.
    pub animation: AnimationFields,
    /// The running export.
    pub export_job: Option<Job<Result<String>>>,
    /// Whether the Compare window is open.
    pub compare_open: bool,
    /// The second design's field (a run folder or 212 bits).
    pub compare_with: String,
    /// The running comparison.
    pub compare_job: Option<Job<Result<CompareResult>>>,
    /// The last comparison.
    pub compare: Option<CompareResult>,
    /// Its figure, uploaded to egui (made by the Compare window when first shown).
    pub compare_texture: Option<egui::TextureHandle>,
    /// Where the Compare figure was drawn in the last frame (for tests and tools).
    pub compare_figure_rect: Option<egui::Rect>,
    /// Whether the generation view is open.
    pub generation_open: bool,
    /// The running trace.
    pub trace_job: Option<Job<Result<GenerationTrace>>>,
    /// The last trace.
    pub trace: Option<GenerationTrace>,
    /// The child shown in the generation view (1..).
    pub child: usize,
}

impl Workbench {
    /// Collects finished jobs; returns the status line of any that ended.
    pub fn poll(&mut self) -> Vec<String> {
        let mut msgs = Vec::new();
        if let Some((r, took)) = self
            .export_job
            .as_ref()
            .and_then(|j| Some((j.poll()?, j.took())))
        {
            self.export_job = None;
            msgs.push(match r {
                Some(Ok(m)) => format!("{m} in {took}"),
                Some(Err(e)) => e.to_string(),
                None => "the animation export stopped".into(),
            });
        }
        if let Some((r, took)) = self
            .compare_job
            .as_ref()
            .and_then(|j| Some((j.poll()?, j.took())))
        {
            self.compare_job = None;
            match r {
                Some(Ok(c)) => {
                    msgs.push(format!("compared: {} rows in {took}", c.rows.len()));
                    self.compare = Some(c);
                    self.compare_texture = None;
                }
                Some(Err(e)) => msgs.push(e.to_string()),
                None => msgs.push("the comparison stopped".into()),
            }
        }
        if let Some((r, took)) = self
            .trace_job
            .as_ref()
            .and_then(|j| Some((j.poll()?, j.took())))
        {
            self.trace_job = None;
            match r {
                Some(Ok(t)) => {
                    msgs.push(format!(
                        "traced generation {} in {took}",
                        t.trace.generation
                    ));
                    self.child = self.child.clamp(1, t.prev.population.len().max(2) - 1);
                    self.trace = Some(t);
                }
                Some(Err(e)) => msgs.push(e.to_string()),
                None => msgs.push("the trace stopped".into()),
            }
        }
        msgs
    }

    /// The progress line of a running job that has one (a comparison's environments, a
    /// trace's generations).
    pub fn progress(&self) -> Option<String> {
        let lines = [
            self.export_job.as_ref().map(Job::progress),
            self.compare_job.as_ref().map(Job::progress),
            self.trace_job.as_ref().map(Job::progress),
        ];
        lines.into_iter().flatten().find(|l| !l.is_empty())
    }

    /// Whether a job is running.
    pub fn busy(&self) -> bool {
        self.export_job.is_some() || self.compare_job.is_some() || self.trace_job.is_some()
    }
}
