//! The world editor panel, and the editor's handling of the colony view's pointer: while
//! the editor is open, a drag that starts on a block, a light or the start area moves it
//! (in world units, with the view's camera) instead of panning.

use egui::{Key, KeyboardShortcut, Modifiers, Ui};
use glam::DVec2;

use super::super::action::Action;
use super::super::editor::{AfterSave, Editor, EditorAction, Item, Question};
use crate::app::view;
use crate::render::scene::Camera;
use crate::render::theme;

/// Slack around each item when picking it with the pointer, in screen points.
const PICK_SLACK_POINTS: f32 = 6.0;

/// Undo (Ctrl+Z, Cmd+Z on a Mac).
pub const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
/// Redo (Ctrl+Shift+Z).
pub const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);

fn item_text(item: Item, ed: &Editor) -> String {
    let at = ed
        .draft
        .pos(item)
        .map_or(String::new(), |p| format!(" at ({:.1}, {:.1})", p.x, p.y));
    let what = match item {
        Item::Block(i) => format!("block {i}"),
        Item::Goal => "UV light (the goal)".into(),
        Item::IrLight => "IR light".into(),
        Item::Start => "start area".into(),
    };
    format!("{what}{at}")
}

/// The panel: open or close the editor; add, delete, undo, redo; the check's message; save
/// and start a run in the edited world.
pub fn ui(ui: &mut Ui, ed: &mut Editor, dark: bool, out: &mut Vec<Action>) {
    if !ed.active {
        ui.label("Drag blocks, the lights and the start area of the world on show.");
        if ui
            .button("Edit this world")
            .on_hover_text(
                "Open the world on show in the editor (the view then shows the edited world)",
            )
            .clicked()
        {
            out.push(Action::EditWorld(true));
        }
        return;
    }
    let mut changed = false;
    // Shortcuts only while no text field has the keyboard (a field keeps its own undo).
    if ui.memory(|m| m.focused().is_none()) {
        let (redo, undo, delete) = ui.input_mut(|i| {
            (
                i.consume_shortcut(&REDO),
                i.consume_shortcut(&UNDO),
                i.consume_key(Modifiers::NONE, Key::Delete),
            )
        });
        changed |= redo && ed.redo();
        changed |= undo && ed.undo();
        changed |= delete && ed.delete_selected();
    }
    changed |= edit_row_ui(ui, ed);
    ui.label(match ed.selected {
        Some(item) => format!("selected: {}", item_text(item, ed)),
        None => "click or drag a block, a light or the start area".into(),
    });
    match ed.check() {
        Ok(()) => {
            ui.label("valid: the start area and the goal stay clear in every trial");
        }
        Err(m) => {
            ui.colored_label(
                view::color32_of(theme::invalid(dark)),
                format!("invalid: {m}"),
            );
        }
    }
    difficulty_ui(ui, ed);
    ui.horizontal(|ui| {
        ui.label("name");
        let old = ed.draft.name.clone();
        if ui
            .add(egui::TextEdit::singleline(&mut ed.draft.name).desired_width(140.0))
            .on_hover_text("The environment's name (it names the run folder)")
            .changed()
        {
            ed.renamed(&old);
        }
    });
    ui.horizontal(|ui| {
        ui.label("save as");
        ui.add(egui::TextEdit::singleline(&mut ed.path).desired_width(160.0))
            .on_hover_text(
                "An environment .toml file: `hexevo envs show FILE` and every --env read it",
            );
    });
    let valid = ed.check().is_ok();
    match ed.question.clone() {
        Some(q) => question_ui(ui, ed, &q, valid, out),
        None => save_buttons_ui(ui, ed, valid, out),
    }
    if let Some(m) = &ed.message {
        ui.label(m.as_str());
    }
    if changed {
        out.push(Action::WorldEdited);
    }
}

/// Saves the draft to the save field, then does `after`; a file this session did not open
/// or write is only overwritten once the panel has asked.
fn save(ed: &mut Editor, after: AfterSave, out: &mut Vec<Action>) {
    let p = match ed.save_path() {
        Ok(p) => p,
        Err(m) => {
            ed.message = Some(m);
            return;
        }
    };
    if ed.needs_overwrite_ok(&p) {
        ed.question = Some(Question::Overwrite(p, after));
    } else {
        save_now(ed, p, after, out);
    }
}

fn save_now(ed: &mut Editor, p: std::path::PathBuf, after: AfterSave, out: &mut Vec<Action>) {
    ed.question = None;
    out.push(match after {
        AfterSave::Stay => Action::SaveWorld(p),
        AfterSave::Close => Action::SaveWorldAndClose(p),
        AfterSave::Run => Action::RunInEditedWorld,
    });
}

/// The question the editor is asking, with its answers in place of the save buttons.
fn question_ui(ui: &mut Ui, ed: &mut Editor, q: &Question, valid: bool, out: &mut Vec<Action>) {
    match q {
        Question::UnsavedOnClose => {
            ui.label(format!(
                "The edits to {} are not saved. Save them to {} before closing?",
                ed.draft.name,
                ed.path.trim()
            ));
            ui.horizontal_wrapped(|ui| {
                if ui
                    .add_enabled(valid, egui::Button::new("Save and close"))
                    .on_hover_text("Save the edits to the save field's file, then close the editor")
                    .on_disabled_hover_text(
                        "Fix what the message names first, or discard the edits",
                    )
                    .clicked()
                {
                    save(ed, AfterSave::Close, out);
                }
                if ui
                    .button("Discard edits")
                    .on_hover_text("Close the editor and drop the edits")
                    .clicked()
                {
                    out.push(Action::EditWorld(false));
                }
                if ui
                    .button("Keep editing")
                    .on_hover_text("Go back to the editor, nothing lost")
                    .clicked()
                {
                    ed.question = None;
                }
            });
        }
        Question::Overwrite(p, after) => {
            ui.label(format!(
                "{} already exists and this editor did not write it. Overwrite it?",
                p.display()
            ));
            ui.horizontal_wrapped(|ui| {
                if ui
                    .button("Overwrite")
                    .on_hover_text("Replace the file with the edited world")
                    .clicked()
                {
                    save_now(ed, p.clone(), *after, out);
                }
                if ui
                    .button("Cancel")
                    .on_hover_text("Write nothing; change the save field to keep the file")
                    .clicked()
                {
                    ed.question = None;
                }
            });
        }
    }
}

/// The row of edits: add a block, delete the selected one, undo, redo. Returns whether
/// the draft changed.
fn edit_row_ui(ui: &mut Ui, ed: &mut Editor) -> bool {
    let mut changed = false;
    ui.horizontal_wrapped(|ui| {
        let n = ed.draft.blocks.len();
        if ui
            .button("Add block")
            .on_hover_text("Add a block at the free place nearest the centre (at most 64)")
            .clicked()
        {
            match ed.add_block() {
                Ok(_) => {
                    ed.message = None;
                    changed = true;
                }
                Err(m) => ed.message = Some(m),
            }
        }
        let block_selected = matches!(ed.selected, Some(Item::Block(_)));
        if ui
            .add_enabled(block_selected, egui::Button::new("Delete block"))
            .on_hover_text("Delete the selected block (Delete)")
            .clicked()
        {
            changed |= ed.delete_selected();
        }
        if ui
            .add_enabled(ed.can_undo(), egui::Button::new("Undo"))
            .on_hover_text("Undo the last edit (Ctrl+Z)")
            .clicked()
        {
            changed |= ed.undo();
        }
        if ui
            .add_enabled(ed.can_redo(), egui::Button::new("Redo"))
            .on_hover_text("Redo the undone edit (Ctrl+Shift+Z)")
            .clicked()
        {
            changed |= ed.redo();
        }
        ui.label(format!("{n} of 64 blocks"));
    });
    changed
}

/// Save, "Start a run in it" and Done (Done asks first when there are unsaved edits).
fn save_buttons_ui(ui: &mut Ui, ed: &mut Editor, valid: bool, out: &mut Vec<Action>) {
    ui.horizontal_wrapped(|ui| {
        if ui
            .add_enabled(valid, egui::Button::new("Save"))
            .on_hover_text("Write the edited world as an environment file")
            .on_disabled_hover_text("Fix what the message names first")
            .clicked()
        {
            save(ed, AfterSave::Stay, out);
        }
        if ui
            .add_enabled(valid, egui::Button::new("Start a run in it"))
            .on_hover_text(
                "Save it, then evolve a new run in it with the Experiment panel's settings",
            )
            .on_disabled_hover_text("Fix what the message names first")
            .clicked()
        {
            save(ed, AfterSave::Run, out);
        }
        if ui
            .button("Done")
            .on_hover_text(
                "Close the editor and show the run's world again (asks first if there are unsaved edits)",
            )
            .clicked()
        {
            if ed.unsaved() {
                ed.question = Some(Question::UnsavedOnClose);
            } else {
                out.push(Action::EditWorld(false));
            }
        }
    });
}

/// The draft's difficulty, as `hexevo envs difficulty` words it (nominal blocks).
fn difficulty_ui(ui: &mut Ui, ed: &mut Editor) {
    let lines = ed.difficulty().nominal_lines();
    let current = ed.difficulty_is_current();
    for (k, v) in lines {
        ui.label(format!("{k}: {v}"))
            .on_hover_text("From the start area's centre to the goal circle, for the robot's footprint disc (`hexevo envs difficulty FILE` also gives the spread over jittered blocks)");
    }
    if !current {
        ui.label("(difficulty: updated when the drag ends)");
    }
}

/// The editor's part of the colony view's pointer handling, in world units with the
/// view's camera `cam` over `rect`: a press on an item selects and grabs it, a drag moves
/// it, the release ends it (one undo step); a click selects. The editor is read here and
/// changed by the [`EditorAction`]s pushed (applied after the frame's layout). Returns
/// whether the pointer is dragging an item (the view then does not pan).
pub fn view_input(
    ui: &Ui,
    resp: &egui::Response,
    rect: egui::Rect,
    cam: &Camera,
    ed: &Editor,
    out: &mut Vec<Action>,
) -> bool {
    let to_world = |p: egui::Pos2| {
        let q = view::to_scene(cam, rect, p);
        DVec2::new(q.x as f64, q.y as f64)
    };
    let tol = {
        let a = to_world(rect.center());
        let b = to_world(rect.center() + egui::vec2(PICK_SLACK_POINTS, 0.0));
        (b - a).length()
    };
    let mut grabbing = ed.dragging();
    if resp.drag_started() {
        if let Some(o) = ui.input(|i| i.pointer.press_origin()) {
            out.push(Action::Editor(EditorAction::Press(to_world(o), tol)));
            grabbing = ed.grabs(to_world(o), tol);
        }
    } else if resp.clicked() {
        if let Some(p) = resp.interact_pointer_pos() {
            out.push(Action::Editor(EditorAction::SelectAt(to_world(p), tol)));
        }
    }
    if grabbing {
        if let Some(p) = resp.interact_pointer_pos() {
            out.push(Action::Editor(EditorAction::DragTo(to_world(p))));
        }
        if resp.drag_stopped() || !resp.dragged() {
            out.push(Action::Editor(EditorAction::Release));
        }
    }
    grabbing
}
