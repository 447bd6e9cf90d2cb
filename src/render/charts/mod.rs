//! Charts drawn with plotters on the CPU, apart from the wgpu renderer: learning curves
//! ([`curves`]), the replication study's charts ([`study`]) and a run's morphology over
//! generations ([`morphology`]), all on one pixel backend ([`backend`]) that places glyphs
//! as the bundled font says. They need no GPU and write PNGs directly; the colony scenes
//! and multi-panel figures are the renderer's ([`crate::render::hexevo`]).

pub mod backend;
pub mod curves;
pub mod morphology;
pub mod study;

use std::path::Path;

use image::RgbaImage;
use plotters::coord::Shift;
use plotters::prelude::*;

use backend::PlotBackend;

use crate::render::RenderError;

/// Draws a plot with `body` (on a white root, with the font size the figure's size gives)
/// and writes it to `path` as a PNG, atomically: the one frame of every plotters chart.
pub(crate) fn draw_png(
    width: u32,
    height: u32,
    path: &Path,
    body: impl FnOnce(&DrawingArea<PlotBackend<'_>, Shift>, f64) -> Result<(), String>,
) -> Result<(), RenderError> {
    draw_png_on(width, height, path, WHITE, body)
}

/// [`draw_png`] on a root filled with `page` (a dark theme's chart).
pub(crate) fn draw_png_on(
    width: u32,
    height: u32,
    path: &Path,
    page: RGBColor,
    body: impl FnOnce(&DrawingArea<PlotBackend<'_>, Shift>, f64) -> Result<(), String>,
) -> Result<(), RenderError> {
    register_plot_font();
    let err = |e: String| RenderError::Png {
        path: path.display().to_string(),
        message: e,
    };
    let mut buf = vec![255u8; width as usize * height as usize * 3];
    {
        let root = PlotBackend::with_buffer(&mut buf, (width, height)).into_drawing_area();
        root.fill(&page).map_err(|e| err(e.to_string()))?;
        let fs = (height.min(width) as f64 / 40.0).clamp(11.0, 24.0);
        body(&root, fs).map_err(err)?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    let rgb =
        image::RgbImage::from_raw(width, height, buf).ok_or_else(|| err("buffer size".into()))?;
    let rgba: RgbaImage = image::DynamicImage::ImageRgb8(rgb).to_rgba8();
    crate::render::save_png_atomic(&rgba, path)
}

/// Registers hexevo's font as plotters' "sans-serif" (once per process), so that charts
/// look the same on every machine (a browser has no registry: [`crate::platform`]).
pub(crate) fn register_plot_font() {
    crate::platform::register_plot_font(crate::render::text::FONT_BYTES);
}

/// A theme colour as plotters' colour.
pub(crate) fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

/// A chart's legend of its labelled series: lower right, on a white box `box_alpha` opaque
/// (a curve panel's lets more of its lines show through), at the chart's font size `fs`.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    fs: f64,
    box_alpha: f64,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", fs * 0.8))
        .background_style(WHITE.mix(box_alpha))
        .border_style(BLACK.mix(0.3))
        .draw()
        .map_err(|e| e.to_string())
}
