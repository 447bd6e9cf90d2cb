//! The live run: the worker started and commanded, its events taken in, the settings
//! applied as a new run.

use super::*;

impl Studio {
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

    pub(super) fn reset_live(&mut self) {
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
}
