//! The keyboard shortcuts window (`?`): the table the key handling reads
//! ([`crate::app::shortcuts::SHORTCUTS`]).

use egui::Context;

use crate::app::action::Action;
use crate::app::shortcuts::ui_text;

/// Draws the shortcuts window while it is open.
pub fn ui(ctx: &Context, open: bool, out: &mut Vec<Action>) {
    if !open {
        return;
    }
    // A Close button of ours rather than the title bar's cross, which has no hover text.
    egui::Window::new("Keyboard shortcuts")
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
            if ui
                .button("Close")
                .on_hover_text("close this list (Esc or ?)")
                .clicked()
            {
                out.push(Action::ShowShortcuts(false));
            }
        });
}
