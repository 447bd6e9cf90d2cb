//! Browsing: a run folder or a run's file opened read-only, a generation's best shown,
//! the browsed run continued as the live run, and back to the live run.

use super::*;

impl Studio {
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
    pub(super) fn browse(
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
    pub(super) fn show_browsed(
        &mut self,
        c: Chromosome,
        label: String,
        g: Option<u32>,
        fit: Option<f64>,
    ) {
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

    /// Returns to the live run after browsing.
    pub fn back_to_live(&mut self) {
        self.browsed = None;
        self.live.follow_live = true;
        self.set_source(Source::Live);
        self.shown = self.live.latest_best.as_deref().map(Shown::of_best);
    }
}
