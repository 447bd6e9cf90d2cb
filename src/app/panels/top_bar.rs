//! The top bar: the live run's controls and progress, or the browsed run's; the theme.

use egui::Ui;

use crate::app::action::Action;
use crate::app::browse::Browsed;
use crate::app::lessons::LessonState;
use crate::app::live::RunView;
use crate::app::worker::{Command, Pace, RunState};

/// What the top bar draws from (read-only: every change is an [`Action`]).
pub struct TopBar<'a> {
    /// The run on show.
    pub run: RunView<'a>,
    /// The open lesson, presenter mode and the shortcuts window.
    pub lessons: &'a LessonState,
    /// The Lessons menu: (name, title, summary) of each shipped lesson, or why they could
    /// not be read.
    pub catalogue: &'a std::result::Result<Vec<(String, String, String)>, String>,
    /// Dark theme.
    pub dark: bool,
    /// The run browser's "continue to N generations" field.
    pub extend_field: u32,
    /// `browsing DIR: ...`: the browsed run's status text.
    pub browse_text: String,
}

/// Draws the top bar.
pub fn ui(ui: &mut Ui, s: &TopBar, out: &mut Vec<Action>) {
    ui.horizontal_wrapped(|ui| {
        // The window's title names the studio; a narrow window keeps the room for the
        // controls. Nothing before a button depends on the run's state, so no button moves
        // when a run starts (a second click lands where the first did); the progress text,
        // whose length changes, comes last and is cut to the bar's line (whole on hover), so
        // the bar stays one line and the colony view keeps its height.
        // (Presenter mode's large text needs the room: no title there.)
        if ui.available_width() > 1100.0 && !s.lessons.presenter {
            ui.heading("hexevo studio");
            ui.separator();
        }
        let status = match s.run.browsed {
            Some(b) => browse_bar_ui(ui, s, b, out),
            None => live_bar_ui(ui, &s.run, out),
        };
        ui.separator();
        lessons_menu_ui(ui, s, out);
        let label = if s.dark { "Light theme" } else { "Dark theme" };
        if ui
            .button(label)
            .on_hover_text("switch the colour theme")
            .clicked()
        {
            out.push(Action::ToggleTheme);
        }
        if ui
            .button("?")
            .on_hover_text("keyboard shortcuts (?)")
            .clicked()
        {
            out.push(Action::ShowShortcuts(!s.lessons.shortcuts_open));
        }
        ui.separator();
        let (text, hover) = status;
        let r = ui.add(egui::Label::new(text).truncate());
        if let Some(h) = hover {
            r.on_hover_text(h);
        }
    });
}

/// The width of the widest of `labels` as a button, so a button whose label changes with
/// the run's state (Pause / Resume) keeps one width.
fn button_width(ui: &Ui, labels: &[&str]) -> f32 {
    let font = egui::TextStyle::Button.resolve(ui.style());
    let text = ui.visuals().text_color();
    let widest = labels
        .iter()
        .map(|l| {
            ui.painter()
                .layout_no_wrap(l.to_string(), font.clone(), text)
                .size()
                .x
        })
        .fold(0.0, f32::max);
    widest + 2.0 * ui.spacing().button_padding.x
}

/// The Lessons menu: each shipped lesson, presenter mode, closing the open lesson.
fn lessons_menu_ui(ui: &mut Ui, s: &TopBar, out: &mut Vec<Action>) {
    ui.menu_button("Lessons", |ui| {
        match s.catalogue {
            Ok(all) => {
                for (name, title, summary) in all {
                    let open = s.lessons.open.as_ref().is_some_and(|l| &l.name == name);
                    if ui
                        .add(egui::Button::selectable(open, title.as_str()))
                        .on_hover_text(summary.as_str())
                        .clicked()
                    {
                        out.push(Action::OpenLesson(name.clone()));
                        ui.close();
                    }
                }
            }
            Err(e) => {
                ui.label(format!("the lessons could not be read: {e}"));
            }
        }
        ui.separator();
        let mut on = s.lessons.presenter;
        if ui
            .checkbox(
                &mut on,
                format!("Presenter mode ({})", crate::app::shortcuts::PRESENTER_KEY),
            )
            .on_hover_text("large text, slow-motion replay, the side panels hidden")
            .changed()
        {
            out.push(Action::SetPresenter(on));
            ui.close();
        }
        if ui
            .add_enabled(s.lessons.open.is_some(), egui::Button::new("Close lesson"))
            .on_hover_text("close the lesson's text; its world and design stay on show")
            .clicked()
        {
            out.push(Action::CloseLesson);
            ui.close();
        }
    })
    .response
    .on_hover_text("guided lessons: a world, a design and what to try");
}

/// The top bar while browsing: the browsed run, not the live one. Returns the status
/// text (and its hover), drawn at the end of the bar.
fn browse_bar_ui(
    ui: &mut Ui,
    s: &TopBar,
    b: &Browsed,
    out: &mut Vec<Action>,
) -> (String, Option<String>) {
    let done = b.curves.len() as u32;
    let total = b.inputs.config.ga.generations;
    let n = s.extend_field.max(done);
    let label = if n > total || done >= total {
        format!("Extend to {n}")
    } else {
        "Continue".to_string()
    };
    if ui
        .add_enabled(n > done && !b.from_file, egui::Button::new(label))
        .on_hover_text(
            "make this run the live run and evolve it on in its own folder, resumed from \
             its checkpoint (set the count in the Run browser)",
        )
        .on_disabled_hover_text(if b.from_file {
            crate::app::studio::CANNOT_CONTINUE_A_FILE
        } else {
            "the run already has that many generations: raise the count in the Run browser"
        })
        .clicked()
    {
        out.push(Action::ContinueBrowsed((n != total).then_some(n)));
    }
    if ui
        .button("Back to the live run")
        .on_hover_text("leave the browsed run; the view shows the live run again")
        .clicked()
    {
        out.push(Action::BackToLive);
    }
    (s.browse_text.clone(), None)
}

/// The live run's controls; returns the status text (and its hover), drawn at the end of
/// the bar.
fn live_bar_ui(ui: &mut Ui, s: &RunView, out: &mut Vec<Action>) -> (String, Option<String>) {
    let st = s.live.state;
    if ui
        .add_enabled(st == RunState::Idle, egui::Button::new("Start"))
        .on_hover_text("evolve with the Experiment panel's settings")
        .clicked()
    {
        out.push(Action::Command(Command::Start));
    }
    let w = button_width(ui, &["Pause", "Resume"]);
    if st == RunState::Running {
        if ui
            .add(egui::Button::new("Pause").min_size(egui::vec2(w, 0.0)))
            .on_hover_text("pause the evolution after the generation being evaluated")
            .clicked()
        {
            out.push(Action::Command(Command::Pause));
        }
    } else if ui
        .add_enabled(
            st == RunState::Paused,
            egui::Button::new("Resume").min_size(egui::vec2(w, 0.0)),
        )
        .on_hover_text("go on evolving")
        .clicked()
    {
        out.push(Action::Command(Command::Resume));
    }
    if ui
        .add_enabled(
            matches!(st, RunState::Idle | RunState::Paused),
            egui::Button::new("Step"),
        )
        .on_hover_text("evaluate one generation, then pause")
        .clicked()
    {
        out.push(Action::Command(Command::Step));
    }
    if ui
        .add_enabled(
            matches!(st, RunState::Running | RunState::Paused),
            egui::Button::new("Stop"),
        )
        .on_hover_text("end the run; its folder keeps every generation done")
        .clicked()
    {
        out.push(Action::Command(Command::Stop));
    }
    if ui
        .button("Reset")
        .on_hover_text("a new run with the same settings")
        .clicked()
    {
        out.push(Action::Reset);
    }
    pace_ui(ui, s.live.pace, s.live.pace_rate, out);
    let text = s.live_bar_text();
    match s.successes_bar_text() {
        Some(more) => {
            let trials = s.live.problem.as_ref().map_or(3, |p| p.trials);
            let hover = format!(
                "{text} {more}\n\nsuccesses: individuals of the last generation that reached \
                 the goal in at least one of their {trials} trials"
            );
            (format!("{text} {more}"), Some(hover))
        }
        None => (text, None),
    }
}

/// The pace control: as fast as possible, N generations per second, or one at a time.
fn pace_ui(ui: &mut Ui, current: Pace, mut rate: f32, out: &mut Vec<Action>) {
    let mut pace = current;
    let name = |p: Pace| match p {
        Pace::Fastest => "as fast as possible",
        Pace::PerSecond(_) => "generations per second",
        Pace::Step => "pause after each generation",
    };
    let l = ui.label("Pace");
    egui::ComboBox::from_id_salt("pace-combo")
        .selected_text(name(pace))
        .show_ui(ui, |ui| {
            for p in [Pace::Fastest, Pace::PerSecond(rate), Pace::Step] {
                let on = std::mem::discriminant(&p) == std::mem::discriminant(&pace);
                if ui.selectable_label(on, name(p)).clicked() {
                    pace = p;
                }
            }
        })
        .response
        .labelled_by(l.id)
        .on_hover_text("how fast the GA evolves; the results are the same at any pace");
    if let Pace::PerSecond(_) = pace {
        let l = ui.label("rate");
        if ui
            .add(
                egui::DragValue::new(&mut rate)
                    .range(0.1..=100.0)
                    .speed(0.1)
                    .suffix(" gen/s"),
            )
            .labelled_by(l.id)
            .on_hover_text("generations per second")
            .changed()
        {
            pace = Pace::PerSecond(rate);
        }
    }
    if pace != current {
        out.push(Action::SetPace(pace));
    }
}
