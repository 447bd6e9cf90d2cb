//! The Compare window: the shown design in every environment (the specialisation matrix's
//! row, seen: small multiples with success rates), or beside a second design in the shown
//! environment on the same trials. The trials run on a background thread; the figure is
//! `hexevo compare --out`'s.

use egui::{Context, RichText};

use crate::app::action::Action;
use crate::app::workbench::{CompareMode, Workbench};

/// Most characters of a design's name in the table.
const NAME_CHARS: usize = 32;

/// `name` cut to its last [`NAME_CHARS`] characters after an ellipsis if it is longer.
fn short_name(name: &str) -> String {
    let n = name.chars().count();
    if n <= NAME_CHARS {
        name.to_string()
    } else {
        let tail: String = name.chars().skip(n - (NAME_CHARS - 1)).collect();
        format!("…{tail}")
    }
}

/// The Compare window's id (its area's, in egui's memory: where it is on screen).
pub fn window_id() -> egui::Id {
    egui::Id::unique("hexevo-compare-window")
}

/// Draws the window while it is open: `can` whether a design is shown, `page` whether it is
/// the page's (which reads no folders: the other design is given as its 212 bits).
pub fn window(ctx: &Context, bench: &mut Workbench, can: bool, page: bool, out: &mut Vec<Action>) {
    let mut open = bench.compare_open;
    egui::Window::new("Compare")
        .id(window_id())
        .open(&mut open)
        // As tall as the screen allows at first, so the fitted figure is large.
        .default_size([760.0, (ctx.content_rect().height() - 80.0).max(400.0)])
        .default_pos([10.0, 40.0])
        // Never taller than the screen; the figure is fitted to what the window leaves.
        .max_height(ctx.content_rect().height() - 60.0)
        .show(ctx, |ui| {
            let busy = bench.compare_job.is_some();
            // What the buttons compare, in words, before anything is run.
            ui.label(
                "\"Shown\" is the design on show in the view. Every environment runs it in each \
                 world of the specialisation matrix; Side by side runs it beside the design \
                 named in \"with\" (a run folder, for that run's best, or 212 bits of 0/1) \
                 in the world on show, on the same fresh trials.",
            );
            if !can {
                ui.label(
                    RichText::new(
                        "No design is shown yet: start a run, or open a run or a lesson.",
                    )
                    .weak(),
                );
            }
            ui.horizontal(|ui| {
                if ui
                    .add_enabled(can && !busy, egui::Button::new("Every environment"))
                    .on_hover_text(
                        "the shown design in each environment of the specialisation matrix, \
                         on the configuration's fresh trials",
                    )
                    .clicked()
                {
                    out.push(Action::Compare(CompareMode::Everywhere));
                }
                ui.separator();
                let l = ui.label("with");
                ui.add(
                    egui::TextEdit::singleline(&mut bench.compare_with)
                        .desired_width(220.0)
                        .hint_text(if page {
                            "212 bits"
                        } else {
                            "a run folder or 212 bits"
                        }),
                )
                .labelled_by(l.id);
                if ui
                    .add_enabled(
                        can && !busy && !bench.compare_with.trim().is_empty(),
                        egui::Button::new("Side by side"),
                    )
                    .on_hover_text(
                        "both designs in the shown environment on the same trials (same \
                         blocks, starts and noise)",
                    )
                    .clicked()
                {
                    out.push(Action::Compare(CompareMode::SideBySide(
                        bench.compare_with.trim().to_string(),
                    )));
                }
            });
            if busy {
                ui.label("running the trials...");
            }
            let Some(c) = &bench.compare else {
                return;
            };
            egui::Grid::new("hexevo-compare-table")
                .striped(true)
                .show(ui, |ui| {
                    for h in ["design", "environment", "success", "mean fitness"] {
                        ui.strong(h);
                    }
                    ui.end_row();
                    for (name, o) in &c.rows {
                        // A long run folder keeps its end (the run's own name) in the
                        // column; the whole path is on hover.
                        ui.label(short_name(name)).on_hover_text(name);
                        ui.label(&o.env.name);
                        ui.label(crate::render::compare::success_text(o));
                        ui.label(format!("{:.1}", o.fresh.mean_fitness));
                        ui.end_row();
                    }
                });
            if let Some(n) = &c.note {
                ui.label(RichText::new(n).weak());
            }
            if let Some(img) = &c.image {
                let tex = bench.compare_texture.get_or_insert_with(|| {
                    let size = [img.width() as usize, img.height() as usize];
                    let ci = egui::ColorImage::from_rgba_unmultiplied(size, img.as_raw());
                    ctx.load_texture("hexevo-compare", ci, egui::TextureOptions::LINEAR)
                });
                // Fitted to the room the window leaves below the table (resize the window
                // for a larger figure), so the whole figure is seen at once: at full size
                // it was cut off at the bottom of the screen.
                let aspect = img.height() as f32 / img.width() as f32;
                let max_h = ui.available_height().max(120.0);
                let w = ui.available_width().max(100.0).min(max_h / aspect);
                let r = ui.add(egui::Image::new((tex.id(), egui::vec2(w, w * aspect))));
                bench.compare_figure_rect = Some(r.rect);
            }
        });
    bench.compare_open = open;
}
