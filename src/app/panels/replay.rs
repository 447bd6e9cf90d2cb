//! Replay controls: trial, play/pause, speed, scrub slider, the current step. Every row
//! keeps one height from frame to frame (text that changes is truncated to one line), so
//! the colony view below does not move while a trial plays.

use egui::{RichText, Ui};

use crate::app::action::Action;
use crate::app::replay::{Replay, Shown};
use crate::app::worker::PopulationPaths;
use crate::sim::sensor::DEFAULT_RULE;
use crate::sim::GaitTable;

/// What the replay controls read besides their own [`Replay`].
pub struct ReplayInputs<'a> {
    /// The shown design.
    pub shown: Option<&'a Shown>,
    /// The environment's name (for the title).
    pub env_name: &'a str,
    /// The gait names.
    pub gaits: &'a GaitTable,
    /// The live run's recorded population cloud.
    pub population: Option<&'a PopulationPaths>,
    /// Whether the cloud belongs to the shown design's generation.
    pub population_matches: bool,
    /// Whether the cloud is drawn.
    pub show_population: bool,
}

/// Draws the controls; `replay` is their own state.
pub fn ui(ui: &mut Ui, replay: &mut Replay, i: &ReplayInputs, out: &mut Vec<Action>) {
    let Some(shown) = i.shown else {
        ui.label("Waiting for the first generation…");
        return;
    };
    let n_trials = shown.trials.len();
    let len = shown.trials.get(replay.trial).map_or(1, |t| t.frames.len());
    let title = match shown.fitness {
        Some(f) => format!(
            "{} \u{b7} {} \u{b7} fitness {f:.1}",
            i.env_name, shown.label
        ),
        None => format!("{} \u{b7} {}", i.env_name, shown.label),
    };
    ui.add(egui::Label::new(RichText::new(title).strong()).truncate());
    ui.horizontal_wrapped(|ui| {
        let l = ui.strong("Replay");
        egui::ComboBox::from_id_salt("trial-combo")
            .width(80.0)
            .selected_text(format!("trial {}", replay.trial))
            .show_ui(ui, |ui| {
                for t in 0..n_trials {
                    ui.selectable_value(&mut replay.trial, t, format!("trial {t}"));
                }
            })
            .response
            .labelled_by(l.id);
        let label = if replay.playing { "Hold" } else { "Play" };
        if ui
            .add(egui::Button::new(label).min_size(egui::vec2(40.0, 0.0)))
            .on_hover_text("play / pause")
            .clicked()
        {
            replay.playing = !replay.playing;
        }
        if ui.button(" < ").on_hover_text("back one step").clicked() {
            replay.playing = false;
            replay.frame = (replay.frame.floor() - 1.0).max(0.0);
        }
        if ui.button(" > ").on_hover_text("forward one step").clicked() {
            replay.playing = false;
            replay.frame = (replay.frame.floor() + 1.0).min((len - 1) as f32);
        }
        ui.add(
            egui::DragValue::new(&mut replay.speed)
                .range(1.0..=300.0)
                .speed(1.0)
                .max_decimals(0)
                .suffix(" steps/s"),
        )
        .accessible_name("replay speed")
        .on_hover_text("replay speed (drag)");
        let matches = i.population_matches || i.population.is_none();
        let tip = match (i.population, shown.generation) {
            (Some(p), g) if !matches => format!(
                "every individual's path in its first trial; hidden now: it is recorded for \
                 generation {}, the view shows {}",
                p.generation,
                g.map_or("a design of no generation".to_string(), |g| format!(
                    "generation {g}"
                ))
            ),
            _ => "every individual's path in its first trial, in the shown best's generation"
                .to_string(),
        };
        let mut show = i.show_population;
        if ui
            .checkbox(&mut show, "population")
            .on_hover_text(tip)
            .changed()
        {
            out.push(Action::ShowPopulation(show));
        }
    });
    ui.horizontal(|ui| {
        let mut f = replay.frame.floor() as usize;
        // Half the row for the slider; the step's rule and gait, truncated to one line,
        // in the rest (so the row's height never changes during replay).
        ui.spacing_mut().slider_width = (ui.available_width() * 0.45 - 60.0).clamp(40.0, 600.0);
        if ui
            .add(
                egui::Slider::new(&mut f, 0..=len.saturating_sub(1))
                    .prefix("t = ")
                    .text("step"),
            )
            .changed()
        {
            replay.frame = f as f32;
            replay.playing = false;
        }
        let mut info = String::new();
        if let Some(fr) = replay.frame_of(Some(shown)) {
            let rule = match fr.rule {
                Some(DEFAULT_RULE) => "default rule".to_string(),
                Some(r) => format!("rule {r}"),
                None => "start".to_string(),
            };
            let gait = fr.gait.map_or("-", |g| i.gaits.name(g));
            info.push_str(&format!("{rule} \u{b7} {gait}"));
        }
        if let Some(t) = shown.trials.get(replay.trial) {
            info.push_str(&match t.outcome.reached_at {
                Some(s) => format!(" \u{b7} goal at step {s}"),
                None => format!(
                    " \u{b7} missed ({:.0} cm from the goal)",
                    t.outcome.final_distance
                ),
            });
        }
        if info.is_empty() {
            info.push(' ');
        }
        ui.add(egui::Label::new(info).truncate());
    });
}
