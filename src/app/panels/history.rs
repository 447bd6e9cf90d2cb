//! The History window: how the population's morphology moved (one heat strip per sensor
//! slot: the share of the population carrying it, generation by generation, with the
//! generation on show marked; click a generation to show its best) and how the shown
//! design was found (its line of descent, each step that changed the design a row: click
//! one to see that ancestor in the design lab, with fresh trials and its fitness; play the
//! line to watch the body change), and where each of its sensors came from. The same as
//! `hexevo lineage` and `hexevo plot --morphology`, which export it.

use egui::{Color32, Context, Pos2, Rect, Sense, Stroke, Ui};

use crate::app::action::Action;
use crate::app::history::HistoryState;
use crate::experiment::history::MorphologyRow;
use crate::ga::lineage::slot_name;
use crate::render::theme;
use crate::sim::sensor::SLOT_COUNT;

/// Draws the window while it is open. `shown_generation` is the generation of the design on
/// show; `can_load` whether the studio has a run to read a history of.
pub fn window(
    ctx: &Context,
    h: &mut HistoryState,
    shown_generation: Option<u32>,
    can_load: bool,
    dark: bool,
    page: bool,
    out: &mut Vec<Action>,
) {
    let mut open = h.open;
    egui::Window::new("History")
        .open(&mut open)
        .default_size([640.0, 560.0])
        // The rows wrap at the window's width rather than widen it over the view.
        .max_width(680.0)
        .max_height(ctx.content_rect().height() - 60.0)
        .vscroll(true)
        .default_pos([760.0, 60.0])
        .show(ctx, |ui| {
            body(ui, h, shown_generation, can_load, dark, out);
            if !page && h.loaded.is_some() {
                export_row(ui, h, out);
            }
        });
    h.open = open;
}

fn body(
    ui: &mut Ui,
    h: &mut HistoryState,
    shown_generation: Option<u32>,
    can_load: bool,
    dark: bool,
    out: &mut Vec<Action>,
) {
    ui.label(
        "How the run's bodies changed: the share of the population carrying each sensor, \
         generation by generation, and the line of descent of the design on show, from \
         the run's own record of who bred whom.",
    );
    let busy = h.job.is_some();
    ui.horizontal(|ui| {
        let label = if h.loaded.is_some() {
            "Reload history"
        } else {
            "Load history"
        };
        if ui
            .add_enabled(can_load && !busy, egui::Button::new(label))
            .on_hover_text(
                "read the run's lineage.csv and morphology.csv (a folder older than them: \
                 the run is evolved again, on a background thread)",
            )
            .clicked()
        {
            out.push(Action::LoadHistory);
        }
        if busy {
            ui.label("reading the history...");
        } else if !can_load {
            ui.label("no run yet: start one or open a run folder");
        }
    });
    let Some(l) = &h.loaded else { return };
    let rows = &l.history.morphology;
    ui.separator();
    ui.strong("Sensors carried by the population");
    if let Some(g) = strips(ui, rows, shown_generation, dark) {
        out.push(Action::ShowGeneration(g));
    }
    if let Some(r) = shown_generation.and_then(|g| rows.get(g as usize)) {
        ui.label(format!(
            "generation {}: diversity {:.1} bits (mean pairwise Hamming distance)",
            r.generation, r.morphology.diversity
        ));
    }
    ui.separator();
    let lin = &l.lineage;
    let who = lin.individual;
    ui.strong(format!(
        "Line of descent of generation {} #{}: {} of {} generations changed the design",
        who.generation,
        who.index,
        lin.key_steps.len().saturating_sub(2),
        lin.line.len()
    ));
    ui.horizontal(|ui| {
        if let Some(g) = shown_generation.filter(|&g| g != who.generation) {
            if ui
                .add_enabled(
                    !busy,
                    egui::Button::new(format!("Lineage of generation {g}")),
                )
                .on_hover_text("the line of descent of the best of the generation on show")
                .clicked()
            {
                out.push(Action::HistoryLineage(g));
            }
        }
        let playing = h.playing.is_some();
        let play = if playing {
            "Stop"
        } else {
            "Play the line of descent"
        };
        if ui
            .button(play)
            .on_hover_text("show each step of the line in turn, in the design lab")
            .clicked()
        {
            out.push(Action::PlayDescent(!playing));
        }
    });
    line_ui(ui, lin, h.step, h.playing.is_some(), out);
    ui.separator();
    ui.strong("Where its sensors came from");
    if lin.sensor_origins.is_empty() {
        ui.label("it has no sensor on");
    }
    for o in &lin.sensor_origins {
        ui.label(match o.how {
            "mutation" => format!(
                "{}: switched on by mutation in generation {} #{}",
                o.sensor, o.origin.generation, o.origin.index
            ),
            _ => format!(
                "{}: on at random in generation 0 #{}",
                o.sensor, o.origin.index
            ),
        });
    }
}

/// The line of descent's key steps, each a button that shows it in the design lab (and a
/// button for a bred step's other parent); `step` is the one on show, scrolled to while
/// `playing`.
fn line_ui(
    ui: &mut Ui,
    lin: &crate::experiment::lineage::Lineage,
    step: usize,
    playing: bool,
    out: &mut Vec<Action>,
) {
    egui::ScrollArea::vertical()
        .id_salt("history-line")
        .max_height(220.0)
        .show(ui, |ui| {
            for (k, key) in lin.key_steps.iter().enumerate() {
                let s = &lin.line[key.at];
                let what = if key.at == 0 {
                    format!("random: {}", s.sensors.join(" "))
                } else {
                    crate::render::history::changes_text(&s.changes, 4)
                };
                let text = format!(
                    "g{} #{}  fitness {:.0} ({}/{})  {what}",
                    s.individual.generation,
                    s.individual.index,
                    key.fitness,
                    key.successes,
                    key.trials
                );
                ui.horizontal(|ui| {
                    ui.style_mut().wrap_mode = Some(egui::TextWrapMode::Wrap);
                    // The parent not on the line: the tree's other branch at this node.
                    let other = s
                        .parents
                        .iter()
                        .copied()
                        .find(|&p| Some(p) != s.from)
                        .filter(|_| s.birth == "bred");
                    if let Some(p) = other {
                        let who = crate::ga::Individual {
                            generation: s.individual.generation - 1,
                            index: p,
                        };
                        if ui
                            .small_button(format!("#{p}"))
                            .on_hover_text(format!(
                                "its other parent, generation {} #{p}: show it in the design lab",
                                who.generation
                            ))
                            .clicked()
                        {
                            out.push(Action::ShowIndividual(who));
                        }
                    }
                    let r = ui.selectable_label(k == step, text);
                    if k == step && playing {
                        r.scroll_to_me(None);
                    }
                    if r.on_hover_text(s.change_labels.join(", ")).clicked() {
                        out.push(Action::ShowAncestor(k));
                    }
                });
            }
        });
}

/// The desktop's export: the lineage figure, the morphology chart and the line of descent
/// as a GIF into a folder (the page has the commands' twins only on the desktop).
fn export_row(ui: &mut Ui, h: &mut HistoryState, out: &mut Vec<Action>) {
    ui.separator();
    ui.horizontal(|ui| {
        ui.label("Folder");
        ui.add(
            egui::TextEdit::singleline(&mut h.export_dir)
                .hint_text("history")
                .desired_width(180.0),
        )
        .on_hover_text("where lineage.png, morphology.png and descent.gif are written");
        if ui
            .add_enabled(
                h.export_job.is_none(),
                egui::Button::new("Export PNGs and GIF"),
            )
            .on_hover_text(
                "the line of descent (as hexevo lineage --out), the morphology chart (as \
                 hexevo plot --morphology) and the line played (as hexevo lineage --animate)",
            )
            .clicked()
        {
            out.push(Action::ExportHistory);
        }
    });
}

/// The heat strips: one row per slot, one column per generation; returns the generation
/// clicked.
fn strips(
    ui: &mut Ui,
    rows: &[MorphologyRow],
    shown_generation: Option<u32>,
    dark: bool,
) -> Option<u32> {
    let label_w = 64.0;
    let row_h = 11.0;
    let width = ui.available_width().max(label_w + 40.0);
    let (rect, resp) =
        ui.allocate_exact_size(egui::vec2(width, row_h * SLOT_COUNT as f32), Sense::click());
    let painter = ui.painter_at(rect);
    let plot = Rect::from_min_max(Pos2::new(rect.min.x + label_w, rect.min.y), rect.max);
    let n = rows.len().max(1) as f32;
    let col_w = plot.width() / n;
    let ink = crate::app::view::color32_of(theme::text(dark));
    for s in 0..SLOT_COUNT {
        let y = rect.min.y + s as f32 * row_h;
        painter.text(
            Pos2::new(rect.min.x, y + row_h * 0.5),
            egui::Align2::LEFT_CENTER,
            slot_name(s),
            egui::FontId::proportional(9.5),
            ink,
        );
        for (i, r) in rows.iter().enumerate() {
            let [cr, cg, cb] = theme::history_heat_rgb(r.morphology.share_on(s), dark);
            let x = plot.min.x + i as f32 * col_w;
            painter.rect_filled(
                Rect::from_min_max(
                    Pos2::new(x, y),
                    Pos2::new(x + col_w.max(1.0), y + row_h - 1.0),
                ),
                0.0,
                Color32::from_rgb(cr, cg, cb),
            );
        }
    }
    if let Some(g) = shown_generation.filter(|&g| (g as usize) < rows.len()) {
        let x = plot.min.x + (g as f32 + 0.5) * col_w;
        painter.line_segment(
            [Pos2::new(x, rect.min.y), Pos2::new(x, rect.max.y)],
            Stroke::new(2.0, crate::app::view::color32_of(theme::highlight(dark))),
        );
    }
    let resp = resp.on_hover_text("click a generation to show its best");
    let p = resp
        .interact_pointer_pos()
        .filter(|p| resp.clicked() && plot.contains(*p))?;
    Some((((p.x - plot.min.x) / col_w) as u32).min(rows.len() as u32 - 1))
}
