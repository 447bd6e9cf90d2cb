//! The studio's actions: the one place that changes runs, modes and the world
//! ([`Studio::apply`]), with the question asked before a run would be left behind and the
//! world editor's saves.

use super::*;

impl Studio {
    /// Applies one panel's action: the one place that changes runs, modes and the world.
    /// An action that would leave the live run behind is asked about first
    /// ([`Studio::discard_question`]); the answer ([`Action::AnswerDiscard`]) does it or not.
    pub fn apply(&mut self, a: Action, gpu: Option<&egui_wgpu::RenderState>) {
        if let Some(q) = self.discard_question(&a) {
            self.discard = Some(q);
            return;
        }
        self.apply_now(a, gpu);
    }

    /// The question to ask before `a`, if `a` would leave a run behind that the user may
    /// want: a lesson or a file opened while the run evolves, or in the page (where the run
    /// lives only in memory) once it has a generation.
    pub fn discard_question(&self, a: &Action) -> Option<DiscardQuestion> {
        let (what, go) = match a {
            Action::OpenLesson(_) => ("Starting the lesson".to_string(), "Start the lesson"),
            Action::OpenEnvironmentText { name, .. } | Action::OpenRunText { name, .. } => {
                (format!("Opening {name}"), "Open it")
            }
            _ => return None,
        };
        let done = self.live.generations_done();
        let page = self.files.mode() == FileMode::Downloads;
        if done == 0 || !(page || self.live.state == RunState::Running) {
            return None;
        }
        let of = self.live.config.ga.generations;
        let text = if page {
            format!(
                "{what} ends the run in this page (generation {done} of {of}); what it found \
                 is lost unless its files were downloaded first (Files)."
            )
        } else {
            format!(
                "{what} stops the run evolving (generation {done} of {of}); its folder {} \
                 keeps what it wrote (the Run browser opens it to continue).",
                self.plan.out.display()
            )
        };
        Some(DiscardQuestion {
            text,
            go: go.to_string(),
            then: Box::new(a.clone()),
        })
    }

    /// The question being asked before the live run is left behind, if any.
    pub fn pending_discard(&self) -> Option<&DiscardQuestion> {
        self.discard.as_ref()
    }

    pub(super) fn apply_now(&mut self, a: Action, gpu: Option<&egui_wgpu::RenderState>) {
        match a {
            Action::AnswerDiscard(go) => {
                if let Some(q) = self.discard.take() {
                    if go {
                        self.apply_now(*q.then, gpu);
                    }
                }
            }
            Action::OpenEnvironmentText { name, text } => {
                self.message = Some(match self.use_environment_text(&name, &text) {
                    Ok(()) => format!("{name}: loaded; Start evolves in it"),
                    Err(e) => e.to_string(),
                });
            }
            Action::OpenRunText { name, text } => {
                self.message = Some(match self.open_run_text(&name, &text) {
                    Ok(()) => {
                        format!("{name}: opened read-only (Run browser: back to the live run)")
                    }
                    Err(e) => e.to_string(),
                });
            }
            Action::Command(c) => self.command(c),
            Action::SetPace(p) => self.set_pace(p),
            Action::Reset => self.reset(),
            Action::ApplySettings => {
                self.apply_settings();
            }
            Action::OpenRun(p) => {
                self.message = Some(match self.open_run(&p) {
                    Ok(()) => format!("opened {}", p.display()),
                    Err(e) => e.to_string(),
                });
            }
            Action::ContinueBrowsed(n) => self.continue_browsed(n),
            Action::BackToLive => self.back_to_live(),
            Action::ShowGeneration(g) => self.show_generation(g),
            Action::FollowLive(on) => {
                self.live.follow_live = on;
                if on {
                    self.shown = self.live.latest_best.as_deref().map(Shown::of_best);
                }
            }
            Action::ShowPopulation(on) => {
                self.show_population = on;
                self.command(Command::WantPopulation(on));
            }
            Action::SelectSlot(s) => self.selected_slot = s,
            Action::ToggleTheme => {
                self.dark = !self.dark;
                self.remembered.dark = Some(self.dark);
            }
            Action::OpenLab(open) => self.open_lab(open),
            Action::EvolveFromDesign(c) => self.evolve_from_design(c),
            Action::SaveDesign(p) => {
                self.message = Some(match self.save_design(&p) {
                    Ok(saved) => saved.describe("the design"),
                    Err(e) => e.to_string(),
                });
            }
            Action::LoadDesign(p) => {
                self.message = Some(match self.load_design(&p) {
                    Ok(true) => format!("loaded the design from {}", p.display()),
                    Ok(false) => "choose the design file to load".to_string(),
                    Err(e) => e.to_string(),
                });
            }
            Action::OpenLesson(name) => {
                if let Err(e) = self.open_lesson(&name) {
                    self.message = Some(e.to_string());
                }
            }
            Action::CloseLesson => {
                // The status line named the lesson: it is over.
                if let Some(l) = self.lessons.open.take() {
                    if self.message.as_deref() == Some(format!("lesson: {}", l.title).as_str()) {
                        self.message = None;
                    }
                }
            }
            Action::SetPresenter(on) => self.set_presenter(on),
            Action::ShowShortcuts(on) => self.lessons.shortcuts_open = on,
            Action::ReplayPlayPause => {
                if self.shown.is_some() {
                    self.replay.playing = !self.replay.playing;
                }
            }
            Action::ReplayStep(n) => self.replay.step_by(self.shown.as_ref(), n),
            Action::ReplaySeek(false) => self.replay.hold_at_start(),
            Action::ReplaySeek(true) => self.replay.hold_at_end(self.shown.as_ref()),
            Action::SavePng(p) => {
                if let Some(g) = gpu {
                    self.message = Some(match self.export_png(g, &p) {
                        Ok(()) => format!("saved {}", p.display()),
                        Err(e) => e.to_string(),
                    });
                }
            }
            Action::EditWorld(open) => {
                if open {
                    let config = match self.browsing() {
                        Some(b) => b.inputs.config.clone(),
                        None => self.live.config.clone(),
                    };
                    let env = self.env.clone();
                    let source = self.world_file();
                    self.editor.open(&config, &env, source.as_deref());
                } else {
                    self.editor.close();
                }
                self.refresh_world();
            }
            Action::WorldEdited => self.refresh_world(),
            Action::SaveWorld(p) => {
                self.save_world(&p);
            }
            Action::SaveWorldAndClose(p) => {
                if self.save_world(&p) {
                    self.editor.close();
                    self.refresh_world();
                }
            }
            Action::RunInEditedWorld => self.run_in_edited_world(),
            Action::ExportAnimation => self.start_export(gpu),
            Action::Compare(mode) => self.start_compare(mode, gpu),
            Action::TraceGeneration(g) => self.start_trace(g),
            Action::LoadHistory => match self.history_source() {
                Ok(src) => {
                    let g = self.shown.as_ref().and_then(|s| s.generation);
                    let wake = self.waker();
                    self.history.load(src, g, wake);
                    self.message = Some("reading the run's history...".into());
                }
                Err(e) => self.message = Some(e),
            },
            Action::HistoryLineage(g) => {
                let wake = self.waker();
                self.history.lineage_of(g, wake);
            }
            Action::ShowIndividual(who) => {
                let c = self.history.loaded.as_ref().and_then(|l| {
                    let p = &l.history.pedigree;
                    p.contains(who).then(|| p.chromosome(who))
                });
                if let Some(c) = c {
                    self.history.playing = None;
                    self.open_lab(true);
                    self.lab.chromosome = c;
                    self.message = Some(format!(
                        "generation {} #{} in the design lab (fresh trials)",
                        who.generation, who.index
                    ));
                }
            }
            Action::ShowAncestor(k) => {
                self.history.playing = None;
                self.show_ancestor(k);
            }
            Action::ExportHistory => {
                let gpu = Self::job_gpu(gpu);
                let world = self.config_on_show().world();
                let wake = self.waker();
                self.message = Some(match self.history.export(gpu, world, self.dark, wake) {
                    Ok(dir) => {
                        format!("exporting the history's pictures into {}...", dir.display())
                    }
                    Err(e) => e,
                });
            }
            Action::PlayDescent(on) => {
                self.history.playing = on.then(|| {
                    let n = self
                        .history
                        .loaded
                        .as_ref()
                        .map_or(0, |l| l.lineage.key_steps.len());
                    // From the start, or on from the step on show when it is not the last.
                    let from = if self.history.step + 1 >= n {
                        0
                    } else {
                        self.history.step
                    };
                    (web_time::Instant::now(), from)
                });
                if on {
                    let k = self.history.playing.map_or(0, |p| p.1);
                    self.show_ancestor(k);
                }
            }
        }
    }

    /// Where the History window reads the run's history from: the browsed run's folder,
    /// the desktop live run's folder, or the page's live run's files; why not, in words.
    pub(super) fn history_source(
        &self,
    ) -> std::result::Result<crate::app::history::HistorySource, String> {
        use crate::app::history::HistorySource;
        if let Some(b) = self.browsing() {
            if b.from_file {
                return Err(
                    "History: a run opened from a lone file has no history; open its folder".into(),
                );
            }
            return Ok(HistorySource::Dir(b.dir.clone()));
        }
        if let Some(files) = self
            .live
            .worker
            .as_ref()
            .and_then(|w| w.with_files(|f| f.clone()))
        {
            return Ok(HistorySource::Files(Box::new(files)));
        }
        match (
            &self.live.run_dir,
            self.live.summaries.is_empty() && self.live.prior_rows.is_empty(),
        ) {
            (Some(d), false) => Ok(HistorySource::Dir(d.clone())),
            _ => Err("History: no generation evaluated yet".into()),
        }
    }

    /// Shows key step `k` of the lineage on show in the design lab (opening it): the
    /// ancestor with fresh trials and its fitness.
    pub(super) fn show_ancestor(&mut self, k: usize) {
        let Some(c) = self.history.chromosome_at(k) else {
            return;
        };
        self.history.step = k;
        self.open_lab(true);
        self.lab.chromosome = c;
        if let Some(l) = &self.history.loaded {
            let s = &l.lineage.line[l.lineage.key_steps[k].at];
            self.message = Some(format!(
                "ancestor generation {} #{} in the design lab (fresh trials)",
                s.individual.generation, s.individual.index
            ));
        }
    }

    /// Saves the editor's draft to `p`, with the outcome as the editor's message. Returns
    /// whether it was written.
    pub(super) fn save_world(&mut self, p: &Path) -> bool {
        let saved = self.editor.file_text().and_then(|text| {
            self.files
                .save(p, text.as_bytes())
                .map_err(|e| e.to_string())
        });
        match saved {
            Ok(saved) => {
                self.editor.message = Some(saved.describe("the world"));
                self.editor.saved_to(p);
                true
            }
            Err(m) => {
                self.editor.message = Some(m);
                false
            }
        }
    }

    /// The environment file the world on show was read from: the applied settings' `--env`
    /// when it is a `.toml` file and no run folder is being browsed (a browsed run's world
    /// is its own record, never a file to write edits into).
    pub(super) fn world_file(&self) -> Option<PathBuf> {
        if self.browsing().is_some() {
            return None;
        }
        let e = self.plan.applied.env.trim();
        let p = PathBuf::from(e);
        (e.ends_with(".toml") && p.is_file()).then_some(p)
    }

    /// Saves the editor's draft to its save field and starts a new run in it with the
    /// Experiment panel's settings: the run's `environment.toml` and `config.toml` record
    /// the edited world, as every run's do. A draft that fails the check starts nothing.
    pub(super) fn run_in_edited_world(&mut self) {
        // A page has no file system: the draft's TOML is the run's environment text, as a
        // picked file's is (nothing is downloaded: Save does that).
        if self.files.mode() == FileMode::Downloads {
            let text = match self.editor.file_text() {
                Ok(t) => t,
                Err(m) => {
                    self.editor.message = Some(m.replacen("not saved", "not started", 1));
                    return;
                }
            };
            let name = self
                .editor
                .save_path()
                .map_or_else(|_| "edited.toml".to_string(), |p| p.display().to_string());
            self.editor.active = false;
            match self.use_environment_text(&name, &text) {
                Ok(()) => self.command(Command::Start),
                Err(e) => self.editor.message = Some(e.to_string()),
            }
            return;
        }
        let saved = self
            .editor
            .save_path()
            .and_then(|p| self.editor.save(&p).map(|()| p));
        let path = match saved {
            Ok(p) => p,
            Err(m) => {
                self.editor.message = Some(m);
                return;
            }
        };
        self.editor.message = Some(format!("saved {}", path.display()));
        self.editor.saved_to(&path);
        self.editor.close();
        self.plan.settings.env = path.display().to_string();
        if self.apply_settings() {
            self.command(Command::Start);
        } else {
            self.refresh_world();
        }
    }
}
