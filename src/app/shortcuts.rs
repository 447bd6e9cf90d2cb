//! Keyboard shortcuts: one table ([`SHORTCUTS`]) that both the key handling and the
//! shortcuts window (`?`) read, so the list shown is the list that works.

use egui::{Context, Key, Modifiers};

use super::action::{Action, ReplayAction};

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

/// Every shortcut: the key as the window names it, the key, and what it does. The
/// editor's ([`EDITOR_SHORTCUTS`]) and egui's UI zoom (`Ctrl +`, `Ctrl -`, `Ctrl 0`) are
/// listed by [`ui_text`] beside these.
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
        PRESENTER_KEY,
        Key::P,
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

/// Presenter mode's key, as the menus name it. Not F5, which a browser owns (it reloads the
/// page and the run in it is lost) and which a page cannot always cancel: one key that
/// works the same on the desktop and in the page.
pub const PRESENTER_KEY: &str = "P";

/// egui's own shortcuts, listed in the window beside [`SHORTCUTS`].
pub const EGUI_SHORTCUTS: [(&str, &str); 3] = [
    ("Ctrl +", "larger UI (zoom in)"),
    ("Ctrl -", "smaller UI (zoom out)"),
    ("Ctrl 0", "UI zoom back to 100%"),
];

/// The world editor's shortcuts ([`crate::app::panels::editor::UNDO`] and `REDO`, and
/// Delete), listed in the window beside [`SHORTCUTS`]; they act while the editor is open.
pub const EDITOR_SHORTCUTS: [(&str, &str); 3] = [
    ("Ctrl Z", "undo the last edit of the world (editor)"),
    ("Ctrl Shift Z", "redo the undone edit (editor)"),
    ("Delete", "delete the selected block (editor)"),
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
            // Every press counts: a frame can hold several (fast typing, a slow frame, key
            // repeat), and each one steps the replay once more.
            let n = i.count_and_consume_key(Modifiers::NONE, key);
            if n == 0 {
                continue;
            }
            // A toggle pressed twice in one frame is back where it was.
            let odd = n % 2 == 1;
            let steps = i32::try_from(n).unwrap_or(i32::MAX);
            out.push(match what {
                Shortcut::PlayPause if odd => Action::Replay(ReplayAction::PlayPause),
                Shortcut::StepBack => Action::Replay(ReplayAction::Step(-steps)),
                Shortcut::StepForward => Action::Replay(ReplayAction::Step(steps)),
                Shortcut::First => Action::Replay(ReplayAction::Seek(false)),
                Shortcut::Last => Action::Replay(ReplayAction::Seek(true)),
                Shortcut::Presenter if odd => Action::SetPresenter(!presenter),
                Shortcut::Help if odd => Action::ShowShortcuts(!help_open),
                Shortcut::Escape if help_open => Action::ShowShortcuts(false),
                Shortcut::Escape if presenter => Action::SetPresenter(false),
                Shortcut::PlayPause | Shortcut::Presenter | Shortcut::Help | Shortcut::Escape => {
                    continue
                }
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
        .chain(EDITOR_SHORTCUTS)
        .chain(EGUI_SHORTCUTS)
        .collect()
}
