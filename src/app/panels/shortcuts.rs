//! The keyboard shortcuts window (`?`): the table the key handling reads
//! ([`crate::app::shortcuts::SHORTCUTS`]).

use egui::Context;

use crate::app::action::Action;
use crate::app::shortcuts::ui_text;

/// Draws the shortcuts window while it is open.
pub fn ui(ctx: &Context, open: bool, out: &mut Vec<Action>) {
    let mut still_open = open;
    egui::Window::new("Keyboard shortcuts")
        .open(&mut still_open)
        .collapsible(false)
        .resizable(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts-grid")
                .num_columns(2)
                .striped(true)
                .show(ui, |ui| {
                    for (key, what) in ui_text() {
                        ui.strong(key);
                        ui.label(what);
                        ui.end_row();
                    }
                });
            ui.add_space(4.0);
            ui.weak("Keys typed into a text field stay in the field.");
        });
    if open && !still_open {
        out.push(Action::ShowShortcuts(false));
    }
}
