//! The status bar: where the run is saved, how far it is, the last message.

use egui::{RichText, Ui};

use super::progress_text;
use crate::app::Studio;

/// Draws the status bar (read-only).
pub fn ui(ui: &mut Ui, s: &Studio) {
    ui.horizontal(|ui| {
        match (s.browsing(), &s.live.run_dir) {
            (Some(b), _) => {
                ui.label(format!(
                    "browsing {} (read-only): {}",
                    b.dir.display(),
                    progress_text(b.curves.len() as u32, b.inputs.config.ga.generations)
                ));
            }
            (None, Some(d)) => {
                ui.label(format!(
                    "run folder: {} (saved every generation): {}",
                    d.display(),
                    progress_text(s.live.generations_done(), s.total_generations())
                ));
            }
            _ => {
                ui.label(format!(
                    "run folder: {} (created on start)",
                    s.plan.out.display()
                ));
            }
        }
        if let Some(m) = &s.message {
            ui.separator();
            ui.label(RichText::new(m).weak());
        }
    });
}
