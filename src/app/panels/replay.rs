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
    /// Whether the world on show was edited after the shown trials were recorded (their
    /// outcome is then not this world's, and the line says so instead).
    pub world_edited: bool,
    /// Whether a live run is under way (with nothing shown, its first generation is due).
    pub evolving: bool,
}

/// Draws the controls; `replay` is their own state.
pub fn ui(ui: &mut Ui, replay: &mut Replay, i: &ReplayInputs, out: &mut Vec<Action>) {
    let Some(shown) = i.shown else {
        // Before Start nothing is coming: say what brings a design on show.
        ui.label(if i.evolving {
            "Waiting for the first generation…"
        } else {
            "Nothing to replay yet: press Start to evolve, or open a run, a lesson or the design lab."
        });
        return;
    };
    let len = shown.trials.get(replay.trial).map_or(1, |t| t.frames.len());
    let title = match shown.fitness {
        Some(f) => format!(
            "{} \u{b7} {} \u{b7} fitness {f:.1}",
            i.env_name, shown.label
        ),
        None => format!("{} \u{b7} {}", i.env_name, shown.label),
    };
    ui.add(egui::Label::new(RichText::new(title).strong()).truncate());
    controls_ui(ui, replay, shown, i, out);
    scrub_ui(ui, replay, shown, i, len);
}

/// The replay's controls: the trial, play / hold, a step back and forward, the speed and
/// the population cloud's checkbox.
fn controls_ui(
    ui: &mut Ui,
    replay: &mut Replay,
    shown: &Shown,
    i: &ReplayInputs,
    out: &mut Vec<Action>,
) {
    let n_trials = shown.trials.len();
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
            .labelled_by(l.id)
            .on_hover_text("which of the design's trials the view replays");
        let label = if replay.playing { "Hold" } else { "Play" };
        if ui
            .add(egui::Button::new(label).min_size(egui::vec2(40.0, 0.0)))
            .on_hover_text("play / hold the replay (Space)")
            .clicked()
        {
            replay.playing = !replay.playing;
        }
        if ui
            .button(" < ")
            .on_hover_text("back one step (Left)")
            .clicked()
        {
            replay.step_by(Some(shown), -1);
        }
        if ui
            .button(" > ")
            .on_hover_text("forward one step (Right)")
            .clicked()
        {
            replay.step_by(Some(shown), 1);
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
}

/// The step's rule and gait and the trial's outcome (a space when there is nothing to say).
fn step_info(replay: &Replay, shown: &Shown, i: &ReplayInputs) -> String {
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
    if i.world_edited {
        info.push_str(" \u{b7} recorded before the edit");
    } else if let Some(t) = shown.trials.get(replay.trial) {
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
    info
}

/// The scrub row: the slider, the step box and the step's text ([`step_info`]).
fn scrub_ui(ui: &mut Ui, replay: &mut Replay, shown: &Shown, i: &ReplayInputs, len: usize) {
    // The step's rule and gait and the trial's outcome: measured first, so the slider
    // leaves it the room it needs (presenter mode's large text was cut at the panel edge).
    let mut info = step_info(replay, shown, i);
    ui.horizontal(|ui| {
        let mut f = replay.frame.floor() as usize;
        // The slider takes what the step box, the word "step" and the text leave (the
        // text truncated to one line only where even a short slider leaves too little),
        // so the row's height never changes during replay.
        let font = egui::TextStyle::Body.resolve(ui.style());
        let width = |t: &str| {
            ui.painter()
                .layout_no_wrap(t.to_string(), font.clone(), egui::Color32::WHITE)
                .size()
                .x
        };
        let pad = ui.spacing().item_spacing.x * 4.0 + ui.spacing().button_padding.x * 2.0;
        // The widest text of this trial (its outcome, the longest rule and gait), so the
        // slider keeps one width while the trial plays.
        let widest_gait = i
            .gaits
            .gaits
            .iter()
            .map(|g| width(&g.name))
            .fold(0.0, f32::max);
        let outcome = info.rsplit_once(" \u{b7} ").map_or("", |(_, o)| o);
        let widest = width(&format!("default rule \u{b7}  \u{b7} {outcome}")) + widest_gait;
        let reserved = widest + width("t = 0000") + width("step") + pad + 8.0;
        ui.spacing_mut().slider_width = (ui.available_width() - reserved).clamp(40.0, 600.0);
        // The slider's own value box would carry no hover text: a drag value of ours does.
        let range = 0..=len.saturating_sub(1);
        let slid = ui
            .add(egui::Slider::new(&mut f, range.clone()).show_value(false))
            .on_hover_text("scrub through the trial's steps (Left / Right, Home / End)")
            .changed();
        let typed = ui
            .add(egui::DragValue::new(&mut f).range(range).prefix("t = "))
            .on_hover_text("the step shown (drag, or click and type)")
            .changed();
        ui.label("step");
        if slid || typed {
            replay.frame = f as f32;
            replay.playing = false;
            info = step_info(replay, shown, i);
        }
        ui.add(egui::Label::new(info).truncate());
    });
}
