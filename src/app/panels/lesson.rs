//! The lesson panel beside the colony view: the open lesson's text, what to try, what to
//! watch, and its preset (world and design). It is the first section of the left panel,
//! or, in presenter mode (the side panels hidden), a panel of its own.

use egui::{RichText, Ui};

use crate::app::action::Action;
use crate::experiment::lessons::Lesson;

/// Draws the open lesson (read-only; closing it and presenter mode are actions).
pub fn ui(ui: &mut Ui, lesson: &Lesson, presenter: bool, out: &mut Vec<Action>) {
    ui.horizontal(|ui| {
        if presenter {
            // Beside the view on its own (outside the left panel's "Lesson" section).
            ui.strong("Lesson");
        }
        if ui
            .button("Close")
            .on_hover_text("close the lesson's text; its world and design stay on show")
            .clicked()
        {
            out.push(Action::CloseLesson);
        }
        let label = if presenter {
            "Leave presenter mode"
        } else {
            "Presenter mode"
        };
        if ui
            .button(label)
            .on_hover_text(format!(
                "large text, slow-motion replay, the other panels hidden ({})",
                crate::app::shortcuts::PRESENTER_KEY
            ))
            .clicked()
        {
            out.push(Action::SetPresenter(!presenter));
        }
    });
    ui.separator();
    ui.heading(&lesson.title);
    ui.add_space(4.0);
    for para in lesson.text.split("\n\n") {
        // The file wraps its lines; the panel wraps them at its own width.
        ui.label(para.split_whitespace().collect::<Vec<_>>().join(" "));
        ui.add_space(4.0);
    }
    ui.strong("Try");
    for t in &lesson.try_ {
        ui.label(format!("\u{2022} {t}"));
    }
    ui.add_space(4.0);
    ui.strong("Watch");
    for w in &lesson.watch {
        ui.label(format!("\u{2022} {w}"));
    }
    ui.add_space(8.0);
    let mut preset = format!("World: {}", lesson.env);
    if let Some(p) = &lesson.profile {
        preset.push_str(&format!(" \u{b7} noise: {p}"));
    }
    ui.label(RichText::new(preset).weak());
    ui.label(RichText::new(format!("Design made by: {}", lesson.made_by)).weak());
}
