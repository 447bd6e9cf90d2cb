//! The Export animation panel: the shown design's replay, or the run's time-lapse, as an
//! animated GIF or PNG, drawn by the renderer of `hexevo render --animate` on a background
//! thread.

use std::path::{Path, PathBuf};

use egui::Ui;

use crate::app::action::Action;
use crate::app::workbench::AnimationFields;
use crate::render::anim_encode::FPS_RANGE;
use crate::render::animation::AnimationKind;

/// Draws the panel: `fields` are its own; `can_export` whether a design is shown; `busy`
/// whether an export is running.
pub fn ui(
    ui: &mut Ui,
    fields: &mut AnimationFields,
    run_dir: Option<&Path>,
    can_export: bool,
    busy: bool,
    out: &mut Vec<Action>,
) {
    if fields.path.is_empty() {
        let dir = run_dir.map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        fields.path = dir.join("replay.gif").display().to_string();
    }
    ui.horizontal(|ui| {
        for (kind, label, tip) in [
            (
                AnimationKind::Replay,
                "Replay",
                "the shown trial step by step, as the replay plays it",
            ),
            (
                AnimationKind::Timelapse,
                "Time-lapse",
                "the run's best design of each generation, on the same fresh trials",
            ),
        ] {
            if ui
                .selectable_label(fields.kind == kind, label)
                .on_hover_text(tip)
                .clicked()
            {
                fields.kind = kind;
                let other = match kind {
                    AnimationKind::Replay => "timelapse",
                    AnimationKind::Timelapse => "replay",
                };
                // Follow the kind in the default file name only.
                fields.path = fields.path.replace(other, kind.name());
            }
        }
    });
    ui.horizontal(|ui| {
        let l = ui.label("File");
        ui.add(egui::TextEdit::singleline(&mut fields.path).desired_width(170.0))
            .labelled_by(l.id)
            .on_hover_text(
                ".gif: animated GIF; .png: animated PNG (APNG, lossless, plays in browsers)",
            );
    });
    ui.horizontal(|ui| {
        ui.add(
            egui::DragValue::new(&mut fields.fps)
                .range(*FPS_RANGE.start()..=*FPS_RANGE.end())
                .suffix(" fps"),
        )
        .on_hover_text("frames per second");
        ui.add(
            egui::DragValue::new(&mut fields.frames)
                .range(2..=2000)
                .suffix(" frames"),
        )
        .on_hover_text("most frames: the steps or generations are subsampled evenly");
        ui.add(
            egui::DragValue::new(&mut fields.size)
                .range(64..=2048)
                .suffix(" px"),
        )
        .on_hover_text("side of the square frames");
    });
    let label = if busy {
        "Exporting..."
    } else {
        "Export animation"
    };
    if ui
        .add_enabled(can_export && !busy, egui::Button::new(label))
        .on_hover_text(
            "writes the file on a background thread, with the frames and encoders of \
             `hexevo render --animate`",
        )
        .clicked()
    {
        out.push(Action::ExportAnimation);
    }
}
