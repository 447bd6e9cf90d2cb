//! The shown design and the replay of its trials.

use std::sync::Arc;

use super::worker::BestDesign;
use crate::ga::Chromosome;
use crate::sim::trial::Frame;
use crate::sim::{Design, Trajectory};

/// The design shown in the colony view, with the trials it is replayed from.
#[derive(Clone, Debug)]
pub struct Shown {
    /// What it is ("generation 12 best", "best.txt", ...).
    pub label: String,
    /// Generation it comes from, if any.
    pub generation: Option<u32>,
    /// Its chromosome.
    pub chromosome: Chromosome,
    /// Decoded.
    pub design: Design,
    /// Its fitness, if known.
    pub fitness: Option<f64>,
    /// Recorded trials.
    pub trials: Arc<Vec<Trajectory>>,
}

impl Shown {
    /// The one way the studio builds a shown design: `chromosome` decoded, with its trials.
    pub fn new(
        label: String,
        generation: Option<u32>,
        chromosome: Chromosome,
        fitness: Option<f64>,
        trials: Arc<Vec<Trajectory>>,
    ) -> Self {
        Self {
            label,
            generation,
            design: chromosome.decode(),
            chromosome,
            fitness,
            trials,
        }
    }

    /// A generation's best as the worker reported it.
    pub fn of_best(b: &BestDesign) -> Self {
        Self::new(
            format!("generation {} best (#{})", b.generation, b.individual),
            Some(b.generation),
            b.chromosome,
            Some(b.fitness),
            Arc::new(b.trials.clone()),
        )
    }
}

/// A change of the replay (its controls, the keyboard shortcuts, a test):
/// [`Replay::apply`] does it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplayAction {
    /// Play or hold (nothing while no design is shown).
    PlayPause,
    /// Play (true) or hold (false) where it is.
    SetPlaying(bool),
    /// Step by this many steps (and hold).
    Step(i32),
    /// Hold at the first step (false) or the last (true: the whole path drawn).
    Seek(bool),
    /// Go to this step (fractional while playing), playing or not as it was.
    SetFrame(f32),
}

/// Replay of the shown design's trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Replay {
    /// Which trial.
    pub trial: usize,
    /// Current frame (fractional while playing).
    pub frame: f32,
    /// Playing.
    pub playing: bool,
    /// Steps per second.
    pub speed: f32,
    /// Loop at the end.
    pub looping: bool,
}

impl Default for Replay {
    fn default() -> Self {
        Self {
            trial: 0,
            frame: 0.0,
            playing: true,
            speed: 30.0,
            looping: true,
        }
    }
}

impl Replay {
    /// Does `a` on the replay of `shown`.
    pub fn apply(&mut self, a: ReplayAction, shown: Option<&Shown>) {
        match a {
            ReplayAction::PlayPause => {
                if shown.is_some() {
                    self.playing = !self.playing;
                }
            }
            ReplayAction::SetPlaying(on) => self.playing = on,
            ReplayAction::Step(n) => self.step_by(shown, n),
            ReplayAction::Seek(false) => self.hold_at_start(),
            ReplayAction::Seek(true) => self.hold_at_end(shown),
            ReplayAction::SetFrame(f) => self.frame = f,
        }
    }

    /// The frame of `shown` at the replay's trial and step.
    pub fn frame_of<'a>(&self, shown: Option<&'a Shown>) -> Option<&'a Frame> {
        let t = shown?.trials.get(self.trial)?;
        t.frames
            .get((self.frame as usize).min(t.frames.len().saturating_sub(1)))
    }

    /// Advances a playing replay by `dt` seconds; true if it is playing.
    pub fn advance(&mut self, shown: Option<&Shown>, dt: f32) -> bool {
        let Some(t) = shown.and_then(|s| s.trials.get(self.trial)) else {
            return false;
        };
        if !self.playing {
            return false;
        }
        let last = t.frames.len().saturating_sub(1) as f32;
        self.frame += dt.min(0.25) * self.speed;
        if self.frame > last {
            if self.looping {
                self.frame = 0.0;
            } else {
                self.frame = last;
                self.playing = false;
            }
        }
        true
    }

    /// Holds the replay `n` steps from its current step (clamped to the trial).
    pub fn step_by(&mut self, shown: Option<&Shown>, n: i32) {
        let Some(t) = shown.and_then(|s| s.trials.get(self.trial)) else {
            return;
        };
        self.playing = false;
        let last = t.frames.len().saturating_sub(1) as f32;
        self.frame = (self.frame.floor() + n as f32).clamp(0.0, last);
    }

    /// Holds the replay at the first step of its trial.
    pub fn hold_at_start(&mut self) {
        self.playing = false;
        self.frame = 0.0;
    }

    /// Holds the replay at the last step of its trial (the whole path drawn).
    pub fn hold_at_end(&mut self, shown: Option<&Shown>) {
        self.playing = false;
        if let Some(t) = shown.and_then(|s| s.trials.get(self.trial)) {
            self.frame = t.frames.len().saturating_sub(1) as f32;
        }
    }
}
