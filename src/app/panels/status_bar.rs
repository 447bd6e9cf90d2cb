//! The status bar: where the run is saved, how far it is, the last message.

use egui::{RichText, Ui};

use super::progress_text;
use crate::app::live::RunView;

/// Draws the status bar (read-only): the run on show, `page` when the run lives in the
/// page's memory (a page has no folders: its run is downloaded from it), the last message.
pub fn ui(ui: &mut Ui, s: &RunView, page: bool, message: Option<&str>) {
    ui.horizontal(|ui| {
        match (s.browsed, &s.live.run_dir) {
            (Some(b), _) if b.from_file => {
                ui.label(format!(
                    "browsing {} (read-only; its world is not in the file: shown in {}): {} generations",
                    b.dir.display(),
                    b.inputs.env.name,
                    b.curves.len()
                ));
            }
            (Some(b), _) => {
                ui.label(format!(
                    "browsing {} (read-only): {}",
                    b.dir.display(),
                    progress_text(b.curves.len() as u32, b.inputs.config.ga.generations)
                ));
            }
            (None, Some(_)) if page => {
                ui.label(format!(
                    "run in this page (Files downloads it): {}",
                    progress_text(s.live.generations_done(), s.total_generations())
                ));
            }
            (None, Some(d)) => {
                ui.label(format!(
                    "run folder: {} (saved every generation): {}",
                    d.display(),
                    progress_text(s.live.generations_done(), s.total_generations())
                ));
            }
            _ if page => {
                ui.label("run in this page (kept in memory; Files downloads it)");
            }
            _ => {
                ui.label(format!(
                    "run folder: {} (created on start)",
                    s.plan.out.display()
                ));
            }
        }
        if let Some(rate) = s.live.generations_per_second() {
            ui.separator();
            ui.label(format!("{rate:.1} generations/s"));
        }
        if let Some(m) = message {
            ui.separator();
            ui.label(RichText::new(m).weak());
        }
    });
}
