//! The Compare window: the shown design in every environment (the specialisation matrix's
//! row, seen: small multiples with success rates), or beside a second design in the shown
//! environment on the same trials. The trials run on a background thread; the figure is
//! `hexevo compare --out`'s.

use egui::{Context, RichText};

use crate::app::action::Action;
use crate::app::workbench::{CompareMode, Workbench};

/// Draws the window while it is open: `can` whether a design is shown.
pub fn window(ctx: &Context, bench: &mut Workbench, can: bool, out: &mut Vec<Action>) {
    let mut open = bench.compare_open;
    egui::Window::new("Compare")
        .open(&mut open)
        .default_size([760.0, 600.0])
        .default_pos([10.0, 40.0])
        .show(ctx, |ui| {
            let busy = bench.compare_job.is_some();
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
                        .hint_text("a run folder or 212 bits"),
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
                        ui.label(name);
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
                let w = ui.available_width().max(100.0);
                let aspect = img.height() as f32 / img.width() as f32;
                ui.add(egui::Image::new((tex.id(), egui::vec2(w, w * aspect))));
            }
        });
    bench.compare_open = open;
}
