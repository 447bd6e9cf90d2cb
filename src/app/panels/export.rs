//! The Export panel: the shown design as a PNG figure, as `hexevo render --run` draws it.

use std::path::{Path, PathBuf};

use egui::{RichText, Ui};

use crate::app::action::Action;
use crate::error::Result;
use crate::render::Figure;

/// The Export panel's fields.
#[derive(Clone, Debug, Default)]
pub struct ExportFields {
    /// The PNG path field.
    pub path: String,
    /// The default the field shows until it is edited (`view.png` in the run folder).
    pub default: String,
}

/// Draws the panel: `fields` are its own; `can_save` whether a GPU and a design are there.
pub fn ui(
    ui: &mut Ui,
    fields: &mut ExportFields,
    run_dir: Option<&Path>,
    can_save: bool,
    out: &mut Vec<Action>,
) {
    if fields.path.is_empty() || fields.path == fields.default {
        let dir = run_dir.map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        fields.default = dir.join("view.png").display().to_string();
        fields.path = fields.default.clone();
    }
    ui.horizontal(|ui| {
        let l = ui.label("PNG");
        ui.add(egui::TextEdit::singleline(&mut fields.path).desired_width(160.0))
            .labelled_by(l.id);
        if ui
            .add_enabled(can_save, egui::Button::new("Save PNG"))
            .on_hover_text(
                "the shown design as a 1024 x 1024 figure (title, legend, the whole \
                 colony), as `hexevo render --run` draws it",
            )
            .clicked()
        {
            out.push(Action::SavePng(PathBuf::from(fields.path.trim())));
        }
    });
    if let Some(d) = run_dir {
        ui.label(RichText::new(format!("The run is saved continuously in {}", d.display())).weak());
    }
}

/// The Save PNG button: `fig` rendered offscreen on the window's GPU at `size` x `size`.
pub fn export_png(
    gpu: &egui_wgpu::RenderState,
    fig: &Figure,
    path: &Path,
    size: u32,
) -> Result<()> {
    let info = gpu.adapter.get_info();
    let ctx = crate::render::GpuContext {
        instance: gpu.instance.clone(),
        adapter: gpu.adapter.clone(),
        device: gpu.device.clone(),
        queue: gpu.queue.clone(),
        info: crate::render::AdapterSummary {
            name: info.name.clone(),
            device_type: info.device_type,
            backend: info.backend,
            driver: info.driver_info.clone(),
        },
    };
    render_figure_png(&ctx, fig, path, size)
}

/// Renders `fig` offscreen on `ctx` at `size` x `size` and saves it atomically: the Save
/// PNG button's path, testable without a window.
pub fn render_figure_png(
    ctx: &crate::render::GpuContext,
    fig: &Figure,
    path: &Path,
    size: u32,
) -> Result<()> {
    let img = crate::render::Offscreen::new(ctx).render_figure(fig, size, size)?;
    Ok(crate::render::save_png_atomic(&img, path)?)
}
