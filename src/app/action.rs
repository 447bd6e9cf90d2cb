//! What a panel asks for. Panels draw from state they are handed and push [`Action`]s;
//! [`crate::app::Studio`] applies them after the frame's layout, so no panel reaches into
//! another's state and every change of mode, run or world goes through one place
//! (`Studio::apply`). Actions that change one sub-state only are that sub-state's own
//! enum ([`ReplayAction`], [`EditorAction`], [`LabAction`], [`HistoryAction`],
//! [`BenchAction`]), which the
//! studio hands to it (`replay.apply(a)`, `editor.apply(a)`, ...); the rest change what the
//! sub-states share (the run, the world, the source, the design on show).

use std::path::PathBuf;

pub use super::editor::EditorAction;
pub use super::history::HistoryAction;
pub use super::lab::LabAction;
pub use super::replay::ReplayAction;
use super::replay::Shown;
use super::settings::Settings;
use super::view::ViewCamera;
pub use super::workbench::BenchAction;
use super::worker::{Command, Pace};
use crate::ga::Chromosome;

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
    /// Open (true: on the world on show) or close the world editor.
    EditWorld(bool),
    /// The world editor's draft changed: show it.
    WorldEdited,
    /// Save the world editor's draft as an environment file.
    SaveWorld(PathBuf),
    /// Save the world editor's draft, then close the editor if the save succeeded.
    SaveWorldAndClose(PathBuf),
    /// Save the world editor's draft and start a new run in it.
    RunInEditedWorld,
    /// Open (true) or close the design lab: the view shows the lab's design while open.
    OpenLab(bool),
    /// A new run with the applied settings whose generation 0 holds this design at
    /// index 0 (`ga.initial_design`), started at once.
    EvolveFromDesign(Chromosome),
    /// Save the lab's design: a `.json` path as `best.json`, else the 212 bits.
    SaveDesign(PathBuf),
    /// Load the lab's design from a chromosome file, `best.json` or a design file.
    LoadDesign(PathBuf),
    /// Open a lesson (a shipped name or a lesson file): its world, its design, its text.
    OpenLesson(String),
    /// Use an environment file's text (read by the page's file picker) for a new run.
    OpenEnvironmentText {
        /// The file's name (labels the world and messages).
        name: String,
        /// Its contents.
        text: String,
    },
    /// Browse a run's `generations.csv` or `best.json` from its text (the page's picker).
    OpenRunText {
        /// The file's name (`.json` is read as best.json).
        name: String,
        /// Its contents.
        text: String,
    },
    /// The answer to the question asked before the live run would be left behind: go on
    /// with what was asked (true), or keep the run (false).
    AnswerDiscard(bool),
    /// Close the lesson's text (the world and the design stay on show).
    CloseLesson,
    /// Presenter mode on or off: large text, slow-motion replay, the side panels hidden.
    SetPresenter(bool),
    /// Open or close the keyboard shortcuts window.
    ShowShortcuts(bool),
    /// Change the replay (play, hold, step, seek).
    Replay(ReplayAction),
    /// Change the world editor from outside its panel (the colony view's pointer); the
    /// world on show follows its draft.
    Editor(EditorAction),
    /// Change the design lab from outside its panel.
    Lab(LabAction),
    /// Change the History window from outside it.
    History(HistoryAction),
    /// Change the workbench from outside its panels.
    Bench(BenchAction),
    /// Set the Experiment panel's settings, as if typed there (Apply or Start runs them).
    EditSettings(Box<Settings>),
    /// Set the run browser's "continue to N generations" field.
    SetExtendTo(u32),
    /// Use the dark (true) or the light theme, without remembering it as the user's choice
    /// (a launch argument; [`Action::ToggleTheme`] is the user's).
    SetDark(bool),
    /// Set the colony view's pan and zoom.
    SetCamera(ViewCamera),
    /// Show this design (one made by a tool or a test) until another replaces it; the
    /// replay keeps its trial and step.
    ShowDesign(Box<Shown>),
    /// Set the status bar's message (None clears it).
    SetMessage(Option<String>),
    /// Export the Export animation panel's animation (on a background thread).
    ExportAnimation,
    /// Compare the shown design (on a background thread).
    Compare(super::workbench::CompareMode),
    /// Trace how generation `g` of the shown run was bred (on a background thread).
    TraceGeneration(u32),
    /// Read the run's history (the live or browsed run's) and the lineage of the shown
    /// generation's best, on a background thread.
    LoadHistory,
    /// The lineage of generation `g`'s best, in the history loaded.
    HistoryLineage(u32),
    /// Show key step `k` of the lineage on show: that ancestor in the design lab (fresh
    /// trials and its fitness).
    ShowAncestor(usize),
    /// Show this individual of the loaded history in the design lab (an ancestor's other
    /// parent).
    ShowIndividual(crate::ga::Individual),
    /// Play the line of descent (true) or stop it.
    PlayDescent(bool),
    /// Export the History window's pictures (the lineage, the morphology, the descent as a
    /// GIF) into its folder, on a background thread.
    ExportHistory,
    /// Offer the live run's file `generations.csv` or `best.json` (before the run ends:
    /// the best so far) as a download (the page's Files window).
    DownloadRunFile(String),
    /// Draw the shown design's figure (1024 px, as Save PNG) and offer it as `view.png`
    /// (the page's Files window; the page draws it without waiting for its GPU).
    DownloadViewPng,
    /// Ask the file picker for a file (the page's Files window); the picked file's text
    /// comes back as [`Action::OpenEnvironmentText`], [`Action::OpenRunText`] or the lab's
    /// loaded design.
    PickFile(super::files::Pick),
}
