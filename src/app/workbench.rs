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
use crate::experiment::compare::{
    design_from, design_name, everywhere, matrix_environments, side_by_side, Outcome,
};
use crate::experiment::run::CurveRow;
use crate::experiment::ExperimentConfig;
pub use crate::ga::GenerationTrace;
use crate::ga::{Chromosome, Problem, Snapshots};
use crate::render::anim_encode::{save_animation_atomic, AnimEncoder, AnimFormat};
use crate::render::animation::{
    render_frame, replay_frames, timelapse_frames, AnimationKind, AnimationStyle, TimelapseTrials,
};
use crate::render::build::PathColoring;
use crate::render::compare::{everywhere_figure, side_by_side_figure};
use crate::render::figures::DesignView;
use crate::render::{GpuContext, Offscreen};
use crate::sim::{Environment, Trajectory};

/// A result computed on a background thread.
pub struct Job<T> {
    rx: Receiver<T>,
    /// What it computes, for the status bar.
    pub what: String,
    /// When it started (the status bar says how long it took).
    started: web_time::Instant,
}

impl<T: Send + 'static> Job<T> {
    /// Runs `f` on a new thread; `wake` is called once its result is sent (a repaint).
    pub fn spawn(
        what: impl Into<String>,
        f: impl FnOnce() -> T + Send + 'static,
        wake: impl Fn() + Send + 'static,
    ) -> Job<T> {
        let (tx, rx) = channel();
        // A page has no threads: the job runs at once, on the calling thread.
        #[cfg(target_arch = "wasm32")]
        {
            let _ = tx.send(f());
            wake();
        }
        #[cfg(not(target_arch = "wasm32"))]
        std::thread::spawn(move || {
            let _ = tx.send(f());
            wake();
        });
        Job {
            rx,
            what: what.into(),
            started: web_time::Instant::now(),
        }
    }

    /// How long it has run, as the status bar says it (`0.7 s`).
    pub fn took(&self) -> String {
        format!("{:.1} s", self.started.elapsed().as_secs_f64())
    }

    /// The result, once it is there (never waits). A job whose thread died gives
    /// `Some(None)`: it will never finish.
    pub fn poll(&self) -> Option<Option<T>> {
        match self.rx.try_recv() {
            Ok(v) => Some(Some(v)),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(None),
        }
    }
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

/// Runs a comparison: the trials of `experiment::compare` and the figure of
/// `render::compare`, as `hexevo compare` does; `gpu` draws the figure.
pub fn run_compare_job(gpu: Option<&GpuContext>, job: &CompareJob) -> Result<CompareResult> {
    let (rows, figure) = match &job.mode {
        CompareMode::Everywhere => {
            let envs = matrix_environments(&job.config)?;
            let o = everywhere(&job.config, &envs, &job.chromosome, 3)?;
            let f = everywhere_figure(&job.config, &o, PathColoring::Time);
            (o.into_iter().map(|o| ("shown".to_string(), o)).collect(), f)
        }
        CompareMode::SideBySide(other) => {
            let text = other.trim();
            let second = design_from(text)?;
            let pair = side_by_side(&job.config, &job.env, [&job.chromosome, &second], 3)?;
            let name = design_name(text);
            let f = side_by_side_figure(&job.config, &pair, ["shown", &name], PathColoring::Time);
            let [a, b] = pair;
            (vec![("shown".to_string(), a), (name, b)], f)
        }
    };
    let (image, note) = match gpu {
        Some(ctx) => {
            let img = Offscreen::new(ctx).render_figure(&figure, job.size[0], job.size[1])?;
            (Some(Arc::new(img)), None)
        }
        None => (None, Some("no GPU: the table only".to_string())),
    };
    Ok(CompareResult { rows, image, note })
}

/// Evolves `problem` again to generation `g - 1`, from the nearest of the run's kept
/// generations, and traces the breeding of generation `g` (every child):
/// [`Problem::trace_generation_from`], with generation 0 refused in words.
pub fn trace_generation(
    problem: &Problem,
    snapshots: &Mutex<Snapshots>,
    g: u32,
) -> Result<GenerationTrace> {
    problem
        .trace_generation_from(snapshots, g)
        .ok_or_else(|| Error::input("generation 0 is random, not bred: pick a later generation"))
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

    /// Whether a job is running.
    pub fn busy(&self) -> bool {
        self.export_job.is_some() || self.compare_job.is_some() || self.trace_job.is_some()
    }
}
