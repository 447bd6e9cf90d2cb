//! Keyboard shortcuts: one table ([`SHORTCUTS`]) that both the key handling and the
//! shortcuts window (`?`) read, so the list shown is the list that works.

use egui::{Context, Key, Modifiers};

use super::action::Action;

/// What a shortcut does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shortcut {
    /// Play or hold the replay.
    PlayPause,
    /// Replay one step back.
    StepBack,
    /// Replay one step forward.
    StepForward,
    /// Replay from the first step.
    First,
    /// Replay at the last step (the whole path).
    Last,
    /// Presenter mode on or off.
    Presenter,
    /// Open or close the shortcuts window.
    Help,
    /// Close the shortcuts window, or leave presenter mode.
    Escape,
}

/// Every shortcut: the key as the window names it, the key, and what it does. `Ctrl +`,
/// `Ctrl -` and `Ctrl 0` (UI zoom) are egui's own and listed by [`ui_text`] beside these.
pub const SHORTCUTS: [(&str, Key, Shortcut, &str); 8] = [
    (
        "Space",
        Key::Space,
        Shortcut::PlayPause,
        "play / hold the replay",
    ),
    (
        "Left",
        Key::ArrowLeft,
        Shortcut::StepBack,
        "replay one step back",
    ),
    (
        "Right",
        Key::ArrowRight,
        Shortcut::StepForward,
        "replay one step forward",
    ),
    (
        "Home",
        Key::Home,
        Shortcut::First,
        "replay from the first step",
    ),
    (
        "End",
        Key::End,
        Shortcut::Last,
        "jump to the last step (the whole path)",
    ),
    (
        "F5",
        Key::F5,
        Shortcut::Presenter,
        "presenter mode on / off",
    ),
    (
        "?",
        Key::Questionmark,
        Shortcut::Help,
        "this list of shortcuts",
    ),
    (
        "Esc",
        Key::Escape,
        Shortcut::Escape,
        "close this list, or leave presenter mode",
    ),
];

/// egui's own shortcuts, listed in the window beside [`SHORTCUTS`].
pub const EGUI_SHORTCUTS: [(&str, &str); 3] = [
    ("Ctrl +", "larger UI (zoom in)"),
    ("Ctrl -", "smaller UI (zoom out)"),
    ("Ctrl 0", "UI zoom back to 100%"),
];

/// The actions of the shortcuts pressed this frame. Keys typed into a text field are the
/// field's: nothing here fires while a text field has the focus.
pub fn read(ctx: &Context, presenter: bool, help_open: bool) -> Vec<Action> {
    if ctx.text_edit_focused() {
        return Vec::new();
    }
    let mut out = Vec::new();
    // Read before the panels are laid out, so a focused button does not also take Space.
    ctx.input_mut(|i| {
        for (_, key, what, _) in SHORTCUTS {
            // Extra Shift and Alt are ignored (`?` is Shift + / on most layouts); Ctrl is not.
            if !i.consume_key(Modifiers::NONE, key) {
                continue;
            }
            out.push(match what {
                Shortcut::PlayPause => Action::ReplayPlayPause,
                Shortcut::StepBack => Action::ReplayStep(-1),
                Shortcut::StepForward => Action::ReplayStep(1),
                Shortcut::First => Action::ReplaySeek(false),
                Shortcut::Last => Action::ReplaySeek(true),
                Shortcut::Presenter => Action::SetPresenter(!presenter),
                Shortcut::Help => Action::ShowShortcuts(!help_open),
                Shortcut::Escape if help_open => Action::ShowShortcuts(false),
                Shortcut::Escape if presenter => Action::SetPresenter(false),
                Shortcut::Escape => continue,
            });
        }
    });
    out
}

/// The lines of the shortcuts window: (key, what it does).
pub fn ui_text() -> Vec<(&'static str, &'static str)> {
    SHORTCUTS
        .iter()
        .map(|(k, _, _, what)| (*k, *what))
        .chain(EGUI_SHORTCUTS)
        .collect()
}
