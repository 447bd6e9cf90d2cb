//! The studio's lesson state: the open lesson, presenter mode and the shortcuts window.
//! Opening a lesson is [`crate::app::Studio::open_lesson`]: its world becomes the planned
//! run's environment (set, like every world, by `Studio::refresh_world`), and its design is
//! shown on fresh trials there.

use crate::experiment::lessons::Lesson;

/// Text size factor of presenter mode (a projector at the back of a classroom).
pub const PRESENTER_FONT_SCALE: f32 = 1.6;

/// Replay speed of presenter mode, steps per second (slow motion: the default is 30).
pub const PRESENTER_REPLAY_SPEED: f32 = 8.0;

/// The lesson on show and how the studio presents it.
#[derive(Clone, Debug, Default)]
pub struct LessonState {
    /// The open lesson, shown in the lesson panel beside the view.
    pub open: Option<Lesson>,
    /// Presenter mode: large text, slow-motion replay, the side panels hidden.
    pub presenter: bool,
    /// The replay speed before presenter mode slowed it (restored when it ends).
    pub saved_speed: Option<f32>,
    /// The text scale last applied to egui's styles (so it is set only when it changes).
    pub applied_font_scale: Option<f32>,
    /// Whether the keyboard shortcuts window is open.
    pub shortcuts_open: bool,
}

impl LessonState {
    /// The text scale the studio should draw with now.
    pub fn font_scale(&self) -> f32 {
        if self.presenter {
            PRESENTER_FONT_SCALE
        } else {
            1.0
        }
    }
}
