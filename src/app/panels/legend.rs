//! The colony view's legend: what the marks mean, in the theme's colours.

use egui::{RichText, Ui};

use super::swatch_ui;
use crate::app::view;
use crate::render::theme;

/// Draws the legend for the dark or the light theme.
pub fn ui(ui: &mut Ui, dark: bool) {
    let st = theme::style_for(dark);
    let c = view::color32_of;
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        for (col, text) in [
            (c(st.start_fill.with_alpha(1.0)), "start area"),
            (c(st.uv_light), "UV light = goal"),
            (c(st.ir_light), "IR light"),
            (c(st.block_fill), "block"),
            (c(st.tactile), "tactile"),
            (c(st.ir_sensor), "IR"),
            (c(st.uv_sensor), "UV sensor (detecting: drawn stronger)"),
            (c(crate::render::theme::time_color(0.0)), "path: start"),
            (c(crate::render::theme::time_color(1.0)), "end"),
        ] {
            swatch_ui(ui, col);
            ui.label(RichText::new(text).small());
        }
        ui.label(RichText::new("faint: other trials \u{b7} cm").small());
    });
}
