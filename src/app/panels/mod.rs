//! The studio's panels, one file each. A panel draws from the state it is handed (its
//! own, mutably; the rest read-only) and pushes [`Action`]s for anything else; the
//! studio applies them after the frame's layout ([`crate::app::Studio::ui`]).
//!
//! To add a panel: a file here with `pub fn ui(ui, <its state>, ..., out: &mut
//! Vec<Action>)`, a variant of [`Action`] for each change it asks of other state (applied
//! in `Studio::apply`), and one call in the layout of `Studio::ui`.

pub mod colony_view;
pub mod compare;
pub mod discard;
pub mod editor;
pub mod experiment;
pub mod export;
pub mod export_animation;
pub mod files;
pub mod fitness_plot;
pub mod generation;
pub mod genome;
pub mod history;
pub mod lab;
pub mod legend;
pub mod lesson;
pub mod replay;
pub mod run_browser;
pub mod shortcuts;
pub mod status_bar;
pub mod top_bar;
pub mod workbench;

use egui::{Color32, Ui};

#[allow(unused_imports)]
use super::action::Action;

/// A small colour square for legends.
pub fn swatch_ui(ui: &mut Ui, c: Color32) {
    let (r, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
    ui.painter().rect_filled(r, 2.0, c);
}

/// `k of N generations done`: the one way the studio counts generations. Generations are
/// numbered 0..N-1 (row k of `generations.csv` is generation k); `k` were evaluated.
pub fn progress_text(done: u32, total: u32) -> String {
    format!("{done} of {total} generations done")
}

/// `successes N of M individuals`: the individuals of a generation that reached the goal
/// in at least one trial.
pub fn successes_text(successes: u32, population: u32) -> String {
    format!("successes {successes} of {population} individuals")
}
