//! The workbench's sub-state (issue 10: export an animation, compare designs, the GA made
//! visible) and the jobs behind it. Every job runs on a background thread, never on the UI
//! thread, and hands its result back through a channel that the studio polls each frame.
//! Each job is a plain function of its inputs, so the same result is had headless (the
//! tests and `hexevo render --animate`, `hexevo compare`, `hexevo trace` call the same
//! library code).

use std::path::PathBuf;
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

// A job runs apart from the UI the platform's way (a thread, or a page's frames).
pub use crate::app::platform::{Job, Step, JOBS_RUN_IN_FRAMES};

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

/// A change of the workbench asked for from outside its panels (a test, a tool):
/// [`Workbench::apply`] does it.
#[derive(Clone, Debug)]
pub enum BenchAction {
    /// Set the Export animation fields.
    SetAnimation(AnimationFields),
    /// Set the Compare window's second design field (a run folder or 212 bits).
    SetCompareWith(String),
    /// Forget the last comparison (and its figure).
    ForgetComparison,
    /// Open (true) or close the Compare window.
    OpenCompare(bool),
    /// Open (true) or close the generation view.
    OpenGeneration(bool),
}

impl Workbench {
    /// Does `a`.
    pub fn apply(&mut self, a: BenchAction) {
        match a {
            BenchAction::SetAnimation(f) => self.animation = f,
            BenchAction::SetCompareWith(w) => self.compare_with = w,
            BenchAction::ForgetComparison => self.compare = None,
            BenchAction::OpenCompare(on) => self.compare_open = on,
            BenchAction::OpenGeneration(on) => self.generation_open = on,
        }
    }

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
