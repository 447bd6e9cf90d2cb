//! The design lab's side of the studio (its worker, opening it, evolving from its design)
//! and where the studio's saves and loads go ([`Files`]).

use super::*;

impl Studio {
    /// Asks the lab's worker for the lab design's fresh trials if the design or the world
    /// on show changed (after the frame's actions; never computed here).
    pub(super) fn sync_lab(&mut self, ctx: &egui::Context) {
        if !self.lab.open {
            return;
        }
        let cfg = match (self.source, &self.browsed) {
            (Source::Browse, Some(b)) => &b.inputs.config,
            _ => &self.live.config,
        };
        let c = ctx.clone();
        self.lab.sync(cfg, &self.env, move || c.request_repaint());
    }

    /// Shows the lab worker's newest result while the lab is open.
    pub(super) fn poll_lab(&mut self) {
        let Some(r) = self.lab.poll() else { return };
        if self.lab.open {
            let keep = self.replay.trial;
            self.shown = Some(Lab::shown_of(&r));
            self.replay.trial = keep.min(r.trials.len().saturating_sub(1));
        }
    }

    /// Opens or closes the design lab: while open the view shows the lab's design; closed,
    /// what it showed before (or the live run's latest best, when following it).
    pub fn open_lab(&mut self, open: bool) {
        if open == self.lab.open {
            return;
        }
        self.lab.open = open;
        if open {
            self.lab.outside = self.shown.clone();
            // It opens on the design on show (a blank all-off design helped no one), but
            // keeps its own edits while the design on show is the one it took last.
            if let Some(s) = &self.shown {
                self.lab.take(s.chromosome);
            }
            if let (true, Some(r)) = (self.lab.is_current(), &self.lab.result) {
                self.shown = Some(Lab::shown_of(r));
            }
        } else {
            let outside = self.lab.outside.take();
            self.shown = match (&self.live.latest_best, self.source) {
                (Some(b), Source::Live) if self.live.follow_live => Some(Shown::of_best(b)),
                _ => outside,
            };
        }
        self.replay = Replay::default();
    }

    /// A new run from the applied settings whose generation 0 holds `c` at index 0, started
    /// at once (the lab closes so the view follows the run).
    pub fn evolve_from_design(&mut self, c: Chromosome) {
        self.open_lab(false);
        self.browsed = None;
        // The Experiment panel's edits first, so the run is what the panel shows.
        if self.plan.edited() && !self.apply_settings() {
            return;
        }
        self.plan.initial_design = Some(c);
        self.reset();
        self.command(Command::Start);
        self.message = Some(format!(
            "evolving from the lab's design (generation 0, individual 0) into {}",
            self.plan.out.display()
        ));
    }

    /// Saves the lab's design: `best.json`'s form for a `.json` path, else the 212 bits;
    /// written to `path`, or in the page downloaded under its file name ([`Files`]).
    pub fn save_design(&mut self, path: &Path) -> Result<Saved> {
        let c = self.lab.chromosome;
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let text = if json {
            design_json(&c, self.config_on_show(), None)
        } else {
            format!("{c}\n")
        };
        self.files.save(path, text.as_bytes())
    }

    /// Loads the lab's design from a chromosome file, `best.json` or a design file at
    /// `path`: `true` once loaded, `false` where the page's file picker was asked for
    /// instead (its file arrives through [`Studio::load_design_text`]).
    pub fn load_design(&mut self, path: &Path) -> Result<bool> {
        match self.files.load(path, Pick::Design)? {
            Some(text) => {
                self.load_design_text(&path.display().to_string(), &text)?;
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Loads the lab's design from `text`, a file's contents (`name` labels it in errors).
    pub fn load_design_text(&mut self, name: &str, text: &str) -> Result<()> {
        self.lab.chromosome = design_from_text(text, name, self.config_on_show())?;
        Ok(())
    }

    /// The studio's file access: where saves go and loads come from ([`Files`]).
    pub fn files_mut(&mut self) -> &mut Files {
        &mut self.files
    }

    /// Makes saves downloads and loads file picks (the page), or disk files (the default).
    pub fn set_file_mode(&mut self, mode: FileMode) {
        self.files = Files::new(mode);
    }

    /// How saves and loads reach the user.
    pub fn file_mode(&self) -> FileMode {
        self.files.mode()
    }
}
