//! Lessons and presenter mode: a lesson's world, design and text; slow replay and large
//! text.

use super::*;

impl Studio {
    /// Opens a lesson (a shipped name or a lesson file): its world becomes the planned
    /// run's environment (a new live run, with the lesson's noise profile if it names one;
    /// the world is set by `refresh_world`, as always), its design is shown on fresh trials
    /// in that world, and its text in the lesson panel. Nothing changes if it cannot be
    /// opened.
    pub fn open_lesson(&mut self, arg: &str) -> Result<()> {
        let lesson = crate::experiment::lessons::lesson(arg)?;
        let mut settings = Settings::of(&self.plan.base, &lesson.env);
        if let Some(p) = &lesson.profile {
            settings.profile = p.clone();
        }
        let (cfg, _) = settings.resolve(&self.plan.base)?;
        let profile = cfg.noise_profile(&cfg.profile)?.clone();
        self.browsed = None;
        self.plan.settings = settings;
        if !self.apply_settings() {
            return Err(Error::input(self.message.clone().unwrap_or_default()));
        }
        let design = lesson.design.decode();
        let trials = record_fresh(
            &self.world,
            &self.env,
            &design,
            &TrialOptions::training(&profile),
            cfg.evaluation.seed,
            cfg.trial.trials.max(1),
        );
        self.shown = Some(Shown::new(
            format!("lesson design ({}, fresh trials)", lesson.design_file),
            None,
            lesson.design,
            None,
            Arc::new(trials),
        ));
        self.replay = Replay {
            trial: lesson.trial,
            ..Replay::default()
        };
        if self.lessons.presenter {
            self.replay.speed = PRESENTER_REPLAY_SPEED;
        }
        // A slot picked in the last design says nothing about this one (it may be off).
        self.selected_slot = None;
        self.message = Some(format!("lesson: {}", lesson.title));
        self.lessons.open = Some(lesson);
        Ok(())
    }

    /// Presenter mode on or off: slow-motion replay while on (the speed before is given
    /// back after), large text and the side panels hidden (in [`Studio::ui`]).
    pub fn set_presenter(&mut self, on: bool) {
        if on == self.lessons.presenter {
            return;
        }
        self.lessons.presenter = on;
        if on {
            self.lessons.saved_speed = Some(self.replay.speed);
            self.replay.speed = PRESENTER_REPLAY_SPEED;
        } else if let Some(v) = self.lessons.saved_speed.take() {
            self.replay.speed = v;
        }
    }
}
