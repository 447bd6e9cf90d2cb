//! The Experiment panel: environment, seed, GA and fitness settings. While browsing it
//! shows the browsed run's settings, read-only.

use egui::{RichText, Ui};

use crate::app::action::Action;
use crate::app::browse::Browsed;
use crate::app::files::Mode as FileMode;
use crate::app::settings::{RunPlan, Settings};
use crate::app::worker::RunState;
use crate::experiment::config::SHIPPED_ENVIRONMENTS;

/// Draws the panel; it edits `plan.settings` (its own draft) and asks for the rest.
pub fn ui(
    ui: &mut Ui,
    plan: &mut RunPlan,
    browsing: Option<&Browsed>,
    state: RunState,
    files: FileMode,
    out: &mut Vec<Action>,
) {
    if let Some(b) = browsing {
        let shown = Settings::of(&b.inputs.config, &b.inputs.env.name);
        ui.label(
            RichText::new(if b.from_file {
                "A run's file holds no settings: it is shown with these (read-only):"
            } else {
                "The browsed run's settings (read-only):"
            })
            .weak(),
        );
        settings_grid_ro(ui, &shown);
        return;
    }
    if plan.continuing.is_some() {
        ui.label(RichText::new("The continued run's settings (from its folder):").weak());
    }
    settings_grid_edit(ui, plan, files);
    let edited = plan.edited();
    if edited {
        let note = if state == RunState::Idle {
            "Edited: Start runs these settings (a new run)."
        } else {
            "Edited: the current run keeps its settings until \"Apply: new run\"."
        };
        ui.label(RichText::new(note).color(ui.visuals().warn_fg_color));
    }
    ui.horizontal(|ui| {
        if ui
            .add_enabled(edited, egui::Button::new("Apply: new run"))
            .on_hover_text("start a new run with these settings")
            .clicked()
        {
            out.push(Action::ApplySettings);
        }
        if edited
            && ui
                .button("Revert")
                .on_hover_text("back to the live run's settings")
                .clicked()
        {
            plan.settings = plan.applied.clone();
        }
    });
}

fn settings_grid_edit(ui: &mut Ui, plan: &mut RunPlan, files: FileMode) {
    let RunPlan { base, settings, .. } = plan;
    // Sideways scrolling where the panel is narrower than the grid (a small screen).
    egui::ScrollArea::horizontal()
        .id_salt("experiment-grid-scroll")
        .show(ui, |ui| {
            egui::Grid::new("experiment-grid")
                .num_columns(2)
                .spacing([8.0, 4.0])
                .show(ui, |ui| {
                    let l = ui.label("Environment");
                    let shipped = SHIPPED_ENVIRONMENTS.iter().any(|(n, _)| *n == settings.env);
                    egui::ComboBox::from_id_salt("env-combo")
                        .selected_text(if shipped {
                            settings.env.as_str()
                        } else {
                            "file…"
                        })
                        .show_ui(ui, |ui| {
                            for (n, _) in SHIPPED_ENVIRONMENTS {
                                if ui
                                    .selectable_value(&mut settings.env, n.to_string(), n)
                                    .changed()
                                {
                                    // A shipped name replaces an environment opened as text.
                                    settings.env_text = None;
                                }
                            }
                        })
                        .response
                        .labelled_by(l.id)
                        .on_hover_text("the world of the next run: a shipped environment");
                    ui.end_row();
                    if files == FileMode::Downloads {
                        // A page cannot read a path: its files come from the file picker.
                        ui.label("or TOML file");
                        ui.label(RichText::new("open one in Files").weak())
                            .on_hover_text("Files, then Open environment TOML…: a file on this computer");
                        ui.end_row();
                    } else {
                    let l = ui.label("or TOML file");
                    let mut file = if shipped {
                        String::new()
                    } else {
                        settings.env.clone()
                    };
                    if ui
                        .add(egui::TextEdit::singleline(&mut file).hint_text("path/to/env.toml"))
                        .labelled_by(l.id)
                        .on_hover_text("or an environment TOML file (as `hexevo envs show FILE` reads)")
                        .changed()
                        && !file.trim().is_empty()
                    {
                        settings.env = file;
                        settings.env_text = None;
                    }
                    ui.end_row();
                    }
                    let l = ui.label("Seed");
                    ui.add(egui::DragValue::new(&mut settings.seed))
                        .labelled_by(l.id)
                        .on_hover_text("the run's seed: the same seed and settings give the same run");
                    ui.end_row();
                    let l = ui.label("Population");
                    ui.add(egui::DragValue::new(&mut settings.population).range(2..=100_000))
                        .labelled_by(l.id)
                        .on_hover_text("individuals per generation");
                    ui.end_row();
                    let l = ui.label("Generations");
                    ui.add(egui::DragValue::new(&mut settings.generations).range(1..=1_000_000))
                        .labelled_by(l.id)
                        .on_hover_text("generations to evaluate");
                    ui.end_row();
                    rate_row(ui, "Gait mutation", &mut settings.gait_mutation, "per-bit mutation rate of the gait bits");
                    rate_row(ui, "Mutation (success)", &mut settings.mutation_after_success, "per-bit rate of the other bits after a generation in which an individual reached the goal");
                    rate_row(ui, "Mutation (no success)", &mut settings.mutation_no_success, "per-bit rate of the other bits after a generation without a success");
                    let l = ui.label("Goal bonus");
                    ui.add(egui::DragValue::new(&mut settings.goal_bonus).speed(10.0))
                        .labelled_by(l.id)
                        .on_hover_text("fitness added when a trial reaches the goal");
                    ui.end_row();
                    let l = ui.label("Noise profile");
                    egui::ComboBox::from_id_salt("profile-combo")
                        .selected_text(settings.profile.as_str())
                        .show_ui(ui, |ui| {
                            for n in base.profiles.keys() {
                                ui.selectable_value(&mut settings.profile, n.clone(), n);
                            }
                        })
                        .response
                        .labelled_by(l.id)
                        .on_hover_text("the noise of training's trials: `paper` or the noisier `reality-gap`");
                    ui.end_row();
                });
        });
}

/// A grid row editing a per-bit rate in 0..=1, labelled `label`, with `hover` as its tip.
fn rate_row(ui: &mut Ui, label: &str, value: &mut f64, hover: &str) {
    let l = ui.label(label);
    ui.add(
        egui::DragValue::new(value)
            .range(0.0..=1.0)
            .speed(0.001)
            .max_decimals(4),
    )
    .labelled_by(l.id)
    .on_hover_text(hover);
    ui.end_row();
}

/// The settings as a read-only grid (the browsed run's).
fn settings_grid_ro(ui: &mut Ui, s: &Settings) {
    egui::Grid::new("experiment-grid-ro")
        .num_columns(2)
        .spacing([8.0, 4.0])
        .show(ui, |ui| {
            for (k, v) in [
                ("Environment", s.env.clone()),
                ("Seed", s.seed.to_string()),
                ("Population", s.population.to_string()),
                ("Generations", s.generations.to_string()),
                ("Gait mutation", s.gait_mutation.to_string()),
                ("Mutation (success)", s.mutation_after_success.to_string()),
                ("Mutation (no success)", s.mutation_no_success.to_string()),
                ("Goal bonus", s.goal_bonus.to_string()),
                ("Noise profile", s.profile.clone()),
            ] {
                ui.label(k);
                ui.label(RichText::new(v).strong());
                ui.end_row();
            }
        });
}
