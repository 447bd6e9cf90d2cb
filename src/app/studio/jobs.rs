//! The workbench's background jobs as the studio starts them: animation export,
//! comparisons, breeding traces, and the Export panel's PNG.

use super::*;

impl Studio {
    /// The generations of the run on show, as `generations.csv` rows (the time-lapse's).
    pub(super) fn run_rows(&self) -> Vec<CurveRow> {
        if let Some(b) = self.browsing() {
            return b.curves.clone();
        }
        let first = self
            .live
            .summaries
            .first()
            .map_or(u32::MAX, |s| s.generation);
        self.live
            .prior_rows
            .iter()
            .filter(|r| r.generation < first)
            .cloned()
            .chain(self.live.summaries.iter().map(|s| CurveRow {
                generation: s.generation,
                best: s.best,
                mean: s.mean,
                min: s.min,
                successes: s.successes,
                chromosome: s.best_chromosome,
            }))
            .collect()
    }

    /// What the Export animation panel asks for, with the shown design and its run.
    pub fn animation_job(&self) -> Option<AnimationJob> {
        let shown = self.shown.as_ref()?;
        let f = &self.bench.animation;
        Some(AnimationJob {
            kind: f.kind,
            path: PathBuf::from(f.path.trim()),
            fps: f.fps,
            frames: f.frames,
            style: crate::render::animation::AnimationStyle {
                size: f.size,
                dark: self.dark,
                coloring: Default::default(),
            },
            config: self.config_on_show().clone(),
            env: self.env.clone(),
            chromosome: shown.chromosome,
            trials: shown.trials.clone(),
            trial: self.replay.trial,
            rows: self.run_rows(),
        })
    }

    /// The GPU a background job draws with: the window's, else a headless one made on the
    /// job's thread.
    pub(super) fn job_gpu(
        gpu: Option<&egui_wgpu::RenderState>,
    ) -> impl FnOnce() -> Result<crate::render::GpuContext> + Send + 'static {
        let ctx = gpu.map(panels::export::gpu_context);
        move || match ctx {
            Some(c) => Ok(c),
            None => Ok(crate::render::GpuContext::headless()?),
        }
    }

    pub(super) fn start_export(&mut self, gpu: Option<&egui_wgpu::RenderState>) {
        let Some(job) = self.animation_job() else {
            self.message = Some("Export animation: no design is shown yet".into());
            return;
        };
        let gpu = Self::job_gpu(gpu);
        self.message = Some(format!("exporting {}...", job.path.display()));
        self.bench.export_job = Some(Job::spawn(
            "animation",
            move || run_animation_job(&gpu()?, &job),
            self.waker(),
        ));
    }

    pub(super) fn start_compare(
        &mut self,
        mode: crate::app::workbench::CompareMode,
        gpu: Option<&egui_wgpu::RenderState>,
    ) {
        let Some(shown) = &self.shown else { return };
        let job = CompareJob {
            mode,
            config: self.config_on_show().clone(),
            env: self.env.clone(),
            chromosome: shown.chromosome,
            size: [1500, 1100],
        };
        // A page cannot block on a GPU readback: it shows the table without the figure, and
        // compares an environment a step, a few milliseconds of them a frame.
        let gpu = (!JOBS_RUN_IN_FRAMES).then(|| Self::job_gpu(gpu));
        let mut steps = compare_steps(job, move || gpu.and_then(|g| g().ok()));
        let page = self.files.mode() == FileMode::Downloads;
        let steps = move || match steps() {
            Step::Done(Ok(mut r)) if page => {
                r.note = Some(
                    "the page shows the table; the desktop studio and `hexevo compare` draw \
                     the figure"
                        .into(),
                );
                Step::Done(Ok(r))
            }
            s => s,
        };
        self.message = Some("comparing...".into());
        self.bench.compare_job = Some(Job::stepped("comparison", steps, self.waker()));
    }

    pub(super) fn start_trace(&mut self, g: u32) {
        let run = match self.browsing() {
            Some(b) => Some((b.problem.clone(), b.snapshots.clone())),
            None => self
                .live
                .problem
                .clone()
                .map(|p| (p, self.live.snapshots.clone())),
        };
        let Some((problem, snapshots)) = run else {
            self.message = Some("Generation view: no run yet".into());
            return;
        };
        self.message = Some(format!("tracing generation {g}..."));
        self.bench.trace_job = Some(Job::stepped(
            "trace",
            trace_steps(problem, snapshots, g),
            self.waker(),
        ));
    }

    pub(super) fn export_png(&self, gpu: &egui_wgpu::RenderState, path: &Path) -> Result<()> {
        let fig = self
            .export_figure()
            .ok_or_else(|| Error::input("Save PNG: no design is shown yet"))?;
        panels::export::export_png(gpu, &fig, path, 1024)
    }
}
