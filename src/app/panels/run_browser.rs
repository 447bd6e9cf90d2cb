//! The run browser: open a run folder made by `hexevo evolve` or `hexevo paper`, and
//! continue or extend it.

use std::path::PathBuf;

use egui::Ui;

use super::progress_text;
use crate::app::action::Action;
use crate::app::browse::{Browsed, BrowserFields};

/// Draws the panel: `fields` are its own; `browsed` is the opened run (if any),
/// `browsing` whether the studio shows it now; `page` whether it is the page's, which has
/// no folders (its Files window opens a run's files instead).
pub fn ui(
    ui: &mut Ui,
    fields: &mut BrowserFields,
    browsed: Option<&Browsed>,
    browsing: bool,
    page: bool,
    out: &mut Vec<Action>,
) {
    if page {
        ui.label(
            egui::RichText::new("Files > Open a run's generations.csv or best.json to browse it")
                .weak(),
        );
    } else {
        folder_row(ui, fields, out);
    }
    if let Some(b) = browsed {
        let done = b.curves.len() as u32;
        ui.label(browser_text(
            &b.problem.env.name,
            done,
            b.inputs.config.ga.generations,
            b.best.is_some(),
        ));
        ui.horizontal(|ui| {
            let l = ui.label("Continue to");
            ui.add(
                egui::DragValue::new(&mut fields.extend_field)
                    .range(done.max(1)..=1_000_000)
                    .suffix(" generations"),
            )
            .labelled_by(l.id)
            .on_hover_text(
                "the generation count to evolve the browsed run to (Continue / Extend in the top bar)",
            );
        });
    }
    if browsing
        && ui
            .button("Back to the live run")
            .on_hover_text("leave the browsed run; the view shows the live run again")
            .clicked()
    {
        out.push(Action::BackToLive);
    }
}

/// The run browser's line for an opened run.
pub fn browser_text(env: &str, done: u32, total: u32, best_txt: bool) -> String {
    let range = match done {
        0 => String::new(),
        1 => " (generation 0)".to_string(),
        n => format!(" (generations 0 to {})", n - 1),
    };
    format!(
        "{env}: {}{range}, {}",
        progress_text(done, total),
        if best_txt {
            "best.txt present"
        } else {
            "no best.txt yet"
        }
    )
}

/// The folder field and its Open button (the desktop's).
fn folder_row(ui: &mut Ui, fields: &mut BrowserFields, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        let l = ui.label("Folder");
        ui.add(
            egui::TextEdit::singleline(&mut fields.path)
                .hint_text("runs/…")
                .desired_width(160.0),
        )
        .labelled_by(l.id)
        .on_hover_text("a run folder made by `hexevo evolve` or the studio");
        if ui
            .button("Open")
            .on_hover_text("open the folder read-only: its curves, its best designs")
            .clicked()
        {
            out.push(Action::OpenRun(PathBuf::from(fields.path.trim())));
        }
    });
}
