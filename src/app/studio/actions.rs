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

    /// Does `a` (asked about already): a sub-state's own action goes to it; each of the
    /// rest is one arm here, so an action the studio does not do is a compile error.
    pub(super) fn apply_now(&mut self, a: Action, gpu: Option<&egui_wgpu::RenderState>) {
        match a {
            Action::AnswerDiscard(go) => self.answer_discard(go, gpu),
            // The sub-states' own actions.
            Action::Replay(r) => self.replay.apply(r, self.shown.as_ref()),
            Action::Editor(e) => {
                if self.editor.apply(e) {
                    self.refresh_world();
                }
            }
            Action::Lab(l) => self.lab.apply(l),
            Action::History(h) => self.history.apply(h),
            Action::Bench(b) => self.bench.apply(b),
            // Fields the panels edit.
            Action::EditSettings(s) => self.plan.settings = *s,
            Action::SetExtendTo(n) => self.browser.extend_field = n,
            Action::SetDark(dark) => self.dark = dark,
            Action::SetCamera(c) => self.camera = c,
            Action::ShowDesign(s) => self.shown = Some(*s),
            Action::SetMessage(m) => self.message = m,
            // The run or the source: the worker's commands, new runs, run folders and
            // files opened, the generation shown.
            Action::OpenEnvironmentText { name, text } => self.load_environment_text(&name, &text),
            Action::OpenRunText { name, text } => self.browse_run_text(&name, &text),
            Action::Command(c) => self.command(c),
            Action::SetPace(p) => self.set_pace(p),
            Action::Reset => self.reset(),
            Action::ApplySettings => {
                self.apply_settings();
            }
            Action::OpenRun(p) => self.open_run_folder(&p),
            Action::ContinueBrowsed(n) => self.continue_browsed(n),
            Action::BackToLive => self.back_to_live(),
            Action::ShowGeneration(g) => self.show_generation(g),
            Action::FollowLive(on) => self.follow_live(on),
            // The design on show and how it is shown: the lab, lessons, presenter mode,
            // the theme, the inspector's slot, the population cloud, its PNG.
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
            Action::SaveDesign(p) => self.save_design_to(&p),
            Action::LoadDesign(p) => self.load_design_from(&p),
            Action::OpenLesson(name) => {
                if let Err(e) = self.open_lesson(&name) {
                    self.message = Some(e.to_string());
                }
            }
            Action::CloseLesson => self.close_lesson(),
            Action::SetPresenter(on) => self.set_presenter(on),
            Action::ShowShortcuts(on) => self.lessons.shortcuts_open = on,
            Action::SavePng(p) => self.save_png(&p, gpu),
            // The world editor: opened and closed, its draft shown, saved, run in.
            Action::EditWorld(open) => self.edit_world(open),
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
            // The workbench's and the History window's: background jobs started, the
            // lineage's designs shown in the lab.
            Action::ExportAnimation => self.start_export(gpu),
            Action::Compare(mode) => self.start_compare(mode, gpu),
            Action::TraceGeneration(g) => self.start_trace(g),
            Action::LoadHistory => self.load_history(),
            Action::HistoryLineage(g) => {
                let wake = self.waker();
                self.history.lineage_of(g, wake);
            }
            Action::ShowIndividual(who) => self.show_individual(who),
            Action::ShowAncestor(k) => {
                self.history.playing = None;
                self.show_ancestor(k);
            }
            Action::ExportHistory => self.export_history(gpu),
            Action::PlayDescent(on) => self.play_descent(on),
            // The page's Files window's (queued for the platform: `downloads.rs`).
            Action::DownloadRunFile(name) => self.download_run_file(&name),
            Action::DownloadViewPng => self.download_view_png(),
            Action::PickFile(p) => self.files.pick(p),
        }
    }

    /// Does the action asked about ([`Action::AnswerDiscard`]) when the answer is to go on.
    fn answer_discard(&mut self, go: bool, gpu: Option<&egui_wgpu::RenderState>) {
        if let Some(q) = self.discard.take() {
            if go {
                self.apply_now(*q.then, gpu);
            }
        }
    }

    /// [`Action::OpenEnvironmentText`]: a new run's environment, with the outcome said.
    fn load_environment_text(&mut self, name: &str, text: &str) {
        self.message = Some(match self.use_environment_text(name, text) {
            Ok(()) => format!("{name}: loaded; Start evolves in it"),
            Err(e) => e.to_string(),
        });
    }

    /// [`Action::OpenRunText`]: a run's file browsed read-only, with the outcome said.
    fn browse_run_text(&mut self, name: &str, text: &str) {
        self.message = Some(match self.open_run_text(name, text) {
            Ok(()) => format!("{name}: opened read-only (Run browser: back to the live run)"),
            Err(e) => e.to_string(),
        });
    }

    /// [`Action::OpenRun`]: a run folder browsed, with the outcome said.
    fn open_run_folder(&mut self, p: &Path) {
        self.message = Some(match self.open_run(p) {
            Ok(()) => format!("opened {}", p.display()),
            Err(e) => e.to_string(),
        });
    }

    /// [`Action::FollowLive`]: the live run's latest best shown as it comes, or not.
    fn follow_live(&mut self, on: bool) {
        self.live.follow_live = on;
        if on {
            self.shown = self.live.latest_best.as_deref().map(Shown::of_best);
        }
    }

    /// [`Action::SaveDesign`], with the outcome said.
    fn save_design_to(&mut self, p: &Path) {
        self.message = Some(match self.save_design(p) {
            Ok(saved) => saved.describe("the design"),
            Err(e) => e.to_string(),
        });
    }

    /// [`Action::LoadDesign`], with the outcome said.
    fn load_design_from(&mut self, p: &Path) {
        self.message = Some(match self.load_design(p) {
            Ok(true) => format!("loaded the design from {}", p.display()),
            Ok(false) => "choose the design file to load".to_string(),
            Err(e) => e.to_string(),
        });
    }

    /// [`Action::CloseLesson`]: the lesson closed, and the status line that named it
    /// cleared.
    fn close_lesson(&mut self) {
        // The status line named the lesson: it is over.
        if let Some(l) = self.lessons.open.take() {
            if self.message.as_deref() == Some(format!("lesson: {}", l.title).as_str()) {
                self.message = None;
            }
        }
    }

    /// [`Action::SavePng`]: the shown design's figure written to `p` (with a GPU only),
    /// with the outcome said.
    fn save_png(&mut self, p: &Path, gpu: Option<&egui_wgpu::RenderState>) {
        if let Some(g) = gpu {
            self.message = Some(match self.export_png(g, p) {
                Ok(()) => format!("saved {}", p.display()),
                Err(e) => e.to_string(),
            });
        }
    }

    /// [`Action::EditWorld`]: the world editor opened on the world on show, or closed.
    fn edit_world(&mut self, open: bool) {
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

    /// [`Action::LoadHistory`]: the History window starts reading the run's history.
    fn load_history(&mut self) {
        match self.history_source() {
            Ok(src) => {
                let g = self.shown.as_ref().and_then(|s| s.generation);
                let wake = self.waker();
                self.history.load(src, g, wake);
                self.message = Some("reading the run's history...".into());
            }
            Err(e) => self.message = Some(e),
        }
    }

    /// [`Action::ExportHistory`]: the history's pictures exported in the background.
    fn export_history(&mut self, gpu: Option<&egui_wgpu::RenderState>) {
        let gpu = Self::job_gpu(gpu);
        let world = self.config_on_show().world();
        let wake = self.waker();
        self.message = Some(match self.history.export(gpu, world, self.dark, wake) {
            Ok(dir) => format!("exporting the history's pictures into {}...", dir.display()),
            Err(e) => e,
        });
    }

    /// Shows this individual of the loaded history in the design lab.
    fn show_individual(&mut self, who: crate::ga::Individual) {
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

    /// Plays the line of descent (from the start, or on from the step on show when it is
    /// not the last) or stops it.
    fn play_descent(&mut self, on: bool) {
        self.history.playing = on.then(|| {
            let n = self
                .history
                .loaded
                .as_ref()
                .map_or(0, |l| l.lineage.key_steps.len());
            let from = if self.history.step + 1 >= n {
                0
            } else {
                self.history.step
            };
            (clock::Instant::now(), from)
        });
        if on {
            let k = self.history.playing.map_or(0, |p| p.1);
            self.show_ancestor(k);
        }
    }

    /// Where the History window reads the run's history from: the browsed run's folder,
    /// the desktop live run's folder, or the page's live run's files; why not, in words.
    pub(super) fn history_source(
        &self,
    ) -> std::result::Result<crate::app::history::HistorySource, String> {
        use crate::app::history::HistorySource;
        self.find_history(
            |d| HistorySource::Dir(d.to_path_buf()),
            |f| HistorySource::Files(Box::new(f.clone())),
        )
    }

    /// Whether [`Studio::history_source`] would find the run's history, without copying
    /// the page's run files (asked every frame: the History window's Load button).
    pub(super) fn can_load_history(&self) -> bool {
        self.find_history(|_| (), |_| ()).is_ok()
    }

    /// [`Studio::history_source`]'s search: `dir` of the folder or `files` of the page's
    /// run files where the history is, or why there is none.
    fn find_history<T>(
        &self,
        dir: impl FnOnce(&Path) -> T,
        files: impl FnOnce(&crate::experiment::run::RunFiles) -> T,
    ) -> std::result::Result<T, String> {
        if let Some(b) = self.browsing() {
            if b.from_file {
                return Err(
                    "History: a run opened from a lone file has no history; open its folder".into(),
                );
            }
            return Ok(dir(&b.dir));
        }
        if let Some(found) = self.live.worker.as_ref().and_then(|w| w.with_files(files)) {
            return Ok(found);
        }
        match (
            &self.live.run_dir,
            self.live.summaries.is_empty() && self.live.prior_rows.is_empty(),
        ) {
            (Some(d), false) => Ok(dir(d)),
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
