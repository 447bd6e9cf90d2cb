//! The Workbench section of the left panel: the Export animation fields (the desktop's) and
//! the toggles that open the workbench's windows (Compare, the generation view) and the
//! History window. Each toggle flips its window's own open flag; the windows are drawn
//! later in the same frame ([`super::compare`], [`super::generation`], [`super::history`]).

use std::path::Path;

use egui::Ui;

use crate::app::action::Action;
use crate::app::workbench::Workbench;

/// What the Workbench section reads.
pub struct WorkbenchInputs<'a> {
    /// The live run's folder (the default animation path goes there).
    pub run_dir: Option<&'a Path>,
    /// Whether a design is shown (an animation needs one).
    pub shown: bool,
    /// The page: it exports no animation (the desktop and the CLI do).
    pub page: bool,
}

/// Draws the section: `bench` is its own state, `history_open` the History window's open
/// flag.
pub fn ui(
    ui: &mut Ui,
    bench: &mut Workbench,
    history_open: &mut bool,
    inputs: &WorkbenchInputs,
    out: &mut Vec<Action>,
) {
    if !inputs.page {
        super::export_animation::ui(
            ui,
            &mut bench.animation,
            inputs.run_dir,
            inputs.shown,
            bench.export_job.is_some(),
            out,
        );
    }
    ui.horizontal(|ui| {
        ui.toggle_value(&mut bench.compare_open, "Compare")
            .on_hover_text(
                "the shown design in every environment, or beside another on the same trials",
            );
        ui.toggle_value(&mut bench.generation_open, "Generation view")
            .on_hover_text(
                "how the shown generation was bred: selection, crossover, mutation, the elite",
            );
        ui.toggle_value(history_open, "History").on_hover_text(
            "how the population's sensors moved over the run, and how the shown design was found",
        );
    });
}
