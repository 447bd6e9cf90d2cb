//! What a panel asks for. Panels draw from state they are handed and push [`Action`]s;
//! [`crate::app::Studio`] applies them after the frame's layout, so no panel reaches into
//! another's state and every change of mode, run or world goes through one place
//! (`Studio::apply`).

use std::path::PathBuf;

use super::worker::{Command, Pace};

/// A change requested by a panel, applied at the end of the frame.
#[must_use = "an Action does nothing until it is pushed to the frame's queue"]
#[derive(Clone, Debug)]
pub enum Action {
    /// Send a command to the evolution worker (Start and Step apply edited settings first).
    Command(Command),
    /// Set the evolution's pace.
    SetPace(Pace),
    /// Drop the live run and prepare a new one with the same settings.
    Reset,
    /// Apply the Experiment panel's edited settings: a new run.
    ApplySettings,
    /// Open a run folder read-only in the run browser.
    OpenRun(PathBuf),
    /// Make the browsed run the live run and evolve it on (to this many generations, or
    /// to its own count).
    ContinueBrowsed(Option<u32>),
    /// Leave the browsed run and show the live one.
    BackToLive,
    /// Show generation `g`'s best design (of the live or the browsed run).
    ShowGeneration(u32),
    /// Whether the view follows each new generation's best.
    FollowLive(bool),
    /// Whether the population cloud is drawn (and recorded by the worker).
    ShowPopulation(bool),
    /// Select a sensor slot in the genome inspector (highlighted in the view).
    SelectSlot(Option<usize>),
    /// Switch between the dark and the light theme.
    ToggleTheme,
    /// Save the shown design as a PNG figure.
    SavePng(PathBuf),
}
