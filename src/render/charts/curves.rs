//! Learning curves (mean and best fitness per generation) of a run, of several
//! environments or of a sweep's cells, with optional bootstrap bands.

use std::path::Path;

use plotters::prelude::*;

use super::backend::PlotBackend;
use super::{draw_legend, rgb};
use crate::experiment::run::CurveRow;
use crate::render::theme;
use crate::render::RenderError;

/// One panel of learning curves: a title and `(generation, mean, best)` rows (the type the
/// experiment layer's pipelines hand their figure drawer).
pub use crate::experiment::pipeline::CurvePanel;

/// Per generation of a panel, the (low, high) interval around its mean and its best curve
/// (a sweep's 95% bootstrap interval over seeds).
pub type CurveBand = Vec<(u32, [f64; 2], [f64; 2])>;

/// Learning curves of one run or of several environments (mean and best per generation),
/// drawn with plotters on the CPU (no GPU needed).
pub fn plot_curves(
    panels: &[CurvePanel],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    plot_curves_with_bands(panels, &[], width, height, path)
}

/// [`plot_curves`] with a shaded band behind each curve of the panels that `bands` covers
/// (same order as `panels`).
pub fn plot_curves_with_bands(
    panels: &[CurvePanel],
    bands: &[CurveBand],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    plot_two_curves(panels, bands, ["mean", "best"], width, height, path)
}

/// [`plot_curves_with_bands`] with the legend's names of the two curves of every panel:
/// `labels[0]` for a row's first value (drawn in the mean's colour), `labels[1]` for its
/// second (the best's colour).
pub fn plot_two_curves(
    panels: &[CurvePanel],
    bands: &[CurveBand],
    labels: [&str; 2],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let options = CurvesOptions {
        labels,
        ..CurvesOptions::default()
    };
    plot_curves_figure(panels, bands, &options, width, height, path)
}

/// How a curves figure is drawn beyond its panels ([`plot_curves_figure`]).
#[derive(Clone, Debug)]
pub struct CurvesOptions<'a> {
    /// The legend's names of a row's two values (default `["mean", "best"]`).
    pub labels: [&'a str; 2],
    /// A title over all the panels (default none).
    pub title: Option<&'a str>,
    /// Whether every panel has the same y range (default false: each fits its own), so that
    /// panels compare at a glance.
    pub shared_y: bool,
}

impl Default for CurvesOptions<'_> {
    fn default() -> Self {
        Self {
            labels: ["mean", "best"],
            title: None,
            shared_y: false,
        }
    }
}

/// The y range `(low, high)` that fits a panel's curves and bands.
fn curve_y_range(rows: &[(u32, f64, f64)], band: Option<&CurveBand>) -> (f64, f64) {
    let band_hi = band.map_or(0.0, |b| {
        b.iter().map(|r| r.1[1].max(r.2[1])).fold(0.0, f64::max)
    });
    let band_lo = band.map_or(0.0, |b| {
        b.iter().map(|r| r.1[0].min(r.2[0])).fold(0.0, f64::min)
    });
    let ymax = rows.iter().map(|r| r.2).fold(band_hi, f64::max).max(1.0) * 1.05;
    let ymin = rows
        .iter()
        .map(|r| r.1)
        .fold(f64::INFINITY, f64::min)
        .min(band_lo)
        .min(0.0);
    (ymin, ymax)
}

/// Panels of two curves each, with bands, a title and shared axes as `options` says.
pub fn plot_curves_figure(
    panels: &[CurvePanel],
    bands: &[CurveBand],
    options: &CurvesOptions,
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let labels = options.labels;
    super::draw_png(width, height, path, |root, _| {
        let root = match options.title {
            Some(t) => titled(root, t, height)?,
            None => root.clone(),
        };
        let shared = options.shared_y.then(|| {
            panels
                .iter()
                .enumerate()
                .map(|(i, (_, rows))| curve_y_range(rows, bands.get(i)))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |a, b| {
                    (a.0.min(b.0), a.1.max(b.1))
                })
        });
        let (rows, cols, fs) = panel_grid(panels.len(), height);
        let areas = root.split_evenly((rows, cols));
        for (i, ((title, rows), area)) in panels.iter().zip(areas).enumerate() {
            let band = bands.get(i);
            let gmax = rows.iter().map(|r| r.0).max().unwrap_or(1).max(1);
            let (ymin, ymax) = shared.unwrap_or_else(|| curve_y_range(rows, band));
            let mut chart = generation_panel(&area, title, fs, gmax, (ymin, ymax), "fitness")?;
            let best = rgb(theme::CURVES_BEST_RGB);
            let mean = rgb(theme::CURVES_MEAN_RGB);
            if let Some(b) = band {
                for (k, colour) in [(0usize, mean), (1, best)] {
                    let iv = |r: &(u32, [f64; 2], [f64; 2])| if k == 0 { r.1 } else { r.2 };
                    let mut outline: Vec<(u32, f64)> = b.iter().map(|r| (r.0, iv(r)[1])).collect();
                    outline.extend(b.iter().rev().map(|r| (r.0, iv(r)[0])));
                    chart
                        .draw_series(std::iter::once(Polygon::new(
                            outline,
                            colour.mix(0.18).filled(),
                        )))
                        .map_err(|e| e.to_string())?;
                }
            }
            chart
                .draw_series(LineSeries::new(
                    rows.iter().map(|r| (r.0, r.2)),
                    best.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(labels[1])
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], best.stroke_width(2))
                });
            chart
                .draw_series(LineSeries::new(
                    rows.iter().map(|r| (r.0, r.1)),
                    mean.stroke_width(2),
                ))
                .map_err(|e| e.to_string())?
                .label(labels[0])
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], mean.stroke_width(2))
                });
            draw_legend(&mut chart, fs, 0.85)?;
        }
        Ok(())
    })
}

/// One curve of a comparison figure: its name (a sweep cell's id) and `(generation, value,
/// [low, high])` rows (a mean over seeds and its interval).
pub type NamedCurve = (String, Vec<(u32, f64, [f64; 2])>);

/// Panels (one per environment: a title and its curves) of several named curves each, one
/// colour per name across panels ([`theme::SWEEP_CELLS_RGB`], cycled), each with its band;
/// every panel on the same y range, under `title`. A sweep's `figures/cells.png`: what a
/// researcher compares first.
pub fn plot_named_curves(
    title: &str,
    y_desc: &str,
    panels: &[(String, Vec<NamedCurve>)],
    width: u32,
    height: u32,
    path: &Path,
) -> Result<(), RenderError> {
    let names: Vec<&str> = {
        let mut v: Vec<&str> = Vec::new();
        for (_, curves) in panels {
            for (n, _) in curves {
                if !v.contains(&n.as_str()) {
                    v.push(n);
                }
            }
        }
        v
    };
    let colour = |name: &str| {
        let k = names.iter().position(|n| *n == name).unwrap_or(0);
        rgb(theme::SWEEP_CELLS_RGB[k % theme::SWEEP_CELLS_RGB.len()])
    };
    let all = || {
        panels
            .iter()
            .flat_map(|(_, c)| c)
            .flat_map(|(_, rows)| rows)
    };
    let ymax = all().map(|r| r.1.max(r.2[1])).fold(1.0, f64::max) * 1.05;
    let ymin = all().map(|r| r.1.min(r.2[0])).fold(0.0, f64::min);
    let gmax = all().map(|r| r.0).max().unwrap_or(1).max(1);
    super::draw_png(width, height, path, |root, _| {
        let root = titled(root, title, height)?;
        let (rows, cols, fs) = panel_grid(panels.len(), height);
        let areas = root.split_evenly((rows, cols));
        for ((panel_title, curves), area) in panels.iter().zip(areas) {
            let mut chart = generation_panel(&area, panel_title, fs, gmax, (ymin, ymax), y_desc)?;
            for (name, rows) in curves {
                let c = colour(name);
                let mut outline: Vec<(u32, f64)> = rows.iter().map(|r| (r.0, r.2[1])).collect();
                outline.extend(rows.iter().rev().map(|r| (r.0, r.2[0])));
                chart
                    .draw_series(std::iter::once(Polygon::new(outline, c.mix(0.15).filled())))
                    .map_err(|e| e.to_string())?;
            }
            for (name, rows) in curves {
                let c = colour(name);
                chart
                    .draw_series(LineSeries::new(
                        rows.iter().map(|r| (r.0, r.1)),
                        c.stroke_width(2),
                    ))
                    .map_err(|e| e.to_string())?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                    });
            }
            draw_legend(&mut chart, fs, 0.85)?;
        }
        Ok(())
    })
}

/// A figure's panels as a grid: `(rows, columns, font size)` for `n` panels in a figure
/// `height` pixels tall (up to 4 panels in 2 columns, more in 3).
fn panel_grid(n: usize, height: u32) -> (usize, usize, f64) {
    let n = n.max(1);
    let cols = if n > 4 {
        3
    } else if n > 1 {
        2
    } else {
        1
    };
    let rows = n.div_ceil(cols);
    let fs = (height as f64 / rows as f64 / 18.0).clamp(11.0, 28.0);
    (rows, cols, fs)
}

/// The chart of one curve panel: `title` over it, generations `0..gmax` along x, `y` (low,
/// high) up the side described as `y_desc`, and its grid drawn, at the panel's font size
/// `fs`. The one frame of every learning-curve panel.
fn generation_panel<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    fs: f64,
    gmax: u32,
    (ymin, ymax): (f64, f64),
    y_desc: &str,
) -> Result<GenerationChart<'a, DB>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", fs * 1.2))
        .margin(fs * 0.6)
        .x_label_area_size(fs * 2.4)
        .y_label_area_size(fs * 4.0)
        .build_cartesian_2d(0u32..gmax, ymin..ymax)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc("generation")
        .y_desc(y_desc)
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", fs * 0.8))
        .axis_desc_style(("sans-serif", fs * 0.9))
        .light_line_style(rgb(theme::CURVES_GRID_RGB))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(chart)
}

/// A learning-curve panel's chart: generations along x, fitness up the side.
type GenerationChart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordu32, plotters::coord::types::RangedCoordf64>,
>;

/// `root` under a title sized for a figure `height` pixels tall (with room above it).
fn titled<'a>(
    root: &DrawingArea<PlotBackend<'a>, plotters::coord::Shift>,
    title: &str,
    height: u32,
) -> Result<DrawingArea<PlotBackend<'a>, plotters::coord::Shift>, String> {
    let size = (height as f64 / 32.0).clamp(14.0, 30.0);
    root.margin(size * 0.5, 0.0, 0.0, 0.0)
        .titled(title, ("sans-serif", size))
        .map_err(|e| e.to_string())
}

/// `(generation, mean, best)` of a run's curve.
pub fn curve_points(rows: &[CurveRow]) -> Vec<(u32, f64, f64)> {
    rows.iter()
        .map(|r| (r.generation, r.mean, r.best))
        .collect()
}
